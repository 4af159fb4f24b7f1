// Dummy derivatives (Mattsson and Soederlind 1993): after Pantelides, choose which derivatives
// become ordinary algebraic unknowns ("dummy derivatives") so that the differentiated system is
// square and of index 1; the remaining differentiated variables are the states.
//
// Level by level, from the most differentiated equations down: at each level the equations
// g (rows differentiated to that level) need |g| columns among the highest derivatives H they
// contain, with a non-singular Jacobian dg/dH restricted to them; those become dummies, and the
// next level's candidates are their antiderivatives. Columns are tried in stateSelect order
// (never first, then avoid, default, prefer, always last, ties by column), each kept only if the
// chosen set stays of full rank: numerically at the start point when Jacobian values are given
// (so a selection that is singular at the start is avoided), else structurally.
#pragma once

#include "lang/graph/bipartite.hpp"
#include "lang/graph/pantelides.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace lbrm::graph {

/// Modelica's StateSelect, as a priority of a column's base variable.
enum class StatePriority : std::int8_t { Never = -2, Avoid = -1, Default = 0, Prefer = 1, Always = 2 };

struct DummyDerivativeInput {
    const IndexSystem* system = nullptr;      ///< after pantelides()
    const PantelidesResult* pantelides = nullptr;
    /// By column (of the base variable of a derivative column); empty = all Default.
    std::vector<StatePriority> priority;
    /// d row / d column at the start point; NaN or unset = not known (structural choice).
    std::function<double(std::int32_t row, std::int32_t column)> jacobian_value;
};

struct StateChoice {
    /// Columns that become dummy derivatives (algebraic unknowns), and the columns whose
    /// derivative is a dummy (so they are not states either).
    std::vector<std::int32_t> dummy_columns;
    /// Columns that are states: a derivative column exists and is not a dummy. Sorted.
    std::vector<std::int32_t> state_columns;
    /// Sets where the choice depends on the values at the start point: the candidate columns and
    /// how many of them are dummies. A static choice there may become singular later (a dynamic
    /// state selection would switch); dae/ warns naming them.
    struct StartDependentSet {
        std::vector<std::int32_t> candidates;
        std::int32_t dummies = 0;
    };
    std::vector<StartDependentSet> start_dependent;
    /// stateSelect = always columns that had to become dummies, and never columns left states.
    std::vector<std::int32_t> always_violated, never_violated;
    bool ok = true;
    std::string failure;  ///< no full-rank selection exists at some level (singular at start)
};

StateChoice select_dummy_derivatives(const DummyDerivativeInput& in);

}  // namespace lbrm::graph
