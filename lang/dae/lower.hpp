// Lowering: flat model -> equation system (equation_system.hpp).
//
// - `lhs = rhs` becomes the residual lhs - rhs; `{a, b} = f(x)` and `(a, b) = f(x)` give one
//   residual per target on Call nodes of the shared call.
// - If-equations with non-parameter conditions become one residual per equation position,
//   `if c1 then r1 elseif ... else rn` (every branch must have the same number of equations).
// - Algorithm sections become a synthesized function of the variables they read, returning the
//   variables they assign, and an equation `(assigned...) = $algorithm_k(read...)`; so an
//   algorithm is one multi-variable block with fixed causality and can be differentiated.
//   Its top-level when-statements become WhenClauses instead (a branch's statements in order:
//   later ones see earlier assignments by substitution); statements that assign nothing become
//   assertions.
// - when-equations/-statements: assignments and reinits per branch; `terminate` a Termination
//   of the branch; `assert` an Assertion `not fired or condition`.
// - der(e) of an expression is expanded by time differentiation; der(x) of a variable is the
//   symbol der(x).
// - Parameters and constants with compile-time values are folded (as Evaluate = true); so are
//   String unknowns defined by compile-time String expressions (Strings are not in the DAG).
// Errors (R codes): a construct that cannot be lowered, e.g. `unsupported: the String variable
// `s` changes at run time ...`, a Boolean equation that is not an assignment, an if-equation
// whose branches have different sizes.
#pragma once

#include "lang/dae/equation_system.hpp"
#include "lang/syntax/diagnostics.hpp"

#include <optional>

namespace lbrm::dae {

std::optional<EquationSystem> lower(flat::FlatModel model, syntax::Diagnostics& diags);

}  // namespace lbrm::dae
