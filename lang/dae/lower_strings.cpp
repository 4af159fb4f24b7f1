// Lowering, part 5: String values (Modelica 3.8: Strings are not in the DAG).
//
// A String unknown defined by an equation `s = e` (or `e = s`) whose `e` is known at compile
// time (literals, folded parameters, String(...) of constants, other folded Strings) takes that
// value as a folded constant; the equation is consumed. They are evaluated once each, in
// dependency order (an iterative depth-first search over the String unknowns `e` refers to), so
// a chain of definitions costs linear time. Comparisons of folded Strings (`s == "a"` in an
// assert) then fold to Booleans in lower_expr.cpp. A String that changes at run time (e.g.
// `String(x)` of a time-varying x) is left out: its equation and its uses report R001 with its
// name.
#include "lang/dae/lower_context.hpp"

namespace lbrm::dae::detail {

using flat::ExprKind;

namespace {

void string_references(const flat::Expr* e, std::vector<std::int32_t>& out) {
    std::vector<const flat::Expr*> stack;
    if (e) stack.push_back(e);
    while (!stack.empty()) {
        const flat::Expr* x = stack.back();
        stack.pop_back();
        if (x->kind == ExprKind::Var) out.push_back(x->index);
        for (const auto& a : x->args)
            if (a) stack.push_back(a.get());
    }
}

}  // namespace

bool Lowerer::string_valued(const flat::Expr& e) const {
    const auto& model = system.model;
    switch (e.kind) {
    case ExprKind::Constant: return e.value && e.value->type == flat::ScalarType::String;
    case ExprKind::Var:
        // (a variable with a symbol is not a String: the compact table first)
        if (static_cast<std::size_t>(e.index) < system.symbol_of_variable.size() &&
            system.symbol_of_variable[static_cast<std::size_t>(e.index)] >= 0)
            return false;
        return static_cast<std::size_t>(e.index) < model.variables.size() &&
               model.variables[static_cast<std::size_t>(e.index)].type == flat::ScalarType::String;
    case ExprKind::Call: {
        if (e.builtin == flat::Builtin::StringOf) return true;
        if (e.builtin != flat::Builtin::None || e.index < 0 ||
            static_cast<std::size_t>(e.index) >= model.functions.size())
            return false;
        const auto& fn = model.functions[static_cast<std::size_t>(e.index)];
        return !fn.outputs.empty() &&
               fn.locals[static_cast<std::size_t>(fn.outputs[0])].type == flat::ScalarType::String;
    }
    case ExprKind::Binary:
        return e.op == flat::Op::Add && !e.args.empty() && e.args[0] && string_valued(*e.args[0]);
    case ExprKind::If: return e.args.size() >= 2 && e.args[1] && string_valued(*e.args[1]);
    default: return false;
    }
}

std::string Lowerer::runtime_string(const flat::Expr& e) const {
    std::vector<std::int32_t> refs;
    string_references(&e, refs);
    for (std::int32_t v : refs) {
        const auto& var = system.model.variables[static_cast<std::size_t>(v)];
        if (var.type == flat::ScalarType::String && !params.value(v)) return var.name;
    }
    return "";
}

void Lowerer::fold_strings() {
    const auto& eqs = system.model.equations;
    const auto& vars = system.model.variables;
    folded_equations.assign(eqs.size(), 0);
    // the defining equation of each String unknown without a value: the first `s = e`
    std::unordered_map<std::int32_t, std::size_t> definition;
    std::vector<std::int32_t> order;  // candidates in equation order
    auto candidate = [&](const flat::ExprPtr& x) {
        return x && x->kind == ExprKind::Var &&
               vars[static_cast<std::size_t>(x->index)].type == flat::ScalarType::String &&
               !params.value(x->index);
    };
    for (std::size_t i = 0; i < eqs.size(); ++i) {
        const flat::Equation& eq = eqs[i];
        if (eq.kind != flat::EquationKind::Equal || eq.initial || !eq.lhs || !eq.rhs) continue;
        const flat::ExprPtr* s = candidate(eq.lhs) ? &eq.lhs : candidate(eq.rhs) ? &eq.rhs : nullptr;
        if (s && definition.emplace((*s)->index, i).second) order.push_back((*s)->index);
    }
    if (order.empty()) return;
    auto defining = [&](std::int32_t v) -> const flat::Expr& {
        const flat::Equation& eq = eqs[definition.at(v)];
        return eq.lhs->kind == ExprKind::Var && eq.lhs->index == v ? *eq.rhs : *eq.lhs;
    };
    // post-order over the candidates each definition refers to (iterative)
    enum : char { Unvisited, Open, Done };
    std::unordered_map<std::int32_t, char> mark;
    struct Frame {
        std::int32_t var;
        std::vector<std::int32_t> deps;
        std::size_t next = 0;
    };
    for (std::int32_t root : order) {
        if (mark[root] != Unvisited) continue;
        std::vector<Frame> stack;
        auto open = [&](std::int32_t v) {
            Frame f{v, {}, 0};
            string_references(&defining(v), f.deps);
            mark[v] = Open;
            stack.push_back(std::move(f));
        };
        open(root);
        while (!stack.empty()) {
            Frame& f = stack.back();
            if (f.next < f.deps.size()) {
                std::int32_t d = f.deps[f.next++];
                if (definition.count(d) && mark[d] == Unvisited) open(d);
                continue;  // an Open one is a cycle: that definition stays unevaluated
            }
            const std::int32_t v = f.var;
            mark[v] = Done;
            stack.pop_back();
            auto value = expr::try_evaluate(defining(v), params);
            if (!value || !value->is_scalar() || value->type != flat::ScalarType::String)
                continue;  // changes at run time: its equation reports it
            params.set(v, *value);
            system.parameters.push_back(ParameterValue{v, std::move(*value)});
            folded_equations[definition.at(v)] = 1;
        }
    }
}

}  // namespace lbrm::dae::detail
