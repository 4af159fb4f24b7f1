// The equation system of symbolic reduction: the flat model lowered to scalar residuals on the
// expression DAG (lower.hpp builds it, alias.hpp shrinks it, reduce.hpp analyses it).
//
// Symbols number every quantity an equation can refer to: unknowns (continuous and discrete),
// their time derivatives (`der(x)`, `der(der(x))`, created on demand), parameters that stay
// symbolic, top-level inputs. Parameters and constants whose values are known at compile time
// are folded into constants while lowering (as `Evaluate = true` would); their values are kept
// in `parameters` for the result file.
#pragma once

#include "lang/expr/value.hpp"
#include "lang/flatten/flat_model.hpp"
#include "lang/graph/dummy_derivatives.hpp"
#include "lang/symbolic/dag.hpp"
#include "lang/syntax/source.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace lbrm::dae {

using symbolic::NodeId;
using syntax::Span;

enum class SymbolKind {
    Unknown,     ///< continuous Real unknown (algebraic, or a state if it has a derivative)
    Derivative,  ///< der(derivative_of)
    Discrete,    ///< discrete-time: Integer/Boolean/enumeration unknowns and `discrete` Reals
    Parameter,   ///< a parameter kept symbolic (fixed = false, or not evaluable at compile time)
    Input,       ///< a top-level input: known, given by the caller at run time
};

struct Symbol {
    std::string name;  ///< `a.b[2]`, `der(a.b[2])`, `der(der(x))`
    SymbolKind kind = SymbolKind::Unknown;
    flat::ScalarType type = flat::ScalarType::Real;
    std::int32_t flat_variable = -1;  ///< into FlatModel::variables (-1 for derivatives)
    std::int32_t derivative = -1;     ///< symbol of der(this), if created
    std::int32_t derivative_of = -1;  ///< Derivative: the symbol differentiated
    /// Attributes evaluated at compile time (unset when absent or not evaluable).
    std::optional<double> start, nominal, min, max;
    bool fixed = false;  ///< Modelica default: true for parameters, false otherwise
    graph::StatePriority state_select = graph::StatePriority::Default;
    Span span;
};

struct ScalarEquation {
    NodeId residual = symbolic::kNoNode;  ///< the equation is residual = 0 (lhs - rhs)
    Span span;
    std::string origin;        ///< instance path of the component that wrote it ("" = top)
    std::int32_t source = -1;  ///< the flat equation it comes from (FlatModel::equations)
    std::int32_t derivative_of = -1;  ///< for an equation made by differentiation: its origin
    std::int32_t order = 0;           ///< how often the source equation was differentiated
};

/// `terminate(message)` in a when-clause: the simulation ends successfully after the event.
struct Termination {
    NodeId condition = symbolic::kNoNode;  ///< within its branch (an enclosing if); kNoNode = always
    flat::ExprPtr message;                 ///< kept as a flat expression (strings are not in the DAG)
    Span span;
};

/// A when-equation or when-statement: at the event of branch k (its condition becoming true),
/// the assignments and reinits of branch k happen (the first true branch wins, Modelica 8.3.5).
/// A when-statement's assignments are already in closed form: a value never refers to a variable
/// the same branch assigned before (those are substituted), only to pre() values and to others.
struct WhenClause {
    struct Branch {
        NodeId condition = symbolic::kNoNode;
        std::vector<std::pair<std::int32_t, NodeId>> assignments;  ///< symbol := value
        std::vector<std::pair<std::int32_t, NodeId>> reinits;      ///< state := value
        std::vector<Span> spans;  ///< of each assignment, then each reinit
        std::vector<Termination> terminations;  ///< terminate() when the branch fires
    };
    std::vector<Branch> branches;
    bool initial = false;  ///< a `when initial()` clause (also evaluated at initialization)
    Span span;
};

struct Assertion {
    NodeId condition = symbolic::kNoNode;
    flat::ExprPtr message;  ///< kept as a flat expression (strings are not in the DAG)
    flat::ExprPtr level;
    Span span;
};

struct ParameterValue {
    std::int32_t flat_variable = -1;
    expr::Value value;
};

struct EquationSystem {
    flat::FlatModel model;  ///< moved in; derived functions are appended to model.functions
    symbolic::Dag dag;
    std::vector<Symbol> symbols;
    std::vector<ScalarEquation> equations;          ///< continuous equations
    std::vector<ScalarEquation> initial_equations;  ///< from `initial equation` sections
    std::vector<WhenClause> whens;
    std::vector<Assertion> assertions;
    std::vector<ParameterValue> parameters;  ///< folded parameters and constants
    std::vector<std::int32_t> symbol_of_variable;  ///< flat variable -> symbol (-1: folded)

    /// The symbol of der(s), created (with kind Derivative and name `der(...)`) if needed.
    std::int32_t derivative_symbol(std::int32_t s);
};

}  // namespace lbrm::dae
