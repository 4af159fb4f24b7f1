// Derivatives of user functions, for the chain rule through calls (differentiate.hpp).
//
// If the function has a `derivative` annotation (Modelica 12.7.1: `annotation(derivative = f_d)`,
// optionally `derivative(order = 2) = ...`, `noDerivative = u`, `zeroDerivative = k`), it is used
// as declared: f_d's inputs are f's inputs followed by the derivatives of f's Real inputs that are
// not noDerivative/zeroDerivative, in order; its outputs are the derivatives of f's Real outputs.
// Otherwise the function's algorithm is differentiated (forward mode, source to source): a new
// flat::Function `f.$der` is appended to the model with inputs (f's inputs, then one derivative
// input per Real input, same shape) and outputs (one derivative per Real output, same shape);
// every Real local v gets a companion `$der.v`, and each assignment v := e becomes
// `$der.v := d(e); v := e`, through if/for/while, array expressions and nested calls (which are
// derived in turn). Impure functions cannot be derived (external functions are rejected by flattening).
// Recursive functions (a cycle of calls back to a function being derived) are a failure.
#pragma once

#include "lang/flatten/flat_model.hpp"
#include "lang/symbolic/differentiate.hpp"

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace lbrm::symbolic {

/// Derives functions of one flat model on demand, each once. Holds a reference to the model,
/// whose `functions` it appends to (indices of existing functions stay valid).
class FunctionDeriver {
public:
    explicit FunctionDeriver(flat::FlatModel& model) : model_(model) {}

    /// The derivative of function f (annotation or derived algorithm), or nullptr with the reason
    /// in `why` (e.g. "function `f` is impure", "`f` has a `while` loop whose condition depends on a
    /// Real input" is fine: loops are kept; "assignment to an array element with a subscript that
    /// depends on a Real" is not differentiable as written).
    const FunctionDerivative* derive(std::int32_t f, std::string& why);

    /// Is the derivative `derive(f)` returns only valid when f's input k has a zero derivative
    /// (a `zeroDerivative = k` of its annotation; derivative_input[k] is then -1)? A caller whose
    /// argument k varies must not use it: derive_for_call does the check.
    bool needs_zero_derivative(std::int32_t f, std::size_t k) const;

    /// The derivative to call for one call of f whose arguments with a non-zero derivative are
    /// marked in `nonzero` (by input position): derive(f), unless that is an annotation declaring
    /// one of them zeroDerivative, then derive_algorithm(f).
    const FunctionDerivative* derive_for_call(std::int32_t f, const std::vector<bool>& nonzero,
                                              std::string& why);

    /// The derivative of f's algorithm (f.$der), ignoring any annotation, or nullptr with why.
    const FunctionDerivative* derive_algorithm(std::int32_t f, std::string& why);

private:
    const FunctionDerivative* from_annotation(std::int32_t f, std::string& why);

    flat::FlatModel& model_;
    std::map<std::int32_t, FunctionDerivative> derived_;
    std::map<std::int32_t, std::string> failed_;
    std::map<std::int32_t, FunctionDerivative> algorithm_derived_;
    std::map<std::int32_t, std::string> algorithm_failed_;
    std::map<std::int32_t, std::vector<bool>> zero_derivative_;  ///< f -> input -> required zero
    std::set<std::int32_t> in_progress_;  ///< algorithms being derived (recursion guard)
};

/// DerivativeRules whose user functions are derived by a FunctionDeriver on one model; the
/// caller still says what a symbol's time derivative is and which symbols are discrete.
class FunctionDeriverRules : public DerivativeRules {
public:
    explicit FunctionDeriverRules(flat::FlatModel& model) : deriver_(model) {}
    const FunctionDerivative* function_derivative(std::int32_t f, std::string& why) override {
        return deriver_.derive(f, why);
    }
    bool needs_zero_derivative(std::int32_t f, std::size_t k) override {
        return deriver_.needs_zero_derivative(f, k);
    }
    const FunctionDerivative* function_derivative_for_call(std::int32_t f,
                                                           const std::vector<bool>& nonzero,
                                                           std::string& why) override {
        return deriver_.derive_for_call(f, nonzero, why);
    }

private:
    FunctionDeriver deriver_;
};

}  // namespace lbrm::symbolic
