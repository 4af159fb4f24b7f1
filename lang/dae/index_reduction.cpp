// Index reduction: Pantelides (1988) finds the equations to differentiate, the differentiation is
// symbolic (symbolic::time_derivative on the DAG), and dummy derivatives (Mattsson and Soederlind
// 1993) choose the states, by stateSelect and by the Jacobian at the start values.
//
// The graph algorithms work on columns = continuous unknowns and their derivatives, rows = the
// continuous equations; EquationIndexSystem is that view of the equation system. Discrete
// unknowns given by equations outside when-clauses (`b = x > 0`) are constant between events:
// they and their equations stay out of index reduction (a derivative of them is 0) and join the
// final system again in BLT.
//
// A system whose highest derivatives and algebraic variables can be matched already (index <= 1,
// the usual case) takes a fast path: one matching, every differentiated variable is a state.
#include "lang/dae/reduce_internal.hpp"
#include "lang/graph/dummy_derivatives.hpp"
#include "lang/graph/matching.hpp"
#include "lang/graph/pantelides.hpp"
#include "lang/symbolic/evaluate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <tuple>
#include <unordered_map>

namespace lbrm::dae::detail {

namespace {

class EquationIndexSystem final : public graph::IndexSystem {
public:
    struct Failure {
        std::int32_t row = -1;
        std::string reason;
    };

    EquationIndexSystem(EquationSystem& sys, std::vector<ScalarEquation>& equations,
                        Classified& cls, ReductionRules& rules)
        : sys_(sys), equations_(equations), cls_(cls), rules_(rules) {
        symbol_column_.assign(sys.symbols.size(), -1);
        rules_.on_new_derivative = [this](std::int32_t d) { grow_symbols(d); };
    }
    ~EquationIndexSystem() override { rules_.on_new_derivative = nullptr; }

    /// Registers the columns and the rows (equation ids) of the continuous system.
    void add_column(std::int32_t s) {
        grow_symbols(s);
        if (symbol_column_[static_cast<std::size_t>(s)] >= 0) return;
        symbol_column_[static_cast<std::size_t>(s)] = static_cast<std::int32_t>(column_symbol_.size());
        column_symbol_.push_back(s);
    }
    /// A derivative and the variables it is the derivative of.
    void add_column_chain(std::int32_t s) { column_or_register(s); }
    void add_row(std::int32_t equation) {
        row_equation_.push_back(equation);
        std::vector<std::int32_t> cols;
        for (std::int32_t s : cls_.incidence[static_cast<std::size_t>(equation)]) {
            if (cls_.of(s) != SymbolClass::Continuous) continue;
            std::int32_t c = column_or_register(s);
            if (c >= 0 && std::find(cols.begin(), cols.end(), c) == cols.end()) cols.push_back(c);
        }
        rows_.push_back(std::move(cols));
    }

    std::int32_t rows() const override { return static_cast<std::int32_t>(rows_.size()); }
    std::int32_t columns() const override {
        return static_cast<std::int32_t>(column_symbol_.size());
    }
    std::span<const std::int32_t> row(std::int32_t r) const override {
        return rows_[static_cast<std::size_t>(r)];
    }
    std::int32_t derivative_column(std::int32_t c) const override {
        std::int32_t d = sys_.symbols[static_cast<std::size_t>(symbol(c))].derivative;
        if (d < 0 || static_cast<std::size_t>(d) >= symbol_column_.size()) return -1;
        return symbol_column_[static_cast<std::size_t>(d)];
    }
    std::int32_t add_derivative_column(std::int32_t c) override {
        std::int32_t d = sys_.derivative_symbol(symbol(c));
        grow_symbols(d);
        add_column(d);
        return symbol_column_[static_cast<std::size_t>(d)];
    }
    std::int32_t differentiate_row(std::int32_t r) override {
        const std::int32_t e = row_equation_[static_cast<std::size_t>(r)];
        rules_.failed_input = -1;
        const ScalarEquation source = equations_[static_cast<std::size_t>(e)];
        symbolic::Derivative d = symbolic::time_derivative(sys_.dag, source.residual, rules_, &memo_);
        if (!d || rules_.failed_input >= 0) {
            std::string why = d ? fmt::format("the derivative of the input `{}` is not known",
                                              sys_.symbols[static_cast<std::size_t>(
                                                               rules_.failed_input)].name)
                                : d.failure;
            failures.push_back({r, why});
            return -1;
        }
        ScalarEquation eq = source;
        eq.residual = d.node;
        eq.derivative_of = e;
        eq.order = source.order + 1;
        equations_.push_back(eq);
        cls_.incidence.push_back(unknowns_of(sys_.dag, d.node, cls_));
        add_row(static_cast<std::int32_t>(equations_.size()) - 1);
        return rows() - 1;
    }

