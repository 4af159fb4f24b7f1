// The parser's working state: a stack of partial results that grammar rules push and pop.
//
// The grammar (grammar.hpp) only recognizes text. Building the AST happens in the parser's
// PEGTL control (parser.cpp): every rule that stands for an AST piece (a "node rule", see
// builders.hpp) records the height of the value stack when it starts; when it succeeds, its
// builder turns the values its sub-rules pushed into one new value; when any rule fails, the
// stack is cut back to the height it had at the rule's start. That makes PEG backtracking safe
// without a parse tree: a failed alternative leaves nothing behind.
//
// Errors are thrown as `SyntaxError` (from `must<>` rules, the lexer and the limit guards) and
// caught by the recovery points of the grammar, which record them in `Diagnostics` and skip to a
// synchronization token.
#pragma once

#include "lang/syntax/ast.hpp"
#include "lang/syntax/diagnostics.hpp"
#include "lang/syntax/parser.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

namespace lbrm::syntax::detail {

/// A keyword or punctuation whose presence matters to a builder.
// clang-format off
enum class Kw {
    Each, Final, Redeclare, Inner, Outer, Replaceable, Partial, Encapsulated, Pure, Impure,
    Flow, Stream, Discrete, Parameter, Constant, Input, Output, Initial, Expandable, Operator,
    Class, Model, Record, Block, Connector, Type, Package, Function,
    Global,     // leading `.` of a global name
    Comma,      // `,` inside an output expression list (positions may be empty)
    Colon,      // `:` (enumeration(:), subscripts)
    Break,      // `break`
    Assign,     // `:=`
    Equal,      // `=`
    Else,       // `else` branch marker
    Public, Protected, Wildcard,
};
// clang-format on

struct Flag {
    Kw kw;
    Span span;
};
struct OpTok {
    ast::Op op;
    Span span;
};
struct StrTok {
    std::string text;
    Span span;
};
struct Subscripts {
    std::vector<ast::ExprPtr> list;
    Span span;
};
struct Row {
    std::vector<ast::ExprPtr> list;
    Span span;
};
struct Args {
    std::vector<ast::ExprPtr> args;
    std::vector<ast::NamedArg> named;
    std::vector<ast::ForIndex> iterators;
    Span span;
};
struct ForIndices {
    std::vector<ast::ForIndex> list;
};
struct Description {
    std::string text;
    ast::ModificationPtr annotation;
};
struct Annotation {
    ast::ModificationPtr mod;
};
struct ClassMod {
    std::vector<ast::ModArg> args;
    Span span;
};
struct Declaration {
    ast::Name name;
    std::vector<ast::ExprPtr> dims;
    ast::ModificationPtr mod;
    ast::ExprPtr condition;
    Description description;
    Span span;
};
using MutElement = std::shared_ptr<ast::Element>;
struct Elements {
    std::vector<MutElement> list;
};
struct ClassPrefixes {
    ast::Restriction restriction = ast::Restriction::Class;
    bool partial = false;
    bool pure = false;
    bool impure = false;
    Span span;
};
struct ClassDefV {
    std::shared_ptr<ast::ClassDef> def;
};
struct EquationList {
    std::vector<ast::Equation> list;
};
struct StatementList {
    std::vector<ast::Statement> list;
};
struct External {
    Span span;
};
struct ImportNames {
    std::vector<ast::Name> names;
};
struct Within {
    std::vector<ast::Name> names;
};

using Value =
    std::variant<Flag, OpTok, StrTok, ast::ExprPtr, ast::Name, ast::ComponentRef, Subscripts, Row,
                 Args, ast::NamedArg, ast::ForIndex, ForIndices, Description, Annotation, ClassMod,
                 ast::ModificationPtr, ast::ModArg, Declaration, Elements, ClassPrefixes, ClassDefV,
                 ast::ConstrainingClause, ast::Equation, ast::Statement, EquationList,
                 StatementList, ast::EquationSection, ast::AlgorithmSection, ast::EnumLiteral,
                 External, ImportNames, Within>;

/// A syntax error on its way to the nearest recovery point.
struct SyntaxError {
    std::string code;
    Span span;
    std::string message;
    std::vector<DiagnosticNote> notes;
};

/// A class whose `end` has not been seen yet (for "missing `end X;`" and name checks).
struct OpenClass {
    std::string name;
    Span span;
};

struct ParseState {
    ParseState(const SourceManager &s, std::uint32_t f, Diagnostics &d, const ParseLimits &l)
        : sources(s), file(f), diags(d), limits(l), text(s.file(f).text()) {}

    const SourceManager &sources;
    std::uint32_t file;
    Diagnostics &diags;
    const ParseLimits &limits;
    const std::string &text;

    std::vector<Value> values;
    std::vector<OpenClass> open_classes;
    std::size_t depth = 0;      ///< current nesting depth (see grammar::nest)
    std::size_t expr_depth = 0; ///< current expression tree depth (nest and chain)

    // The whitespace rule records the run it skipped, so a node's span can end at its last token
    // rather than after the whitespace and comments that follow it.
    std::uint32_t ws_begin = 0;
    std::uint32_t ws_end = 0;

    // error bookkeeping (see report)
    bool reported_any = false;
    std::uint32_t last_error_at = 0;
    bool nesting_exceeded = false;
    /// where class_end closed a class without consuming an `end` (see implicit_class_end)
    std::uint32_t implicit_end_at = 0xFFFFFFFFu;

    Span span(std::uint32_t b, std::uint32_t e) const { return Span{file, b, e}; }
    /// The end of the last token before offset `at` (skipping the whitespace run that ends there).
    std::uint32_t token_end(std::uint32_t at) const { return at == ws_end ? ws_begin : at; }

    template <typename T> void push(T &&v) { values.emplace_back(std::forward<T>(v)); }
    /// Cuts the value stack back to `mark` (called on every rule failure: the check is inline).
    void truncate(std::size_t mark) {
        if (values.size() > mark) truncate_slow(mark);
    }
    void truncate_slow(std::size_t mark);

    /// Records an error (respecting the Diagnostics cap).
    void report(const SyntaxError &e);
};

/// Throws a SyntaxError (used by the lexer and the guards).
[[noreturn]] void fail(std::string code, Span span, std::string message);

} // namespace lbrm::syntax::detail
