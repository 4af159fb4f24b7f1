// The abstract syntax tree of an lbr (Modelica subset) source file.
//
// Holds exactly what the text says, with a span on every node: no name is resolved, no modifier
// merged, no expression simplified. Sema reads it; nothing writes it after the parser. Nodes are
// immutable once built and shared by `shared_ptr<const T>`, so later phases may keep pointers into
// the tree (e.g. a modifier's expression) without copying.
//
// Grammar references are to the Modelica 3.6 specification, appendix A.2.
#pragma once

#include "lang/syntax/source.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace lbrm::ast {

using syntax::Span;

struct Expr;
struct Modification;
struct ClassDef;
struct Element;
using ExprPtr = std::shared_ptr<const Expr>;
using ModificationPtr = std::shared_ptr<const Modification>;
using ClassDefPtr = std::shared_ptr<const ClassDef>;
using ElementPtr = std::shared_ptr<const Element>;

struct Name {
    std::string text;
    Span span;
};

/// `a.b[1].c` or `.A.B` (global). For type names the subscripts are empty.
struct RefPart {
    Name name;
    std::vector<ExprPtr> subscripts;  ///< a `:` subscript is an Expr of kind Colon
};
struct ComponentRef {
    bool global = false;  ///< leading dot: lookup starts at the top level
    std::vector<RefPart> parts;
    Span span;
};
using TypeName = ComponentRef;

/// `for i in 1:n, j` (range may be null: implicit range deduced from the uses of i).
struct ForIndex {
    Name name;
    ExprPtr range;
};

struct NamedArg {
    Name name;
    ExprPtr value;
};

// clang-format off
enum class ExprKind {
    Real, Integer, Boolean, String,  // literals
    Ref,            // component reference (ref)
    Call,           // ref(args, named) or reduction ref(body for iterators); der/pre/... too
    Unary,          // op args[0]
    Binary,         // args[0] op args[1]
    If,             // args = {c1, t1, c2, t2, ..., else}
    Range,          // args = {start, step-or-null, stop}
    Array,          // {args...}
    Comprehension,  // {args[0] for iterators}
    Matrix,         // [rows]: rows separated by ';', elements by ','
    Tuple,          // (args...) output expression list; an omitted position is a null ExprPtr
    End,            // `end` inside a subscript
    Colon,          // `:` as a subscript
    Function,       // `function name(named)`: a function partial application (unsupported)
};
enum class Op {
    Neg, Plus, Not,                                    // unary
    Add, Sub, Mul, Div, Pow,                           // + - * / ^
    ElemAdd, ElemSub, ElemMul, ElemDiv, ElemPow,       // .+ .- .* ./ .^
    Lt, Le, Gt, Ge, Eq, Ne,                            // < <= > >= == <>
    And, Or,
};
// clang-format on

struct Expr {
    ExprKind kind = ExprKind::Integer;
    Span span;
    double real = 0;           ///< Real
    std::int64_t integer = 0;  ///< Integer
    bool boolean = false;      ///< Boolean
    std::string string;        ///< String (escapes already decoded)
    std::string literal_text;  ///< Real/Integer: the digits as written (for exact printing)
    ComponentRef ref;          ///< Ref; Call and Function: the function name
    Op op = Op::Add;           ///< Unary, Binary
    std::vector<ExprPtr> args;
    std::vector<NamedArg> named;                ///< Call, Function
    std::vector<ForIndex> iterators;            ///< Comprehension, reduction Call
    std::vector<std::vector<ExprPtr>> rows;     ///< Matrix
};

// ---------------------------------------------------------------------------------------------
// Modifications (A.2.5)

struct ModArg;

/// `(args) = binding` or `= binding` or `:= binding` (the latter only where allowed).
struct Modification {
    std::vector<ModArg> args;  ///< class-modification
    bool has_args = false;     ///< `()` written, even if empty
    ExprPtr binding;           ///< may be null
    bool binding_is_break = false;  ///< `= break` (Modelica 3.4 selective model extension)
    bool binding_is_assign = false;  ///< written `:= binding` rather than `= binding`
    Span span;
};

