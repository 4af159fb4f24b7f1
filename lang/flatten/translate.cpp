// AST expressions -> flat expressions: every name resolved (Modelica 3.6 chapter 5) against the
// instance tree, for-iterators substituted, parameters replaced by their values in structural
// mode, references to arrays expanded into Array nodes of scalar variables (which scalarize.hpp
// then rewrites elementwise), calls bound to builtins or to flat functions.
#include "lang/flatten/flattener.hpp"

#include "lang/expr/builder.hpp"
#include "lang/expr/builtins.hpp"
#include "lang/expr/scalarize.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace lbrm::flatten {

using sema::BuiltinType;
using sema::InstKind;
using sema::LookupResult;

namespace {

flat::Op map_op(ast::Op op) {
    switch (op) {
    case ast::Op::Neg: return flat::Op::Neg;
    case ast::Op::Not: return flat::Op::Not;
    case ast::Op::Add: return flat::Op::Add;
    case ast::Op::Sub: return flat::Op::Sub;
    case ast::Op::Mul: return flat::Op::Mul;
    case ast::Op::Div: return flat::Op::Div;
    case ast::Op::Pow: return flat::Op::Pow;
    case ast::Op::ElemAdd: return flat::Op::ElemAdd;
    case ast::Op::ElemSub: return flat::Op::ElemSub;
    case ast::Op::ElemMul: return flat::Op::ElemMul;
    case ast::Op::ElemDiv: return flat::Op::ElemDiv;
    case ast::Op::ElemPow: return flat::Op::ElemPow;
    case ast::Op::Lt: return flat::Op::Lt;
    case ast::Op::Le: return flat::Op::Le;
    case ast::Op::Gt: return flat::Op::Gt;
    case ast::Op::Ge: return flat::Op::Ge;
    case ast::Op::Eq: return flat::Op::Eq;
    case ast::Op::Ne: return flat::Op::Ne;
    case ast::Op::And: return flat::Op::And;
    case ast::Op::Or: return flat::Op::Or;
    case ast::Op::Plus: return flat::Op::Add;
    }
    return flat::Op::Add;
}

std::string ref_text(const ast::ComponentRef& r, std::size_t upto) {
    std::string s = r.global ? "." : "";
    for (std::size_t i = 0; i <= upto && i < r.parts.size(); ++i) {
        if (i) s += '.';
        s += r.parts[i].name.text;
    }
    return s;
}

flat::ScalarType scalar_type(const ClassNode* c) {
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

// Nested Array nodes of Var nodes first, first+1, ... over `dims` (row-major).
flat::ExprPtr var_array(std::int32_t& next, const std::vector<std::int64_t>& dims, std::size_t k,
                        syntax::Span span) {
    if (k == dims.size()) return expr::var(next++, span);
    std::vector<flat::ExprPtr> elems;
    elems.reserve(static_cast<std::size_t>(dims[k]));
    for (std::int64_t i = 0; i < dims[k]; ++i) elems.push_back(var_array(next, dims, k + 1, span));
    return expr::array(std::move(elems), span);
}

expr::Value dummy_value(flat::ScalarType t, std::int32_t et, const std::vector<std::int64_t>& d) {
    expr::Value v;
    v.type = t;
    v.enum_type = et;
    v.dims = d;
    std::int64_t n = 1;
    for (auto x : d) n *= x;
    switch (t) {
    case flat::ScalarType::Real: v.reals.assign(static_cast<std::size_t>(n), 0.0); break;
    case flat::ScalarType::String: v.strings.assign(static_cast<std::size_t>(n), ""); break;
    default: v.ints.assign(static_cast<std::size_t>(n), t == flat::ScalarType::Enumeration); break;
    }
    return v;
}

}  // namespace

std::int32_t Flattener::enum_index(ClassNode* e) {
    ClassNode* en = e->enum_node ? e->enum_node : e;
    if (en->flat_enum >= 0) return en->flat_enum;
    tree.elaborate(en);
    flat::EnumType t;
    t.name = en->name;
    if (en->def)
        for (const auto& lit : en->def->literals) t.literals.push_back(lit.name.text);
    en->flat_enum = static_cast<std::int32_t>(model.enums.size());
    model.enums.push_back(std::move(t));
    return en->flat_enum;
}

flat::ExprPtr Flattener::pick_element(flat::ExprPtr e, const std::vector<std::int64_t>& subs,
                                      syntax::Span span) {
    for (std::size_t k = 0; k < subs.size() && e; ++k) {
        std::int64_t i = subs[k];
        if (e->kind == flat::ExprKind::Array) {
            if (i < 1 || i > static_cast<std::int64_t>(e->args.size())) {
                diags.error("S031", span,
                            fmt::format("index {} out of bounds 1..{}", i, e->args.size()));
                return nullptr;
            }
            e = e->args[static_cast<std::size_t>(i - 1)];
            continue;
        }
        if (const expr::Value* v = expr::constant_value(*e)) {
            if (!v->dims.empty()) {
                std::int64_t stride = 1;
                for (std::size_t d = 1; d < v->dims.size(); ++d) stride *= v->dims[d];
                if (i < 1 || i > v->dims[0]) {
                    diags.error("S031", span,
                                fmt::format("index {} out of bounds 1..{}", i, v->dims[0]));
                    return nullptr;
                }
                expr::Value r;
                r.type = v->type;
                r.enum_type = v->enum_type;
                r.dims.assign(v->dims.begin() + 1, v->dims.end());
                for (std::int64_t j = 0; j < stride; ++j) {
                    std::int64_t at = (i - 1) * stride + j;
                    if (!v->reals.empty()) r.reals.push_back(v->reals[static_cast<std::size_t>(at)]);
                    if (!v->ints.empty()) r.ints.push_back(v->ints[static_cast<std::size_t>(at)]);
                    if (!v->strings.empty())
                        r.strings.push_back(v->strings[static_cast<std::size_t>(at)]);
                }
                e = expr::constant(std::move(r), span);
                continue;
            }
        }
        // a general array expression: scalarize it first
        auto s = scalarized(e);
        if (s && s->kind == flat::ExprKind::Array) {
            e = s;
            --k;
            continue;
        }
        e = expr::index(e, {expr::integer(i, span)}, span);
    }
    return e;
}

flat::ExprPtr Flattener::scalarized(const flat::ExprPtr& e) {
    if (!e) return e;
    return expr::scalarize(e, type_ctx, eval_ctx, diags);
}

flat::ExprPtr Flattener::scalarized_for_output_list(const flat::ExprPtr& rhs) {
    if (!rhs) return rhs;
    if (rhs->kind != flat::ExprKind::Call || rhs->builtin != flat::Builtin::None)
        return scalarized(rhs);
    auto call = std::make_shared<flat::Expr>(*rhs);
    for (auto& a : call->args) {
        if (!a) continue;
        a = scalarized(a);
        if (!a) return nullptr;
    }
    return call;
}

flat::ExprPtr Flattener::binding_expr(const sema::Mod& mod, Instance* node, Mode mode) {
    (void)node;
    if (!mod.binding) return nullptr;
    TranslateCtx ctx;
    ctx.env = mod.env;
    ctx.env.relative = false;
    ctx.mode = mode;
    auto e = translate(*mod.binding, ctx);
    if (!e) return nullptr;
    if (!mod.binding_subscripts.empty()) {
        syntax::Diagnostics quiet(lib.sources());
        auto t = expr::type_of(*e, type_ctx, quiet);
        if (t && t->dims.size() < mod.binding_subscripts.size()) {
            bool first = true;
            for (auto i : mod.binding_subscripts) first = first && i == 1;
            if (!first) return nullptr;  // reported once, for the first element
            diags.error("S023", mod.binding_span,
                        "a modifier of an array of components needs `each` or an array value "
                        "with one element per component");
            return nullptr;
        }
        e = pick_element(e, mod.binding_subscripts, mod.binding_span);
    }
    return e;
}

flat::ExprPtr Flattener::instance_expr(Instance* node, TranslateCtx& ctx, syntax::Span span) {
    if (node->is_outer && node->outer_target) node = node->outer_target;
    if (!expand(node)) return nullptr;
    if (!node->enabled) {
        diags.error("S004", span,
                    fmt::format("`{}` is a disabled conditional component", node->path()));
        return nullptr;
    }
    if (node->kind == InstKind::Scalar) {
        if (ctx.mode == Mode::Structural) {
            auto v = value_of(node, span);
            if (!v) return nullptr;
            return expr::constant(*v, span);
        }
        if (node->first_var < 0) {
            // before variables exist (sizing `[:]` from a binding): a value of the right shape
            flat::ScalarType t = scalar_type(node->cls);
            std::int32_t et = t == flat::ScalarType::Enumeration ? enum_index(node->cls) : -1;
            if (node->prefix.variability == ast::Variability::Parameter ||
                node->prefix.variability == ast::Variability::Constant) {
                syntax::Diagnostics quiet(lib.sources());
                (void)quiet;
            }
            return expr::constant(dummy_value(t, et, node->dims), span);
        }
        std::int32_t next = node->first_var;
        return var_array(next, node->dims, 0, span);
    }
    if (node->kind == InstKind::Array) {
        // an array of records: elementwise
        diags.error("S001", span,
                    fmt::format("unsupported: array of records `{}` used as a value", node->path()));
        return nullptr;
    }
    diags.error("S001", span,
                fmt::format("unsupported: record-valued expression `{}`", node->path()));
    return nullptr;
}

flat::ExprPtr Flattener::apply_subscripts(flat::ExprPtr base, Instance* node,
                                          const std::vector<ast::ExprPtr>& subs,
                                          TranslateCtx& ctx, syntax::Span span) {
    if (subs.empty() || !base) return base;
    std::vector<flat::ExprPtr> fsubs;
    std::vector<std::int64_t> ints;
    bool all_int = true;
    for (std::size_t k = 0; k < subs.size(); ++k) {
        std::int64_t endv = node && k < node->dims.size() ? node->dims[k] : -1;
        if (endv < 0) {
            if (const expr::Value* v = expr::constant_value(*base)) {
                if (k < v->dims.size()) endv = v->dims[k];
            } else if (base->kind == flat::ExprKind::Array) {
                auto shape = expr::array_shape(*base);
                if (k < shape.size()) endv = shape[k];
            }
        }
        ctx.end_values.push_back(endv);
        auto s = translate(*subs[k], ctx);
        ctx.end_values.pop_back();
        if (!s) return nullptr;
        if (s->kind == flat::ExprKind::Colon) {
            all_int = false;
            fsubs.push_back(s);
            continue;
        }
        auto v = expr::try_evaluate(*s, eval_ctx);
        if (v && v->is_scalar() &&
            (v->type == flat::ScalarType::Integer || v->type == flat::ScalarType::Enumeration ||
             v->type == flat::ScalarType::Boolean)) {
            std::int64_t i = v->as_integer();
            if (v->type == flat::ScalarType::Boolean) i = v->as_bool() ? 2 : 1;
            ints.push_back(i);
            fsubs.push_back(expr::integer(i, subs[k]->span));
        } else {
            all_int = false;
            if (v) fsubs.push_back(expr::constant(*v, subs[k]->span));
            else fsubs.push_back(s);
        }
    }
    if (node && node->kind == InstKind::Scalar && subs.size() > node->dims.size()) {
        diags.error("S031", span,
                    fmt::format("too many subscripts for `{}` ({} given, {} dimensions)",
                                node->path(), subs.size(), node->dims.size()));
        return nullptr;
    }
    // A function-local array is not scalarized: the function body keeps array values, and the
    // model-level scalarizer cannot type Local nodes.
    if (base->kind == flat::ExprKind::Local) return expr::index(base, std::move(fsubs), span);
    if (all_int) {
        if (node && node->kind == InstKind::Scalar) {
            for (std::size_t k = 0; k < ints.size(); ++k) {
                if (ints[k] < 1 || ints[k] > node->dims[k]) {
                    diags.error("S031", span,
                                fmt::format("subscript {} of `{}` out of bounds 1..{}", ints[k],
                                            node->path(), node->dims[k]));
                    return nullptr;
                }
            }
        }
        return pick_element(base, ints, span);
    }
    return expr::index(base, std::move(fsubs), span);
}

Instance* Flattener::resolve_instance_ref(const ast::ComponentRef& ref, TranslateCtx& ctx,
                                          std::vector<Instance*>* path_out) {
    if (ref.parts.empty() || ref.global) return nullptr;
    LookupResult r = tree.lookup_first(ctx.env.cls, ref.parts[0].name.text);
    if (r.kind != LookupResult::Kind::Component || r.via_enclosing || !ctx.env.inst) return nullptr;
    Instance* cur = ctx.env.inst->child(ref.parts[0].name.text);
    for (std::size_t k = 0; cur; ++k) {
        if (cur->is_outer && cur->outer_target) cur = cur->outer_target;
        expand(cur);
        if (path_out) path_out->push_back(cur);
        const auto& subs = ref.parts[k].subscripts;
        if (cur->kind == InstKind::Array && !subs.empty()) {
            std::vector<std::int64_t> idx;
            for (const auto& s : subs) {
                TranslateCtx c2 = ctx;
                auto v = eval_structural(*s, c2, "subscript");
                if (!v || !v->is_scalar()) return nullptr;
                idx.push_back(v->as_integer());
            }
            if (idx.size() != cur->dims.size()) return nullptr;
            std::int64_t lin = 0;
            for (std::size_t d = 0; d < idx.size(); ++d) {
                if (idx[d] < 1 || idx[d] > cur->dims[d]) return nullptr;
                lin = lin * cur->dims[d] + (idx[d] - 1);
            }
            cur = cur->children[static_cast<std::size_t>(lin)].get();
            if (path_out) path_out->push_back(cur);
        } else if (!subs.empty()) {
            return k + 1 == ref.parts.size() ? cur : nullptr;
        }
        if (k + 1 == ref.parts.size()) return cur;
        if (cur->kind != InstKind::Class) return nullptr;
        cur = cur->child(ref.parts[k + 1].name.text);
    }
    return nullptr;
}

flat::ExprPtr Flattener::translate_ref(const ast::Expr& e, TranslateCtx& ctx) {
    const ast::ComponentRef& ref = e.ref;
    if (ref.parts.empty()) return nullptr;
    const ast::RefPart& p0 = ref.parts[0];
    const std::string& n0 = p0.name.text;
    if (!ref.global) {
        for (auto it = ctx.iterators.rbegin(); it != ctx.iterators.rend(); ++it) {
            if (it->first == n0) {
                if (ref.parts.size() > 1) break;
                return apply_subscripts(expr::constant(it->second, e.span), nullptr,
                                        p0.subscripts, ctx, e.span);
            }
        }
        for (auto it = ctx.slots.rbegin(); it != ctx.slots.rend(); ++it) {
            if (it->first == n0)
                return apply_subscripts(expr::iterator(it->second, e.span), nullptr,
                                        p0.subscripts, ctx, e.span);
        }
        if (ctx.fn) {
            auto it = ctx.fn->name_to_slot.find(n0);
            if (it != ctx.fn->name_to_slot.end()) {
                if (ref.parts.size() > 1) {
                    diags.error("S001", e.span, "unsupported: record fields in functions");
                    return nullptr;
                }
                return apply_subscripts(expr::local(it->second, e.span), nullptr, p0.subscripts,
                                        ctx, e.span);
            }
        }
    }
    LookupResult r;
    if (ref.global) {
        ClassNode* top = tree.resolve_qualified(n0);
        if (top) {
            r.kind = LookupResult::Kind::Class;
            r.cls = top;
        }
    } else {
        r = tree.lookup_first(ctx.env.cls, n0);
    }
    if (r.kind == LookupResult::Kind::None) {
        if (n0 == "time" && ref.parts.size() == 1 && p0.subscripts.empty())
            return expr::time_var(e.span);
        tree.report_unknown("S004", "variable", p0.name, ctx.env.cls, false);
        return nullptr;
    }
    if (r.kind == LookupResult::Kind::Component) {
        if (!r.via_enclosing && ctx.env.inst && !ctx.in_function) {
            Instance* cur = ctx.env.inst->child(n0);
            if (!cur) {
                diags.error("S004", p0.name.span, fmt::format("unknown variable `{}`", n0));
                return nullptr;
            }
            // walk the parts through the instance tree
            std::function<flat::ExprPtr(Instance*, std::size_t)> walk =
                [&](Instance* node, std::size_t k) -> flat::ExprPtr {
                if (node->is_outer && node->outer_target) {
                    // members are those of the outer's declared class (5.4)
                    if (k + 1 < ref.parts.size() && node->cls &&
                        node->cls->builtin == BuiltinType::None) {
                        const ElementEntry* m =
                            tree.find_member(node->cls, ref.parts[k + 1].name.text);
                        if (!m || m->is_class) {
                            diags.error("S004", ref.parts[k + 1].name.span,
                                        fmt::format("unknown variable `{}` in outer `{}` of class "
                                                    "`{}`",
                                                    ref.parts[k + 1].name.text, node->name,
                                                    node->cls->name));
                            return nullptr;
                        }
                    }
                    node = node->outer_target;
                }
                if (!expand(node)) return nullptr;
                if (node->element && node->element->condition) {
                    // 4.4.5: only modifications and connections may use it
                    diags.error("S034", e.span,
                                fmt::format("conditional component `{}` can only be used in "
                                            "connect equations",
                                            node->path()));
                    return nullptr;
                }
                const auto& subs = ref.parts[k].subscripts;
                if (k + 1 == ref.parts.size()) {
                    if (node->kind == InstKind::Array) {
                        diags.error("S001", e.span,
                                    fmt::format("unsupported: array of records `{}` used as a "
                                                "value",
                                                node->path()));
                        return nullptr;
                    }
                    if (node->kind == InstKind::Scalar && ctx.mode == Mode::Flat &&
                        node->first_var >= 0 && !subs.empty() &&
                        subs.size() == node->dims.size()) {
                        // x[i, j] with constant subscripts: the variable directly (no array
                        // of all elements built, so loops over big arrays stay linear)
                        std::int64_t lin = 0;
                        bool direct = true;
                        for (std::size_t d = 0; d < subs.size() && direct; ++d) {
                            if (subs[d]->kind == ast::ExprKind::Colon) {
                                direct = false;
                                break;
                            }
                            ctx.end_values.push_back(node->dims[d]);
                            auto s = translate(*subs[d], ctx);
                            ctx.end_values.pop_back();
                            if (!s) return nullptr;
                            auto v = expr::try_evaluate(*s, eval_ctx);
                            if (!v || !v->is_scalar() ||
                                !(v->type == flat::ScalarType::Integer ||
                                  v->type == flat::ScalarType::Enumeration)) {
                                direct = false;
                                break;
                            }
                            std::int64_t i = v->as_integer();
                            if (i < 1 || i > node->dims[d]) {
                                diags.error("S031", e.span,
                                            fmt::format("subscript {} of `{}` out of bounds 1..{}",
                                                        i, node->path(), node->dims[d]));
                                return nullptr;
                            }
                            lin = lin * node->dims[d] + (i - 1);
                        }
                        if (direct)
                            return expr::var(node->first_var + static_cast<std::int32_t>(lin),
                                             e.span);
                    }
                    auto base = instance_expr(node, ctx, e.span);
                    return apply_subscripts(base, node, subs, ctx, e.span);
                }
                const std::string& next = ref.parts[k + 1].name.text;
                auto step = [&](Instance* elem) -> flat::ExprPtr {
                    if (!expand(elem)) return nullptr;
                    if (!elem->enabled) {
                        diags.error("S004", e.span,
                                    fmt::format("`{}` is a disabled conditional component",
                                                elem->path()));
                        return nullptr;
                    }
                    if (elem->kind != InstKind::Class) {
                        diags.error("S004", ref.parts[k + 1].name.span,
                                    fmt::format("`{}` has no element `{}`", elem->path(), next));
                        return nullptr;
                    }
                    Instance* ch = elem->child(next);
                    if (!ch) {
                        diags.error("S004", ref.parts[k + 1].name.span,
                                    fmt::format("unknown variable `{}` in `{}`", next,
                                                elem->path()));
                        if (elem->cls && elem->cls->find_local(next))
                            diags.note(syntax::Span{}, "it is a class, not a component");
                        return nullptr;
                    }
                    if (ch->entry && ch->entry->visibility == ast::Visibility::Protected) {
                        diags.error("S008", ref.parts[k + 1].name.span,
                                    fmt::format("`{}` is protected in `{}`", next, elem->path()));
                        return nullptr;
                    }
                    return walk(ch, k + 1);
                };
                if (node->kind == InstKind::Array) {
                    std::vector<std::vector<std::int64_t>> sel;  // per dim selected indices
                    bool scalar_pick = true;
                    for (std::size_t d = 0; d < node->dims.size(); ++d) {
                        std::vector<std::int64_t> s;
                        if (d < subs.size() && subs[d]->kind != ast::ExprKind::Colon) {
                            ctx.end_values.push_back(node->dims[d]);
                            auto fe = translate(*subs[d], ctx);
                            ctx.end_values.pop_back();
                            if (!fe) return nullptr;
                            auto v = expr::evaluate(*fe, eval_ctx, diags);
                            if (!v) return nullptr;
                            if (v->is_scalar()) {
                                s.push_back(v->as_integer());
                            } else {
                                scalar_pick = false;
                                for (std::int64_t i = 0; i < v->element_count(); ++i)
                                    s.push_back(v->as_integer(i));
                            }
                        } else {
                            scalar_pick = false;
                            for (std::int64_t i = 1; i <= node->dims[d]; ++i) s.push_back(i);
                        }
                        for (auto i : s) {
                            if (i < 1 || i > node->dims[d]) {
                                diags.error("S031", e.span,
                                            fmt::format("subscript {} of `{}` out of bounds 1..{}",
                                                        i, node->path(), node->dims[d]));
                                return nullptr;
                            }
                        }
                        sel.push_back(std::move(s));
                    }
                    std::function<flat::ExprPtr(std::size_t, std::int64_t)> build =
                        [&](std::size_t d, std::int64_t lin) -> flat::ExprPtr {
                        if (d == sel.size())
                            return step(node->children[static_cast<std::size_t>(lin)].get());
                        std::vector<flat::ExprPtr> elems;
                        for (auto i : sel[d]) {
                            auto x = build(d + 1, lin * node->dims[d] + (i - 1));
                            if (!x) return nullptr;
                            elems.push_back(x);
                        }
                        if (sel[d].size() == 1 && d < subs.size()) {
                            // a scalar subscript drops the dimension
                        }
                        return expr::array(std::move(elems), e.span);
                    };
                    if (scalar_pick) {
                        std::int64_t lin = 0;
                        for (std::size_t d = 0; d < sel.size(); ++d)
                            lin = lin * node->dims[d] + (sel[d][0] - 1);
                        return step(node->children[static_cast<std::size_t>(lin)].get());
                    }
                    return build(0, 0);
                }
                if (!subs.empty()) {
                    diags.error("S031", e.span,
                                fmt::format("`{}` is not an array", node->path()));
                    return nullptr;
                }
                return step(node);
            };
            return walk(cur, 0);
        }
        // a constant of an enclosing class or package
        if (r.entry && r.entry->element &&
            r.entry->element->prefix.variability != ast::Variability::Constant &&
            !(ctx.in_function && !r.via_enclosing)) {
            diags.error("S014", p0.name.span,
                        fmt::format("`{}` is found in an enclosing class but is not a constant",
                                    n0));
            diags.note(r.entry->element->span, "declared");
            return nullptr;
        }
        if (ref.parts.size() > 1) {
            diags.error("S001", e.span,
                        fmt::format("unsupported: member access `{}` of a package constant",
                                    ref_text(ref, ref.parts.size())));
            return nullptr;
        }
        auto v = package_constant(r.entry, e.span);
        if (!v) return nullptr;
        return apply_subscripts(expr::constant(*v, e.span), nullptr, p0.subscripts, ctx, e.span);
    }
    // a class: the rest names a member (package constant or enumeration literal)
    ClassNode* cls = r.cls;
    for (std::size_t k = 1; k < ref.parts.size(); ++k) {
        const ast::RefPart& pk = ref.parts[k];
        if (!cls) return nullptr;
        const ElementEntry* m = tree.find_member(cls, pk.name.text);
        if (!m) {
            diags.error("S004", pk.name.span,
                        fmt::format("unknown variable `{}` in `{}`", pk.name.text, cls->name));
            return nullptr;
        }
        if (!tree.member_step_ok(cls, m, pk.name.span, true)) return nullptr;
        if (m->enum_index > 0) {
            if (k + 1 != ref.parts.size()) return nullptr;
            return expr::enumeration(enum_index(cls), m->enum_index, e.span);
        }
        if (m->is_class) {
            cls = tree.class_of(*m, cls);
            continue;
        }
        if (k + 1 != ref.parts.size()) {
            diags.error("S001", e.span,
                        fmt::format("unsupported: member access of package constant `{}`",
                                    ref_text(ref, k)));
            return nullptr;
        }
        auto v = package_constant(m, e.span);
        if (!v) return nullptr;
        return apply_subscripts(expr::constant(*v, e.span), nullptr, pk.subscripts, ctx, e.span);
    }
    if (cls && (cls->builtin == BuiltinType::Enumeration || cls->builtin == BuiltinType::Boolean ||
                cls->builtin == BuiltinType::StateSelect ||
                cls->builtin == BuiltinType::AssertionLevel)) {
        // an enumeration or Boolean type as a range: all its values in order (11.2.2.2)
        std::vector<flat::ExprPtr> all;
        if (cls->builtin == BuiltinType::Boolean) {
            all.push_back(expr::boolean(false, e.span));
            all.push_back(expr::boolean(true, e.span));
        } else {
            std::int32_t et = enum_index(cls);
            auto n = static_cast<std::int64_t>(model.enums[static_cast<std::size_t>(et)].literals.size());
            for (std::int64_t i = 1; i <= n; ++i) all.push_back(expr::enumeration(et, i, e.span));
        }
        return expr::array(std::move(all), e.span);
    }
    diags.error("S005", e.span,
                fmt::format("`{}` is a class, not a variable", ref_text(ref, ref.parts.size())));
    return nullptr;
}

flat::ExprPtr Flattener::translate_call(const ast::Expr& e, TranslateCtx& ctx) {
    const ast::ComponentRef& fref = e.ref;
    if (fref.parts.empty()) return nullptr;
    const std::string& n0 = fref.parts[0].name.text;
    if (n0 == "Connections" && fref.parts.size() == 2) {
        // the operators of overdetermined connectors (9.4.1); the statements are equations,
        // taken before translation (equations.cpp), so here they are misplaced
        const std::string& op = fref.parts[1].name.text;
        if (op == "isRoot" || op == "rooted") return connections_query(e, op, ctx);
        if (op == "root" || op == "potentialRoot" || op == "branch") {
            diags.error("F020", e.span,
                        fmt::format("`Connections.{}` is only allowed as an equation, not in an "
                                    "algorithm or an expression",
                                    op));
            return nullptr;
        }
        if (op == "uniqueRoot" || op == "uniqueRootIndices") {
            diags.error("S001", e.span, fmt::format("unsupported: `Connections.{}`", op));
            return nullptr;
        }
        diags.error("S003", fref.parts[1].name.span,
                    fmt::format("unknown function `Connections.{}`", op));
        return nullptr;
    }
    ClassNode* fcls = nullptr;
    bool builtin_name = false;
    if (fref.parts.size() == 1 && !fref.global) {
        LookupResult r = tree.lookup_first(ctx.env.cls, n0);
        if (r.kind == LookupResult::Kind::Class && r.cls && r.cls->builtin == BuiltinType::None &&
            !(r.via_enclosing && !r.found_in && tree.builtin_by_name(n0))) {
            fcls = r.cls;
        } else if (r.kind == LookupResult::Kind::Component) {
            diags.error("S005", e.span, fmt::format("`{}` is a component, not a function", n0));
            return nullptr;
        } else {
            builtin_name = true;
        }
    } else {
        fcls = tree.lookup_class(ctx.env.cls, fref, false);
        if (!fcls) {
            tree.lookup_class(ctx.env.cls, fref, true);
            return nullptr;
        }
    }
    // argument translation
    auto translate_args = [&](std::vector<flat::ExprPtr>& out) {
        for (const auto& a : e.args) {
            if (!a) {
                out.push_back(nullptr);
                continue;
            }
            auto fa = translate(*a, ctx);
            if (!fa) return false;
            out.push_back(fa);
        }
        return true;
    };
    if (builtin_name) {
        if (n0 == "rooted") return connections_query(e, "rooted", ctx);  // deprecated name
        auto b = expr::builtin_by_name(n0);
        if (n0 == "inStream" || n0 == "actualStream") {
            diags.error("S001", e.span, fmt::format("unsupported: stream connectors (`{}`)", n0));
            return nullptr;
        }
        if (!b && (n0 == "semiLinear" || n0 == "spatialDistribution" || n0 == "getInstanceName" ||
                   n0 == "ndims" || n0 == "promote" || n0 == "previous" || n0 == "hold" ||
                   n0 == "Clock" || n0 == "subSample" || n0 == "superSample" ||
                   n0 == "shiftSample" || n0 == "backSample" || n0 == "noClock" ||
                   n0 == "interval")) {
            diags.error("S001", e.span, fmt::format("unsupported: builtin `{}`", n0));
            return nullptr;
        }
        if (!b) {
            ast::Name nm = fref.parts[0].name;
            tree.report_unknown("S003", "function", nm, ctx.env.cls, true);
            return nullptr;
        }
        if ((*b == flat::Builtin::Gradient || *b == flat::Builtin::Jacobian) && ctx.fn) {
            diags.error("S001", e.span, fmt::format("unsupported: `{}` in a function (the compiler "
                                                    "differentiates equations, not algorithms): write "
                                                    "the derivative out, or move the criterion into "
                                                    "an equation",
                                                    *b == flat::Builtin::Gradient ? "gradient" : "jacobian"));
            return nullptr;
        }
        if (!e.iterators.empty()) {
            // reduction or comprehension-like call: sum(e for i in r)
            flat::Builtin rb = *b;
            if (rb == flat::Builtin::ArrayCtor || rb == flat::Builtin::Sum ||
                rb == flat::Builtin::Product || rb == flat::Builtin::Min ||
                rb == flat::Builtin::Max) {
                std::vector<flat::ExprPtr> ranges;
                auto first = static_cast<std::int32_t>(ctx.slots.size() + 1000 * function_depth);
                std::size_t pushed = 0;
                for (const auto& it : e.iterators) {
                    if (!it.range) {
                        diags.error("S001", it.name.span, "unsupported: implicit iterator ranges");
                        return nullptr;
                    }
                    auto rg = translate(*it.range, ctx);
                    if (!rg) return nullptr;
                    ranges.push_back(rg);
                    ctx.slots.emplace_back(it.name.text,
                                           first + static_cast<std::int32_t>(pushed++));
                }
                flat::ExprPtr body = e.args.empty() ? nullptr : translate(*e.args[0], ctx);
                for (std::size_t i = 0; i < pushed; ++i) ctx.slots.pop_back();
                if (!body) return nullptr;
                return expr::reduction(rb, body, first, std::move(ranges), e.span);
            }
            diags.error("S001", e.span, fmt::format("unsupported: reduction with `{}`", n0));
            return nullptr;
        }
        // size/ndims of a component: from the instance's dimensions
        if ((*b == flat::Builtin::Size || *b == flat::Builtin::Ndims) && !e.args.empty() &&
            e.args[0] && e.args[0]->kind == ast::ExprKind::Ref && ctx.env.inst) {
            Instance* node = resolve_instance_ref(e.args[0]->ref, ctx, nullptr);
            bool has_subs = false;
            for (const auto& p : e.args[0]->ref.parts) has_subs = has_subs || !p.subscripts.empty();
            if (node && !has_subs && (node->kind == InstKind::Scalar ||
                                      node->kind == InstKind::Array)) {
                if (*b == flat::Builtin::Ndims)
                    return expr::integer(static_cast<std::int64_t>(node->dims.size()), e.span);
                if (e.args.size() == 1) {
                    std::vector<flat::ExprPtr> ds;
                    for (auto d : node->dims) ds.push_back(expr::integer(d, e.span));
                    return expr::array(std::move(ds), e.span);
                }
                auto k = eval_structural(*e.args[1], ctx, "size dimension");
                if (!k) return nullptr;
                std::int64_t kk = k->as_integer();
                if (kk < 1 || kk > static_cast<std::int64_t>(node->dims.size())) {
                    diags.error("S031", e.span,
                                fmt::format("size dimension {} out of range 1..{}", kk,
                                            node->dims.size()));
                    return nullptr;
                }
                return expr::integer(node->dims[static_cast<std::size_t>(kk - 1)], e.span);
            }
        }
        std::vector<flat::ExprPtr> args;
        if (!translate_args(args)) return nullptr;
        if (!e.named.empty()) {
            const auto& params = expr::builtin_params(*b);
            for (const auto& na : e.named) {
                std::size_t pos = params.size();
                for (std::size_t i = 0; i < params.size(); ++i)
                    if (params[i] == na.name.text) pos = i;
                if (pos == params.size()) {
                    diags.error("S031", na.name.span,
                                fmt::format("`{}` has no argument named `{}`", n0, na.name.text));
                    return nullptr;
                }
                if (args.size() <= pos) args.resize(pos + 1);
                if (args[pos]) {
                    diags.error("S031", na.name.span,
                                fmt::format("argument `{}` given twice", na.name.text));
                    return nullptr;
                }
                auto v = translate(*na.value, ctx);
                if (!v) return nullptr;
                args[pos] = v;
            }
        }
        if ((*b == flat::Builtin::Pre || *b == flat::Builtin::Edge ||
             *b == flat::Builtin::Change) &&
            !e.args.empty() && e.args[0] && e.args[0]->kind != ast::ExprKind::Ref) {
            diags.error("S031", e.args[0]->span,
                        fmt::format("the argument of `{}` must be a variable", n0));
            return nullptr;
        }
        if (*b == flat::Builtin::Cardinality) {
            diags.error("S001", e.span, "unsupported: cardinality");
            return nullptr;
        }
        return expr::call(*b, std::move(args), e.span);
    }
    // user function
    if (fcls->restriction == ast::Restriction::Record) {
        diags.error("S001", e.span,
                    fmt::format("unsupported: record constructor `{}`", fcls->name));
        return nullptr;
    }
    if (fcls->restriction != ast::Restriction::Function) {
        diags.error("S005", e.span, fmt::format("`{}` is not a function", fcls->name));
        return nullptr;
    }
    if (!e.iterators.empty()) {
        diags.error("S001", e.span, "unsupported: reductions over user functions");
        return nullptr;
    }
    std::int32_t idx = function_index(fcls, e.span);
    if (idx < 0) return nullptr;
    std::vector<flat::ExprPtr> args;
    if (!translate_args(args)) return nullptr;
    const flat::Function& fn = model.functions[static_cast<std::size_t>(idx)];
    if (args.size() > fn.inputs.size()) {
        diags.error("S031", e.span,
                    fmt::format("too many arguments for `{}`: {} given, {} inputs", fcls->name,
                                args.size(), fn.inputs.size()));
        return nullptr;
    }
    for (const auto& na : e.named) {
        std::size_t pos = fn.inputs.size();
        for (std::size_t i = 0; i < fn.inputs.size(); ++i)
            if (fn.locals[static_cast<std::size_t>(fn.inputs[i])].name == na.name.text) pos = i;
        if (pos == fn.inputs.size()) {
            diags.error("S031", na.name.span,
                        fmt::format("`{}` has no input named `{}`", fcls->name, na.name.text));
            return nullptr;
        }
        if (args.size() <= pos) args.resize(pos + 1);
        if (args[pos]) {
            diags.error("S031", na.name.span,
                        fmt::format("argument `{}` given twice", na.name.text));
            return nullptr;
        }
        auto v = translate(*na.value, ctx);
        if (!v) return nullptr;
        args[pos] = v;
    }
    return expr::call_user(idx, std::move(args), e.span);
}

flat::ExprPtr Flattener::translate(const ast::Expr& e, TranslateCtx& ctx) {
    switch (e.kind) {
    case ast::ExprKind::Real: return expr::real(e.real, e.span);
    case ast::ExprKind::Integer: return expr::integer(e.integer, e.span);
    case ast::ExprKind::Boolean: return expr::boolean(e.boolean, e.span);
    case ast::ExprKind::String: return expr::string(e.string, e.span);
    case ast::ExprKind::Ref: return translate_ref(e, ctx);
    case ast::ExprKind::Call: return translate_call(e, ctx);
    case ast::ExprKind::Unary: {
        if (e.args.empty() || !e.args[0]) return nullptr;
        auto a = translate(*e.args[0], ctx);
        if (!a) return nullptr;
        if (e.op == ast::Op::Plus) return a;
        return expr::unary(map_op(e.op), a, e.span);
    }
    case ast::ExprKind::Binary: {
        if (e.args.size() < 2 || !e.args[0] || !e.args[1]) return nullptr;
        auto a = translate(*e.args[0], ctx);
        if (!a) return nullptr;
        auto b = translate(*e.args[1], ctx);
        if (!b) return nullptr;
        return expr::binary(map_op(e.op), a, b, e.span);
    }
    case ast::ExprKind::If: {
        std::vector<flat::ExprPtr> parts;
        for (std::size_t i = 0; i < e.args.size(); ++i) {
            if (!e.args[i]) return nullptr;
            // a condition known at compile time selects its branch (keeps structure simple)
            auto p = translate(*e.args[i], ctx);
            if (!p) return nullptr;
            parts.push_back(p);
        }
        return expr::if_expr(std::move(parts), e.span);
    }
    case ast::ExprKind::Range: {
        if (e.args.size() < 3 || !e.args[0] || !e.args[2]) return nullptr;
        auto a = translate(*e.args[0], ctx);
        flat::ExprPtr step = e.args[1] ? translate(*e.args[1], ctx) : nullptr;
        auto b = translate(*e.args[2], ctx);
        if (!a || !b || (e.args[1] && !step)) return nullptr;
        return expr::range(a, step, b, e.span);
    }
    case ast::ExprKind::Array: {
        std::vector<flat::ExprPtr> elems;
        for (const auto& a : e.args) {
            if (!a) return nullptr;
            auto x = translate(*a, ctx);
            if (!x) return nullptr;
            elems.push_back(x);
        }
        return expr::array(std::move(elems), e.span);
    }
    case ast::ExprKind::Comprehension: {
        std::vector<flat::ExprPtr> ranges;
        auto first = static_cast<std::int32_t>(ctx.slots.size() + 1000 * function_depth);
        std::size_t pushed = 0;
        for (const auto& it : e.iterators) {
            if (!it.range) {
                diags.error("S001", it.name.span, "unsupported: implicit iterator ranges");
                return nullptr;
            }
            auto rg = translate(*it.range, ctx);
            if (!rg) return nullptr;
            ranges.push_back(rg);
            ctx.slots.emplace_back(it.name.text, first + static_cast<std::int32_t>(pushed++));
        }
        flat::ExprPtr body = e.args.empty() || !e.args[0] ? nullptr : translate(*e.args[0], ctx);
        for (std::size_t i = 0; i < pushed; ++i) ctx.slots.pop_back();
        if (!body) return nullptr;
        return expr::reduction(flat::Builtin::ArrayCtor, body, first, std::move(ranges), e.span);
    }
    case ast::ExprKind::Matrix: {
        std::vector<flat::ExprPtr> rows;
        bool all_scalar = true;
        std::vector<std::vector<flat::ExprPtr>> cells;
        for (const auto& row : e.rows) {
            std::vector<flat::ExprPtr> r;
            for (const auto& a : row) {
                if (!a) return nullptr;
                auto x = translate(*a, ctx);
                if (!x) return nullptr;
                syntax::Diagnostics quiet(lib.sources());
                auto t = expr::type_of(*x, type_ctx, quiet);
                if (!t || !t->dims.empty()) all_scalar = false;
                r.push_back(x);
            }
            cells.push_back(std::move(r));
        }
        if (all_scalar) {
            for (auto& r : cells) rows.push_back(expr::array(std::move(r), e.span));
            return expr::array(std::move(rows), e.span);
        }
        // [A, B; C, D] = cat(1, cat(2, A, B), cat(2, C, D)) with vectors as columns
        for (auto& r : cells) {
            std::vector<flat::ExprPtr> args{expr::integer(2, e.span)};
            for (auto& x : r) {
                syntax::Diagnostics quiet(lib.sources());
                auto t = expr::type_of(*x, type_ctx, quiet);
                // (a type not known here, as of a function's local, may be a scalar too:
                // matrix() of a matrix is the matrix)
                if (!t || t->dims.size() < 2) x = expr::call(flat::Builtin::Matrix, {x}, e.span);
                args.push_back(x);
            }
            rows.push_back(expr::call(flat::Builtin::Cat, std::move(args), e.span));
        }
        if (rows.size() == 1) return rows[0];
        rows.insert(rows.begin(), expr::integer(1, e.span));
        return expr::call(flat::Builtin::Cat, std::move(rows), e.span);
    }
    case ast::ExprKind::Tuple: {
        std::vector<flat::ExprPtr> elems;
        for (const auto& a : e.args) {
            if (!a) {
                elems.push_back(nullptr);
                continue;
            }
            auto x = translate(*a, ctx);
            if (!x) return nullptr;
            elems.push_back(x);
        }
        return expr::tuple(std::move(elems), e.span);
    }
    case ast::ExprKind::End: {
        if (ctx.end_values.empty() || ctx.end_values.back() < 0) {
            diags.error("S031", e.span, "`end` outside a subscript of a known size");
            return nullptr;
        }
        return expr::integer(ctx.end_values.back(), e.span);
    }
    case ast::ExprKind::Colon: return expr::colon(e.span);
    case ast::ExprKind::Function:
        diags.error("S001", e.span, "unsupported: function partial application");
        return nullptr;
    }
    return nullptr;
}

}  // namespace lbrm::flatten
