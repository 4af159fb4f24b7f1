// Functions -> flat::Function (Modelica 3.6 chapter 12): inputs in declaration order (their
// positional order), outputs, protected locals, defaults and the algorithm, with names bound to
// local slots. Built once per function class on first call; a function calling itself finds its
// own index already reserved, so recursion works (its depth is bounded by the evaluator).
// `annotation(derivative(order = k, noDerivative = u, zeroDerivative = v) = g)` (12.7.1) is kept
// in Function::derivatives, g being flattened like any called function, for symbolic
// differentiation through calls (lang/symbolic/function_derivative.hpp).
#include "lang/flatten/flattener.hpp"

#include "lang/expr/builder.hpp"
#include "lang/expr/types.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace lbrm::flatten {

using sema::BuiltinType;

namespace {

const char* kDerivativeCode = "F016";

/// The input named by `e` (a plain name) among fn's inputs, or "" after an error.
std::string input_name(const ast::Expr* e, const flat::Function& fn, const char* attr,
                       syntax::Diagnostics& diags, syntax::Span where) {
    if (!e || e->kind != ast::ExprKind::Ref || e->ref.parts.size() != 1 || e->ref.global ||
        !e->ref.parts[0].subscripts.empty()) {
        diags.error(kDerivativeCode, e ? e->span : where,
                    fmt::format("`{}` of a `derivative` annotation must name an input", attr));
        return {};
    }
    const std::string& n = e->ref.parts[0].name.text;
    for (std::int32_t slot : fn.inputs)
        if (fn.locals[static_cast<std::size_t>(slot)].name == n) return n;
    diags.error(kDerivativeCode, e->span,
                fmt::format("`{}` in `{}` is not an input of function `{}`", n, attr, fn.name));
    return {};
}

// 12.7.1: a first-order derivative g takes f's inputs, then one derivative per Real input that is
// not noDerivative/zeroDerivative; it returns one derivative per Real output.
bool first_order_signature_ok(Flattener& fl, std::int32_t f, const flat::DerivativeAnnotation& a,
                              syntax::Span where) {
    const flat::Function& fn = fl.model.functions[static_cast<std::size_t>(f)];
    const flat::Function& g = fl.model.functions[static_cast<std::size_t>(a.function)];
    auto listed = [](const std::vector<std::string>& names, const std::string& n) {
        return std::find(names.begin(), names.end(), n) != names.end();
    };
    std::size_t inputs = fn.inputs.size(), outputs = 0;
    for (std::int32_t slot : fn.inputs) {
        const flat::FunctionVar& v = fn.locals[static_cast<std::size_t>(slot)];
        if (v.type == flat::ScalarType::Real && !listed(a.no_derivative, v.name) &&
            !listed(a.zero_derivative, v.name))
            ++inputs;
    }
    for (std::int32_t slot : fn.outputs)
        if (fn.locals[static_cast<std::size_t>(slot)].type == flat::ScalarType::Real) ++outputs;
    if (g.inputs.size() == inputs && g.outputs.size() == outputs) return true;
    fl.diags.error(kDerivativeCode, where,
                   fmt::format("derivative `{}` of function `{}` has {} input{} and {} output{}, "
                               "expected {} and {}",
                               g.name, fn.name, g.inputs.size(), g.inputs.size() == 1 ? "" : "s",
                               g.outputs.size(), g.outputs.size() == 1 ? "" : "s", inputs,
                               outputs));
    fl.diags.note(syntax::Span{},
                  "the inputs of the function, then one derivative per Real input not declared "
                  "noDerivative or zeroDerivative; one derivative per Real output");
    return false;
}

// annotation(derivative(order = k, noDerivative = u, zeroDerivative = v) = g, ...) -> the
// function's `derivatives`, by increasing order. False after an error.
bool read_derivative_annotations(Flattener& fl, ClassNode* fn, std::int32_t idx) {
    auto& diags = fl.diags;
    auto& model = fl.model;
    const ast::ClassDef* def = fn->def;
    if (!def || !def->annotation) return true;
    bool ok = true;
    std::vector<flat::DerivativeAnnotation> found;
    for (const auto& arg : def->annotation->args) {
        if (arg.kind != ast::ModArg::Kind::Modify || arg.path.size() != 1 ||
            arg.path[0].text != "derivative")
            continue;
        syntax::Span where = arg.span;
        const ast::Expr* target = arg.mod ? arg.mod->binding.get() : nullptr;
        if (!target || target->kind != ast::ExprKind::Ref) {
            diags.error(kDerivativeCode, target ? target->span : where,
                        "a `derivative` annotation must name a function: `derivative = f_der`");
            ok = false;
            continue;
        }
        ClassNode* g = fl.tree.lookup_class(fn, target->ref, true);
        if (!g) {
            ok = false;
            continue;
        }
        fl.tree.elaborate(g);
        if (g->restriction != ast::Restriction::Function) {
            diags.error(kDerivativeCode, target->span,
                        fmt::format("derivative `{}` of function `{}` is not a function", g->name,
                                    fn->name));
            ok = false;
            continue;
        }
        flat::DerivativeAnnotation a;
        std::size_t errors_before = diags.error_count();
        const flat::Function& self = model.functions[static_cast<std::size_t>(idx)];
        for (const auto& m : arg.mod->args) {
            if (m.kind != ast::ModArg::Kind::Modify || m.path.size() != 1) continue;
            const std::string& attr = m.path[0].text;
            const ast::Expr* value = m.mod ? m.mod->binding.get() : nullptr;
            if (attr == "order") {
                if (!value || value->kind != ast::ExprKind::Integer || value->integer < 1) {
                    diags.error(kDerivativeCode, value ? value->span : m.span,
                                "`order` of a `derivative` annotation must be an Integer >= 1");
                    ok = false;
                    continue;
                }
                a.order = static_cast<std::int32_t>(value->integer);
            } else if (attr == "noDerivative" || attr == "zeroDerivative") {
                std::string n = input_name(value, self, attr.c_str(), diags, m.span);
                if (n.empty()) {
                    ok = false;
                    continue;
                }
                (attr == "noDerivative" ? a.no_derivative : a.zero_derivative).push_back(n);
            } else {
                diags.error(kDerivativeCode, m.span,
                            fmt::format("unknown `derivative` annotation attribute `{}`", attr));
                ok = false;
            }
        }
        // may append to model.functions: `self` is not used past this point
        a.function = fl.function_index(g, target->span);
        if (a.function < 0) {
            ok = false;
            continue;
        }
        // (after an attribute error the expected signature is unknown: no follow-on error)
        if (a.order == 1 && diags.error_count() == errors_before &&
            !first_order_signature_ok(fl, idx, a, target->span)) {
            ok = false;
            continue;
        }
        found.push_back(std::move(a));
    }
    std::stable_sort(found.begin(), found.end(),
                     [](const auto& x, const auto& y) { return x.order < y.order; });
    model.functions[static_cast<std::size_t>(idx)].derivatives = std::move(found);
    return ok;
}

}  // namespace

