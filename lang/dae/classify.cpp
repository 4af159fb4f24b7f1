// The classification of symbols after alias elimination (which are unknowns of the continuous
// system, which are discrete unknowns, which are known), equation incidence, and the derivative
// rules of a system (reduce_internal.hpp).
#include "lang/dae/reduce_internal.hpp"

#include <fmt/format.h>

namespace lbrm::dae::detail {

Classified classify(const EquationSystem& sys, const std::vector<Alias>& aliases,
                    const std::vector<ScalarEquation>& equations) {
    Classified cls;
    const std::size_t n = sys.symbols.size();
    cls.klass.assign(n, SymbolClass::Known);
    cls.when_assigned.assign(n, 0);
    cls.aliased.assign(n, 0);
    for (const Alias& a : aliases)
        if (a.symbol >= 0 && static_cast<std::size_t>(a.symbol) < n)
            cls.aliased[static_cast<std::size_t>(a.symbol)] = 1;
    // A variable assigned in a when-clause is discrete whatever its type (Modelica 4.5): it is
    // known between events, so it is no unknown of the continuous equations.
    for (const WhenClause& w : sys.whens)
        for (const WhenClause::Branch& b : w.branches)
            for (const auto& [s, value] : b.assignments)
                if (s >= 0 && static_cast<std::size_t>(s) < n)
                    cls.when_assigned[static_cast<std::size_t>(s)] = 1;
    for (std::size_t s = 0; s < n; ++s) {
        const Symbol& sym = sys.symbols[s];
        if (cls.aliased[s] || cls.when_assigned[s]) continue;
        switch (sym.kind) {
        case SymbolKind::Unknown:
        case SymbolKind::Derivative: cls.klass[s] = SymbolClass::Continuous; break;
        case SymbolKind::Discrete: cls.klass[s] = SymbolClass::Discrete; break;
        case SymbolKind::Parameter:
        case SymbolKind::Input: break;
        }
    }
    for (const Alias& a : aliases)
        if (a.representative >= 0 &&
            sys.symbols[static_cast<std::size_t>(a.representative)].kind == SymbolKind::Derivative &&
            cls.klass[static_cast<std::size_t>(a.representative)] == SymbolClass::Continuous)
            cls.alias_derivatives.push_back(a.representative);
    cls.incidence.reserve(equations.size());
    for (const ScalarEquation& eq : equations)
        cls.incidence.push_back(unknowns_of(sys.dag, eq.residual, cls));
    return cls;
}

std::vector<std::int32_t> unknowns_of(const symbolic::Dag& dag, NodeId root,
                                      const Classified& cls) {
    std::vector<std::int32_t> all;
    if (root != symbolic::kNoNode) symbolic::collect_symbols(dag, root, all);
    std::vector<std::int32_t> out;
    out.reserve(all.size());
    for (std::int32_t s : all)
        if (cls.unknown(s)) out.push_back(s);
    return out;
}

std::int32_t base_symbol(const EquationSystem& sys, std::int32_t s) {
    // Bounded by the number of symbols: derivative_of chains cannot cycle.
    for (std::size_t guard = 0; guard <= sys.symbols.size(); ++guard) {
        std::int32_t of = sys.symbols[static_cast<std::size_t>(s)].derivative_of;
        if (of < 0) return s;
        s = of;
    }
    return s;
}

std::optional<std::int32_t> ReductionRules::time_derivative(std::int32_t s) {
    const Symbol& sym = sys_.symbols[static_cast<std::size_t>(s)];
    if (sym.kind == SymbolKind::Parameter) return std::nullopt;
    if (sym.kind == SymbolKind::Input) {
        // The derivative of a top-level input is not known (it is not zero): differentiating
        // an equation that uses one is a failure the caller reports.
        if (failed_input < 0) failed_input = s;
        return std::nullopt;
    }
    if (is_discrete(s)) return std::nullopt;
    const bool existed = sym.derivative >= 0;
    std::int32_t d = sys_.derivative_symbol(s);
    if (!existed && on_new_derivative) on_new_derivative(d);
    return d;
}

bool ReductionRules::is_discrete(std::int32_t s) const {
    const Symbol& sym = sys_.symbols[static_cast<std::size_t>(s)];
    if (sym.kind == SymbolKind::Discrete) return true;
    return classified && static_cast<std::size_t>(s) < classified->when_assigned.size() &&
           classified->when_assigned[static_cast<std::size_t>(s)];
}

}  // namespace lbrm::dae::detail
