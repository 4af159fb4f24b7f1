// Instantiation: the instance tree of the flattened class (Modelica 3.6 sections 5.6 and 7.2).
//
// Every component gets its effective modifier (outer over extends over declaration), its class
// (after redeclaration, 7.3), its dimensions and condition (structural parameters, evaluated here
// on demand) and its children. Structural parameters are evaluated from the instance tree, not
// from flat variables, so `Real x[n]` may precede `parameter Integer n = 3` and `m.n` may name a
// component that is not expanded yet; a binding that needs itself is reported as a cycle.
#include "lang/flatten/flattener.hpp"

#include "lang/expr/builder.hpp"
#include "lang/expr/types.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace lbrm::flatten {

using sema::BuiltinType;
using sema::InstKind;
using sema::Mod;



namespace {

bool is_attribute_name(BuiltinType t, std::string_view n) {
    if (n == "quantity" || n == "start" || n == "fixed") return true;
    switch (t) {
    case BuiltinType::Real:
        return n == "min" || n == "max" || n == "nominal" || n == "unit" || n == "displayUnit" ||
               n == "stateSelect" || n == "unbounded";
    case BuiltinType::Integer:
    case BuiltinType::Enumeration: return n == "min" || n == "max";
    case BuiltinType::Boolean: return false;
    case BuiltinType::String: return false;
    default: return true;
    }
}

std::string subs_text(const std::vector<std::int64_t>& subs) {
    std::string s = "[";
    for (std::size_t i = 0; i < subs.size(); ++i) {
        if (i) s += ',';
        s += std::to_string(subs[i]);
    }
    return s + "]";
}

}  // namespace

bool Flattener::is_connector_class(const ClassNode* c) const {
    return c && (c->restriction == ast::Restriction::Connector ||
                 c->restriction == ast::Restriction::ExpandableConnector);
}

bool Flattener::class_ok_for_instance(ClassNode* cls, syntax::Span where) {
    if (cls->restriction == ast::Restriction::Package) {
        diags.error("S002", where, fmt::format("cannot declare a component of package `{}`",
                                               cls->name));
        return false;
    }
    if (cls->restriction == ast::Restriction::Function ||
        cls->restriction == ast::Restriction::OperatorFunction) {
        diags.error("S002", where, fmt::format("cannot declare a component of function `{}`",
                                               cls->name));
        return false;
    }
    if (cls->restriction == ast::Restriction::ExpandableConnector) {
        diags.error("S001", where, "unsupported: expandable connectors");
        return false;
    }
    if (cls->restriction == ast::Restriction::OperatorRecord ||
        cls->restriction == ast::Restriction::Operator) {
        diags.error("S001", where, "unsupported: operator records");
        return false;
    }
    if (cls->is_partial) {
        diags.error("S002", where, fmt::format("cannot instantiate partial class `{}`", cls->name));
        if (cls->def) diags.note(cls->def->name.span, "declared partial");
        return false;
    }
    if (cls->has_unsupported) {
        if (cls->enum_node && cls->enum_node->def && cls->enum_node->def->enum_colon)
            diags.error("S001", where, "unsupported: enumeration(:)");
        return false;
    }
    return true;
}

void Flattener::instantiate_root(ClassNode* cls) {
    root = std::make_unique<Instance>();
    root->cls = cls;
    root->kind = InstKind::Class;
    root->state = Instance::State::Expanding;
    if (!tree.elaborate(cls)) return;
    instantiate_children(root.get());
    root->state = Instance::State::Expanded;
}

ModPtr Flattener::class_mod_of_type(Instance* node, const ElementEntry& entry) {
    // `extends A(B(x = 4))` or `A a(B(x = 4))` modifies the local class B of A: every component
    // of A declared with type B gets the modifier, below the component's own (7.2). Only a
    // simple type name that resolves to that very class element is affected.
    const ast::Element* el = entry.element;
    if (!el || el->type.global || el->type.parts.size() != 1) return nullptr;
    const std::string& tname = el->type.parts[0].name.text;
    const ElementEntry* ce = node->cls->find_local(tname);
    if (!ce || !ce->is_class) return nullptr;
    ModPtr outer = node->mod ? node->mod->find_ptr(tname) : nullptr;
    ModPtr inherited = sema::bind_mod(ce->inherited_mod, node);
    if ((!outer || outer->empty()) && (!inherited || inherited->empty())) return nullptr;
    if ((outer && outer->redeclare) || (inherited && inherited->redeclare)) return nullptr;
    ClassNode* used = tree.lookup_class(entry.scope, el->type, false);
    ClassNode* local = tree.lookup_class(node->cls, el->type, false);
    if (!used || used != local) return nullptr;
    return sema::merge_mods(outer, inherited, diags);
}

