// Lowering, part 1: parameters and symbols.
//
// Parameters and constants with compile-time values fold to constants (as `Evaluate = true`
// would): each is evaluated once, in dependency order found by an iterative depth-first search
// over the variables its binding (or start value) refers to, so a chain of 100,000 parameters
// never recurses in the evaluator. A parameter stays a symbol when `fixed = false` (it is
// computed at initialization, from initial equations) or when its binding refers to such a
// parameter (then the binding `p = e` becomes an initial equation). A parameter with neither a
// binding nor a start value takes the default start (0, false, the first literal) with a
// warning R007.
#include "lang/dae/lower_context.hpp"

#include "lang/expr/builtins.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace lbrm::dae::detail {

namespace {

bool is_parameter(const flat::Variable& v) {
    return v.variability == flat::Variability::Parameter ||
           v.variability == flat::Variability::Constant;
}

const flat::Expr* attribute(const flat::Variable& v, const char* name) {
    auto it = v.attributes.find(name);
    return it == v.attributes.end() || !it->second ? nullptr : it->second.get();
}

/// Flat variables referred to by `e` (iterative: bindings may be long sums).
void referenced_variables(const flat::Expr* e, std::vector<std::int32_t>& out) {
    std::vector<const flat::Expr*> stack;
    if (e) stack.push_back(e);
    while (!stack.empty()) {
        const flat::Expr* x = stack.back();
        stack.pop_back();
        if (x->kind == flat::ExprKind::Var) out.push_back(x->index);
        for (const auto& a : x->args)
            if (a) stack.push_back(a.get());
    }
}

/// The value of `e` at compile time: a literal directly (most bindings and attributes are), else
/// by the evaluator.
std::optional<expr::Value> known_value(const flat::Expr& e, expr::EvalContext& ctx) {
    if (e.kind == flat::ExprKind::Constant && e.value) return *e.value;
    return expr::try_evaluate(e, ctx);
}

/// A scalar literal's value as a number (nullopt for anything else, and for Strings).
std::optional<double> literal_number(const flat::Expr& e) {
    if (e.kind != flat::ExprKind::Constant || !e.value || !e.value->is_scalar() ||
        e.value->type == flat::ScalarType::String)
        return std::nullopt;
    return e.value->as_real();
}

/// The value that defines parameter v: its binding, else its start value (Modelica 8.6 says a
/// parameter without binding uses its start value, with a warning).
const flat::Expr* defining_expression(const flat::Variable& v) {
    return v.binding ? v.binding.get() : attribute(v, "start");
}

expr::Value default_value(const flat::Variable& v) {
    switch (v.type) {
    case flat::ScalarType::Integer: return expr::Value::integer(0);
    case flat::ScalarType::Boolean: return expr::Value::boolean(false);
    case flat::ScalarType::String: return expr::Value::string("");
    case flat::ScalarType::Enumeration: return expr::Value::enumeration(v.enum_type, 1);
    case flat::ScalarType::Real: break;
    }
    return expr::Value::real(0);
}

/// A value converted to the declared type of its variable (an Integer binding of a Real).
expr::Value as_declared(const flat::Variable& v, expr::Value x) {
    if (v.type == flat::ScalarType::Real && x.type == flat::ScalarType::Integer && x.is_scalar())
        return expr::Value::real(static_cast<double>(x.as_integer()));
    return x;
}

graph::StatePriority state_priority(const expr::Value& v, const std::vector<flat::EnumType>& enums) {
    std::int64_t k = v.as_integer();
    std::string name;
    if (v.enum_type >= 0 && static_cast<std::size_t>(v.enum_type) < enums.size()) {
        const auto& lits = enums[static_cast<std::size_t>(v.enum_type)].literals;
        if (k >= 1 && static_cast<std::size_t>(k) <= lits.size())
            name = lits[static_cast<std::size_t>(k - 1)];
    }
    if (name.empty()) {  // by position in StateSelect's declaration order
        static const char* const order[] = {"never", "avoid", "default", "prefer", "always"};
        if (k >= 1 && k <= 5) name = order[k - 1];
    }
    if (name == "never") return graph::StatePriority::Never;
    if (name == "avoid") return graph::StatePriority::Avoid;
    if (name == "prefer") return graph::StatePriority::Prefer;
    if (name == "always") return graph::StatePriority::Always;
    return graph::StatePriority::Default;
}

}  // namespace

