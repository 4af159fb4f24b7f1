// Internal to lowering (lower.hpp): the state shared by its files.
//
// - lower_parameters.cpp: which parameters fold to constants (evaluated once each, in dependency
//   order, so the evaluator never recurses through a chain of parameters), the symbols, their
//   attributes.
// - lower_expr.cpp: flat expressions -> DAG nodes (builtins, user calls, der).
// - lower_algorithm.cpp: algorithm sections -> synthesized functions.
// - lower_when_statement.cpp: when-statements of algorithm sections -> when-clauses.
// - lower_strings.cpp: String unknowns with compile-time values folded like parameters.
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
class SystemDerivativeRules : public symbolic::FunctionDeriverRules {
public:
    explicit SystemDerivativeRules(EquationSystem& system)
        : symbolic::FunctionDeriverRules(system.model), system_(system) {}
    std::optional<std::int32_t> time_derivative(std::int32_t s) override;
    bool is_discrete(std::int32_t s) const override;

private:
    EquationSystem& system_;
};

/// The equations `v = e` that give continuous unknowns explicitly, which gradient() follows
/// (lower_gradient.cpp); found on the first gradient.
struct ExplicitDefinitions {
    struct Definition {
        std::int32_t equation = -1;         ///< into FlatModel::equations
        std::int32_t element = 0;           ///< of its left side, row-major
        std::int32_t second_equation = -1;  ///< another equation giving it (ambiguous), or -1
    };
    bool built = false;
    std::unordered_map<std::int32_t, Definition> of_symbol;
    std::unordered_map<std::int32_t, std::vector<NodeId>> right_sides;  ///< equation -> elements
    /// symbol -> its definition in the variables no equation gives (for an x no equation gives)
    std::unordered_map<std::int32_t, NodeId> expanded;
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
    /// dag.symbol(s), interned once per symbol (a variable is referred to many times).
    NodeId symbol_node(std::int32_t s);
    /// The compile-time type of `e`, silently (nullopt when it cannot be typed).
    std::optional<expr::ExprType> type_of(const flat::Expr& e);

    // ---- lower_algorithm.cpp
    /// An algorithm section: a synthesized function and one residual per assigned variable
    /// (its when-statements: when-clauses, its checks without assignments: assertions).
    void lower_algorithm(const flat::Equation& eq, std::int32_t source,
                         std::vector<ScalarEquation>& out);
    /// Statements that assign nothing (asserts, if-statements of them, empty ones): assertions
    /// guarded by `guard` (kNoNode = always). False after an error.
    bool lower_checks(const std::vector<flat::Statement>& body, NodeId guard);
    /// Ordinary statements of a section (no when-statements) as a synthesized function.
    void lower_statements(const std::vector<flat::Statement>& stmts, const flat::Equation& eq,
                          std::int32_t source, std::vector<ScalarEquation>& out);

    // ---- lower_when_statement.cpp
    /// A top-level when-statement of an algorithm section. `as_pre`: flat variables whose value
    /// a read sees is their pre() value (assigned by this or a later when-statement).
    void lower_when_statement(const flat::Statement& s, const std::vector<std::int32_t>& as_pre);
    /// The flat variables `body` assigns (with repetitions), also inside its branches.
    static void statement_targets(const std::vector<flat::Statement>& body,
                                  std::vector<std::int32_t>& out);

    // ---- lower_strings.cpp
    /// String unknowns given by an equation `s = e` with `e` known at compile time take that
    /// value (as a folded constant); those equations are marked in `folded_equations`.
    void fold_strings();
    /// Whether `e` is String-valued (a cheap syntactic test on what flattening produces).
    bool string_valued(const flat::Expr& e) const;
    /// The name of a String variable in `e` not known at compile time ("" if none).
    std::string runtime_string(const flat::Expr& e) const;

    // ---- lower.cpp
    void mark_when_assigned();
    void lower_equations();
    /// The residuals of equations (Equal, If; Assert inside them adds an assertion guarded by
    /// `guard`, kNoNode = always). False after an error.
    bool residuals(const flat::Equation& eq, std::vector<NodeId>& out, NodeId guard);
    void lower_when(const flat::Equation& eq);
    /// A when condition: a vector `{c1, c2}` fires when any element becomes true.
    NodeId when_condition(const flat::ExprPtr& c);
    /// The instant a when condition fires: `edge(c)`, or `c` itself if it is an instant.
    NodeId fired(NodeId condition);
    /// Whether a when condition contains initial() (the clause also acts at initialization).
    bool is_initial_condition(NodeId condition) const;
    /// assert(condition) checked only while `guard` holds (kNoNode = always).
    void add_guarded_assertion(const flat::Expr& condition, const flat::ExprPtr& message,
                               const flat::ExprPtr& level, syntax::Span span, NodeId guard);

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
    /// Values that replace flat variables' symbols while a when-statement branch is lowered:
    /// what the branch assigned so far, pre(v) for variables it assigns later.
    std::unordered_map<std::int32_t, NodeId> var_values;
    /// Flat equations consumed before lower_equations (String values folded).
    std::vector<char> folded_equations;

private:
    NodeId builtin(const flat::Expr& e);
    NodeId der(const flat::Expr& e);
    // ---- lower_gradient.cpp
    NodeId gradient(const flat::Expr& e);
    void find_explicit_definitions();
    bool is_explicitly_defined(std::int32_t s) const;
    /// The right side of the equation giving s explicitly; kNoNode after an error (reported at use).
    NodeId definition_of(std::int32_t s, syntax::Span use);
    /// f with every explicitly given symbol but x replaced by its definition, recursively;
    /// kNoNode after an error. `expanded` memoizes the definitions so replaced.
    NodeId expand_definitions(NodeId f, std::int32_t x, syntax::Span use,
                              std::unordered_map<std::int32_t, NodeId>& expanded);
    ExplicitDefinitions explicit_definitions_;
    NodeId index(const flat::Expr& e);
    NodeId constant_of(const expr::Value& v, syntax::Span span);
    bool call_arguments(const flat::Expr& call, std::vector<NodeId>& out);
    std::unordered_map<const flat::Expr*, std::vector<NodeId>> call_args_memo_;
    std::vector<NodeId> symbol_nodes_;  // symbol -> its node (kNoNode: not interned yet)
    std::int32_t algorithm_count_ = 0;
    /// Function-local slots while a default argument is lowered: slot -> its lowered argument.
    std::unordered_map<std::int32_t, LoweredValue> locals_;
};

}  // namespace lbrm::dae::detail
