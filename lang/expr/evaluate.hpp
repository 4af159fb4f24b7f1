// The compile-time evaluator: computes the value of a flat expression (flat_model.hpp) whose
// variables are known, and interprets flat functions (their algorithms) on values.
//
// Used by flattening for structural parameters (array sizes, component conditions, for ranges,
// if-equation conditions) and by the REPL; the runtime compiles expressions instead. Limits are
// enforced, with an error, not a crash: function call depth, loop iterations, array sizes.
//
// Semantics (Modelica 3.6 sections 3.4-3.7, 10.6, 12.4):
// - Integer arithmetic is exact on int64; an overflow is an error (S221). `/` and scalar `^` always
//   give a Real (Modelica 3.4, 10.6.7); `A ^ k` of a square matrix keeps the element type.
//   `div` truncates towards zero, `mod(x, y) = x - floor(x / y) * y`, `rem(x, y) = x - div(x, y) *
//   y`. Division by zero (Integer or Real, also in div/mod/rem) is an error (S222) at compile time.
// - Real results that are not finite or out of a function's domain (sqrt(-1), log(0)) are errors.
// - Arrays: elementwise operators need equal sizes; `*` is the matrix/vector product (10.6.4);
//   scalar-array broadcasting for `*`, `/` (array by scalar), `.op` and `^` of square matrices
//   by a non-negative Integer. Index out of bounds is an error naming the index and the size.
// - Calls of user functions: `Call.args` are in the positional order of `Function::inputs`; a
//   null entry, or a missing trailing entry, means "use the input's default" (the defaults are
//   evaluated in declaration order, so a default may use earlier inputs). Builtin calls take
//   their arguments in the positional order of builtin_params() (builtins.hpp); null = default.
// - Reductions (`sum(e for i in r)`, `{e for i in r, j in s}`): iterator k is Iterator slot
//   `Reduction.index + k`. As Modelica 10.4.2.1 defines several iterators by nesting
//   (`{e for i in r, j in s}` = `{{e for i in r} for j in s}`), the last iterator is the
//   outermost loop and the array form has shape [size(s), size(r)].
// - der, pre, edge, change, sample, initial, terminal, time, delay, cardinality and variables
//   without a known value are "not constant" (S220); `noEvent`, `smooth`, `homotopy` evaluate
//   their (actual) argument.
#pragma once

#include "lang/expr/value.hpp"
#include "lang/flatten/flat_model.hpp"
#include "lang/syntax/diagnostics.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace lbrm::expr {

struct EvalLimits {
    std::size_t max_call_depth = 256;
    std::int64_t max_loop_iterations = 10'000'000;
    std::int64_t max_array_elements = 10'000'000;
};

/// What the evaluator needs from its caller.
class EvalContext {
public:
    virtual ~EvalContext() = default;
    /// The value of flat variable `index` (a parameter or constant), or nullopt if it has none
    /// known at compile time (the caller reports why, e.g. a cycle or a missing binding).
    virtual std::optional<Value> variable(std::int32_t index, syntax::Span use) = 0;
    virtual const std::vector<flat::Function>& functions() const = 0;
    virtual const std::vector<flat::EnumType>& enums() const = 0;
    /// Current simulation time, if any (compile time: none, so `time` is not constant).
    virtual std::optional<double> time() const { return std::nullopt; }
    /// True while try_evaluate runs: variable() should then not report anything either.
    bool quiet() const { return quiet_; }
    void set_quiet(bool q) { quiet_ = q; }
    /// The value of an Iterator slot bound by the caller (e.g. the loop variable of a for-equation
    /// being unrolled, if the flattener keeps it as an Iterator node instead of substituting it).
    /// Slots bound by a Reduction inside `e` shadow this. Default: none.
    virtual std::optional<Value> iterator(std::int32_t slot) const {
        (void)slot;
        return std::nullopt;
    }

private:
    bool quiet_ = false;
};

/// Evaluates `e`. On failure reports an error (codes S2xx: division by zero, index out of range,
/// size mismatch, not constant, limit exceeded, ...) and returns nullopt.
std::optional<Value> evaluate(const flat::Expr& e, EvalContext& ctx, syntax::Diagnostics& diags,
                              const EvalLimits& limits = {});

/// Like evaluate, but silent: returns nullopt on any failure without reporting (for "is this
/// known at compile time?" questions, e.g. trying to fold a size or a condition).
std::optional<Value> try_evaluate(const flat::Expr& e, EvalContext& ctx,
                                  const EvalLimits& limits = {});

/// Calls flat function `index` with positional argument values (in `Function::inputs` order; fewer
/// than the inputs means the rest take their defaults); returns its outputs in order.
std::optional<std::vector<Value>> call_function(std::int32_t index, const std::vector<Value>& args,
                                                EvalContext& ctx, syntax::Diagnostics& diags,
                                                syntax::Span call_site,
                                                const EvalLimits& limits = {});

/// True when `e` contains nothing that varies at run time, given which variables are constant
/// or parameter (used to decide whether an if-equation condition selects a branch statically).
bool is_constant_structure(const flat::Expr& e, const std::vector<flat::Variable>& vars);

}  // namespace lbrm::expr