std::optional<expr::Value> ParameterValues::variable(std::int32_t index, syntax::Span use) {
    (void)use;
    if (index < 0 || static_cast<std::size_t>(index) >= values_.size()) return std::nullopt;
    return values_[static_cast<std::size_t>(index)];
}

expr::ExprType VariableTypes::variable(std::int32_t index) {
    const auto& v = model_.variables.at(static_cast<std::size_t>(index));
    expr::ExprType t;
    t.scalar = v.type;
    t.enum_type = v.enum_type;
    return t;
}

bool Lowerer::make_symbols() {
    const auto& vars = system.model.variables;
    const std::size_t n = vars.size();
    std::size_t errors_before = diags.error_count();

    // 1. Parameters in dependency order (post-order of an iterative DFS).
    enum : char { Unvisited, Open, Done };
    std::vector<char> mark(n, Unvisited);
    std::vector<std::int32_t> order;
    std::vector<char> symbolic(n, 0);  // parameter kept as a symbol
    std::vector<std::int32_t> refs;
    for (std::size_t root = 0; root < n; ++root) {
        if (!is_parameter(vars[root]) || mark[root] != Unvisited) continue;
        // stack of (variable, its dependencies, next dependency)
        struct Frame {
            std::int32_t var;
            std::vector<std::int32_t> deps;
            std::size_t next = 0;
        };
        {
            // a parameter defined by a literal has no dependencies (most of them)
            const auto& var = vars[root];
            const flat::Expr* def = defining_expression(var);
            if (def && def->kind == flat::ExprKind::Constant && !attribute(var, "fixed")) {
                mark[root] = Done;
                order.push_back(static_cast<std::int32_t>(root));
                continue;
            }
        }
        std::vector<Frame> stack;
        auto open = [&](std::int32_t v) {
            Frame f{v, {}, 0};
            const auto& var = vars[static_cast<std::size_t>(v)];
            referenced_variables(defining_expression(var), f.deps);
            referenced_variables(attribute(var, "fixed"), f.deps);
            mark[static_cast<std::size_t>(v)] = Open;
            stack.push_back(std::move(f));
        };
        open(static_cast<std::int32_t>(root));
        while (!stack.empty()) {
            Frame& f = stack.back();
            if (f.next < f.deps.size()) {
                std::int32_t d = f.deps[f.next++];
                if (d >= 0 && static_cast<std::size_t>(d) < n &&
                    is_parameter(vars[static_cast<std::size_t>(d)]) &&
                    mark[static_cast<std::size_t>(d)] == Unvisited)
                    open(d);
                // an Open dependency is a cycle: the flattener reported it (S013); evaluation
                // of the binding then fails below
                continue;
            }
            mark[static_cast<std::size_t>(f.var)] = Done;
            order.push_back(f.var);
            stack.pop_back();
        }
    }

    // 2. Evaluate them in that order.
    for (std::int32_t p : order) {
        const auto& var = vars[static_cast<std::size_t>(p)];
        bool fixed = true;
        if (const flat::Expr* fx = attribute(var, "fixed")) {
            auto v = known_value(*fx, params);
            if (v && v->is_scalar()) fixed = v->as_bool();
        }
        if (var.variability == flat::Variability::Parameter && !fixed) {
            symbolic[static_cast<std::size_t>(p)] = 1;
            continue;
        }
        const flat::Expr* def = defining_expression(var);
        if (!def) {
            diags.warning("R007", var.span,
                          fmt::format("parameter `{}` has neither a value nor a start value; the "
                                      "default {} is used",
                                      var.name, expr::to_string(default_value(var), &system.model.enums)));
            params.set(p, default_value(var));
            continue;
        }
        if (def->kind == flat::ExprKind::Constant && def->value) {
            params.set(p, as_declared(var, *def->value));
            continue;
        }
        refs.clear();
        referenced_variables(def, refs);
        bool on_symbolic = std::any_of(refs.begin(), refs.end(), [&](std::int32_t r) {
            return r >= 0 && static_cast<std::size_t>(r) < n && symbolic[static_cast<std::size_t>(r)];
        });
        if (on_symbolic && var.variability == flat::Variability::Parameter) {
            symbolic[static_cast<std::size_t>(p)] = 1;
            continue;
        }
        auto v = expr::evaluate(*def, params, diags);
        if (!v) continue;  // reported (S2xx)
        if (!v->is_scalar()) {
            unsupported(var.span, fmt::format("unsupported: array value for the scalar `{}`", var.name));
            continue;
        }
        params.set(p, as_declared(var, std::move(*v)));
    }
    if (diags.error_count() != errors_before) return false;

    // 3. The symbols, in flat variable order.
    system.parameters.reserve(order.size());
    system.symbol_of_variable.assign(n, -1);
    system.symbols.reserve(n + n / 4);  // and some derivatives later
    for (std::size_t i = 0; i < n; ++i) {
        const auto& var = vars[i];
        const auto vi = static_cast<std::int32_t>(i);
        if (is_parameter(var) && !symbolic[i]) {
            system.parameters.push_back(ParameterValue{vi, *params.value(vi)});
            continue;
        }
        if (var.type == flat::ScalarType::String) continue;  // no DAG value; uses are R001
        Symbol s;
        s.name = var.name;
        s.type = var.type;
        s.flat_variable = vi;
        s.span = var.span;
        if (is_parameter(var)) {
            s.kind = SymbolKind::Parameter;
            s.fixed = true;
        } else if (var.causality == flat::Causality::Input) {
            s.kind = SymbolKind::Input;
        } else if (var.type != flat::ScalarType::Real ||
                   var.variability == flat::Variability::Discrete || assigned_in_when[i]) {
            s.kind = SymbolKind::Discrete;
        } else {
            s.kind = SymbolKind::Unknown;
        }
        auto number = [&](const char* name) -> std::optional<double> {
            const flat::Expr* a = attribute(var, name);
            if (!a) return std::nullopt;
            if (a->kind == flat::ExprKind::Constant) return literal_number(*a);
            auto v = expr::try_evaluate(*a, params);
            if (!v || !v->is_scalar() || v->type == flat::ScalarType::String) return std::nullopt;
            return v->as_real();
        };
        s.start = number("start");
        s.nominal = number("nominal");
        s.min = number("min");
        s.max = number("max");
        if (const flat::Expr* fx = attribute(var, "fixed")) {
            auto v = known_value(*fx, params);
            if (v && v->is_scalar() && v->type == flat::ScalarType::Boolean) s.fixed = v->as_bool();
        }
        if (const flat::Expr* ss = attribute(var, "stateSelect")) {
            auto v = known_value(*ss, params);
            if (v && v->is_scalar() && v->type == flat::ScalarType::Enumeration)
                s.state_select = state_priority(*v, system.model.enums);
        }
        system.symbol_of_variable[i] = static_cast<std::int32_t>(system.symbols.size());
        system.symbols.push_back(std::move(s));
    }

    // 4. Bindings of symbolic parameters are computed at initialization: `p = binding`.
    for (std::size_t i = 0; i < n; ++i) {
        const auto& var = vars[i];
        if (!symbolic[i] || !var.binding) continue;
        NodeId rhs = scalar(*var.binding);
        if (rhs == symbolic::kNoNode) continue;
        ScalarEquation eq;
        eq.residual = system.dag.sub(system.dag.symbol(system.symbol_of_variable[i]), rhs);
        eq.span = var.binding->span.valid() ? var.binding->span : var.span;
        eq.origin = "";
        system.initial_equations.push_back(std::move(eq));
    }
    return diags.error_count() == errors_before;
}

}  // namespace lbrm::dae::detail