    std::int32_t symbol(std::int32_t c) const { return column_symbol_[static_cast<std::size_t>(c)]; }
    std::int32_t column(std::int32_t s) const {
        return static_cast<std::size_t>(s) < symbol_column_.size()
                   ? symbol_column_[static_cast<std::size_t>(s)]
                   : -1;
    }
    std::int32_t equation(std::int32_t r) const { return row_equation_[static_cast<std::size_t>(r)]; }

    std::vector<Failure> failures;

private:
    // A derivative symbol created by differentiation: continuous, and a column once its
    // variable is one.
    void grow_symbols(std::int32_t s) {
        const std::size_t n = sys_.symbols.size();
        if (cls_.klass.size() < n) {
            cls_.klass.resize(n, SymbolClass::Continuous);
            cls_.when_assigned.resize(n, 0);
            cls_.aliased.resize(n, 0);
        }
        if (symbol_column_.size() < n) symbol_column_.resize(n, -1);
        (void)s;
    }
    std::int32_t column_or_register(std::int32_t s) {
        grow_symbols(s);
        std::int32_t c = symbol_column_[static_cast<std::size_t>(s)];
        if (c >= 0) return c;
        // A derivative first seen here: its variable chain gets columns too.
        std::int32_t of = sys_.symbols[static_cast<std::size_t>(s)].derivative_of;
        if (of >= 0) column_or_register(of);
        add_column(s);
        return symbol_column_[static_cast<std::size_t>(s)];
    }

    EquationSystem& sys_;
    std::vector<ScalarEquation>& equations_;
    Classified& cls_;
    ReductionRules& rules_;
    std::vector<std::vector<std::int32_t>> rows_;
    std::vector<std::int32_t> row_equation_;
    std::vector<std::int32_t> column_symbol_;
    std::vector<std::int32_t> symbol_column_;
    std::unordered_map<NodeId, NodeId> memo_;
};

// Values at the start point for the numeric choice of dummy derivatives: start, else nominal,
// else 0 (derivatives too: a model rarely gives der(x).start).
std::vector<double> start_point(const EquationSystem& sys) {
    std::vector<double> v(sys.symbols.size(), 0.0);
    for (std::size_t s = 0; s < sys.symbols.size(); ++s) {
        const Symbol& sym = sys.symbols[s];
        if (sym.start) v[s] = *sym.start;
        else if (sym.nominal) v[s] = *sym.nominal;
    }
    return v;
}

// The derivatives that occur in the continuous rows, ordered by derivative chain. A chain
// links v to x through an equation `v = der(x)` (a row whose only continuous unknowns are v and
// der(x)): its root is the variable at the start, a derivative's place is how many steps
// (derivatives and such equations) it is from the root. Sorted by (root, place, symbol).
std::vector<std::int32_t> chain_order(const EquationSystem& sys,
                                      const std::vector<ScalarEquation>& equations,
                                      const Classified& cls, const std::vector<char>& discrete_row) {
    const std::size_t n = sys.symbols.size();
    std::vector<std::int32_t> partner(n, -1);  // v -> x for `v = der(x)`
    std::vector<char> seen(n, 0);
    std::vector<std::int32_t> derivatives, continuous;
    for (std::size_t r = 0; r < equations.size(); ++r) {
        if (discrete_row[r]) continue;
        continuous.clear();
        for (std::int32_t s : cls.incidence[r]) {
            if (cls.of(s) != SymbolClass::Continuous) continue;
            continuous.push_back(s);
            if (sys.symbols[static_cast<std::size_t>(s)].kind == SymbolKind::Derivative &&
                !seen[static_cast<std::size_t>(s)]) {
                seen[static_cast<std::size_t>(s)] = 1;
                derivatives.push_back(s);
            }
        }
        if (continuous.size() != 2) continue;
        for (int k = 0; k < 2; ++k) {
            const std::int32_t v = continuous[static_cast<std::size_t>(k)];
            const std::int32_t d = continuous[static_cast<std::size_t>(1 - k)];
            const Symbol& dv = sys.symbols[static_cast<std::size_t>(d)];
            if (sys.symbols[static_cast<std::size_t>(v)].kind != SymbolKind::Derivative &&
                dv.kind == SymbolKind::Derivative && partner[static_cast<std::size_t>(v)] < 0 &&
                dv.derivative_of != v)
                partner[static_cast<std::size_t>(v)] = dv.derivative_of;
        }
    }
    // Root and place of each variable, following partners (bounded: a cycle of partners, which
    // `w = der(phi); phi = der(w)` would make, stops after n steps).
    auto root_of = [&](std::int32_t s, std::int32_t& place) {
        place = 0;
        for (std::size_t guard = 0; guard < n; ++guard) {
            const std::int32_t b = base_symbol(sys, s);
            place += static_cast<std::int32_t>(guard == 0 ? 0 : 1);
            for (std::int32_t t = s; t != b; t = sys.symbols[static_cast<std::size_t>(t)].derivative_of)
                ++place;
            const std::int32_t p = partner[static_cast<std::size_t>(b)];
            if (p < 0) return b;
            s = p;
        }
        return s;
    };
    struct Key {
        std::int32_t root, place, symbol;
    };
    std::vector<Key> keys;
    keys.reserve(derivatives.size());
    for (std::int32_t d : derivatives) {
        std::int32_t place = 0;
        const std::int32_t root = root_of(d, place);
        keys.push_back({root, place, d});
    }
    std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
        return std::tie(a.root, a.place, a.symbol) < std::tie(b.root, b.place, b.symbol);
    });
    std::vector<std::int32_t> out;
    out.reserve(keys.size());
    for (const Key& k : keys) out.push_back(k.symbol);
    return out;
}

}  // namespace

