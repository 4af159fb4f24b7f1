// Checks a source text must pass before the grammar sees it.
//
// The grammar works on bytes and would report a binary file or a file in another encoding as a
// cascade of syntax errors; these checks turn such input into one clear diagnostic instead:
// source size above ParseLimits::max_source_bytes [P010], NUL bytes (a binary file) [P009],
// invalid UTF-8 (RFC 3629: no overlong forms, no surrogates, nothing above U+10FFFF) [P008].
// A UTF-8 byte order mark is accepted and skipped.
#pragma once

#include "lang/syntax/diagnostics.hpp"
#include "lang/syntax/parser.hpp"

#include <cstdint>
#include <string>

namespace lbrm::syntax {

/// True when `text` may be parsed; `start` is set past a byte order mark.
bool check_input(const std::string &text, std::uint32_t file, Diagnostics &diags,
                 const ParseLimits &limits, std::uint32_t &start);

/// The offset of the first byte that is not part of valid UTF-8, or text.size().
std::size_t first_invalid_utf8(const std::string &text);

} // namespace lbrm::syntax
