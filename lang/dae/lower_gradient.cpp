// Lowering of gradient(f, x), lbr's derivative operator (an extension that parses as a call).
//
// The derivative is taken through the equations that give continuous unknowns explicitly: an
// equation `v = e` whose left side is a reference to v (a variable, an element or a slice) makes
// v stand for e in f, and in turn for every such v inside e, down to the variables no equation
// gives explicitly (unknowns solved implicitly, states, inputs, parameters kept symbolic), which
// are held fixed. So a criterion may be written through intermediate variables (qd = (q - q_last)
// / T_s, the joint torques of an inverse-dynamics model, the flange pose) and its gradient is
// the total derivative a user means. x itself is never replaced (gradient(f, qd) of a defined qd
// differentiates by qd, holding the independent variables fixed). Not followed: equations inside
// if-equations, when-equations and algorithms (what they give is held fixed), initial equations.
// A variable given explicitly by two equations, or by a loop of them, is an R008 error where f
// needs it.
#include "lang/dae/lower_context.hpp"

#include <fmt/format.h>

namespace lbrm::dae::detail {

using flat::ExprKind;
using symbolic::kNoNode;

namespace {

/// A reference to variables: `v`, `v[i, :]`, `{v, w}` (what flattening leaves of a left side
/// that names variables).
bool is_reference(const flat::Expr& e) {
    switch (e.kind) {
    case ExprKind::Var: return true;
    case ExprKind::Index: return !e.args.empty() && e.args[0] && is_reference(*e.args[0]);
    case ExprKind::Array:
        for (const auto& a : e.args)
            if (!a || !is_reference(*a)) return false;
        return !e.args.empty();
    default: return false;
    }
}

}  // namespace

void Lowerer::find_explicit_definitions() {
    ExplicitDefinitions& defs = explicit_definitions_;
    defs.built = true;
    const auto& eqs = system.model.equations;
    for (std::size_t i = 0; i < eqs.size(); ++i) {
        const flat::Equation& eq = eqs[i];
        if (folded_equations[i] || eq.initial || eq.kind != flat::EquationKind::Equal || !eq.lhs ||
            !eq.rhs || !is_reference(*eq.lhs) || string_valued(*eq.lhs))
            continue;
        LoweredValue l;
        if (!value(*eq.lhs, l)) continue;  // (its own lowering reports it)
        for (std::size_t j = 0; j < l.elements.size(); ++j) {
            const symbolic::Node& n = system.dag.node(l.elements[j]);
            if (n.kind != symbolic::Kind::Symbol) continue;
            const Symbol& sym = system.symbols[static_cast<std::size_t>(n.symbol)];
            if (sym.kind != SymbolKind::Unknown || sym.type != flat::ScalarType::Real) continue;
            auto [it, fresh] = defs.of_symbol.try_emplace(
                n.symbol, ExplicitDefinitions::Definition{static_cast<std::int32_t>(i),
                                                          static_cast<std::int32_t>(j), -1});
            if (!fresh && it->second.second_equation < 0)
                it->second.second_equation = static_cast<std::int32_t>(i);
        }
    }
}

bool Lowerer::is_explicitly_defined(std::int32_t s) const {
    return explicit_definitions_.of_symbol.count(s) != 0;
}

NodeId Lowerer::definition_of(std::int32_t s, syntax::Span use) {
    ExplicitDefinitions& defs = explicit_definitions_;
    const auto& d = defs.of_symbol.at(s);
    const auto& eqs = system.model.equations;
    const std::string& name = system.symbols[static_cast<std::size_t>(s)].name;
    if (d.second_equation >= 0) {
        diags.error("R008", use, fmt::format("cannot differentiate through `{}`: two equations give "
                                             "it explicitly (`{} = ...`), so it is not clear which "
                                             "one `gradient` should follow",
                                             name, name));
        diags.note(eqs[static_cast<std::size_t>(d.equation)].span, "one is here");
        diags.note(eqs[static_cast<std::size_t>(d.second_equation)].span, "the other here");
        return kNoNode;
    }
    auto it = defs.right_sides.find(d.equation);
    if (it == defs.right_sides.end()) {
        LoweredValue r;
        if (!value(*eqs[static_cast<std::size_t>(d.equation)].rhs, r)) return kNoNode;
        it = defs.right_sides.emplace(d.equation, std::move(r.elements)).first;
    }
    if (static_cast<std::size_t>(d.element) >= it->second.size()) {
        unsupported(eqs[static_cast<std::size_t>(d.equation)].span,
                    "unsupported: the sides of the equation have different sizes");
        return kNoNode;
    }
    return it->second[static_cast<std::size_t>(d.element)];
}

NodeId Lowerer::expand_definitions(NodeId f, std::int32_t x, syntax::Span use,
                                   std::unordered_map<std::int32_t, NodeId>& expanded) {
    symbolic::Dag& dag = system.dag;
    auto follows = [&](std::int32_t s) { return s != x && is_explicitly_defined(s); };
    auto replace = [&](std::int32_t s) -> NodeId {
        if (!follows(s)) return kNoNode;
        return expanded.at(s);
    };
    // Depth first over the definitions f needs, with an explicit stack (a chain of definitions
    // can be as long as the model): a symbol is expanded once its definition's symbols are.
    struct Frame {
        std::int32_t symbol;
        NodeId definition = kNoNode;
        std::vector<std::int32_t> needs;
        std::size_t next = 0;
    };
    std::vector<Frame> stack;
    std::unordered_map<std::int32_t, bool> on_stack;
    std::vector<std::int32_t> roots;
    symbolic::collect_symbols(dag, f, roots);
    for (std::int32_t root : roots) {
        if (!follows(root) || expanded.count(root)) continue;
        stack.push_back(Frame{root, kNoNode, {}, 0});
        while (!stack.empty()) {
            const std::size_t top = stack.size() - 1;
            if (stack[top].definition == kNoNode) {
                NodeId def = definition_of(stack[top].symbol, use);
                if (def == kNoNode) return kNoNode;
                stack[top].definition = def;
                symbolic::collect_symbols(dag, def, stack[top].needs);
                on_stack[stack[top].symbol] = true;
            }
            bool pushed = false;
            while (stack[top].next < stack[top].needs.size()) {
                const std::int32_t c = stack[top].needs[stack[top].next++];
                if (!follows(c) || expanded.count(c)) continue;
                if (on_stack[c]) {
                    const std::string& name = system.symbols[static_cast<std::size_t>(c)].name;
                    diags.error("R008", use,
                                fmt::format("cannot differentiate through `{}`: the equations that "
                                            "give it explicitly form a loop (`{}` depends on itself)",
                                            name, name));
                    return kNoNode;
                }
                stack.push_back(Frame{c, kNoNode, {}, 0});
                pushed = true;
                break;
            }
            if (pushed) continue;
            const Frame& done = stack[top];
            expanded[done.symbol] = symbolic::substitute(dag, done.definition, replace);
            on_stack[done.symbol] = false;
            stack.pop_back();
        }
    }
    return symbolic::substitute(dag, f, replace);
}

// gradient(f, x) after scalarization: x one scalar variable.
NodeId Lowerer::gradient(const flat::Expr& e) {
    if (e.args.size() != 2 || !e.args[0] || !e.args[1]) return kNoNode;
    const flat::Expr& x = *e.args[1];
    std::int32_t s = -1;
    if (x.kind == ExprKind::Var && static_cast<std::size_t>(x.index) < system.symbol_of_variable.size())
        s = system.symbol_of_variable[static_cast<std::size_t>(x.index)];
    if (s < 0) {
        diags.error("R008", x.span, "`gradient(f, x)` needs a variable x (or an array of variables), "
                                    "not a parameter or an expression");
        return kNoNode;
    }
    if (!var_values.empty()) {
        unsupported(e.span, "unsupported: `gradient` in a when-statement: compute it in an equation");
        return kNoNode;
    }
    NodeId f = scalar(*e.args[0]);
    if (f == kNoNode) return kNoNode;
    if (!explicit_definitions_.built) find_explicit_definitions();
    // the expansions hold for every x no equation gives (x is then never among them); a defined
    // x stops them, so they are its own
    std::unordered_map<std::int32_t, NodeId> own;
    auto& expanded = is_explicitly_defined(s) ? own : explicit_definitions_.expanded;
    f = expand_definitions(f, s, e.span, expanded);
    if (f == kNoNode) return kNoNode;
    auto d = symbolic::partial_derivative(system.dag, f, s, rules);
    if (!d) {
        diags.error("R008", e.span, fmt::format("cannot differentiate `f` of `gradient` by `{}`: {}",
                                                system.symbols[static_cast<std::size_t>(s)].name, d.failure));
        return kNoNode;
    }
    return d.node;
}

}  // namespace lbrm::dae::detail