void Flattener::instantiate_children(Instance* node) {
    ClassNode* c = node->cls;
    if (!tree.elaborate(c)) return;
    if (c->builtin != BuiltinType::None) return;
    bool in_connector = node->in_connector || is_connector_class(c);
    // a record bound as a whole (`R r = R(1, 2)`, `x5 = x3`): per-field bindings
    std::vector<std::pair<std::string, ModPtr>> from_binding;
    if (node->mod && node->mod->binding && c->restriction == ast::Restriction::Record)
        from_binding = record_binding_mods(node);
    for (const ElementEntry& entry : c->elements) {
        if (entry.is_class || entry.enum_index > 0 || !entry.element) continue;
        auto ch = std::make_unique<Instance>();
        ch->name = entry.name;
        ch->parent = node;
        ch->entry = &entry;
        ch->depth = node->depth + 1;
        ch->in_connector = in_connector;
        ModPtr outer = node->mod ? node->mod->find_ptr(entry.name) : nullptr;
        for (const auto& [fn, fm] : from_binding)
            if (fn == entry.name) outer = sema::merge_mods(fm, outer, diags);
        if (outer && entry.visibility == ast::Visibility::Protected &&
            (outer->binding || !outer->subs.empty() || outer->redeclare)) {
            diags.error("S024", outer->binding ? outer->binding_span : outer->span,
                        fmt::format("protected element `{}` cannot be modified", entry.name));
            outer = nullptr;
        }
        const ast::Element* el = entry.element;
        ModPtr decl = sema::mod_from_ast(el->mod.get(), Env{entry.scope, node, false}, diags);
        if (el->final) decl = sema::make_final(decl);
        if (ModPtr cm = class_mod_of_type(node, entry)) decl = sema::merge_mods(decl, cm, diags);
        ModPtr inherited = sema::bind_mod(entry.inherited_mod, node);
        auto redeclares = [](const ModPtr& m) {
            return m && m->redeclare && m->redeclare->kind == ast::ElementKind::Component;
        };
        // A redeclaration replaces the declaration. Its modifier goes too when a constrainedby
        // clause is the constraining type; without one the declaration itself, modifier
        // included, is the constraining type, whose modifiers apply to the redeclaration (7.3.2).
        if (el->constrainedby && (redeclares(outer) || redeclares(inherited))) decl = nullptr;
        ch->mod = sema::merge_mods(outer, sema::merge_mods(inherited, decl, diags), diags);
        node->children.push_back(std::move(ch));
    }
    if (node->children.size() > 12) {
        node->child_map.reserve(node->children.size());
        for (const auto& ch : node->children) node->child_map.emplace(ch->name, ch.get());
    }
    if (node->mod) {
        for (const auto& [n, sm] : node->mod->subs) {
            if (const ElementEntry* e = c->find_local(n)) {
                // components are checked where their instance is made; a protected local
                // class can be modified only by an extends clause (4.1, 7.2)
                if (e->is_class && e->visibility == ast::Visibility::Protected && sm &&
                    (sm->binding || !sm->subs.empty() || sm->redeclare))
                    diags.error("S024", sm->binding ? sm->binding_span : sm->span,
                                fmt::format("protected element `{}` cannot be modified", n));
                continue;
            }
            diags.error("S022", sm->span,
                        fmt::format("modified element `{}` not found in `{}`", n, c->name));
        }
    }
    // by index: an outer without inner adds its inner to the root's children meanwhile
    for (std::size_t i = 0; i < node->children.size(); ++i) {
        if (size_limit_hit) return;
        expand(node->children[i].get());
    }
    if (c->restriction == ast::Restriction::Block) check_block_connectors(node);
}

// 4.7: the public connectors of a block hold only inputs and outputs (no flows, no plain
// variables), so a block is causal.
void Flattener::check_block_connectors(Instance* node) {
    for (const auto& ch : node->children) {
        if (!ch->enabled || ch->visibility == ast::Visibility::Protected) continue;
        if (!ch->cls || !is_connector_class(ch->cls) || ch->cls->builtin != BuiltinType::None)
            continue;
        std::vector<const Instance*> stack{ch.get()};
        while (!stack.empty()) {
            const Instance* x = stack.back();
            stack.pop_back();
            if (x->kind == InstKind::Scalar) {
                bool causal = false;
                for (const Instance* p = x; p && p != node; p = p->parent)
                    if (p->prefix.causality != ast::Causality::None) causal = true;
                if (x->prefix.variability == ast::Variability::Parameter ||
                    x->prefix.variability == ast::Variability::Constant)
                    causal = true;
                if (!causal || x->prefix.connector == ast::ConnectorKind::Flow) {
                    diags.error("S036", ch->element ? ch->element->span : syntax::Span{},
                                fmt::format("connector `{}` of block `{}` has `{}` without "
                                            "`input` or `output`",
                                            ch->name, node->cls->name, x->path()));
                    return;
                }
                continue;
            }
            for (const auto& g : x->children) stack.push_back(g.get());
        }
    }
}

