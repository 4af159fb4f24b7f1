// Scalarization: rewriting an array expression over scalar variables into an array of scalar
// expressions, so that every equation of the flat model is scalar (flat_model.hpp).
//
// Input: a flat expression whose array-valued leaves are `Array` nodes of scalar expressions
// (nested for matrices: the flattener expands a reference to `Real x[3]` into
// `{x[1], x[2], x[3]}`, i.e. an Array of Var nodes), constants, or calls. Output: an equivalent
// expression that is either a scalar expression or an `Array` (nested per dimension) of scalar
// expressions, with
// - elementwise operators, broadcasting, if-expressions with array branches expanded per element
//   (Modelica 3.6 section 10.6);
// - matrix/vector products written as sums of products (`A * x` -> `{A11*x1 + A12*x2, ...}`);
// - transpose, cross, skew, outerProduct, symmetric, identity, zeros, ones, fill, diagonal,
//   linspace, cat, vector, matrix, scalar, array, sum, product, min, max (of arrays) expanded;
// - indexing and slicing with constant subscripts resolved (subscripts are evaluated with
//   `evaluate`, so they may be parameter expressions), ranges with constant bounds expanded,
//   reductions over constant ranges unrolled (iterator values substituted), size/ndims folded;
// - user function calls and builtins that cannot be expanded (e.g. der of an array argument is
//   expanded, but `f(x)` returning Real[3] is not) kept as calls with scalarized arguments; an
//   element of such a result is `Index(call, k)` (at top level the bare call is returned, so
//   `x = f(y)` stays one equation of size 3).
// Only trivially safe constant folding is done (a node whose operands are all literal constants,
// e.g. `2 * 3` -> `6`); parameter references stay symbolic.
#pragma once

#include "lang/expr/evaluate.hpp"
#include "lang/expr/types.hpp"
#include "lang/flatten/flat_model.hpp"
#include "lang/syntax/diagnostics.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace lbrm::expr {

struct ScalarizeLimits {
    std::int64_t max_elements = 10'000'000;  ///< elements of any intermediate array
};

/// Scalarizes `e` (see above). `types` types calls and variables, `eval` evaluates subscripts,
/// sizes and ranges. Returns null after reporting an error (size mismatch S2xx, non-constant
/// subscript or size, limit).
flat::ExprPtr scalarize(const flat::ExprPtr& e, TypeContext& types, EvalContext& eval,
                        syntax::Diagnostics& diags, const ScalarizeLimits& limits = {});

/// The shape of a scalarized expression: the nesting of its Array nodes ({} for a scalar).
std::vector<std::int64_t> array_shape(const flat::Expr& e);

/// The scalar leaves of a scalarized expression, row-major (the expression itself if scalar).
std::vector<flat::ExprPtr> array_elements(const flat::ExprPtr& e);

/// One scalar equation produced from an array equation. `size` > 1 only when one side is an
/// unexpanded array-valued call (`{x[1], x[2]} = f(y)`): then lhs is the Array and rhs the call.
struct ScalarEquation {
    flat::ExprPtr lhs, rhs;
    std::int32_t size = 1;
};

/// Splits `lhs = rhs` (both already scalarized) into scalar equations, element by element.
/// Errors (S240): `array equation sizes differ: \`Real[3]\` = \`Real[2]\`` at `span`.
/// `types` types an unexpanded call side. Returns nullopt after an error.
std::optional<std::vector<ScalarEquation>> split_equation(const flat::ExprPtr& lhs,
                                                          const flat::ExprPtr& rhs,
                                                          syntax::Span span, TypeContext& types,
                                                          syntax::Diagnostics& diags);

}  // namespace lbrm::expr