IndexReduction reduce_index(EquationSystem& sys, std::vector<ScalarEquation>& equations,
                            Classified& cls, ReductionRules& rules,
                            const std::vector<std::int32_t>& matched, syntax::Diagnostics& diags,
                            PassReport& report) {
    IndexReduction out;
    report.name = "index reduction";

    // Discrete unknowns keep the equations the structural matching gave them (that matching
    // is perfect, so the continuous rest is matchable too).
    std::vector<char> discrete_row(equations.size(), 0);
    for (std::size_t r = 0; r < equations.size() && r < matched.size(); ++r)
        discrete_row[r] = cls.of(matched[r]) == SymbolClass::Discrete;

    EquationIndexSystem isys(sys, equations, cls, rules);
    const std::size_t n_symbols = sys.symbols.size();
    for (std::size_t s = 0; s < n_symbols; ++s)
        if (cls.of(static_cast<std::int32_t>(s)) == SymbolClass::Continuous &&
            sys.symbols[s].kind != SymbolKind::Derivative)
            isys.add_column(static_cast<std::int32_t>(s));
    // Derivative columns in the order of their derivative chains (see chain_order): among equal
    // stateSelect priorities the dummy derivatives are chosen by column, so a chain's
    // derivatives come together and the levels choose consistently: a dummy der(w) with
    // `w = der(phi)` at one level makes der(phi) the first candidate of the next, which keeps
    // an angle and its own speed together as states (two rigidly coupled inertias: one
    // inertia's angle and speed, not the first's angle and the second's speed).
    for (std::int32_t d : chain_order(sys, equations, cls, discrete_row)) isys.add_column_chain(d);
    for (std::int32_t d : cls.alias_derivatives) isys.add_column_chain(d);
    const std::size_t n_original = equations.size();
    for (std::size_t r = 0; r < n_original; ++r)
        if (!discrete_row[r]) isys.add_row(static_cast<std::int32_t>(r));

    auto priority_of = [&](std::int32_t c) {
        return sys.symbols[static_cast<std::size_t>(base_symbol(sys, isys.symbol(c)))].state_select;
    };
    auto finish = [&](const std::vector<std::int32_t>& state_columns) {
        std::vector<char> is_state(static_cast<std::size_t>(isys.columns()), 0);
        for (std::int32_t c : state_columns) is_state[static_cast<std::size_t>(c)] = 1;
        bool ok = true;
        for (std::int32_t c : state_columns) {
            out.states.push_back(isys.symbol(c));
            std::int32_t d = isys.derivative_column(c);
            // der(x) a state too (a second-order state, `der(der(x)) = ...`): reduce() gives x
            // a separate derivative symbol tied to the state der(x) by an equation.
            if (d >= 0 && is_state[static_cast<std::size_t>(d)]) out.higher_order.push_back(isys.symbol(c));
        }
        std::sort(out.states.begin(), out.states.end());
        std::vector<char> state_derivative(sys.symbols.size(), 0);
        for (std::int32_t s : out.states) {
            std::int32_t d = sys.symbols[static_cast<std::size_t>(s)].derivative;
            if (d >= 0) state_derivative[static_cast<std::size_t>(d)] = 1;
        }
        for (std::int32_t c = 0; c < isys.columns(); ++c) {
            if (is_state[static_cast<std::size_t>(c)]) continue;
            std::int32_t s = isys.symbol(c);
            const Symbol& sym = sys.symbols[static_cast<std::size_t>(s)];
            if (sym.kind == SymbolKind::Derivative && !state_derivative[static_cast<std::size_t>(s)]) {
                const bool higher = sys.symbols[static_cast<std::size_t>(sym.derivative_of)].kind ==
                                    SymbolKind::Derivative;
                (higher ? out.higher_dummies : out.dummies).push_back(s);
            } else
                out.algebraic.push_back(s);
        }
        const std::int64_t unknowns =
            static_cast<std::int64_t>(isys.columns()) - static_cast<std::int64_t>(state_columns.size());
        if (ok && unknowns != isys.rows()) {
            diags.error("G019", {},
                        fmt::format("internal: after index reduction {} continuous equations "
                                    "for {} unknowns",
                                    isys.rows(), unknowns));
            ok = false;
        }
        for (std::int32_t c : state_columns)
            if (priority_of(c) == graph::StatePriority::Never && out.differentiations == 0) {
                const Symbol& s = sys.symbols[static_cast<std::size_t>(isys.symbol(c))];
                diags.warning("G015", s.span,
                              fmt::format("`{}` has stateSelect = never but must be a state: "
                                          "it appears differentiated and index reduction has "
                                          "no other choice",
                                          s.name));
            }
        report.unknowns = unknowns;
        report.equations = isys.rows();
        out.ok = ok;
    };

    // Fast path: index <= 1 when the highest derivatives and algebraic variables match.
    {
        std::vector<char> candidate(static_cast<std::size_t>(isys.columns()), 0);
        std::vector<std::int32_t> candidates;
        for (std::int32_t c = 0; c < isys.columns(); ++c)
            if (isys.derivative_column(c) >= 0) {
                candidate[static_cast<std::size_t>(c)] = 1;
                candidates.push_back(c);
            }
        std::vector<std::vector<std::int32_t>> rows(static_cast<std::size_t>(isys.rows()));
        for (std::int32_t r = 0; r < isys.rows(); ++r) {
            auto row = isys.row(r);
            rows[static_cast<std::size_t>(r)].assign(row.begin(), row.end());
        }
        graph::Matching m = graph::maximum_matching(
            graph::Bipartite::from_rows(isys.columns(), rows), nullptr, nullptr,
            [&](std::int32_t c) { return !candidate[static_cast<std::size_t>(c)]; });
        if (m.size == isys.rows() &&
            static_cast<std::int64_t>(m.size) ==
                static_cast<std::int64_t>(isys.columns()) - static_cast<std::int64_t>(candidates.size())) {
            report.detail = fmt::format("index <= 1: {} states, no equation differentiated",
                                        candidates.size());
            finish(candidates);
            return out;
        }
    }

    graph::PantelidesResult pres = graph::pantelides(isys);
    out.differentiations = pres.differentiations;
    if (!isys.failures.empty()) {
        for (const auto& f : isys.failures) {
            const ScalarEquation& eq = equations[static_cast<std::size_t>(isys.equation(f.row))];
            diags.error("R040", eq.span,
                        fmt::format("index reduction must differentiate {} but cannot: {}",
                                    describe_equation(sys, eq), f.reason));
        }
        return out;
    }
    if (!pres.ok) {
        Span span;
        if (!pres.failed_rows.empty())
            span = equations[static_cast<std::size_t>(isys.equation(pres.failed_rows.front()))].span;
        diags.error("G010", span, fmt::format("index reduction failed: {}", pres.failure));
        for (std::size_t i = 0; i < pres.failed_rows.size() && i < 20; ++i) {
            const ScalarEquation& eq =
                equations[static_cast<std::size_t>(isys.equation(pres.failed_rows[i]))];
            diags.note(eq.span, fmt::format("equation {}", describe_equation(sys, eq)));
        }
        return out;
    }

    // Dummy derivatives, with the Jacobian at the start point so that a selection singular there
    // is avoided.
    // One point for every call (the selection asks for many entries of many small blocks:
    // a copy per call would be quadratic); symbols added meanwhile are 0.
    std::vector<double> start = start_point(sys);
    graph::DummyDerivativeInput in;
    in.system = &isys;
    in.pantelides = &pres;
    in.priority.resize(static_cast<std::size_t>(isys.columns()));
    for (std::int32_t c = 0; c < isys.columns(); ++c)
        in.priority[static_cast<std::size_t>(c)] = priority_of(c);
    in.jacobian_value = [&](std::int32_t row, std::int32_t column) -> double {
        const ScalarEquation& eq = equations[static_cast<std::size_t>(isys.equation(row))];
        symbolic::Derivative d =
            symbolic::partial_derivative(sys.dag, eq.residual, isys.symbol(column), rules);
        if (!d) return std::nan("");
        if (start.size() < sys.symbols.size()) start.resize(sys.symbols.size(), 0.0);
        symbolic::EvalPoint at;
        at.symbols = start;
        double v = symbolic::evaluate(sys.dag, d.node, at);
        return std::isfinite(v) ? v : std::nan("");
    };
    in.jacobian_constant = [&](std::int32_t row, std::int32_t column) -> bool {
        const ScalarEquation& eq = equations[static_cast<std::size_t>(isys.equation(row))];
        symbolic::Derivative d =
            symbolic::partial_derivative(sys.dag, eq.residual, isys.symbol(column), rules);
        return d && unknowns_of(sys.dag, d.node, cls).empty();
    };
    graph::StateChoice choice = graph::select_dummy_derivatives(in);
    if (!choice.ok) {
        diags.error("G012", {}, fmt::format("state selection failed: {}", choice.failure));
        return out;
    }
    for (std::int32_t c : choice.always_violated) {
        // c is the variable that is no state; the dummy derivative is its derivative column.
        const Symbol& s = sys.symbols[static_cast<std::size_t>(base_symbol(sys, isys.symbol(c)))];
        const std::int32_t d = isys.derivative_column(c);
        const std::int32_t dummy = isys.symbol(d >= 0 ? d : c);
        diags.warning("G014", s.span,
                      fmt::format("`{}` has stateSelect = always but cannot be a state: index "
                                  "reduction made `{}` a dummy derivative",
                                  s.name, sys.symbols[static_cast<std::size_t>(dummy)].name));
    }
    for (std::int32_t c : choice.never_violated) {
        const Symbol& s = sys.symbols[static_cast<std::size_t>(isys.symbol(c))];
        diags.warning("G015", s.span,
                      fmt::format("`{}` has stateSelect = never but must be a state", s.name));
    }
    report.detail = fmt::format("{} equations differentiated", pres.differentiations);
    finish(choice.state_columns);
    // Warned after the choice is known, so the message names what was chosen.
    std::vector<char> dummy_column(static_cast<std::size_t>(isys.columns()), 0);
    for (std::int32_t c : choice.dummy_columns) dummy_column[static_cast<std::size_t>(c)] = 1;
    for (const auto& set : choice.start_dependent) {
        std::vector<std::int32_t> names, chosen;
        for (std::int32_t c : set.candidates) {
            names.push_back(isys.symbol(c));
            if (dummy_column[static_cast<std::size_t>(c)]) chosen.push_back(isys.symbol(c));
        }
        const Symbol& lead = sys.symbols[static_cast<std::size_t>(
            base_symbol(sys, names.empty() ? 0 : names.front()))];
        diags.warning("G013", lead.span,
                      fmt::format("state selection depends on the start values: {} chosen "
                                  "as dummy derivatives among the candidates {}, because the "
                                  "Jacobian at the start point is regular for that choice; the "
                                  "choice is static and may become singular later in the "
                                  "simulation (unsupported: dynamic state selection)",
                                  name_list(sys, chosen, 12), name_list(sys, names, 12)));
    }
    report.detail += fmt::format(", {} states, {} dummy derivatives", out.states.size(),
                                 out.dummies.size());
    return out;
}

}  // namespace lbrm::dae::detail