std::vector<std::pair<std::string, ModPtr>> Flattener::record_binding_mods(Instance* node) {
    std::vector<std::pair<std::string, ModPtr>> out;
    const sema::Mod& m = *node->mod;
    const ast::Expr& b = *m.binding;
    ClassNode* c = node->cls;
    auto field = [&](const std::string& name, ast::ExprPtr value) {
        auto fm = std::make_shared<sema::Mod>();
        fm->binding = std::move(value);
        fm->binding_span = fm->binding ? fm->binding->span : m.binding_span;
        fm->env = m.env;
        fm->span = m.span;
        out.emplace_back(name, fm);
    };
    if (!m.binding_subscripts.empty()) {
        diags.error("S001", m.binding_span,
                    fmt::format("unsupported: array of records `{}` bound element-wise",
                                node->path()));
        return out;
    }
    if (b.kind == ast::ExprKind::Ref) {
        for (const auto& e : c->elements) {
            if (e.is_class || !e.element) continue;
            auto r = std::make_shared<ast::Expr>(b);
            ast::RefPart part;
            part.name.text = e.name;
            part.name.span = b.span;
            r->ref.parts.push_back(std::move(part));
            field(e.name, r);
        }
        return out;
    }
    if (b.kind == ast::ExprKind::Call) {
        ClassNode* rc = tree.lookup_class(m.env.cls, b.ref, false);
        if (rc && rc->restriction == ast::Restriction::Record) {
            tree.elaborate(rc);
            std::vector<const ElementEntry*> inputs;
            for (const auto& e : rc->elements) {
                if (e.is_class || !e.element) continue;
                if (e.element->prefix.variability == ast::Variability::Constant && e.element->mod &&
                    e.element->mod->binding)
                    continue;
                if (e.element->final && e.element->mod && e.element->mod->binding) continue;
                inputs.push_back(&e);
            }
            if (b.args.size() > inputs.size()) {
                diags.error("S031", b.span,
                            fmt::format("too many arguments for record constructor `{}`",
                                        rc->name));
                return out;
            }
            for (std::size_t i = 0; i < b.args.size(); ++i) field(inputs[i]->name, b.args[i]);
            for (const auto& na : b.named) {
                bool found = false;
                for (auto* e : inputs) found = found || e->name == na.name.text;
                if (!found) {
                    diags.error("S031", na.name.span,
                                fmt::format("record `{}` has no field `{}`", rc->name,
                                            na.name.text));
                    continue;
                }
                field(na.name.text, na.value);
            }
            return out;
        }
    }
    diags.error("S001", m.binding_span,
                fmt::format("unsupported: this binding of record `{}`", node->path()));
    return out;
}

void Flattener::resolve_outer(Instance* node) {
    // A candidate declared after the outer's holder (`extends B; extends C;` with the inner in C)
    // is not expanded yet, and only expansion tells whether it is inner (a redeclaration may
    // change that): expand it first.
    auto is_inner = [&](Instance* cand) {
        if (cand->state == Instance::State::Declared && cand->entry) expand(cand);
        return cand->is_inner;
    };
    for (Instance* p = node->parent ? node->parent->parent : nullptr; p; p = p->parent) {
        // the element's enclosing instances; array parents are transparent
        Instance* cand = p->child(node->name);
        if (cand && cand != node && is_inner(cand)) {
            expand(cand);
            node->outer_target = cand;
            return;
        }
    }
    // no inner: one is added at the top level (5.4), with a warning
    Instance* top = root.get();
    for (const auto& ch : top->children) {
        if (ch->name == node->name && is_inner(ch.get())) {
            node->outer_target = ch.get();
            return;
        }
    }
    for (const auto& ch : top->children) {
        if (ch->name == node->name && ch->entry == nullptr) {
            if (ch->cls != node->cls) {
                diags.error("S029", node->element ? node->element->span : syntax::Span{},
                            fmt::format("missing inner declaration of `{}`; the outer "
                                        "declarations have different classes",
                                        node->name));
            }
            node->outer_target = ch.get();
            return;
        }
    }
    diags.warning("S029", node->element ? node->element->span : syntax::Span{},
                  fmt::format("no inner declaration for outer `{}`; one is added at the top level",
                              node->name));
    auto ch = std::make_unique<Instance>();
    ch->name = node->name;
    ch->parent = top;
    ch->entry = nullptr;
    ch->cls = node->cls;
    ch->element = node->element;
    ch->decl_scope = node->decl_scope;
    ch->prefix = node->prefix;
    ch->is_inner = true;
    ch->depth = 1;
    ch->dims = node->dims;
    ch->kind = node->kind == InstKind::Scalar ? InstKind::Scalar : InstKind::Class;
    ch->state = Instance::State::Expanding;
    Instance* raw = ch.get();
    top->children.push_back(std::move(ch));
    if (!top->child_map.empty()) top->child_map.emplace(raw->name, raw);
    if (raw->kind == InstKind::Class) instantiate_children(raw);
    raw->state = Instance::State::Expanded;
    node->outer_target = raw;
}

namespace {

bool is_subtype(sema::ClassTree& tree, ClassNode* derived, ClassNode* base) {
    return tree.is_subtype(derived, base);
}

}  // namespace

