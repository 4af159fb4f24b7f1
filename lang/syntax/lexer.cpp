// Scanners for the lexical units of Modelica 3.6 appendix A.1 (see lexer.hpp).
#include "lang/syntax/lexer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <limits>

namespace lbrm::syntax::detail {

namespace {

bool is_nondigit(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

// Modelica 3.6 section 2.3.3: the keywords, sorted for binary search.
// clang-format off
constexpr std::array<std::string_view, 59> keywords = {
    "algorithm", "and", "annotation", "block", "break", "class", "connect", "connector",
    "constant", "constrainedby", "der", "discrete", "each", "else", "elseif", "elsewhen",
    "encapsulated", "end", "enumeration", "equation", "expandable", "extends", "external",
    "false", "final", "flow", "for", "function", "if", "import", "impure", "in", "initial",
    "inner", "input", "loop", "model", "not", "operator", "or", "outer", "output", "package",
    "parameter", "partial", "protected", "public", "pure", "record", "redeclare", "replaceable",
    "return", "stream", "then", "true", "type", "when", "while", "within",
};
// clang-format on

std::uint32_t word_length(const std::string &text, std::uint32_t at) {
    std::uint32_t i = at;
    if (i >= text.size() || !is_nondigit(text[i])) return 0;
    while (i < text.size() && (is_nondigit(text[i]) || is_digit(text[i])))
        ++i;
    return i - at;
}

} // namespace

bool is_keyword(std::string_view word) {
    return std::binary_search(keywords.begin(), keywords.end(), word);
}

std::uint32_t scan_keyword(const std::string &text, std::uint32_t at) {
    std::uint32_t n = word_length(text, at);
    return n != 0 && is_keyword(std::string_view(text).substr(at, n)) ? n : 0;
}

// Whitespace is any of the ASCII layout characters; comments are those of section 2.2 (not
// nested: the first `*/` closes a `/*`).
std::uint32_t skip_whitespace(ParseState &st, std::uint32_t at) {
    const std::string &t = st.text;
    const auto n = static_cast<std::uint32_t>(t.size());
    std::uint32_t i = at;
    while (i < n) {
        char c = t[i];
        if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v') {
            ++i;
        } else if (c == '/' && i + 1 < n && t[i + 1] == '/') {
            while (i < n && t[i] != '\n' && t[i] != '\r')
                ++i;
        } else if (c == '/' && i + 1 < n && t[i + 1] == '*') {
            std::size_t close = t.find("*/", i + 2);
            if (close == std::string::npos)
                fail("P005", st.span(i, i + 2), "unterminated comment: `/*` without `*/`");
            i = static_cast<std::uint32_t>(close + 2);
        } else {
            break;
        }
    }
    return i;
}

// IDENT = NONDIGIT { DIGIT | NONDIGIT } | Q-IDENT
// Q-IDENT = "'" { Q-CHAR | S-ESCAPE } "'"
// The quotes are part of a Q-IDENT (`'x'` and `x` are different names), so the text is kept as
// written.
std::uint32_t scan_ident(ParseState &st, std::uint32_t at) {
    const std::string &t = st.text;
    const auto n = static_cast<std::uint32_t>(t.size());
    std::uint32_t len = 0;
    if (at < n && t[at] == '\'') {
        std::uint32_t i = at + 1;
        while (i < n && t[i] != '\'' && t[i] != '\n' && t[i] != '\r') {
            if (t[i] == '\\' && i + 1 < n) ++i;
            ++i;
        }
        if (i >= n || t[i] != '\'')
            fail("P019", st.span(at, at + 1),
                 "unterminated quoted identifier: `'` without a closing `'`");
        len = i + 1 - at;
    } else {
        len = word_length(t, at);
        if (len == 0) return 0;
        if (len <= 13 && is_keyword(std::string_view(t).substr(at, len))) return 0;
    }
    if (len > st.limits.max_identifier_bytes)
        fail("P012", st.span(at, at + len),
             fmt::format("identifier of {} bytes is longer than the limit of {} bytes "
                         "(max_identifier_bytes)",
                         len, st.limits.max_identifier_bytes));
    return len;
}

// STRING = '"' { S-CHAR | S-ESCAPE } '"'
// S-ESCAPE = "\'" | "\"" | "\?" | "\\" | "\a" | "\b" | "\f" | "\n" | "\r" | "\t" | "\v"
std::uint32_t scan_string(ParseState &st, std::uint32_t at, std::string &out) {
    const std::string &t = st.text;
    const auto n = static_cast<std::uint32_t>(t.size());
    if (at >= n || t[at] != '"') return 0;
    out.clear();
    std::uint32_t i = at + 1;
    while (true) {
        if (i >= n)
            fail("P004", st.span(at, at + 1), "unterminated string: `\"` without a closing `\"`");
        char c = t[i];
        if (c == '"') break;
        if (c == '\\') {
            if (i + 1 >= n)
                fail("P004", st.span(at, at + 1),
                     "unterminated string: `\"` without a closing `\"`");
            char e = t[i + 1];
            char d = 0;
            switch (e) {
            case '\'': d = '\''; break;
            case '"': d = '"'; break;
            case '?': d = '?'; break;
            case '\\': d = '\\'; break;
            case 'a': d = '\a'; break;
            case 'b': d = '\b'; break;
            case 'f': d = '\f'; break;
            case 'n': d = '\n'; break;
            case 'r': d = '\r'; break;
            case 't': d = '\t'; break;
            case 'v': d = '\v'; break;
            default: {
                std::string shown =
                    (static_cast<unsigned char>(e) < 0x20) ? std::string(" ") : std::string(1, e);
                fail("P014", st.span(i, i + 2),
                     fmt::format("invalid escape sequence `\\{}` in a string; valid are \\' \\\" "
                                 "\\? \\\\ \\a \\b \\f \\n \\r \\t \\v",
                                 shown));
            }
            }
            out += d;
            i += 2;
        } else {
            out += c;
            ++i;
        }
        if (out.size() > st.limits.max_literal_bytes)
            fail("P011", st.span(at, at + 1),
                 fmt::format("string literal longer than the limit of {} bytes (max_literal_bytes)",
                             st.limits.max_literal_bytes));
    }
    return i + 1 - at;
}

// UNSIGNED-NUMBER = UNSIGNED-INTEGER [ "." [ UNSIGNED-INTEGER ] ]
//                   [ ( "e" | "E" ) [ "+" | "-" ] UNSIGNED-INTEGER ]
// A literal without "." or exponent is an Integer literal, any other a Real literal.
std::uint32_t scan_number(ParseState &st, std::uint32_t at, ast::Expr &expr) {
    const std::string &t = st.text;
    const auto n = static_cast<std::uint32_t>(t.size());
    if (at >= n || !is_digit(t[at])) return 0;
    std::uint32_t i = at;
    bool real = false;
    while (i < n && is_digit(t[i]))
        ++i;
    if (i < n && t[i] == '.' &&
        !(i + 1 < n && (t[i + 1] == '*' || t[i + 1] == '/' || t[i + 1] == '^' || t[i + 1] == '+' ||
                        t[i + 1] == '-'))) {
        // `1.*x` reads as `1 .* x`, the element-wise operator, not as `1. * x`
        real = true;
        ++i;
        while (i < n && is_digit(t[i]))
            ++i;
    }
    if (i < n && (t[i] == 'e' || t[i] == 'E')) {
        std::uint32_t j = i + 1;
        if (j < n && (t[j] == '+' || t[j] == '-')) ++j;
        if (j >= n || !is_digit(t[j]))
            fail("P016", st.span(at, j),
                 fmt::format("malformed number `{}`: expected digits in the exponent",
                             t.substr(at, j - at)));
        real = true;
        i = j;
        while (i < n && is_digit(t[i]))
            ++i;
    }
    std::uint32_t len = i - at;
    if (len > st.limits.max_literal_bytes)
        fail("P011", st.span(at, at + 1),
             fmt::format("number literal longer than the limit of {} bytes (max_literal_bytes)",
                         st.limits.max_literal_bytes));
    const char *b = t.data() + at;
    const char *e = t.data() + i;
    expr.literal_text.assign(b, e);
    if (real) {
        expr.kind = ast::ExprKind::Real;
        auto r = std::from_chars(b, e, expr.real);
        if (r.ec == std::errc::result_out_of_range) {
            // underflow to zero is harmless; overflow is an error
            bool tiny = false;
            for (const char *p = b; p < e && *p != 'e' && *p != 'E'; ++p)
                if (*p >= '1' && *p <= '9') tiny = true;
            std::size_t epos = expr.literal_text.find_first_of("eE");
            if (tiny && epos != std::string::npos && epos + 1 < expr.literal_text.size() &&
                expr.literal_text[epos + 1] == '-') {
                expr.real = 0.0;
            } else {
                fail("P016", st.span(at, i),
                     fmt::format("real literal `{}` is out of range", expr.literal_text));
            }
        }
    } else {
        expr.kind = ast::ExprKind::Integer;
        auto r = std::from_chars(b, e, expr.integer);
        if (r.ec == std::errc::result_out_of_range)
            fail("P015", st.span(at, i),
                 fmt::format("integer literal `{}` is too large (the largest Integer is {}); "
                             "write `{}.0` for a Real",
                             expr.literal_text, std::numeric_limits<std::int64_t>::max(),
                             expr.literal_text));
    }
    return len;
}

std::string describe_token(const ParseState &st, std::uint32_t at) {
    const std::string &t = st.text;
    if (at >= t.size()) return "end of file";
    if (std::uint32_t k = scan_keyword(t, at)) return fmt::format("keyword `{}`", t.substr(at, k));
    if (std::uint32_t w = word_length(t, at)) {
        if (w > 40) return fmt::format("`{}...`", t.substr(at, 40));
        return fmt::format("`{}`", t.substr(at, w));
    }
    char c = t[at];
    if (c == '"') return "a string";
    if (c == '\'') return "a quoted identifier";
    if (is_digit(c)) {
        std::uint32_t i = at;
        while (i < t.size() && i - at < 40 && (is_digit(t[i]) || t[i] == '.'))
            ++i;
        return fmt::format("number `{}`", t.substr(at, i - at));
    }
    auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u >= 0x7f) return fmt::format("character U+{:04X}", u < 0x80 ? u : 0xFFFD);
    // two-character operators
    static constexpr std::array<std::string_view, 10> ops = {":=", "==", "<=", ">=", "<>",
                                                             ".+", ".-", ".*", "./", ".^"};
    for (std::string_view op : ops)
        if (t.compare(at, op.size(), op) == 0) return fmt::format("`{}`", op);
    return fmt::format("`{}`", c);
}

} // namespace lbrm::syntax::detail
