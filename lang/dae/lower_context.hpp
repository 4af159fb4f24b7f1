// Internal to lowering (lower.hpp): the state shared by its files.
//
// - lower_parameters.cpp: which parameters fold to constants (evaluated once each, in dependency
//   order, so the evaluator never recurses through a chain of parameters), the symbols, their
//   attributes.
// - lower_expr.cpp: flat expressions -> DAG nodes (builtins, user calls, der).
// - lower_algorithm.cpp: algorithm sections -> synthesized functions.
// - lower.cpp: the driver and the equations (equal, if, when, assert).
//
// Flat expressions are lowered by recursion over their tree: their depth is bounded by the
// parser's expression depth limit (ParseLimits::max_expression_depth) plus what scalarization
// adds, not by the model's size.
#pragma once

#include "lang/dae/equation_system.hpp"
#include "lang/expr/evaluate.hpp"
#include "lang/expr/types.hpp"
#include "lang/symbolic/differentiate.hpp"
#include "lang/symbolic/function_derivative.hpp"
#include "lang/syntax/diagnostics.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace lbrm::dae::detail {

/// Compile-time values of the model's parameters and constants: filled by fold_parameters in
/// dependency order; a parameter kept symbolic has no value.
class ParameterValues : public expr::EvalContext {
public:
    explicit ParameterValues(const flat::FlatModel& model)
        : model_(model), values_(model.variables.size()) {}
    std::optional<expr::Value> variable(std::int32_t index, syntax::Span use) override;
    const std::vector<flat::Function>& functions() const override { return model_.functions; }
    const std::vector<flat::EnumType>& enums() const override { return model_.enums; }

    const std::optional<expr::Value>& value(std::int32_t index) const {
        return values_[static_cast<std::size_t>(index)];
    }
    void set(std::int32_t index, expr::Value v) {
        values_[static_cast<std::size_t>(index)] = std::move(v);
    }

private:
    const flat::FlatModel& model_;
    std::vector<std::optional<expr::Value>> values_;
};

/// Types of flat expressions over the model's variables (for the shapes of call outputs).
class VariableTypes : public expr::TypeContext {
public:
    VariableTypes(const flat::FlatModel& model, expr::EvalContext& eval)
        : model_(model), eval_(eval) {}
    expr::ExprType variable(std::int32_t index) override;
    const std::vector<flat::Function>& functions() const override { return model_.functions; }
    const std::vector<flat::EnumType>& enums() const override { return model_.enums; }
    expr::EvalContext* evaluator() override { return &eval_; }

private:
    const flat::FlatModel& model_;
    expr::EvalContext& eval_;
};

/// Differentiation rules over the symbols of an equation system: der of an unknown (or of a
/// derivative, or of an input) is its derivative symbol; parameters and discrete symbols are
/// constant between events; user functions are derived by a FunctionDeriver on the system's model.
class SystemDerivativeRules : public symbolic::DerivativeRules {
public:
    explicit SystemDerivativeRules(EquationSystem& system)
        : system_(system), deriver_(system.model) {}
    std::optional<std::int32_t> time_derivative(std::int32_t s) override;
    const symbolic::FunctionDerivative* function_derivative(std::int32_t f,
                                                            std::string& why) override;
    bool is_discrete(std::int32_t s) const override;

private:
    EquationSystem& system_;
    symbolic::FunctionDeriver deriver_;
};

/// A lowered value: a scalar (dims empty, one element) or an array in row-major order.
struct LoweredValue {
    std::vector<std::int64_t> dims;
    std::vector<NodeId> elements;
};

class Lowerer {
public:
    Lowerer(EquationSystem& system, syntax::Diagnostics& diags);

    // ---- lower_parameters.cpp
    /// Folds parameters, creates the symbols (with attributes) and the equations of symbolic
    /// parameters' bindings. False after an error.
    bool make_symbols();

    // ---- lower_expr.cpp
    /// A scalar expression as a DAG node; kNoNode after reporting an error.
    NodeId scalar(const flat::Expr& e);
    /// A scalar or array expression as its elements; false after reporting an error.
    bool value(const flat::Expr& e, LoweredValue& out);
    /// Output `output` of a user call, all its elements (row-major); false after an error.
    bool call_outputs(const flat::Expr& call, std::int32_t output, LoweredValue& out);
    /// The compile-time type of `e`, silently (nullopt when it cannot be typed).
    std::optional<expr::ExprType> type_of(const flat::Expr& e);

    // ---- lower_algorithm.cpp
    /// An algorithm section: a synthesized function and one residual per assigned variable.
    void lower_algorithm(const flat::Equation& eq, std::int32_t source,
                         std::vector<ScalarEquation>& out);

    // ---- lower.cpp
    void mark_when_assigned();
    void lower_equations();
    /// The residuals of equations (Equal, If; Assert inside them adds an assertion guarded by
    /// `guard`, kNoNode = always). False after an error.
    bool residuals(const flat::Equation& eq, std::vector<NodeId>& out, NodeId guard);
    void lower_when(const flat::Equation& eq);

    /// An R001 error (`unsupported: ...` messages and other constructs that cannot be lowered).
    void unsupported(syntax::Span span, const std::string& what);

    EquationSystem& system;
    syntax::Diagnostics& diags;
    ParameterValues params;
    VariableTypes types;
    SystemDerivativeRules rules;
    std::unordered_map<NodeId, NodeId> derivative_memo;
    /// Flat variables assigned in a when-clause: discrete-time even when Real (Modelica 3.8.3).
    std::vector<char> assigned_in_when;
    /// For silent Diagnostics (type questions whose failure is not the user's error).
    syntax::SourceManager quiet_sources;

private:
    NodeId builtin(const flat::Expr& e);
    NodeId der(const flat::Expr& e);
    NodeId index(const flat::Expr& e);
    NodeId constant_of(const expr::Value& v, syntax::Span span);
    bool call_arguments(const flat::Expr& call, std::vector<NodeId>& out);
    std::unordered_map<const flat::Expr*, std::vector<NodeId>> call_args_memo_;
    std::int32_t algorithm_count_ = 0;
    /// Function-local slots while a default argument is lowered: slot -> its lowered argument.
    std::unordered_map<std::int32_t, LoweredValue> locals_;
};

}  // namespace lbrm::dae::detail
