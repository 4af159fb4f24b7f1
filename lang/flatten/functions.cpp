// Functions -> flat::Function (Modelica 3.6 chapter 12): inputs in declaration order (their
// positional order), outputs, protected locals, defaults and the algorithm, with names bound to
// local slots. Built once per function class on first call; a function calling itself finds its
// own index already reserved, so recursion works (its depth is bounded by the evaluator).
#include "lang/flatten/flattener.hpp"

#include "lang/expr/builder.hpp"
#include "lang/expr/types.hpp"

#include <fmt/format.h>

namespace lbrm::flatten {

using sema::BuiltinType;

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
    return idx;
}

}  // namespace lbrm::flatten
