// Symbolic differentiation on the DAG: with respect to time (index reduction differentiates
// equations) and with respect to a symbol (Jacobians, linear-system matrices, tearing).
//
// Rules: sums, products (Leibniz over the n-ary product), powers (constant and variable
// exponents), every elementary Fn (sign/abs/min/max/if are differentiated piecewise, the
// condition kept: d/dx abs(x) = sign(x) * dx; ceil/floor/integer/div/mod-quotients have
// derivative 0 between events), noEvent and smooth pass through, homotopy(a, s) -> homotopy(da,
// ds), comparisons and logic are not differentiated (a Boolean has no derivative; differentiating
// one is a failure reported to the caller), pre(x) has derivative 0 when x is discrete and is a
// failure otherwise. Chain rule through user functions via a FunctionDerivative (derived function
// or `derivative` annotation, see function_derivative.hpp); an annotation's `zeroDerivative`
// input whose argument varies makes the call use the derived algorithm instead (or fail).
#pragma once

#include "lang/symbolic/dag.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace lbrm::symbolic {

/// How to call the derivative of user function `f` (Modelica 12.7.1 generalised): the derived
/// function takes, at input position i < n, f's input i, and at position derivative_input[i]
/// (>= n, or -1 if none, e.g. a non-Real or zeroDerivative input) the derivative of input i;
/// output slot output_of[o] of it is the derivative of f's output o (-1: f's output o has a zero
/// derivative or is not Real). Array inputs and outputs keep their shapes.
struct FunctionDerivative {
    std::int32_t function = -1;  ///< into FlatModel::functions
    std::vector<std::int32_t> derivative_input;
    std::vector<std::int32_t> output_of;
};

/// What differentiation needs from its caller.
class DerivativeRules {
public:
    virtual ~DerivativeRules() = default;
    /// Time derivative of symbol s: the symbol of der(s), creating it if needed; nullopt when s
    /// is constant in time between events (a parameter, a discrete variable) so its derivative
    /// is 0.
    virtual std::optional<std::int32_t> time_derivative(std::int32_t s) = 0;
    /// The derivative of user function f, or nullptr if it cannot be differentiated (the reason
    /// is put in `why`).
    virtual const FunctionDerivative* function_derivative(std::int32_t f, std::string& why) = 0;
    /// Is symbol s discrete (so pre(s) and s are constant between events)?
    virtual bool is_discrete(std::int32_t s) const = 0;

    /// Is function_derivative(f) valid only while f's input k does not vary (a `zeroDerivative`
    /// input of its annotation, derivative_input[k] == -1)? The chain rule then differentiates
    /// argument k too, and if it varies asks function_derivative_for_call instead.
    /// The default (no such input) suits rules whose functions have no annotations; rules built
    /// on a FunctionDeriver override it and function_derivative_for_call by forwarding to it.
    virtual bool needs_zero_derivative(std::int32_t /*f*/, std::size_t /*k*/) { return false; }
    /// The derivative to call for one call of f whose inputs with a non-zero derivative are
    /// marked in `nonzero` (FunctionDeriver::derive_for_call), or nullptr with the reason.
    virtual const FunctionDerivative* function_derivative_for_call(
        std::int32_t f, const std::vector<bool>& /*nonzero*/, std::string& why) {
        return function_derivative(f, why);
    }
};

/// Outcome of a differentiation: the derivative node, or kNoNode with a reason naming what
/// could not be differentiated (`der of a Boolean expression`, `function f is impure`).
struct Derivative {
    NodeId node = kNoNode;
    std::string failure;
    explicit operator bool() const { return node != kNoNode; }
};

/// d(root)/dt. `memo` may be shared across calls on the same Dag and rules (differentiating
/// the equations of one system reuses the derivatives of shared subexpressions).
Derivative time_derivative(Dag& dag, NodeId root, DerivativeRules& rules,
                           std::unordered_map<NodeId, NodeId>* memo = nullptr);

/// d(root)/d(symbol s): other symbols are held fixed (a partial derivative); time and pre(x)
/// are held fixed too, delay(...) is a past value (derivative 0). A `memo` is valid for one s.
Derivative partial_derivative(Dag& dag, NodeId root, std::int32_t s, DerivativeRules& rules,
                              std::unordered_map<NodeId, NodeId>* memo = nullptr);

}  // namespace lbrm::symbolic