struct ModArg {
    enum class Kind {
        Modify,       ///< [each] [final] a.b.c(mod) = e "desc"
        Redeclare,    ///< redeclare [each] [final] element
        Replaceable,  ///< [each] [final] replaceable element  (element-replaceable in a mod)
        Break,        ///< `break name` or `break connect(a, b)` (inheritance-modification)
    };
    Kind kind = Kind::Modify;
    bool each = false;
    bool final = false;
    std::vector<Name> path;  ///< Modify: the dotted name being modified
    ModificationPtr mod;     ///< Modify: may be null (`a.b` alone is legal only in annotations)
    std::string description;
    ElementPtr element;      ///< Redeclare/Replaceable: a component clause or short class definition
    std::vector<ExprPtr> break_connect;  ///< Break of a connect: its two references
    Span span;
};

// ---------------------------------------------------------------------------------------------
// Equations and statements (A.2.6)

// clang-format off
enum class EquationKind {
    Equal,    // lhs = rhs
    Connect,  // connect(lhs, rhs): both Ref exprs
    For,      // for iterators loop body end for
    If,       // branches: condition (null for else) and body
    When,     // branches: condition (no else) and body; elsewhen are further branches
    Call,     // lhs is a Call expression: assert, terminate, reinit, or any function call
};
// clang-format on

struct Equation;
struct EquationBranch {
    ExprPtr condition;  ///< null for the `else` branch
    std::vector<Equation> body;
};
struct Equation {
    EquationKind kind = EquationKind::Equal;
    Span span;
    ExprPtr lhs, rhs;
    std::vector<ForIndex> iterators;
    std::vector<Equation> body;             ///< For
    std::vector<EquationBranch> branches;   ///< If, When
    std::string description;
    ModificationPtr annotation;
};

// clang-format off
enum class StatementKind {
    Assign,  // lhs := rhs; lhs a Ref, or a Tuple `(a, , b) := f(x)`
    Call,    // lhs is a Call expression (f(x); assert(...); reinit(...); terminate(...))
    If, For, While, When,
    Break, Return,
};
// clang-format on

struct Statement;
struct StatementBranch {
    ExprPtr condition;  ///< null for the `else` branch
    std::vector<Statement> body;
};
struct Statement {
    StatementKind kind = StatementKind::Assign;
    Span span;
    ExprPtr lhs, rhs;
    std::vector<ForIndex> iterators;         ///< For
    ExprPtr condition;                       ///< While
    std::vector<Statement> body;             ///< For, While
    std::vector<StatementBranch> branches;   ///< If, When
    std::string description;
    ModificationPtr annotation;
};

struct EquationSection {
    bool initial = false;
    std::vector<Equation> equations;
    Span span;
};
struct AlgorithmSection {
    bool initial = false;
    std::vector<Statement> statements;
    Span span;
};

// ---------------------------------------------------------------------------------------------
// Elements (A.2.2-A.2.4)

enum class Variability { Continuous, Discrete, Parameter, Constant };
enum class Causality { None, Input, Output };
enum class ConnectorKind { None, Flow, Stream };
enum class Visibility { Public, Protected };

/// type-prefix: flow/stream, discrete/parameter/constant, input/output.
struct TypePrefix {
    ConnectorKind connector = ConnectorKind::None;
    Variability variability = Variability::Continuous;
    Causality causality = Causality::None;
};

/// `constrainedby Name(mod) "description"` after a replaceable element.
struct ConstrainingClause {
    TypeName type;
    ModificationPtr mod;  ///< may be null
    std::string description;
    Span span;
};

enum class ImportKind {
    Qualified,  ///< import A.B.C;       (C is visible)
    Renaming,   ///< import D = A.B.C;   (D is visible)
    Single,     ///< import A.B.{C, D};  (C and D are visible)
    Wildcard,   ///< import A.B.*;       (every public element of A.B)
};

enum class ElementKind { Component, Class, Extends, Import };

