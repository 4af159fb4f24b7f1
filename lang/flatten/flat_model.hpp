// The flat model: what flattening produces and every later phase starts from.
//
// Holds scalar variables with dotted, subscripted names (`robot.joint1.phi`, `a[2,3]`), their
// attributes and bindings, and equations over them with every name resolved to a variable index;
// the functions those equations call, with their algorithms; enumeration types. Each variable and
// equation keeps the span and instance path that wrote it.
//
// It must not hold: unresolved names, modifiers, classes, connect equations (already expanded into
// potential and flow equations), for-equations (unrolled) or if-equations whose condition is a
// parameter expression (the chosen branch is kept). Array variables are split into their scalar
// elements; an array-valued expression survives only as an argument or result of a function call,
// an `Array` node of scalar expressions, or inside function bodies.
#pragma once

#include "lang/syntax/source.hpp"

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace lbrm::expr {
struct Value;  // expr/value.hpp
}

namespace lbrm::flat {

using syntax::Span;

struct EnumType {
    std::string name;                   ///< fully qualified, e.g. `Modelica.Blocks.Types.Init`
    std::vector<std::string> literals;  ///< in order; a value is its 1-based index
};

enum class ScalarType { Real, Integer, Boolean, String, Enumeration };

struct Expr;
using ExprPtr = std::shared_ptr<const Expr>;

// clang-format off
enum class ExprKind {
    Constant,  // value (scalar or array)
    Var,       // flat scalar variable `index`
    Local,     // function-local variable `index` (only inside Function bodies)
    Iterator,  // the value of an iterator of an enclosing reduction/comprehension, slot `index`
    Time,      // the built-in variable time
    Unary,     // op args[0]
    Binary,    // args[0] op args[1]
    If,        // args = {c1, t1, c2, t2, ..., else}
    Call,      // builtin `builtin`, or user function `index` into FlatModel::functions
    Array,     // {args...}; matrices are arrays of rows
    Index,     // args[0][args[1], ...]; a Colon argument keeps that dimension
    Colon,     // `:` inside Index
    Range,     // args = {start, step-or-null, stop}
    Reduction, // builtin (Sum/Product/Min/Max/ArrayCtor) of args[0] over iterators `index`..
               //   args[1..] are the iterator ranges; iterator k is slot `index + k`
    Tuple,     // the outputs of a multi-output call: lhs of `(a, b) = f(x)`; null = skipped
};
// Operators, with Modelica's meaning on scalars and arrays (`*` of matrices is the matrix product).
enum class Op {
    Neg, Not,
    Add, Sub, Mul, Div, Pow,
    ElemAdd, ElemSub, ElemMul, ElemDiv, ElemPow,
    Lt, Le, Gt, Ge, Eq, Ne,
    And, Or,
};
enum class Builtin {
    None,
    // operators of the DAE
    Der, Pre, Edge, Change, Initial, Terminal, Sample, NoEvent, Smooth, Reinit, Homotopy,
    Delay, Cardinality,
    // lbr extensions: gradient(f, x) and jacobian(h, x), the derivatives of f (h) by the
    // variable(s) x through the equations that give variables explicitly (lower_gradient.cpp);
    // scalarization turns jacobian into gradient calls
    Gradient, Jacobian,
    // elementary maths
    Sin, Cos, Tan, Asin, Acos, Atan, Atan2, Sinh, Cosh, Tanh, Exp, Log, Log10, Sqrt,
    Abs, Sign, Min, Max, Mod, Rem, Div, Ceil, Floor, Integer, IntegerOfEnum, RealOf, StringOf,
    // arrays
    Size, Ndims, Sum, Product, Transpose, Cross, Skew, Identity, Diagonal, Zeros, Ones, Fill,
    Linspace, Cat, Vector, Matrix, Scalar, OuterProduct, Symmetric, ArrayCtor,
    // events and checks (as calls in statements)
    Assert, Terminate,
};
// clang-format on

struct Expr {
    ExprKind kind = ExprKind::Constant;
    Span span;
    std::shared_ptr<const expr::Value> value;  ///< Constant
    std::int32_t index = -1;             ///< Var, Local, Iterator, user Call, Reduction
    Op op = Op::Add;                     ///< Unary, Binary
    Builtin builtin = Builtin::None;     ///< Call, Reduction
    std::vector<ExprPtr> args;           ///< null entries only in Tuple
};

// ---------------------------------------------------------------------------------------------
// Functions: kept whole (not scalarized), interpreted at compile time by expr/ and
// compiled later by the runtime.

// clang-format off
enum class StatementKind { Assign, Call, If, For, While, Break, Return, Assert, Terminate,
                           When,    // model algorithms only: branches = when/elsewhen
                           Reinit,  // inside When: reinit(lhs, rhs)
};
// clang-format on

struct Statement;
struct StatementBranch {
    ExprPtr condition;  ///< null for else
    std::vector<Statement> body;
};
struct Statement {
    StatementKind kind = StatementKind::Assign;
    Span span;
    ExprPtr lhs;  ///< Assign: a Local/Var, an Index of one, or a Tuple of them
    ExprPtr rhs;  ///< Assign: value; Call: the call; While: condition; For: the range
                  ///< Assert: condition, with `message` and `level`
    std::int32_t iterator = -1;  ///< For: the Local slot of the loop variable
    std::vector<Statement> body;
    std::vector<StatementBranch> branches;  ///< If
    ExprPtr message;                         ///< Assert, Terminate
    ExprPtr level;                           ///< Assert: AssertionLevel, null = error
};

struct FunctionVar {
    std::string name;
    ScalarType type = ScalarType::Real;
    std::int32_t enum_type = -1;  ///< into FlatModel::enums when type == Enumeration
    enum class Role { Input, Output, Protected } role = Role::Protected;
    std::vector<ExprPtr> dims;  ///< null entry = `:` (sized by the argument or an assignment)
    ExprPtr default_value;      ///< inputs: default argument; outputs/protected: initial value
    Span span;
};

/// `annotation(derivative(order = k, noDerivative = u, zeroDerivative = v) = g)` of a function.
struct DerivativeAnnotation {
    std::int32_t function = -1;  ///< g, into FlatModel::functions
    std::int32_t order = 1;
    std::vector<std::string> no_derivative;    ///< input names
    std::vector<std::string> zero_derivative;  ///< input names
};

struct Function {
    std::string name;  ///< fully qualified
    std::vector<FunctionVar> locals;  ///< inputs first in declaration order, then the others
    std::vector<std::int32_t> inputs;   ///< local slots, in positional order
    std::vector<std::int32_t> outputs;  ///< local slots, in order
    std::vector<Statement> body;
    bool impure = false;
    std::vector<DerivativeAnnotation> derivatives;  ///< by increasing order
    Span span;
};

// ---------------------------------------------------------------------------------------------
// Variables and equations

enum class Variability { Continuous, Discrete, Parameter, Constant };
enum class Causality { None, Input, Output };

struct Variable {
    std::string name;  ///< `a.b[2].c[1,3]`
    ScalarType type = ScalarType::Real;
    std::int32_t enum_type = -1;
    Variability variability = Variability::Continuous;
    Causality causality = Causality::None;  ///< only top-level inputs/outputs keep it
    bool is_flow = false;
    bool is_protected = false;
    bool is_state = false;  ///< appears in der()
    /// start, fixed, min, max, nominal, unit, displayUnit, quantity, stateSelect: as expressions
    std::map<std::string, ExprPtr> attributes;
    ExprPtr binding;  ///< declaration equation; for parameters and constants their value
    std::string description;
    Span span;  ///< the declaration
};

// clang-format off
enum class EquationKind {
    Equal,       // lhs = rhs (scalar, or Array/Tuple = call; `size` counts the scalars)
    If,          // branches: condition (null = else) with equations; non-parameter conditions
    When,        // branches: condition with equations; elsewhen are further branches
    Reinit,      // inside When: reinit(lhs, rhs)
    Assert,      // lhs condition, rhs message, level
    Terminate,   // rhs message
    Algorithm,   // algorithm section: statements, over flat variables
};
// clang-format on

struct Equation;
struct EquationBranch {
    ExprPtr condition;
    std::vector<Equation> body;
};
struct Equation {
    EquationKind kind = EquationKind::Equal;
    Span span;
    std::string origin;  ///< instance path of the component whose class wrote it ("" = top)
    ExprPtr lhs, rhs, level;
    std::int32_t size = 1;  ///< number of scalar equations it stands for
    std::vector<EquationBranch> branches;
    std::vector<Statement> statements;  ///< Algorithm
    bool initial = false;  ///< in an `initial equation` / `initial algorithm` section
};

struct Experiment {
    std::optional<double> start_time, stop_time, tolerance, interval;
};

struct FlatModel {
    std::string name;  ///< the class that was flattened
    std::vector<EnumType> enums;
    std::vector<Variable> variables;
    std::vector<Equation> equations;  ///< equations, initial equations and algorithms
    std::vector<Function> functions;
    Experiment experiment;
    /// A component model checked alone (Modelica 3.6 section 4.7): one node of each spanning
    /// tree of overdetermined connectors that has no root but reaches a top-level public
    /// connector (its root is outside the class). Each such tree counts size(record) -
    /// size(equalityConstraint residue) equations more; the model balances as a component but
    /// cannot be simulated.
    std::vector<std::string> unrooted;
    std::int64_t unrooted_equations = 0;
};

}  // namespace lbrm::flat