bool Flattener::check_prefixes(Instance* node, const ast::Element* el) {
    ClassNode* cls = node->cls;
    const ast::TypePrefix& p = el->prefix;
    auto kind_name = [&]() { return ast::restriction_keyword(cls->restriction); };
    bool is_model_like = cls->builtin == BuiltinType::None &&
                         (cls->restriction == ast::Restriction::Model ||
                          cls->restriction == ast::Restriction::Block);
    if (is_model_like) {
        const char* bad = nullptr;
        if (p.variability == ast::Variability::Parameter) bad = "parameter";
        else if (p.variability == ast::Variability::Constant) bad = "constant";
        else if (p.variability == ast::Variability::Discrete) bad = "discrete";
        else if (p.causality == ast::Causality::Input) bad = "input";
        else if (p.causality == ast::Causality::Output) bad = "output";
        else if (p.connector == ast::ConnectorKind::Flow) bad = "flow";
        if (bad) {
            diags.error("S035", el->span,
                        fmt::format("prefix `{}` is not allowed on `{}` of {} `{}`", bad,
                                    node->name, kind_name(), cls->name));
            return false;
        }
    }
    if (cls->builtin == BuiltinType::None && is_connector_class(cls) &&
        (p.variability == ast::Variability::Parameter ||
         p.variability == ast::Variability::Constant)) {
        diags.error("S035", el->span,
                    fmt::format("prefix `{}` is not allowed on connector `{}`",
                                p.variability == ast::Variability::Parameter ? "parameter"
                                                                             : "constant",
                                node->name));
        return false;
    }
    if (p.connector == ast::ConnectorKind::Flow) {
        if (cls->builtin != BuiltinType::None && cls->builtin != BuiltinType::Real) {
            diags.error("S035", el->span,
                        fmt::format("flow variable `{}` must be of a Real type, not `{}`",
                                    node->name, cls->name));
            return false;
        }
        if (cls->builtin == BuiltinType::None) {
            tree.elaborate(cls);
            for (const auto& e : cls->elements) {
                if (e.element && !e.is_class &&
                    e.element->prefix.connector == ast::ConnectorKind::Flow) {
                    diags.error("S035", el->span,
                                fmt::format("`flow` on `{}` whose class `{}` already has flow "
                                            "element `{}`",
                                            node->name, cls->name, e.name));
                    return false;
                }
            }
        }
    }
    // the declaration's causality, or that of a short class's prefix (`connector InputC =
    // input C;`): either conflicts with an element's own (4.4.2.2)
    const ast::Causality given =
        p.causality != ast::Causality::None ? p.causality : cls->type_prefix.causality;
    if (given != ast::Causality::None && cls->builtin == BuiltinType::None) {
        tree.elaborate(cls);
        for (const auto& e : cls->elements) {
            if (e.element && !e.is_class &&
                e.element->prefix.causality != ast::Causality::None) {
                diags.error("S035", el->span,
                            fmt::format("`{}` on `{}` conflicts with the causality of its element "
                                        "`{}`",
                                        given == ast::Causality::Input ? "input" : "output",
                                        node->name, e.name));
                return false;
            }
        }
    }
    for (const char* reserved : {"Real", "Integer", "Boolean", "String"}) {
        if (node->name == reserved) {
            diags.error("S006", el->name.span,
                        fmt::format("`{}` is a reserved name of a builtin type", reserved));
            return false;
        }
    }
    // elements of records and connectors (4.7)
    Instance* parent = node->parent;
    if (parent && parent->kind == InstKind::Array) parent = parent->parent;
    if (parent && parent->cls && node->entry && node->entry->element) {
        const ast::Element* own = node->entry->element;
        ast::Restriction pr = parent->cls->restriction;
        if (pr == ast::Restriction::Record) {
            const char* bad = nullptr;
            if (own->prefix.causality == ast::Causality::Input) bad = "input";
            else if (own->prefix.causality == ast::Causality::Output) bad = "output";
            else if (own->inner) bad = "inner";
            else if (own->outer) bad = "outer";
            else if (own->prefix.connector == ast::ConnectorKind::Flow) bad = "flow";
            else if (node->entry->visibility == ast::Visibility::Protected) bad = "protected";
            if (bad) {
                diags.error("S035", own->span,
                            fmt::format("record `{}` cannot have {} element `{}`",
                                        parent->cls->name, bad, node->name));
                return false;
            }
        }
        if (pr == ast::Restriction::Connector && (own->inner || own->outer)) {
            diags.error("S035", own->span,
                        fmt::format("connector `{}` cannot have {} element `{}`",
                                    parent->cls->name, own->inner ? "inner" : "outer",
                                    node->name));
            return false;
        }
    }
    return true;
}