/// One element of a class. A component clause declaring several names (`Real x, y;`) becomes one
/// Element per name; they share the type name and the prefixes.
struct Element {
    ElementKind kind = ElementKind::Component;
    Span span;
    Visibility visibility = Visibility::Public;
    // element prefixes
    bool redeclare = false;
    bool final = false;
    bool inner = false;
    bool outer = false;
    bool replaceable = false;
    std::optional<ConstrainingClause> constrainedby;

    // Component
    TypePrefix prefix;
    TypeName type;                     ///< the component's class
    std::vector<ExprPtr> type_dims;    ///< `Real[3] x`: dimensions written on the type
    Name name;                         ///< Component, Class (the class's name)
    std::vector<ExprPtr> dims;         ///< `Real x[3]`; `:` is an Expr of kind Colon
    ModificationPtr mod;               ///< may be null
    ExprPtr condition;                 ///< `if cond` of a conditional component; may be null
    std::string description;
    ModificationPtr annotation;        ///< may be null

    // Class (local class definition)
    ClassDefPtr class_def;

    // Extends: `type` is the base class, `mod` its modification, `annotation` its annotation.

    // Import: `type` is the imported path; `name` the alias (Renaming); `import_names` (Single).
    ImportKind import_kind = ImportKind::Qualified;
    std::vector<Name> import_names;
};

// ---------------------------------------------------------------------------------------------
// Classes (A.2.2)

// clang-format off
enum class Restriction {
    Class, Model, Record, OperatorRecord, Block, Connector, ExpandableConnector,
    Type, Package, Function, OperatorFunction, Operator,
};
// clang-format on

/// The keyword of a restriction as written: `model`, `expandable connector`, ...
constexpr const char* restriction_keyword(Restriction r) {
    switch (r) {
    case Restriction::Class: return "class";
    case Restriction::Model: return "model";
    case Restriction::Record: return "record";
    case Restriction::OperatorRecord: return "operator record";
    case Restriction::Block: return "block";
    case Restriction::Connector: return "connector";
    case Restriction::ExpandableConnector: return "expandable connector";
    case Restriction::Type: return "type";
    case Restriction::Package: return "package";
    case Restriction::Function: return "function";
    case Restriction::OperatorFunction: return "operator function";
    case Restriction::Operator: return "operator";
    }
    return "class";
}

struct EnumLiteral {
    Name name;
    std::string description;
    ModificationPtr annotation;
};

struct ClassDef {
    enum class Form {
        Long,         ///< class A ... end A;
        Short,        ///< class A = [prefix] B[dims](mod) "desc";
        Enumeration,  ///< type E = enumeration(a, b, c) / enumeration(:)
        ExtendsLong,  ///< class extends A(mod) ... end A;   (redeclare-extends)
        Der,          ///< function df = der(f, x, y);  (unsupported)
    };
    Form form = Form::Long;
    Restriction restriction = Restriction::Class;
    Name name;
    Span span;  ///< the whole definition
    bool partial = false;
    bool encapsulated = false;
    bool pure = false;    ///< `pure function`
    bool impure = false;  ///< `impure function`
    std::string description;
    ModificationPtr annotation;  ///< the class annotation (merged if written several times)

    // Long and ExtendsLong
    std::vector<ElementPtr> elements;  ///< in source order, with their visibility
    std::vector<EquationSection> equations;
    std::vector<AlgorithmSection> algorithms;
    bool has_external = false;  ///< `external ...` clause (unsupported); span in external_span
    Span external_span;
    Span end_name_span;  ///< the name after `end`

    // Short: `= prefix base[dims](mod)`; ExtendsLong: base is the class being extended, `mod`
    // its modification.
    TypePrefix short_prefix;
    TypeName base;
    std::vector<ExprPtr> short_dims;
    ModificationPtr mod;

    // Enumeration
    std::vector<EnumLiteral> literals;
    bool enum_colon = false;  ///< enumeration(:)
};

/// A whole file: `within A.B;` and its top-level classes.
struct StoredDefinition {
    std::uint32_t file = 0;
    bool has_within = false;
    std::vector<Name> within;  ///< empty with has_within: `within;` (top level)
    std::vector<ClassDefPtr> classes;
    std::vector<bool> class_final;  ///< `final class ...` at top level, parallel to classes
};

}  // namespace lbrm::ast
