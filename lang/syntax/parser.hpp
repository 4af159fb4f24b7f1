// The parser: lbr text -> AST (syntax/ast.hpp), with a span on every node.
//
// A PEGTL grammar (grammar.hpp) following Modelica 3.6 appendix A. The parser recovers at
// statement, element and class boundaries, so one run reports several syntax errors [P...]. Input
// that cannot be text (invalid UTF-8, NUL bytes) and inputs past the limits below are diagnosed,
// never crash: nesting depth is counted explicitly so `((((...` 100,000 deep is an error, not a
// stack overflow.
#pragma once

#include "lang/syntax/ast.hpp"
#include "lang/syntax/diagnostics.hpp"

#include <cstddef>

namespace lbrm::syntax {

struct ParseLimits {
    std::size_t max_source_bytes = 64u << 20;  ///< 64 MiB
    std::size_t max_nesting = 200;             ///< parentheses, brackets, nested classes/branches
    /// Depth of an expression tree: each bracket, call, if-expression and each operator of a
    /// chain `a + b + c` (a left-leaning tree) counts one level. Bounds the recursion of every
    /// later walk over the tree, including its destruction.
    std::size_t max_expression_depth = 1000;
    std::size_t max_literal_bytes = 1u << 20;  ///< one string literal or number
    std::size_t max_identifier_bytes = 1024;
};

/// Parses one whole file. On errors the returned tree holds what could be recovered.
ast::StoredDefinition parse_file(const SourceManager& sources, std::uint32_t file,
                                 Diagnostics& diags, const ParseLimits& limits = {});

/// Parses a lone expression (REPL input, `--set x=...` on the command line); null on error.
ast::ExprPtr parse_expression(const SourceManager& sources, std::uint32_t file, Diagnostics& diags,
                              const ParseLimits& limits = {});

}  // namespace lbrm::syntax
