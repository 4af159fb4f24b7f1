// The lexical layer of the grammar (Modelica 3.6 appendix A.1): whitespace and comments,
// identifiers, string literals and unsigned numbers.
//
// These are written as plain scanners over a byte range rather than as PEGTL combinators: they
// run once per token and dominate the parse time, they must enforce the literal limits before
// copying anything, and their errors must point at the opening quote or comment rather than at
// the end of the file. grammar.hpp wraps each of them in a PEGTL rule of the production's name
// (IDENT, STRING, UNSIGNED_NUMBER, ws), so the grammar still reads as the specification.
//
// Every scanner returns the number of bytes of its token (0: no such token here, the rule fails)
// and throws detail::SyntaxError for a token that starts correctly but is malformed.
#pragma once

#include "lang/syntax/parse_state.hpp"

#include <cstddef>
#include <string>
#include <string_view>

namespace lbrm::syntax::detail {

/// Skips whitespace and comments (`// ...` to the end of the line, `/* ... */`) from `at`;
/// returns the offset after them. An unterminated `/*` is an error [P005].
std::uint32_t skip_whitespace(ParseState &st, std::uint32_t at);

/// IDENT = NONDIGIT { DIGIT | NONDIGIT } | Q-IDENT. Keywords are not identifiers (returns 0).
/// Enforces max_identifier_bytes [P012]; an unterminated quoted identifier is an error [P019].
std::uint32_t scan_ident(ParseState &st, std::uint32_t at);

/// The length of the keyword at `at`, or 0 (used to say "found keyword `model`").
std::uint32_t scan_keyword(const std::string &text, std::uint32_t at);
bool is_keyword(std::string_view word);

/// STRING = '"' { S-CHAR | S-ESCAPE } '"', decoded into `out` [P004, P011, P014].
std::uint32_t scan_string(ParseState &st, std::uint32_t at, std::string &out);

/// UNSIGNED-NUMBER; pushes nothing, fills `expr` as an Integer or Real literal [P011, P015, P016].
std::uint32_t scan_number(ParseState &st, std::uint32_t at, ast::Expr &expr);

/// A short description of the token at `at` for "found ..." in messages.
std::string describe_token(const ParseState &st, std::uint32_t at);

} // namespace lbrm::syntax::detail
