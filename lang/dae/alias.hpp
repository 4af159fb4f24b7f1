// Alias elimination: exact elimination of the integer-linear part of the equation system before
// matching (as removeSimpleEquations / ModelingToolkit's alias elimination do).
//
// Equations of the forms `a = b`, `a = -b`, `a + b = 0`, `a = c`, `a = b + c` (c constant) and,
// through exact integer elimination over the equations whose residual is an integer combination of at
// most two unknowns plus a constant, the aliases they imply together (`a = b`, `b = -c` gives
// `a = -c`), are removed: each alias class keeps one representative (a state over an algebraic
// variable, stateSelect priority, then a public one, then the shortest name), the others are
// replaced by `sign * representative + offset` or by the constant everywhere. Attributes merge into the
// representative: start (the fixed one wins; two different fixed starts are an error G020,
// differing non-fixed starts a warning G021), nominal, min/max intersected (empty: G022),
// stateSelect the strongest. An alias of a constant with a fixed start that differs is G023.
// Alias equations that close a cycle with contradicting signs (`a = b`, `a = -b` with a, b not
// both zero) keep one equation: the contradiction is left to the solver, not hidden.
#pragma once

#include "lang/dae/equation_system.hpp"
#include "lang/syntax/diagnostics.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace lbrm::dae {

/// An eliminated symbol: symbol = sign * representative + value (value is the constant offset of
/// `a = b + c`, 0 for a plain alias), or symbol = value when representative < 0. The derivatives
/// of an eliminated state are aliases too: der(y) = sign * der(representative) (value 0).
struct Alias {
    std::int32_t symbol = -1;
    std::int32_t representative = -1;
    double sign = 1;
    double value = 0;
};

struct AliasResult {
    std::vector<Alias> aliases;
    std::int32_t removed_equations = 0;
};

/// Removes the alias equations from `system.equations`, substitutes the eliminated symbols in
/// every remaining equation, initial equation, when-clause and assertion. The eliminated symbols
/// stay in `system.symbols` (names are kept for the results) but no equation refers to them.
AliasResult eliminate_aliases(EquationSystem& system, syntax::Diagnostics& diags);

}  // namespace lbrm::dae