bool Flattener::expand(Instance* node) {
    using State = Instance::State;
    if (node->state == State::Expanded) return true;
    if (node->state == State::Failed) return false;
    if (node->state == State::Expanding) {
        diags.error("S009", node->element ? node->element->span : syntax::Span{},
                    fmt::format("`{}` depends on itself during instantiation", node->path()));
        return false;
    }
    node->state = State::Expanding;
    auto fail = [&]() {
        node->state = State::Failed;
        return false;
    };
    if (node->depth > limits.max_instance_depth) {
        diags.error("S010", node->entry && node->entry->element ? node->entry->element->span
                                                                : syntax::Span{},
                    fmt::format("instance depth limit of {} exceeded at `{}` (recursive class?)",
                                limits.max_instance_depth, node->path()));
        size_limit_hit = true;
        return fail();
    }
    const ast::Element* el = node->entry->element;
    ClassNode* scope = node->entry->scope;
    ModPtr mod = node->mod;
    Env redecl_env;
    if (el->replaceable && el->constrainedby && !(mod && mod->redeclare)) {
        ClassNode* own = tree.lookup_class(scope, el->type, false);
        ClassNode* constraining = tree.lookup_class(scope, el->constrainedby->type, false);
        if (own && constraining && !is_subtype(tree, own, constraining)) {
            diags.error("S026", el->span,
                        fmt::format("replaceable `{}` of class `{}` is not a subtype of its "
                                    "constraining class `{}`",
                                    node->name, own->name, constraining->name));
            return fail();
        }
        // the constraining clause's modifiers apply to the declaration too (7.3.2), below its own
        if (el->constrainedby->mod) {
            node->mod = sema::merge_mods(
                node->mod,
                sema::mod_from_ast(el->constrainedby->mod.get(), Env{scope, node->parent}, diags),
                diags);
            mod = node->mod;
        }
    }
    if (mod && mod->redeclare && mod->redeclare->kind == ast::ElementKind::Component) {
        const ast::Element* r = mod->redeclare;
        if (el->prefix.variability == ast::Variability::Constant) {
            diags.error("S025", mod->span,
                        fmt::format("constant `{}` cannot be redeclared", node->name));
            return fail();
        }
        if (!el->replaceable) {
            diags.error("S025", mod->span,
                        fmt::format("`{}` is not replaceable and cannot be redeclared",
                                    node->name));
            diags.note(el->span, "declared");
        } else if (node->entry->element->final) {
            diags.error("S021", mod->span, fmt::format("final element `{}` cannot be redeclared",
                                                       node->name));
        }
        // The constraining clauses in force, newest first: those of the redeclarations this one
        // overrides (a `redeclare replaceable ... constrainedby` sets a new one), then the
        // original declaration's; its type constrains the replacement, and the modifiers of all
        // of them apply to it, newer over older (7.3.2).
        struct Constraint {
            const ast::ConstrainingClause* clause;
            Env env;
        };
        std::vector<Constraint> constraints;
        for (const sema::Mod* m = mod->replaced.get(); m; m = m->replaced.get())
            if (m->redeclare && m->redeclare->constrainedby)
                constraints.push_back({&*m->redeclare->constrainedby, m->env});
        if (el->constrainedby)
            constraints.push_back({&*el->constrainedby, Env{scope, node->parent}});
        ClassNode* constraining = nullptr;
        if (!constraints.empty()) {
            constraining = tree.lookup_class(constraints[0].env.cls, constraints[0].clause->type);
        } else {
            // no constrainedby anywhere: the original declaration's type
            constraining = tree.lookup_class(scope, el->type);
        }
        ClassNode* replacement = tree.lookup_class(mod->env.cls, r->type);
        if (!replacement) return fail();
        if (constraining && !is_subtype(tree, replacement, constraining)) {
            diags.error("S026", r->type.span,
                        fmt::format("redeclared class `{}` is not a subtype of the constraining "
                                    "class `{}`",
                                    replacement->name, constraining->name));
            return fail();
        }
        if (r->replaceable && r->constrainedby) {
            // a new constraining clause: its type must itself satisfy the one it replaces
            ClassNode* own = tree.lookup_class(mod->env.cls, r->constrainedby->type);
            if (!own) return fail();
            if (!is_subtype(tree, replacement, own)) {
                diags.error("S026", r->type.span,
                            fmt::format("replaceable `{}` of class `{}` is not a subtype of its "
                                        "constraining class `{}`",
                                        node->name, replacement->name, own->name));
                return fail();
            }
            if (constraining && !is_subtype(tree, own, constraining)) {
                diags.error("S026", r->constrainedby->type.span,
                            fmt::format("constraining class `{}` of the redeclaration is not a "
                                        "subtype of the constraining class `{}`",
                                        own->name, constraining->name));
                return fail();
            }
            constraints.insert(constraints.begin(), Constraint{&*r->constrainedby, mod->env});
        }
        ModPtr rmod = sema::mod_from_ast(r->mod.get(), mod->env, diags);
        auto outer_rest = std::make_shared<Mod>(*mod);
        outer_rest->redeclare = nullptr;
        outer_rest->replaced = nullptr;
        ModPtr cmod;
        for (auto it = constraints.rbegin(); it != constraints.rend(); ++it)
            if (it->clause->mod)
                cmod = sema::merge_mods(sema::mod_from_ast(it->clause->mod.get(), it->env, diags),
                                        cmod, diags);
        node->mod = sema::merge_mods(outer_rest, sema::merge_mods(rmod, cmod, diags), diags);
        mod = node->mod;
        scope = mod->env.cls ? mod->env.cls : scope;
        redecl_env = mod->env;
        el = r;
    }
    node->element = el;
    node->decl_scope = scope;
    node->prefix = el->prefix;
    node->visibility = node->entry->visibility;
    node->is_inner = el->inner || node->entry->element->inner;
    node->is_outer = el->outer || node->entry->element->outer;
    node->is_final = el->final;
    Instance* parent = node->parent;
    if (parent && parent->parent) {
        if (parent->prefix.variability > node->prefix.variability)
            node->prefix.variability = parent->prefix.variability;
        if (node->prefix.causality == ast::Causality::None)
            node->prefix.causality = parent->prefix.causality;
        if (parent->prefix.connector == ast::ConnectorKind::Flow &&
            node->prefix.connector == ast::ConnectorKind::None)
            node->prefix.connector = ast::ConnectorKind::Flow;
    }
    if (node->prefix.connector == ast::ConnectorKind::Stream) {
        diags.error("S001", el->span, "unsupported: stream connectors");
        return fail();
    }
    Instance* env_inst = redecl_env.cls ? redecl_env.inst : parent;
    if (parent && parent->kind == InstKind::Array) env_inst = parent->parent;
    // condition (4.4.5): a parameter Boolean expression
    if (el->condition) {
        TranslateCtx ctx;
        ctx.env = Env{node->entry->scope, env_inst};
        auto v = eval_structural(*el->condition, ctx, "component condition");
        if (!v) return fail();
        if (v->type != flat::ScalarType::Boolean || !v->is_scalar()) {
            diags.error("S028", el->condition->span,
                        "the condition of a conditional component must be a Boolean scalar");
            return fail();
        }
        node->enabled = v->as_bool();
        if (!node->enabled) {
            node->state = State::Expanded;
            return true;
        }
    }
    ClassNode* cls = tree.lookup_class(scope, el->type);
    if (!cls) return fail();
    if (mod) {
        std::vector<std::pair<std::string, ModPtr>> redecl;
        for (const auto& [n, sm] : mod->subs)
            if (sm && sm->redeclare && sm->redeclare->kind == ast::ElementKind::Class)
                redecl.emplace_back(n, sm);
        if (!redecl.empty() && cls->def) cls = tree.make_node(cls->def, cls->parent, redecl);
    }
    if (!tree.elaborate(cls)) return fail();
    if (!node->is_outer && !class_ok_for_instance(cls, el->type.span)) return fail();
    if (node->is_outer && cls->is_partial && false) return fail();
    if (cls->type_prefix.causality != ast::Causality::None &&
        node->prefix.causality == ast::Causality::None)
        node->prefix.causality = cls->type_prefix.causality;
    if (cls->type_prefix.variability > node->prefix.variability)
        node->prefix.variability = cls->type_prefix.variability;
    if (cls->type_prefix.connector != ast::ConnectorKind::None &&
        node->prefix.connector == ast::ConnectorKind::None)
        node->prefix.connector = cls->type_prefix.connector;
    node->cls = cls;
    if (is_connector_class(cls)) node->in_connector = true;
    if (!check_prefixes(node, el)) return fail();

    // dimensions: component dims, then those of the type name and of the class
    std::vector<sema::DimSpec> dimspecs;
    Env denv{node->entry->scope, env_inst};
    if (redecl_env.cls) denv = redecl_env;
    for (const auto& d : el->dims) dimspecs.push_back(sema::DimSpec{d, denv});
    for (const auto& d : el->type_dims) dimspecs.push_back(sema::DimSpec{d, denv});
    for (const auto& d : cls->type_dims) dimspecs.push_back(d);
    std::vector<std::int64_t> dims;
    for (std::size_t k = 0; k < dimspecs.size(); ++k) {
        const auto& ds = dimspecs[k];
        if (!ds.expr) return fail();
        if (ds.expr->kind == ast::ExprKind::Colon) {
            // sized from the binding (10.1)
            if (!mod || !mod->binding) {
                if (parent && parent->cls &&
                    (parent->cls->restriction == ast::Restriction::Function)) {
                    dims.push_back(-1);
                    continue;
                }
                diags.error("S030", ds.expr->span,
                            fmt::format("size of `{}` is `:` but it has no binding to take the "
                                        "size from",
                                        node->name));
                return fail();
            }
            TranslateCtx ctx;
            ctx.env = mod->env;
            ctx.mode = Mode::Structural;
            auto e = binding_expr(*mod, node, Mode::Flat);
            std::optional<expr::ExprType> t;
            if (e) {
                syntax::Diagnostics quiet(lib.sources());
                t = expr::type_of(*e, type_ctx, quiet);
                if (!t) {
                    // report the binding's own problem rather than a vague size error
                    std::size_t before = diags.error_count();
                    expr::type_of(*e, type_ctx, diags);
                    if (diags.error_count() != before) return fail();
                }
                // an if-expression whose branches differ in size (a table inline or from a
                // file): the chosen branch's size counts, and its condition must be structural.
                // (The flat binding holds placeholders for parameters here, so neither its type
                // nor its evaluation can choose the branch.)
                const bool branches_differ = t && e->kind == flat::ExprKind::If && [&] {
                    std::optional<std::vector<std::int64_t>> first;
                    for (std::size_t b = 1; b <= e->args.size(); b += 2) {
                        auto bt = expr::type_of(*e->args[std::min(b, e->args.size() - 1)], type_ctx, quiet);
                        if (!bt || (first && *first != bt->dims)) return true;
                        if (std::find(bt->dims.begin(), bt->dims.end(), -1) != bt->dims.end()) return true;
                        first = bt->dims;
                    }
                    return false;
                }();
                if (branches_differ) {
                    auto v = eval_structural(*mod->binding, ctx, "binding of branches of different sizes");
                    if (!v) return fail();
                    t->dims = v->dims;
                }
                if (t && t->dims.size() > k && t->dims[k] < 0) {
                    // a size known only by evaluation (e.g. a range with parameter bounds)
                    auto ev = expr::try_evaluate(*e, eval_ctx);
                    if (!ev) {
                        std::size_t before = diags.error_count();
                        auto v2 = eval_structural(*mod->binding, ctx, "binding");
                        if (!v2 && diags.error_count() != before) return fail();
                        if (v2) ev = v2;
                    }
                    if (ev && ev->dims.size() > k) t->dims[k] = ev->dims[k];
                }
            }
            if (!t || t->dims.size() <= k || t->dims[k] < 0) {
                diags.error("S030", ds.expr->span,
                            fmt::format("cannot determine the size of `{}` from its binding",
                                        node->name));
                return fail();
            }
            dims.push_back(t->dims[k]);
            continue;
        }
        TranslateCtx ctx;
        ctx.env = ds.env;
        auto v = eval_structural(*ds.expr, ctx, "array dimension");
        if (!v) return fail();
        if (!v->is_scalar() || (v->type != flat::ScalarType::Integer)) {
            if (v->dims.size() == 1 && (v->type == flat::ScalarType::Boolean ||
                                        v->type == flat::ScalarType::Enumeration)) {
                dims.push_back(v->dims[0]);  // `Real x[Boolean]`, `Real x[E]`
                continue;
            }
            diags.error("S030", ds.expr->span, "an array dimension must be an Integer scalar");
            return fail();
        }
        if (v->as_integer() < 0) {
            diags.error("S030", ds.expr->span,
                        fmt::format("negative array dimension {}", v->as_integer()));
            return fail();
        }
        dims.push_back(v->as_integer());
    }
    // flattened size, checked before anything is allocated
    std::int64_t count = 1;
    for (auto d : dims) {
        if (d > 0 && count > limits.max_scalars / d) {
            count = limits.max_scalars + 1;
            break;
        }
        count *= d;
    }
    if (count > limits.max_scalars || scalar_total + count > limits.max_scalars) {
        diags.error("S011", el->span,
                    fmt::format("`{}` has {} elements: the flattened model would exceed the limit "
                                "of {} scalars",
                                node->path(), count, limits.max_scalars));
        size_limit_hit = true;
        return fail();
    }
    node->dims = dims;
    if (node->is_outer) {
        if (cls->builtin != BuiltinType::None) node->kind = InstKind::Scalar;
        node->state = State::Expanded;
        resolve_outer(node);
        if (node->outer_target && node->outer_target->cls &&
            !is_subtype(tree, node->outer_target->cls, cls)) {
            diags.error("S029", el->span,
                        fmt::format("inner `{}` of class `{}` is not a subtype of the outer's "
                                    "class `{}`",
                                    node->name, node->outer_target->cls->name, cls->name));
        }
        if (node->outer_target && node->outer_target->cls && node->outer_target->cls->is_partial) {
            diags.error("S002", el->span,
                        fmt::format("inner `{}` has a partial class", node->name));
        }
        if (mod && (mod->binding || !mod->subs.empty())) {
            diags.error("S023", mod->span,
                        fmt::format("an outer component `{}` cannot be modified", node->name));
        }
        return true;
    }
    if (cls->builtin != BuiltinType::None) {
        if (cls->has_unsupported && !class_ok_for_instance(cls, el->type.span)) return fail();
        node->kind = InstKind::Scalar;
        if (cls->type_mod) node->mod = sema::merge_mods(node->mod, cls->type_mod, diags);
        scalar_total += count;
        check_attribute_mods(node);
        node->state = State::Expanded;
        return true;
    }
    // recursion: the same declaration of the same class above this node
    for (Instance* p = node->parent; p; p = p->parent) {
        if (p->cls && p->cls->def && p->cls->def == cls->def && p->element == el && !el->condition) {
            diags.error("S009", el->span,
                        fmt::format("recursive instantiation: `{}` contains itself through `{}`",
                                    cls->name, node->path()));
            size_limit_hit = true;
            return fail();
        }
    }
    if (mod && mod->binding && cls->restriction != ast::Restriction::Record) {
        diags.error("S027", mod->binding_span,
                    fmt::format("`{}` of {} `{}` cannot have a binding", node->name,
                                ast::restriction_keyword(cls->restriction), cls->name));
    }
    if (!dims.empty()) {
        node->kind = InstKind::Array;
        std::vector<std::int64_t> subs(dims.size(), 1);
        if (count > 0) {
            scalar_total += 0;
            node->children.reserve(static_cast<std::size_t>(count));
            for (std::int64_t k = 0; k < count; ++k) {
                auto ch = std::make_unique<Instance>();
                ch->kind = InstKind::Class;
                ch->name = node->name + subs_text(subs);
                ch->parent = node;
                ch->entry = node->entry;
                ch->cls = cls;
                ch->element = el;
                ch->decl_scope = scope;
                ch->prefix = node->prefix;
                ch->visibility = node->visibility;
                ch->subscripts = subs;
                ch->depth = node->depth;
                ch->in_connector = node->in_connector;
                ch->mod = sema::split_mod(mod, subs);
                ch->state = State::Expanding;
                Instance* raw = ch.get();
                node->children.push_back(std::move(ch));
                instantiate_children(raw);
                raw->state = State::Expanded;
                if (size_limit_hit) break;
                for (std::size_t d = dims.size(); d-- > 0;) {
                    if (++subs[d] <= dims[d]) break;
                    subs[d] = 1;
                }
            }
        }
        node->state = State::Expanded;
        return true;
    }
    node->kind = InstKind::Class;
    instantiate_children(node);
    node->state = State::Expanded;
    return true;
}

