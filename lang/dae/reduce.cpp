// The reduction driver (reduce.hpp): runs the passes in order, each timed and counted into
// Dae::passes, and stops at the first pass that reports an error. The passes live one per file:
// lower.cpp, alias.cpp, structure.cpp, index_reduction.cpp, causalize.cpp (BLT + tearing),
// jacobian.cpp, init_problem.cpp, zero_crossings.cpp.
#include "lang/dae/reduce.hpp"

#include "lang/dae/alias.hpp"
#include "lang/dae/lower.hpp"
#include "lang/dae/reduce_internal.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace lbrm::dae {

namespace {

std::int64_t count_unknowns(const EquationSystem& sys, const std::vector<char>* aliased) {
    std::int64_t n = 0;
    for (std::size_t s = 0; s < sys.symbols.size(); ++s) {
        SymbolKind k = sys.symbols[s].kind;
        if (k != SymbolKind::Unknown && k != SymbolKind::Discrete) continue;
        if (aliased && (*aliased)[s]) continue;
        ++n;
    }
    return n;
}

}  // namespace

std::optional<Dae> reduce(flat::FlatModel model, syntax::Diagnostics& diags,
                          const ReduceOptions& options) {
    using detail::Stopwatch;
    const std::size_t errors_before = diags.error_count();
    auto failed = [&] { return diags.error_count() > errors_before; };

    Dae dae;
    {
        Stopwatch t;
        std::optional<EquationSystem> sys = lower(std::move(model), diags);
        if (!sys || failed()) return std::nullopt;
        dae.system = std::move(*sys);
        dae.passes.push_back({"lower", count_unknowns(dae.system, nullptr),
                              static_cast<std::int64_t>(dae.system.equations.size()),
                              t.seconds(), ""});
    }
    EquationSystem& sys = dae.system;
    {
        Stopwatch t;
        const std::size_t equations_before = sys.equations.size();
        AliasResult aliases = eliminate_aliases(sys, diags);
        if (failed()) return std::nullopt;
        dae.aliases = std::move(aliases.aliases);
        std::vector<char> aliased(sys.symbols.size(), 0);
        for (const Alias& a : dae.aliases) aliased[static_cast<std::size_t>(a.symbol)] = 1;
        dae.passes.push_back({"alias", count_unknowns(sys, &aliased),
                              static_cast<std::int64_t>(sys.equations.size()), t.seconds(),
                              fmt::format("{} aliases, {} equations removed", dae.aliases.size(),
                                          equations_before - sys.equations.size())});
    }

    dae.equations = sys.equations;
    detail::Classified cls = detail::classify(sys, dae.aliases, dae.equations);
    detail::ReductionRules rules(sys);
    rules.classified = &cls;
    std::vector<std::int32_t> matched;  // row -> variable, from the structural matching
    {
        Stopwatch t;
        PassReport report;
        bool ok = detail::check_structure(sys, dae.equations, cls, diags, report, matched);
        report.seconds = t.seconds();
        dae.passes.push_back(report);
        if (!ok) return std::nullopt;
    }
    detail::IndexReduction index;
    {
        Stopwatch t;
        PassReport report;
        index = detail::reduce_index(sys, dae.equations, cls, rules, matched, diags, report);
        report.seconds = t.seconds();
        dae.passes.push_back(report);
        if (!index.ok || failed()) return std::nullopt;
    }

    // Roles, states and the final system: every equation, every unknown except the states.
    const std::size_t n_symbols = sys.symbols.size();
    dae.roles.assign(n_symbols, Role::Unused);
    for (std::size_t s = 0; s < n_symbols; ++s) {
        const auto si = static_cast<std::int32_t>(s);
        if (cls.aliased[s]) dae.roles[s] = Role::Alias;
        else if (sys.symbols[s].kind == SymbolKind::Parameter) dae.roles[s] = Role::Parameter;
        else if (sys.symbols[s].kind == SymbolKind::Input) dae.roles[s] = Role::Input;
        else if (cls.when_assigned[s] || cls.of(si) == detail::SymbolClass::Discrete)
            dae.roles[s] = Role::Discrete;
    }
    dae.states = index.states;
    for (std::int32_t s : dae.states) {
        dae.roles[static_cast<std::size_t>(s)] = Role::State;
        dae.derivatives.push_back(sys.symbols[static_cast<std::size_t>(s)].derivative);
    }
    // A state x whose derivative D = der(x) is a state too: IDA integrates both, so y'(x) needs
    // a symbol of its own, `$der(x)`, with the equation $der(x) = D (first-order form).
    for (std::int32_t x : index.higher_order) {
        const auto i = static_cast<std::size_t>(
            std::find(dae.states.begin(), dae.states.end(), x) - dae.states.begin());
        const std::int32_t d = dae.derivatives[i];
        Symbol p;
        p.name = "$" + sys.symbols[static_cast<std::size_t>(d)].name;
        p.kind = SymbolKind::Derivative;
        p.derivative_of = x;
        p.span = sys.symbols[static_cast<std::size_t>(x)].span;
        const auto ps = static_cast<std::int32_t>(sys.symbols.size());
        sys.symbols.push_back(std::move(p));
        dae.roles.push_back(Role::Unused);
        cls.klass.push_back(detail::SymbolClass::Continuous);
        cls.when_assigned.push_back(0);
        cls.aliased.push_back(0);
        ScalarEquation eq;
        eq.residual = sys.dag.sub(sys.dag.symbol(ps), sys.dag.symbol(d));
        eq.span = sys.symbols[static_cast<std::size_t>(x)].span;
        dae.equations.push_back(eq);
        cls.incidence.push_back({ps, d});
        dae.derivatives[i] = ps;
        index.algebraic.push_back(ps);
    }
    for (std::int32_t d : dae.derivatives) dae.roles[static_cast<std::size_t>(d)] = Role::StateDerivative;
    dae.dummy_derivatives = index.dummies;
    for (std::int32_t d : index.dummies) dae.roles[static_cast<std::size_t>(d)] = Role::DummyDerivative;
    for (std::int32_t d : index.higher_dummies)
        dae.roles[static_cast<std::size_t>(d)] = Role::DummyDerivative;
    for (std::int32_t a : index.algebraic)
        if (dae.roles[static_cast<std::size_t>(a)] == Role::Unused)
            dae.roles[static_cast<std::size_t>(a)] = Role::Algebraic;

    detail::CausalSystem cs;
    std::vector<std::int32_t> column_of(sys.symbols.size(), -1);
    auto add_column = [&](std::int32_t s) {
        column_of[static_cast<std::size_t>(s)] = static_cast<std::int32_t>(cs.column_symbol.size());
        cs.column_symbol.push_back(s);
        cs.given.push_back(dae.roles[static_cast<std::size_t>(s)] == Role::StateDerivative);
        cs.discrete.push_back(cls.of(s) == detail::SymbolClass::Discrete);
    };
    for (std::int32_t s : index.algebraic) add_column(s);
    for (std::int32_t s : index.dummies) add_column(s);
    for (std::int32_t s : index.higher_dummies) add_column(s);
    for (std::size_t s = 0; s < n_symbols; ++s)
        if (cls.of(static_cast<std::int32_t>(s)) == detail::SymbolClass::Discrete)
            add_column(static_cast<std::int32_t>(s));
    {
        std::vector<std::vector<std::int32_t>> rows(dae.equations.size());
        for (std::size_t r = 0; r < dae.equations.size(); ++r) {
            for (std::int32_t s : cls.incidence[r])
                if (column_of[static_cast<std::size_t>(s)] >= 0)
                    rows[r].push_back(column_of[static_cast<std::size_t>(s)]);
            cs.residuals.push_back(dae.equations[r].residual);
            cs.equation_of.push_back(static_cast<std::int32_t>(r));
        }
        cs.incidence = graph::Bipartite::from_rows(static_cast<std::int32_t>(cs.column_symbol.size()), rows);
    }
    cs.span_of = [&](std::int32_t row) { return dae.equations[static_cast<std::size_t>(row)].span; };
    cs.describe_row = [&](std::int32_t row) {
        return detail::describe_equation(sys, dae.equations[static_cast<std::size_t>(row)]);
    };
    detail::CausalStats stats;
    detail::LinearForms forms;
    detail::DaeBlt dae_blt;
    auto blocks = detail::causalize(sys, rules, forms, cs, options.max_tearing_block, diags, stats,
                                    nullptr, &dae_blt.order);
    {
        std::size_t largest = 0;
        if (blocks)
            for (const Block& b : *blocks) largest = std::max(largest, b.symbols.size());
        dae.passes.push_back({"blt", static_cast<std::int64_t>(cs.column_symbol.size()),
                              static_cast<std::int64_t>(cs.residuals.size()), stats.blt_seconds,
                              fmt::format("{} blocks, largest {}", blocks ? blocks->size() : 0,
                                          largest)});
        dae.passes.push_back({"tearing", stats.loop_unknowns, stats.loop_unknowns,
                              stats.tearing_seconds,
                              fmt::format("{} explicit, {} linear, {} residual blocks; loops of "
                                          "{} unknowns torn to {}",
                                          stats.explicit_blocks, stats.linear_blocks,
                                          stats.residual_blocks, stats.loop_unknowns,
                                          stats.torn_unknowns)});
    }
    if (!blocks) return std::nullopt;
    dae.blocks = std::move(*blocks);
    // Tearing variables of Residual blocks that are not state derivatives are algebraic IDA
    // components, in block order.
    for (const Block& b : dae.blocks)
        if (b.kind == BlockKind::Residual)
            for (std::int32_t s : b.tearing)
                if (dae.roles[static_cast<std::size_t>(s)] != Role::StateDerivative)
                    dae.algebraic_components.push_back(s);

    if (options.jacobian) {
        Stopwatch t;
        detail::build_jacobian(dae, rules);
        std::int64_t rows = 0;
        for (const Block& b : dae.blocks) rows += block_rows(dae, b);
        dae.passes.push_back({"jacobian",
                              static_cast<std::int64_t>(dae.states.size() +
                                                        dae.algebraic_components.size()),
                              rows, t.seconds(),
                              fmt::format("{} entries", dae.jacobian.size())});
    }
    {
        Stopwatch t;
        PassReport report;
        dae_blt.column_symbol = std::move(cs.column_symbol);
        bool ok = detail::build_init_problem(dae, cls, rules, forms, options, diags, report,
                                             &dae_blt);
        report.seconds = t.seconds();
        dae.passes.push_back(report);
        if (!ok || failed()) return std::nullopt;
    }
    {
        Stopwatch t;
        detail::collect_zero_crossings(dae, cls);
        dae.passes.push_back({"zero crossings", 0,
                              static_cast<std::int64_t>(dae.zero_crossings.size()), t.seconds(),
                              ""});
    }
    return dae;
}

}  // namespace lbrm::dae
