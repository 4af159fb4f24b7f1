// The compile-time evaluator: computes the value of a flat expression (flat_model.hpp) whose
// variables are known, and interprets flat functions (their algorithms) on values.
//
// Used by flattening for structural parameters (array sizes, component conditions, for ranges,
// if-equation conditions) and by the REPL; the runtime compiles expressions instead. Limits are
// enforced, with an error, not a crash: function call depth, loop iterations, array sizes.
#pragma once

#include "lang/flatten/flat_model.hpp"
#include "lang/expr/value.hpp"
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
};

/// Evaluates `e`. On failure reports an error (codes S2xx: division by zero, index out of range,
/// size mismatch, not constant, limit exceeded, ...) and returns nullopt.
std::optional<Value> evaluate(const flat::Expr& e, EvalContext& ctx, syntax::Diagnostics& diags,
                              const EvalLimits& limits = {});

/// Calls flat function `index` with positional argument values; returns its outputs in order.
std::optional<std::vector<Value>> call_function(std::int32_t index, const std::vector<Value>& args,
                                                EvalContext& ctx, syntax::Diagnostics& diags,
                                                syntax::Span call_site,
                                                const EvalLimits& limits = {});

/// True when `e` contains nothing that varies at run time, given which variables are constant
/// or parameter (used to decide whether an if-equation condition selects a branch statically).
bool is_constant_structure(const flat::Expr& e, const std::vector<flat::Variable>& vars);

}  // namespace lbrm::expr