bool Flattener::check_attribute_mods(Instance* node) {
    if (!node->mod) return true;
    bool ok = true;
    for (const auto& [n, sm] : node->mod->subs) {
        if (!is_attribute_name(node->cls->builtin, n)) {
            diags.error("S022", sm->span,
                        fmt::format("modified element `{}` not found in `{}`", n, node->cls->name));
            ok = false;
        } else if (sm->redeclare) {
            diags.error("S025", sm->span, fmt::format("attribute `{}` cannot be redeclared", n));
            ok = false;
        }
    }
    return ok;
}

std::optional<expr::Value> Flattener::eval_structural(const ast::Expr& e, const TranslateCtx& c,
                                                      const char* what) {
    TranslateCtx ctx = c;
    ctx.mode = Mode::Structural;
    auto fe = translate(e, ctx);
    if (!fe) return std::nullopt;
    std::size_t before = diags.error_count();
    auto v = expr::evaluate(*fe, eval_ctx, diags);
    if (!v && diags.error_count() == before) {
        diags.error("S012", e.span, fmt::format("cannot evaluate the {} at compile time", what));
    }
    return v;
}

namespace {

expr::Value convert_to(const expr::Value& v, flat::ScalarType t) {
    if (t == flat::ScalarType::Real && v.type == flat::ScalarType::Integer) {
        expr::Value r;
        r.type = flat::ScalarType::Real;
        r.dims = v.dims;
        r.reals.reserve(v.ints.size());
        for (auto x : v.ints) r.reals.push_back(static_cast<double>(x));
        return r;
    }
    return v;
}

flat::ScalarType scalar_type_of(const ClassNode* c) {
    switch (c ? c->builtin : BuiltinType::None) {
    case BuiltinType::Integer: return flat::ScalarType::Integer;
    case BuiltinType::Boolean: return flat::ScalarType::Boolean;
    case BuiltinType::String: return flat::ScalarType::String;
    case BuiltinType::Enumeration:
    case BuiltinType::StateSelect:
    case BuiltinType::AssertionLevel: return flat::ScalarType::Enumeration;
    default: return flat::ScalarType::Real;
    }
}

}  // namespace