std::int32_t Flattener::function_index(ClassNode* fn, syntax::Span use) {
    auto it = function_of.find(fn);
    if (it != function_of.end()) return it->second;
    if (!tree.elaborate(fn)) return -1;
    if (fn->has_unsupported) return -1;
    if (fn->restriction == ast::Restriction::OperatorFunction) {
        diags.error("S001", fn->def ? fn->def->name.span : use,
                    fmt::format("unsupported: operator function `{}`", fn->name));
        return -1;
    }
    if (fn->is_partial) {
        diags.error("S002", use, fmt::format("cannot call partial function `{}`", fn->name));
        return -1;
    }
    if (function_depth > 64) {
        diags.error("S010", use, "function nesting limit exceeded");
        return -1;
    }
    auto idx = static_cast<std::int32_t>(model.functions.size());
    function_of[fn] = idx;
    model.functions.emplace_back();
    flat::Function f;
    f.name = fn->name;
    f.span = fn->def ? fn->def->name.span : syntax::Span{};
    f.impure = fn->def && fn->def->impure;
    FunctionScope scope;
    ++function_depth;
    // declaration order, inputs first
    std::vector<const ElementEntry*> comps;
    for (const auto& e : fn->elements)
        if (!e.is_class && e.element && e.element->kind == ast::ElementKind::Component)
            comps.push_back(&e);
    std::vector<const ElementEntry*> ordered;
    for (auto* e : comps)
        if (e->element->prefix.causality == ast::Causality::Input) ordered.push_back(e);
    for (auto* e : comps)
        if (e->element->prefix.causality != ast::Causality::Input) ordered.push_back(e);
    bool ok = true;
    for (auto* e : ordered) {
        const ast::Element& el = *e->element;
        flat::FunctionVar v;
        v.name = e->name;
        v.span = el.name.span;
        ClassNode* cls = tree.lookup_class(e->scope, el.type);
        if (!cls) {
            ok = false;
            continue;
        }
        tree.elaborate(cls);
        switch (cls->builtin) {
        case BuiltinType::Real: v.type = flat::ScalarType::Real; break;
        case BuiltinType::Integer: v.type = flat::ScalarType::Integer; break;
        case BuiltinType::Boolean: v.type = flat::ScalarType::Boolean; break;
        case BuiltinType::String: v.type = flat::ScalarType::String; break;
        case BuiltinType::Enumeration:
        case BuiltinType::StateSelect:
        case BuiltinType::AssertionLevel:
            v.type = flat::ScalarType::Enumeration;
            v.enum_type = enum_index(cls);
            break;
        default:
            diags.error("S001", el.type.span,
                        fmt::format("unsupported: function `{}` has a non-scalar-type local `{}` "
                                    "(records in functions)",
                                    fn->name, e->name));
            ok = false;
            continue;
        }
        v.role = el.prefix.causality == ast::Causality::Input    ? flat::FunctionVar::Role::Input
                 : el.prefix.causality == ast::Causality::Output ? flat::FunctionVar::Role::Output
                                                                 : flat::FunctionVar::Role::Protected;
        if (el.visibility == ast::Visibility::Protected &&
            v.role != flat::FunctionVar::Role::Protected) {
            diags.error("S031", el.span,
                        fmt::format("function input/output `{}` must be public", e->name));
            ok = false;
        }
        if (el.visibility == ast::Visibility::Public && v.role == flat::FunctionVar::Role::Protected &&
            el.prefix.variability != ast::Variability::Constant &&
            el.prefix.variability != ast::Variability::Parameter) {
            diags.error("S031", el.span,
                        fmt::format("public function variable `{}` must be an input or an output",
                                    e->name));
            ok = false;
        }
        auto slot = static_cast<std::int32_t>(f.locals.size());
        scope.name_to_slot[e->name] = slot;
        if (v.role == flat::FunctionVar::Role::Input) f.inputs.push_back(slot);
        if (v.role == flat::FunctionVar::Role::Output) f.outputs.push_back(slot);
        f.locals.push_back(std::move(v));
    }
    // the signature is known now: a recursive call inside the body or defaults can use it
    {
        flat::Function sig;
        sig.name = f.name;
        sig.locals = f.locals;
        sig.inputs = f.inputs;
        sig.outputs = f.outputs;
        sig.span = f.span;
        model.functions[static_cast<std::size_t>(idx)] = std::move(sig);
    }
    // dims and defaults need all names
    scope.fn = &f;
    TranslateCtx ctx;
    ctx.env = Env{fn, nullptr};
    ctx.fn = &scope;
    ctx.in_function = true;
    for (std::size_t k = 0; k < ordered.size() && k < f.locals.size(); ++k) {
        const ElementEntry* e = ordered[k];
        const ast::Element& el = *e->element;
        auto slot_it = scope.name_to_slot.find(e->name);
        if (slot_it == scope.name_to_slot.end()) continue;
        flat::FunctionVar& v = f.locals[static_cast<std::size_t>(slot_it->second)];
        std::vector<ast::ExprPtr> dims = el.dims;
        for (const auto& d : el.type_dims) dims.push_back(d);
        ClassNode* cls = tree.lookup_class(e->scope, el.type, false);
        for (const auto& d : dims) {
            if (!d || d->kind == ast::ExprKind::Colon) {
                v.dims.push_back(nullptr);
                continue;
            }
            auto fd = translate(*d, ctx);
            if (!fd) ok = false;
            v.dims.push_back(fd);
        }
        if (cls)
            for (const auto& ds : cls->type_dims) {
                TranslateCtx c2 = ctx;
                c2.env = ds.env;
                auto fd = ds.expr && ds.expr->kind != ast::ExprKind::Colon
                              ? translate(*ds.expr, c2)
                              : nullptr;
                v.dims.push_back(fd);
            }
        if (el.mod && el.mod->binding) {
            auto b = translate(*el.mod->binding, ctx);
            if (!b) ok = false;
            v.default_value = b;
        }
    }
    if (!fn->equations.empty()) {
        diags.error("S031", fn->equations[0].first->span,
                    fmt::format("function `{}` cannot have equations", fn->name));
        ok = false;
    }
    if (fn->algorithms.size() > 1) {
        diags.error("S031", fn->algorithms[1].first->span,
                    fmt::format("function `{}` has more than one algorithm section", fn->name));
        ok = false;
    }
    for (const auto& [sec, owner] : fn->algorithms) {
        TranslateCtx c2 = ctx;
        c2.env = Env{owner, nullptr};
        std::size_t before = diags.error_count();
        translate_statements(sec->statements, c2, f.body);
        if (diags.error_count() != before) ok = false;
    }
    --function_depth;
    scope.fn = nullptr;
    model.functions[static_cast<std::size_t>(idx)] = std::move(f);
    if (!ok) return -1;
    if (!expr::check_function(model.functions[static_cast<std::size_t>(idx)], type_ctx, diags))
        return -1;
    if (!read_derivative_annotations(*this, fn, idx)) return -1;
    return idx;
}

}  // namespace lbrm::flatten
