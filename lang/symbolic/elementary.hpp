// Values of the elementary functions and comparisons of the DAG, shared by constant folding
// (dag.cpp) and numeric evaluation (evaluate.cpp) so both agree to the bit.
//
// Never raises: a domain error gives NaN or an infinity (IEEE semantics, no floating-point
// traps), which the folder recognises as "not finite, do not fold".
#pragma once

#include "lang/symbolic/dag.hpp"

#include <span>

namespace lbrm::symbolic {

/// Number of arguments of `f`.
int arity(Fn f);

/// f(args) with Modelica meaning: mod(x, y) = x - floor(x/y)*y, rem(x, y) = x - div(x, y)*y,
/// div truncates toward zero, integer = floor, smooth(k, e) = e, homotopy(a, s) = a,
/// semiLinear(x, kp, km) = x >= 0 ? kp*x : km*x, delay(e, ...) = e (no history here: the value
/// as if e had been constant).
double elementary_value(Fn f, std::span<const double> args);

/// 1 or 0 for `a c b`.
double compare_value(Cmp c, double a, double b);

}  // namespace lbrm::symbolic