std::optional<expr::Value> Flattener::value_of(Instance* node, syntax::Span use) {
    if (!expand(node)) return std::nullopt;
    if (node->is_outer && node->outer_target) return value_of(node->outer_target, use);
    if (node->value) return node->value;
    if (!node->enabled) {
        diags.error("S012", use, fmt::format("`{}` is a disabled conditional component",
                                             node->path()));
        return std::nullopt;
    }
    if (node->kind != InstKind::Scalar) {
        diags.error("S001", use,
                    fmt::format("unsupported: `{}` (a record or model) in a structural expression",
                                node->path()));
        return std::nullopt;
    }
    if (node->prefix.variability != ast::Variability::Parameter &&
        node->prefix.variability != ast::Variability::Constant) {
        diags.error("S012", use,
                    fmt::format("`{}` is not a parameter or constant, but its value is needed at "
                                "compile time",
                                node->path()));
        if (node->element) diags.note(node->element->span, "declared");
        return std::nullopt;
    }
    if (node->evaluating) {
        std::string cycle;
        bool in = false;
        for (Instance* p : eval_stack) {
            if (p == node) in = true;
            if (in) cycle += "`" + p->path() + "` -> ";
        }
        cycle += "`" + node->path() + "`";
        diags.error("S013", use, fmt::format("cyclic parameter binding: {}", cycle));
        return std::nullopt;
    }
    const sema::Mod* bmod = node->mod && node->mod->binding ? node->mod.get() : nullptr;
    bool from_start = false;
    if (!bmod && node->mod) {
        const sema::Mod* s = node->mod->find("start");
        if (s && s->binding && node->prefix.variability == ast::Variability::Parameter) {
            bmod = s;
            from_start = true;
        }
    }
    if (!bmod) {
        diags.error("S012", use,
                    fmt::format("parameter `{}` has no value, but its value is needed at compile "
                                "time",
                                node->path()));
        if (node->element) diags.note(node->element->span, "declared");
        return std::nullopt;
    }
    (void)from_start;
    node->evaluating = true;
    eval_stack.push_back(node);
    std::optional<expr::Value> v;
    auto fe = binding_expr(*bmod, node, Mode::Structural);
    if (fe) {
        std::size_t before = diags.error_count();
        v = expr::evaluate(*fe, eval_ctx, diags);
        if (!v && diags.error_count() == before)
            diags.error("S012", use, fmt::format("cannot evaluate `{}`", node->path()));
    }
    eval_stack.pop_back();
    node->evaluating = false;
    if (!v) return std::nullopt;
    expr::Value cv = convert_to(*v, scalar_type_of(node->cls));
    if (cv.dims != node->dims) {
        bool scalar_fill = false;
        if (!scalar_fill) {
            diags.error("S027", bmod->binding_span,
                        fmt::format("binding of `{}` has {} elements in shape [{}], the "
                                    "declaration [{}]",
                                    node->path(), cv.element_count(),
                                    fmt::join(cv.dims, ","), fmt::join(node->dims, ",")));
            return std::nullopt;
        }
    }
    node->value = cv;
    return node->value;
}

