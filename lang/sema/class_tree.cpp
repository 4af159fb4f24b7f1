#include "lang/sema/class_tree.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace lbrm::sema {

const ElementEntry* ClassNode::find_local(std::string_view name) const {
    auto it = name_to_element.find(std::string(name));
    return it == name_to_element.end() ? nullptr : &elements[it->second];
}

std::size_t edit_distance(std::string_view a, std::string_view b, std::size_t limit) {
    if (a.size() > b.size() + limit || b.size() > a.size() + limit) return limit + 1;
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        std::size_t row_min = cur[0];
        for (std::size_t j = 1; j <= b.size(); ++j) {
            std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
            row_min = std::min(row_min, cur[j]);
        }
        if (row_min > limit) return limit + 1;
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

namespace {

std::shared_ptr<ast::ClassDef> synthetic_enum(const char* name,
                                              std::initializer_list<const char*> lits) {
    auto d = std::make_shared<ast::ClassDef>();
    d->form = ast::ClassDef::Form::Enumeration;
    d->restriction = ast::Restriction::Type;
    d->name.text = name;
    for (const char* l : lits) {
        ast::EnumLiteral lit;
        lit.name.text = l;
        d->literals.push_back(lit);
    }
    return d;
}

std::vector<std::shared_ptr<ast::ClassDef>>& synthetic_defs() {
    static std::vector<std::shared_ptr<ast::ClassDef>> defs = {
        synthetic_enum("StateSelect", {"never", "avoid", "default", "prefer", "always"}),
        synthetic_enum("AssertionLevel", {"error", "warning"}),
    };
    return defs;
}

}  // namespace

ClassTree::ClassTree(library::Library& lib, syntax::Diagnostics& diags) : lib_(lib), diags_(diags) {
    const char* names[] = {"", "Real", "Integer", "Boolean", "String", "", "StateSelect",
                           "AssertionLevel", ""};
    for (int i = 1; i <= 4; ++i) {
        ClassNode* n = new_node();
        n->name = names[i];
        n->builtin = static_cast<BuiltinType>(i);
        n->restriction = ast::Restriction::Type;
        n->elaborated = true;
        builtins_[i] = n;
    }
    for (int i = 6; i <= 7; ++i) {
        ClassNode* n = make_node(synthetic_defs()[static_cast<std::size_t>(i - 6)].get(), nullptr);
        builtins_[i] = n;
    }
}

ClassNode* ClassTree::new_node() {
    nodes_.emplace_back();
    return &nodes_.back();
}

ClassNode* ClassTree::builtin(BuiltinType t) { return builtins_[static_cast<int>(t)]; }

ClassNode* ClassTree::builtin_by_name(std::string_view name) {
    if (name == "Real") return builtins_[1];
    if (name == "Integer") return builtins_[2];
    if (name == "Boolean") return builtins_[3];
    if (name == "String") return builtins_[4];
    if (name == "StateSelect") return builtins_[6];
    if (name == "AssertionLevel") return builtins_[7];
    return nullptr;
}

ClassNode* ClassTree::make_node(const ast::ClassDef* def, ClassNode* parent,
                                std::vector<std::pair<std::string, ModPtr>> redeclares) {
    if (redeclares.empty() && parent) {
        auto it = parent->nested.find(def);
        if (it != parent->nested.end()) return it->second;
    }
    ClassNode* n = new_node();
    n->def = def;
    n->parent = parent;
    n->name = parent && !parent->name.empty() ? parent->name + "." + def->name.text
                                              : def->name.text;
    n->restriction = def->restriction;
    n->is_partial = def->partial;
    n->is_encapsulated = def->encapsulated;
    n->redeclares = std::move(redeclares);
    if (def->form == ast::ClassDef::Form::Enumeration) {
        n->builtin = BuiltinType::Enumeration;
        n->enum_node = n;
    }
    if (n->redeclares.empty() && parent) parent->nested.emplace(def, n);
    return n;
}

ClassNode* ClassTree::resolve_qualified(std::string_view dotted) {
    std::size_t pos = 0;
    ClassNode* cur = nullptr;
    while (pos <= dotted.size()) {
        std::size_t dot = dotted.find('.', pos);
        std::string_view part = dotted.substr(pos, dot == std::string_view::npos ? dotted.npos
                                                                                 : dot - pos);
        if (!cur) {
            auto it = top_level_.find(std::string(part));
            if (it != top_level_.end()) {
                cur = it->second;
            } else {
                auto def = lib_.top_level(part);
                if (!def) return builtin_by_name(part);
                cur = make_node(def.get(), nullptr);
                top_level_.emplace(std::string(part), cur);
            }
        } else {
            const ElementEntry* e = find_member(cur, part);
            if (!e || !e->is_class) return nullptr;
            cur = class_of(*e, cur);
            if (!cur) return nullptr;
        }
        if (dot == std::string_view::npos) break;
        pos = dot + 1;
    }
    return cur;
}

void ClassTree::add_entry(ClassNode* c, ElementEntry e) {
    std::string key = e.name;
    c->name_to_element[key] = c->elements.size();
    c->elements.push_back(std::move(e));
}

const ElementEntry* ClassTree::find_member(ClassNode* c, std::string_view name) {
    if (!c) return nullptr;
    if (c->elaborating && c->def) {
        // a lookup into a class from inside its own elaboration (e.g. the base of a nested
        // class's extends): its local classes are known already
        if (const ElementEntry* e = c->find_local(name)) return e;
        for (const auto& el : c->def->elements) {
            if (el->kind != ast::ElementKind::Class || el->name.text != name || !el->class_def)
                continue;
            ElementEntry e;
            e.name = el->name.text;
            e.element = el.get();
            e.scope = c;
            e.is_class = true;
            e.visibility = el->visibility;
            e.class_def = el->class_def.get();
            for (const auto& r : c->redeclares) {
                if (r.first == e.name) {
                    e.redeclared = r.second->redeclare;
                    e.redeclare_env = r.second->env;
                }
            }
            c->early.push_back(std::move(e));
            return &c->early.back();
        }
        if (c->restriction != ast::Restriction::Package) return nullptr;
    }
    if (!c->elaborating) elaborate(c);
    if (const ElementEntry* e = c->find_local(name)) return e;
    if (c->def && c->restriction == ast::Restriction::Package) {
        auto fit = c->folder_members.find(std::string(name));
        if (fit != c->folder_members.end()) return c->find_local(name);
        auto def = lib_.folder_member(*c->def, name);
        if (def) {
            ElementEntry e;
            e.name = std::string(name);
            e.scope = c;
            e.is_class = true;
            e.class_def = def.get();
            e.cls = make_node(def.get(), c);
            e.cls->from_library_folder = true;
            c->folder_members.emplace(std::string(name), e.cls);
            add_entry(c, std::move(e));
            return c->find_local(name);
        }
    }
    return nullptr;
}

ClassNode* ClassTree::class_of(const ElementEntry& e, ClassNode* owner) {
    (void)owner;
    if (e.cls) return e.cls;
    auto& me = const_cast<ElementEntry&>(e);
    if (e.redeclared && e.redeclared->class_def) {
        ClassNode* p = e.redeclare_env.cls;
        me.cls = make_node(e.redeclared->class_def.get(), p);
        const ast::Element* orig = e.element;
        if (orig && !orig->replaceable) {
            diags_.error("S025", e.redeclared->span,
                         fmt::format("class `{}` is not replaceable and cannot be redeclared",
                                     e.name));
            diags_.note(orig->span, "declared");
        } else if (orig && orig->final) {
            diags_.error("S021", e.redeclared->span,
                         fmt::format("final class `{}` cannot be redeclared", e.name));
        } else if (orig) {
            ClassNode* constraining =
                orig->constrainedby ? lookup_class(e.scope, orig->constrainedby->type, false)
                : e.class_def       ? make_node(e.class_def, e.scope)
                                    : nullptr;
            if (constraining && !is_subtype(me.cls, constraining)) {
                diags_.error("S026", e.redeclared->span,
                             fmt::format("redeclared class `{}` is not a subtype of the "
                                         "constraining class `{}`",
                                         me.cls->name, constraining->name));
            }
        }
        return me.cls;
    }
    if (e.class_def) me.cls = make_node(e.class_def, e.scope);
    if (me.cls && e.element && e.element->constrainedby) {
        ClassNode* constraining = lookup_class(e.scope, e.element->constrainedby->type, false);
        if (constraining && !is_subtype(me.cls, constraining)) {
            diags_.error("S026", e.element->span,
                         fmt::format("replaceable class `{}` is not a subtype of its constraining "
                                     "class `{}`",
                                     me.cls->name, constraining->name));
        }
    }
    return me.cls;
}

bool ClassTree::is_subtype(ClassNode* derived, ClassNode* base) {
    if (!derived || !base || derived == base) return true;
    elaborate(derived);
    elaborate(base);
    if (base->builtin != BuiltinType::None || derived->builtin != BuiltinType::None)
        return base->builtin == derived->builtin;
    for (const auto& e : base->elements) {
        if (e.is_class || e.visibility != ast::Visibility::Public || !e.element) continue;
        const ElementEntry* d = derived->find_local(e.name);
        if (!d || d->is_class || !d->element) return false;
        if (d->element->dims.size() + d->element->type_dims.size() !=
            e.element->dims.size() + e.element->type_dims.size())
            return false;
    }
    return true;
}

bool ClassTree::elaborate(ClassNode* c) {
    if (!c) return false;
    if (c->elaborated) return true;
    if (c->elaborating) {
        diags_.error("S009", c->def ? c->def->name.span : syntax::Span{},
                     fmt::format("class `{}` inherits from itself", c->name));
        return false;
    }
    if (elaboration_depth_ > max_depth) {
        diags_.error("S010", c->def ? c->def->name.span : syntax::Span{},
                     fmt::format("class nesting limit of {} exceeded in `{}`", max_depth, c->name));
        return false;
    }
    c->elaborating = true;
    ++elaboration_depth_;
    if (c->def) {
        switch (c->def->form) {
        case ast::ClassDef::Form::Short: elaborate_short(c); break;
        case ast::ClassDef::Form::Enumeration: {
            std::int64_t k = 0;
            for (const auto& lit : c->def->literals) {
                ElementEntry e;
                e.name = lit.name.text;
                e.scope = c;
                e.enum_index = ++k;
                if (c->find_local(e.name)) {
                    diags_.error("S006", lit.name.span,
                                 fmt::format("duplicate enumeration literal `{}`", e.name));
                    continue;
                }
                add_entry(c, std::move(e));
            }
            if (c->def->enum_colon) c->has_unsupported = true;  // reported where instantiated
            break;
        }
        case ast::ClassDef::Form::Der:
            diags_.error("S001", c->def->span, "unsupported: der short class definitions");
            c->has_unsupported = true;
            break;
        default: elaborate_long(c); break;
        }
    }
    --elaboration_depth_;
    c->elaborating = false;
    c->elaborated = true;
    return true;
}

namespace {

// Which kinds of class may be a base of which (Modelica 3.6 table 7.1, essentials).
bool base_kind_allowed(const ClassNode* derived, const ClassNode* base) {
    using R = ast::Restriction;
    R d = derived->restriction;
    if (base->builtin != BuiltinType::None)
        return d == R::Type || d == R::Connector || d == R::Class;
    R b = base->restriction;
    if (d == R::Class || b == R::Class) return true;
    switch (d) {
    case R::Package: return b == R::Package;
    case R::Function: return b == R::Function;
    case R::OperatorFunction: return b == R::Function || b == R::OperatorFunction;
    case R::Type: return b == R::Type;
    case R::Record: return b == R::Record;
    case R::OperatorRecord: return b == R::OperatorRecord;
    case R::Connector: return b == R::Connector || b == R::Record || b == R::Type;
    case R::ExpandableConnector: return b == R::ExpandableConnector;
    case R::Block: return b == R::Block || b == R::Record;
    case R::Model: return b == R::Model || b == R::Block || b == R::Record;
    case R::Operator: return b == R::Operator;
    default: return true;
    }
}

std::vector<std::pair<std::string, ModPtr>> class_redeclares_of(const ModPtr& m) {
    std::vector<std::pair<std::string, ModPtr>> r;
    if (!m) return r;
    for (const auto& [n, sm] : m->subs)
        if (sm && sm->redeclare && sm->redeclare->kind == ast::ElementKind::Class)
            r.emplace_back(n, sm);
    return r;
}

}  // namespace

void ClassTree::elaborate_short(ClassNode* c) {
    const ast::ClassDef& d = *c->def;
    ClassNode* scope = c->parent;
    ClassNode* base = nullptr;
    if (scope) {
        base = lookup_class(scope, d.base);
    } else {
        // top-level short class: look up from the top
        base = lookup_class(nullptr, d.base);
    }
    if (!base) return;
    if (base == c) {
        diags_.error("S009", d.base.span, fmt::format("class `{}` is defined by itself", c->name));
        return;
    }
    ModPtr mod = mod_from_ast(d.mod.get(), Env{scope, nullptr, false}, diags_);
    auto redecl = class_redeclares_of(mod);
    if (!redecl.empty() && base->def) base = make_node(base->def, base->parent, redecl);
    if (!elaborate(base)) return;
    if (!base_kind_allowed(c, base)) {
        diags_.error("S015", d.base.span,
                     fmt::format("a {} cannot be defined as {} `{}`",
                                 ast::restriction_keyword(c->restriction),
                                 base->builtin != BuiltinType::None
                                     ? "builtin type"
                                     : ast::restriction_keyword(base->restriction),
                                 base->name));
        return;
    }
    c->bases.push_back(base);
    c->builtin = base->builtin;
    c->enum_node = base->enum_node;
    if (base->builtin != BuiltinType::None) {
        c->type_mod = merge_mods(mod, base->type_mod, diags_);
    } else {
        c->type_mod = base->type_mod;
    }
    for (const auto& dim : d.short_dims) c->type_dims.push_back(DimSpec{dim, Env{scope, nullptr}});
    for (const auto& dim : base->type_dims) c->type_dims.push_back(dim);
    c->type_prefix = base->type_prefix;
    if (d.short_prefix.causality != ast::Causality::None)
        c->type_prefix.causality = d.short_prefix.causality;
    if (d.short_prefix.variability != ast::Variability::Continuous)
        c->type_prefix.variability = d.short_prefix.variability;
    if (d.short_prefix.connector != ast::ConnectorKind::None)
        c->type_prefix.connector = d.short_prefix.connector;
    c->is_partial = d.partial || (base->is_partial && false);
    for (const ElementEntry& be : base->elements) {
        ElementEntry e = be;
        e.inherited = true;
        if (mod && base->builtin == BuiltinType::None) {
            e.inherited_mod = merge_mods(mod->find_ptr(be.name), be.inherited_mod, diags_);
        }
        add_entry(c, std::move(e));
    }
    if (mod && base->builtin == BuiltinType::None) {
        for (const auto& [n, sm] : mod->subs) {
            if (!base->find_local(n) && !find_member(base, n)) {
                diags_.error("S022", sm->span,
                             fmt::format("modified element `{}` not found in `{}`", n, base->name));
            }
        }
    }
    c->equations = base->equations;
    c->algorithms = base->algorithms;
}

void ClassTree::elaborate_long(ClassNode* c) {
    const ast::ClassDef& d = *c->def;
    // names declared in this class's own text (to route class redeclarations to bases)
    auto declared_here = [&](std::string_view n) {
        for (const auto& el : d.elements)
            if ((el->kind == ast::ElementKind::Component || el->kind == ast::ElementKind::Class) &&
                el->name.text == n && !el->redeclare)
                return true;
        return false;
    };
    std::vector<std::pair<std::string, ModPtr>> pass_down;
    for (const auto& r : c->redeclares)
        if (!declared_here(r.first)) pass_down.push_back(r);
    // `redeclare model M = B;` as an element redeclares the inherited class for the bases too
    for (const auto& el : d.elements) {
        if (el->kind != ast::ElementKind::Class || !el->redeclare || !el->class_def ||
            el->class_def->form == ast::ClassDef::Form::ExtendsLong)
            continue;
        bool outer_wins = false;
        for (const auto& r : c->redeclares) outer_wins = outer_wins || r.first == el->name.text;
        if (outer_wins) continue;
        auto m = std::make_shared<Mod>();
        m->env = Env{c, nullptr, false};
        m->redeclare = el.get();
        m->replaceable_again = el->replaceable;
        m->span = el->span;
        pass_down.emplace_back(el->name.text, m);
    }

    if (d.form == ast::ClassDef::Form::ExtendsLong) {
        // `model extends X ... end X;`: the inherited X of the enclosing class is the base
        ClassNode* base = nullptr;
        if (c->parent) {
            for (ClassNode* pb : c->parent->bases) {
                const ElementEntry* e = find_member(pb, d.name.text);
                if (e && e->is_class) {
                    base = class_of(*e, pb);
                    break;
                }
            }
        }
        if (!base) {
            diags_.error("S003", d.name.span,
                         fmt::format("class extends `{}`: no inherited class of that name",
                                     d.name.text));
        } else if (elaborate(base)) {
            ModPtr mod = mod_from_ast(d.mod.get(), Env{c, nullptr, true}, diags_);
            c->bases.push_back(base);
            c->builtin = base->builtin;
            c->enum_node = base->enum_node;
            c->type_mod = base->type_mod;
            c->type_dims = base->type_dims;
            for (const ElementEntry& be : base->elements) {
                ElementEntry e = be;
                e.inherited = true;
                e.inherited_mod = merge_mods(mod ? mod->find_ptr(be.name) : nullptr,
                                             be.inherited_mod, diags_);
                add_entry(c, std::move(e));
            }
            c->equations = base->equations;
            c->algorithms = base->algorithms;
        }
    }

    for (const auto& elp : d.elements) {
        const ast::Element& el = *elp;
        switch (el.kind) {
        case ast::ElementKind::Import: break;
        case ast::ElementKind::Extends: {
            if (el.type.parts.size() == 1 && el.type.parts[0].name.text == "ExternalObject") {
                // 12.9.7: a class extending ExternalObject is an external object class; the
                // whole class is outside the subset, so report it at the class and mark it
                diags_.error("S001", d.name.span,
                             fmt::format("unsupported: external objects (`{}` extends "
                                         "`ExternalObject`)",
                                         c->name));
                c->has_unsupported = true;
                break;
            }
            ClassNode* base = nullptr;
            // the base name is looked up without the inherited elements of this class (5.6.1)
            {
                const std::string& first = el.type.parts.empty() ? std::string()
                                                                  : el.type.parts[0].name.text;
                const ast::ClassDef* local = nullptr;
                for (const auto& e2 : d.elements)
                    if (e2->kind == ast::ElementKind::Class && e2->name.text == first &&
                        e2->class_def)
                        local = e2->class_def.get();
                ClassNode* local_node = nullptr;
                if (!local && !el.type.global && c->restriction == ast::Restriction::Package) {
                    auto fit = c->folder_members.find(first);
                    if (fit != c->folder_members.end()) {
                        local_node = fit->second;
                    } else if (auto fdef = lib_.folder_member(d, first)) {
                        local = fdef.get();
                    }
                }
                if ((local || local_node) && !el.type.global) {
                    base = local_node ? local_node : make_node(local, c);
                    for (std::size_t i = 1; base && i < el.type.parts.size(); ++i) {
                        const ElementEntry* m = find_member(base, el.type.parts[i].name.text);
                        base = m && m->is_class ? class_of(*m, base) : nullptr;
                    }
                    if (!base)
                        diags_.error("S003", el.type.span,
                                     fmt::format("unknown class `{}`",
                                                 el.type.parts.back().name.text));
                } else {
                    ClassNode* icls = nullptr;
                    if (!el.type.global) lookup_import(c, first, &icls);
                    if (icls) {
                        base = icls;
                        for (std::size_t i = 1; base && i < el.type.parts.size(); ++i) {
                            const ElementEntry* m = find_member(base, el.type.parts[i].name.text);
                            base = m && m->is_class ? class_of(*m, base) : nullptr;
                        }
                    } else {
                        base = lookup_class(c->parent, el.type);
                    }
                }
            }
            if (!base) break;
            if (base == c) {
                diags_.error("S009", el.type.span,
                             fmt::format("class `{}` extends itself", c->name));
                break;
            }
            ModPtr mod = mod_from_ast(el.mod.get(), Env{c, nullptr, true}, diags_);
            auto redecl = class_redeclares_of(mod);
            for (const auto& r : pass_down) redecl.push_back(r);
            if (!redecl.empty() && base->def) base = make_node(base->def, base->parent, redecl);
            if (!elaborate(base)) break;
            if (!base_kind_allowed(c, base)) {
                diags_.error("S015", el.type.span,
                             fmt::format("a {} cannot extend {} `{}`",
                                         ast::restriction_keyword(c->restriction),
                                         base->builtin != BuiltinType::None
                                             ? "builtin type"
                                             : ast::restriction_keyword(base->restriction),
                                         base->name));
                break;
            }
            if (base->builtin == BuiltinType::None &&
                (base->type_prefix.causality != ast::Causality::None ||
                 base->type_prefix.variability != ast::Variability::Continuous) &&
                !base->elements.empty()) {
                diags_.error("S015", el.type.span,
                             fmt::format("cannot extend `{}`: a class with type prefixes and "
                                         "components",
                                         base->name));
                break;
            }
            c->bases.push_back(base);
            if (base->builtin != BuiltinType::None) {
                c->builtin = base->builtin;
                c->enum_node = base->enum_node;
                c->type_mod = merge_mods(mod, base->type_mod, diags_);
                c->type_dims = base->type_dims;
                break;
            }
            if (base->type_mod) c->type_mod = base->type_mod;
            for (const ElementEntry& be : base->elements) {
                ElementEntry e = be;
                e.inherited = true;
                if (el.visibility == ast::Visibility::Protected)
                    e.visibility = ast::Visibility::Protected;  // `protected extends B;`
                e.inherited_mod =
                    merge_mods(mod ? mod->find_ptr(be.name) : nullptr, be.inherited_mod, diags_);
                if (const ElementEntry* old = c->find_local(be.name)) {
                    if (old->element == be.element && old->class_def == be.class_def) continue;
                    // identical duplicates are allowed (7.1), others conflict
                    bool same = false;
                    if (old->element && be.element) {
                        const auto& src = lib_.sources();
                        auto text = [&](syntax::Span s) -> std::string {
                            if (!s.valid() || s.file >= src.size()) return {};
                            const std::string& t = src.file(s.file).text();
                            if (s.end > t.size() || s.begin > s.end) return {};
                            return t.substr(s.begin, s.end - s.begin);
                        };
                        same = text(old->element->span) == text(be.element->span) &&
                               !text(be.element->span).empty() && !e.inherited_mod &&
                               !old->inherited_mod;
                    }
                    if (!same) {
                        diags_.error("S007", el.span,
                                     fmt::format("inherited element `{}` conflicts with another "
                                                 "declaration of the same name",
                                                 be.name));
                        if (old->element) diags_.note(old->element->span, "other declaration");
                    }
                    continue;
                }
                add_entry(c, std::move(e));
            }
            if (mod) {
                for (const auto& [n, sm] : mod->subs) {
                    if (!base->find_local(n)) {
                        diags_.error("S022", sm->span,
                                     fmt::format("modified element `{}` not found in `{}`", n,
                                                 base->name));
                    } else if (base->find_local(n)->visibility == ast::Visibility::Protected &&
                               false) {
                    }
                }
            }
            for (const auto& eq : base->equations) c->equations.push_back(eq);
            for (const auto& al : base->algorithms) c->algorithms.push_back(al);
            break;
        }
        case ast::ElementKind::Component:
        case ast::ElementKind::Class: {
            if (el.kind == ast::ElementKind::Component && c->restriction == ast::Restriction::Type) {
                diags_.error("S033", d.name.span,
                             fmt::format("type `{}` cannot have components; it can only extend "
                                         "a predefined type, an enumeration or an array of them",
                                         c->name));
                diags_.note(el.name.span, "component");
                break;
            }
            if (el.kind == ast::ElementKind::Component &&
                c->restriction == ast::Restriction::Package &&
                el.prefix.variability != ast::Variability::Constant) {
                diags_.error("S033", el.name.span,
                             fmt::format("package `{}` may only hold classes and constants, not "
                                         "`{}`",
                                         c->name, el.name.text));
                // kept as a member so that uses of it add no "unknown" follow-on errors
            }
            // a type or record with a function equalityConstraint is overdetermined (9.4); the
            // flattener recognizes it by that member (flatten/overdetermined.cpp)
            if (el.kind == ast::ElementKind::Class &&
                (el.name.text == "Real" || el.name.text == "Integer" ||
                 el.name.text == "Boolean" || el.name.text == "String" ||
                 el.name.text == "ExternalObject")) {
                diags_.error("S006", el.name.span,
                             fmt::format("`{}` is a reserved name of a builtin type",
                                         el.name.text));
                break;
            }
            ElementEntry e;
            e.name = el.name.text;
            e.element = &el;
            e.scope = c;
            e.visibility = el.visibility;
            if (el.kind == ast::ElementKind::Class) {
                e.is_class = true;
                e.class_def = el.class_def.get();
                if (el.class_def && el.class_def->form == ast::ClassDef::Form::ExtendsLong) {
                    // class extends: replaces the inherited class of that name
                    if (const ElementEntry* old = c->find_local(e.name)) {
                        auto idx = c->name_to_element[e.name];
                        (void)old;
                        c->elements[idx] = e;
                        break;
                    }
                }
            }
            for (const auto& r : c->redeclares) {
                if (r.first == e.name && e.is_class) {
                    e.redeclared = r.second->redeclare;
                    e.redeclare_env = r.second->env;
                }
            }
            if (const ElementEntry* old = c->find_local(e.name)) {
                auto idx = c->name_to_element[e.name];
                if (el.redeclare && old->inherited) {
                    if (old->visibility != el.visibility) {
                        diags_.error("S025", el.span,
                                     fmt::format("redeclaration of `{}` changes its visibility",
                                                 e.name));
                    }
                    if (old->element && !old->element->replaceable) {
                        diags_.error("S025", el.span,
                                     fmt::format("`{}` is not replaceable and cannot be "
                                                 "redeclared",
                                                 e.name));
                    }
                    e.inherited_mod = old->inherited_mod;
                    c->elements[idx] = e;
                    break;
                }
                bool same_text = false;
                if (old->inherited && old->element) {
                    const auto& src = lib_.sources();
                    auto text = [&](syntax::Span s) -> std::string {
                        if (!s.valid() || s.file >= src.size()) return {};
                        const std::string& t = src.file(s.file).text();
                        if (s.end > t.size() || s.begin > s.end) return {};
                        return t.substr(s.begin, s.end - s.begin);
                    };
                    same_text = text(old->element->span) == text(el.span) && !old->inherited_mod;
                }
                if (!same_text) {
                    diags_.error("S006", el.name.span,
                                 fmt::format("duplicate declaration of `{}`", e.name));
                    if (old->element) diags_.note(old->element->name.span, "previous declaration");
                }
                break;
            }
            add_entry(c, std::move(e));
            break;
        }
        }
    }
    for (const auto& sec : d.equations) c->equations.emplace_back(&sec, c);
    for (const auto& sec : d.algorithms) c->algorithms.emplace_back(&sec, c);
    if (d.has_external) {
        diags_.error("S001", d.external_span, "unsupported: external functions");
        c->has_unsupported = true;
    }
}

bool ClassTree::package_like(ClassNode* c) {
    if (!c) return true;
    if (c->restriction == ast::Restriction::Package || c->builtin != BuiltinType::None)
        return true;
    elaborate(c);
    for (const auto& e : c->elements)
        if (!e.is_class && e.element && e.element->prefix.variability != ast::Variability::Constant)
            return false;
    return true;
}

bool ClassTree::member_step_ok(ClassNode* cur, const ElementEntry* m, syntax::Span span,
                               bool report) {
    if (m->visibility == ast::Visibility::Protected) {
        if (report)
            diags_.error("S008", span,
                         fmt::format("`{}` is protected in `{}`", m->name, cur->name));
        return false;
    }
    if (m->enum_index > 0) return true;
    bool encapsulated = m->is_class && ((m->class_def && m->class_def->encapsulated) ||
                                        (m->cls && m->cls->is_encapsulated));
    if (!encapsulated && !package_like(cur)) {
        if (report)
            diags_.error("S017", span,
                         fmt::format("`{}` cannot be looked up inside `{}`: a {} that is not a "
                                     "package gives access to encapsulated elements only (5.3.2)",
                                     m->name, cur->name, "class"));
        return false;
    }
    return true;
}

const ElementEntry* ClassTree::lookup_import(ClassNode* c, std::string_view name,
                                             ClassNode** cls_out) {
    if (!c->def) return nullptr;
    // two imports making the same name visible conflict (13.2.1)
    {
        int count = 0;
        for (const auto& elp : c->def->elements) {
            const ast::Element& el = *elp;
            if (el.kind != ast::ElementKind::Import || el.type.parts.empty()) continue;
            if (el.import_kind == ast::ImportKind::Renaming) count += el.name.text == name;
            else if (el.import_kind == ast::ImportKind::Qualified)
                count += el.type.parts.back().name.text == name;
            else if (el.import_kind == ast::ImportKind::Single)
                for (const auto& n : el.import_names) count += n.text == name;
        }
        if (count > 1) {
            diags_.error("S016", c->def->name.span,
                         fmt::format("conflicting imports of `{}` in `{}`", name, c->name));
            return nullptr;
        }
    }
    for (const auto& elp : c->def->elements) {
        const ast::Element& el = *elp;
        if (el.kind != ast::ElementKind::Import) continue;
        auto resolve_path = [&](std::size_t nparts) -> ClassNode* {
            ClassNode* cur = nullptr;
            for (std::size_t i = 0; i < nparts; ++i) {
                const std::string& p = el.type.parts[i].name.text;
                if (i == 0) {
                    cur = resolve_qualified(p);
                } else {
                    const ElementEntry* m = find_member(cur, p);
                    if (!m) return nullptr;
                    if (!m->is_class) return nullptr;
                    if (!member_step_ok(cur, m, el.type.parts[i].name.span, true)) return nullptr;
                    cur = class_of(*m, cur);
                }
                if (!cur) return nullptr;
            }
            return cur;
        };
        auto must_be_package = [&](ClassNode* pkg) {
            if (pkg && pkg->restriction != ast::Restriction::Package) {
                diags_.error("S016", el.type.span,
                             fmt::format("cannot import from `{}`: it is not a package",
                                         pkg->name));
                return false;
            }
            return true;
        };
        const auto& parts = el.type.parts;
        if (parts.empty()) continue;
        switch (el.import_kind) {
        case ast::ImportKind::Qualified:
        case ast::ImportKind::Renaming: {
            std::string_view visible = el.import_kind == ast::ImportKind::Renaming
                                           ? std::string_view(el.name.text)
                                           : std::string_view(parts.back().name.text);
            if (visible != name) break;
            if (parts.size() == 1) {
                *cls_out = resolve_qualified(parts[0].name.text);
                if (!*cls_out) {
                    diags_.error("S016", el.type.span,
                                 fmt::format("imported class `{}` not found", parts[0].name.text));
                }
                return nullptr;
            }
            ClassNode* pkg = resolve_path(parts.size() - 1);
            if (!must_be_package(pkg)) return nullptr;
            const ElementEntry* m = pkg ? find_member(pkg, parts.back().name.text) : nullptr;
            if (!m) {
                diags_.error("S016", el.type.span,
                             fmt::format("imported element `{}` not found",
                                         parts.back().name.text));
                return nullptr;
            }
            if (m->visibility == ast::Visibility::Protected) {
                diags_.error("S008", el.type.span,
                             fmt::format("cannot import protected element `{}`", m->name));
                return nullptr;
            }
            if (m->is_class) *cls_out = class_of(*m, pkg);
            return m;
        }
        case ast::ImportKind::Single: {
            bool listed = false;
            for (const auto& n : el.import_names)
                if (n.text == name) listed = true;
            if (!listed) break;
            ClassNode* pkg = resolve_path(parts.size());
            if (!must_be_package(pkg)) return nullptr;
            const ElementEntry* m = pkg ? find_member(pkg, name) : nullptr;
            if (m && m->visibility == ast::Visibility::Protected) {
                diags_.error("S008", el.type.span,
                             fmt::format("cannot import protected element `{}`", m->name));
                return nullptr;
            }
            if (!m) {
                diags_.error("S016", el.type.span,
                             fmt::format("imported element `{}` not found", name));
                return nullptr;
            }
            if (m->is_class) *cls_out = class_of(*m, pkg);
            return m;
        }
        case ast::ImportKind::Wildcard: {
            ClassNode* pkg = resolve_path(parts.size());
            if (!pkg) {
                diags_.error("S016", el.type.span, "imported package not found");
                break;
            }
            if (!must_be_package(pkg)) return nullptr;
            const ElementEntry* m = find_member(pkg, name);
            if (m && m->visibility == ast::Visibility::Public) {
                // another wildcard import providing the same name makes it ambiguous (13.2.1)
                bool after = false;
                for (const auto& other : c->def->elements) {
                    if (other.get() == elp.get()) {
                        after = true;
                        continue;
                    }
                    if (!after || other->kind != ast::ElementKind::Import ||
                        other->import_kind != ast::ImportKind::Wildcard)
                        continue;
                    ClassNode* p2 = resolve_qualified(other->type.parts[0].name.text);
                    for (std::size_t i = 1; p2 && i < other->type.parts.size(); ++i) {
                        const ElementEntry* x = find_member(p2, other->type.parts[i].name.text);
                        p2 = x && x->is_class ? class_of(*x, p2) : nullptr;
                    }
                    const ElementEntry* m2 = p2 && p2 != pkg ? find_member(p2, name) : nullptr;
                    if (m2 && m2->visibility == ast::Visibility::Public) {
                        diags_.error("S016", other->type.span,
                                     fmt::format("`{}` is ambiguous: imported by two wildcard "
                                                 "imports",
                                                 name));
                        return nullptr;
                    }
                }
                if (m->is_class) *cls_out = class_of(*m, pkg);
                return m;
            }
            break;
        }
        }
    }
    return nullptr;
}

LookupResult ClassTree::lookup_first(ClassNode* start, std::string_view name) {
    LookupResult r;
    bool stopped = false;
    for (ClassNode* c = start; c; c = c->parent) {
        if (const ElementEntry* e = find_member(c, name)) {
            r.entry = e;
            r.found_in = c;
            r.via_enclosing = c != start;
            if (e->is_class) {
                r.kind = LookupResult::Kind::Class;
                r.cls = class_of(*e, c);
            } else {
                r.kind = LookupResult::Kind::Component;
            }
            return r;
        }
        ClassNode* icls = nullptr;
        if (const ElementEntry* e = lookup_import(c, name, &icls)) {
            r.entry = e;
            r.found_in = e->scope;
            r.via_enclosing = true;
            r.via_import = true;
            r.kind = e->is_class ? LookupResult::Kind::Class : LookupResult::Kind::Component;
            r.cls = icls;
            return r;
        }
        if (icls) {
            r.kind = LookupResult::Kind::Class;
            r.cls = icls;
            r.via_enclosing = true;
            r.via_import = true;
            return r;
        }
        if (c->is_encapsulated) {
            stopped = true;
            break;
        }
    }
    if (!stopped) {
        std::string key(name);
        auto it = top_level_.find(key);
        ClassNode* top = nullptr;
        if (it != top_level_.end()) {
            top = it->second;
        } else if (auto def = lib_.top_level(name)) {
            top = make_node(def.get(), nullptr);
            top_level_.emplace(key, top);
        }
        if (top) {
            r.kind = LookupResult::Kind::Class;
            r.cls = top;
            r.via_enclosing = true;
            return r;
        }
    }
    if (ClassNode* b = builtin_by_name(name)) {
        r.kind = LookupResult::Kind::Class;
        r.cls = b;
        r.via_enclosing = true;
        return r;
    }
    return r;
}

std::vector<std::string> ClassTree::visible_names(ClassNode* start, bool classes) {
    std::vector<std::string> out;
    for (ClassNode* c = start; c; c = c->parent) {
        elaborate(c);
        for (const auto& e : c->elements)
            if (e.is_class == classes) out.push_back(e.name);
    }
    if (classes) {
        for (auto& n : lib_.top_level_names()) out.push_back(n);
        for (const char* b : {"Real", "Integer", "Boolean", "String"}) out.emplace_back(b);
    }
    return out;
}

void ClassTree::report_unknown(const char* code, const char* what, const ast::Name& name,
                               ClassNode* scope, bool classes) {
    if (name.text == "ExternalObject") {
        diags_.error("S001", name.span, "unsupported: external objects (`ExternalObject`)");
        return;
    }
    diags_.error(code, name.span, fmt::format("unknown {} `{}`", what, name.text));
    std::size_t best = 3;
    std::string best_name;
    for (const auto& n : visible_names(scope, classes)) {
        std::size_t d = edit_distance(n, name.text, 2);
        if (d < best && n != name.text) {
            best = d;
            best_name = n;
        }
    }
    if (!best_name.empty()) {
        syntax::Span where;
        for (ClassNode* c = scope; c && !where.valid(); c = c->parent) {
            if (const ElementEntry* e = c->find_local(best_name)) {
                if (e->element) where = e->element->name.span;
                else if (e->class_def) where = e->class_def->name.span;
            }
        }
        if (!where.valid()) {
            if (auto def = lib_.top_level(best_name)) where = def->name.span;
        }
        diags_.note(where, where.valid() ? fmt::format("did you mean `{}`? declared", best_name)
                                         : fmt::format("did you mean `{}`?", best_name));
    }
}

ClassNode* ClassTree::lookup_class(ClassNode* start, const ast::TypeName& name, bool report) {
    if (name.parts.empty()) return nullptr;
    ClassNode* cur = nullptr;
    const ast::Name& first = name.parts[0].name;
    if (name.global) {
        cur = resolve_qualified(first.text);
        if (!cur) {
            if (report) report_unknown("S003", "class", first, nullptr, true);
            return nullptr;
        }
    } else {
        LookupResult r = lookup_first(start, first.text);
        if (r.kind == LookupResult::Kind::None) {
            if (report) report_unknown("S003", "class", first, start, true);
            return nullptr;
        }
        if (r.kind != LookupResult::Kind::Class || !r.cls) {
            if (report)
                diags_.error("S005", first.span,
                             fmt::format("`{}` is a component, not a class", first.text));
            return nullptr;
        }
        cur = r.cls;
    }
    for (std::size_t i = 1; i < name.parts.size(); ++i) {
        const ast::Name& part = name.parts[i].name;
        const ElementEntry* m = find_member(cur, part.text);
        if (!m) {
            if (report) {
                diags_.error("S003", part.span,
                             fmt::format("unknown class `{}` in `{}`", part.text, cur->name));
            }
            return nullptr;
        }
        if (!m->is_class) {
            if (report)
                diags_.error("S005", part.span,
                             fmt::format("`{}` is a component, not a class", part.text));
            return nullptr;
        }
        if (!member_step_ok(cur, m, part.span, report)) return nullptr;
        cur = class_of(*m, cur);
        if (!cur) return nullptr;
    }
    return cur;
}

}  // namespace lbrm::sema