std::optional<expr::Value> Flattener::package_constant(const ElementEntry* entry,
                                                       syntax::Span use) {
    auto it = package_values.find(entry);
    if (it != package_values.end()) {
        if (!it->second)
            diags.error("S013", use, fmt::format("cyclic or failed constant `{}`", entry->name));
        return it->second;
    }
    const ast::Element* el = entry->element;
    if (!el) return std::nullopt;
    if (el->prefix.variability != ast::Variability::Constant) {
        // a non-constant declared in a package is already an error at its declaration (S033)
        if (entry->scope && entry->scope->restriction == ast::Restriction::Package)
            return std::nullopt;
        diags.error("S014", use,
                    fmt::format("`{}` is found in an enclosing class but is not a constant",
                                entry->name));
        diags.note(el->span, "declared");
        return std::nullopt;
    }
    package_values[entry] = std::nullopt;  // in progress: a reference back is a cycle
    ModPtr decl = sema::mod_from_ast(el->mod.get(), Env{entry->scope, nullptr}, diags);
    ModPtr mod = sema::merge_mods(sema::bind_mod(entry->inherited_mod, nullptr), decl, diags);
    if (!mod || !mod->binding) {
        diags.error("S012", use, fmt::format("constant `{}` has no value", entry->name));
        return std::nullopt;
    }
    TranslateCtx ctx;
    ctx.env = mod->env;
    ctx.env.relative = false;
    ctx.mode = Mode::Structural;
    auto fe = translate(*mod->binding, ctx);
    if (!fe) return std::nullopt;
    auto v = expr::evaluate(*fe, eval_ctx, diags);
    if (!v) return std::nullopt;
    ClassNode* cls = tree.lookup_class(entry->scope, el->type, false);
    expr::Value cv = convert_to(*v, scalar_type_of(cls));
    package_values[entry] = cv;
    return cv;
}

}  // namespace lbrm::flatten
