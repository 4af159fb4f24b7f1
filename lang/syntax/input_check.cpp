#include "lang/syntax/input_check.hpp"

#include <fmt/format.h>

namespace lbrm::syntax {

// RFC 3629 section 4 (UTF8-octets): the well-formed byte sequences.
std::size_t first_invalid_utf8(const std::string &text) {
    const auto *s = reinterpret_cast<const unsigned char *>(text.data());
    const std::size_t n = text.size();
    std::size_t i = 0;
    while (i < n) {
        unsigned char c = s[i];
        if (c < 0x80) {
            ++i;
            continue;
        }
        std::size_t len = 0;
        unsigned char lo = 0x80, hi = 0xBF; // range of the second byte
        if (c >= 0xC2 && c <= 0xDF) {
            len = 2;
        } else if (c >= 0xE0 && c <= 0xEF) {
            len = 3;
            if (c == 0xE0) lo = 0xA0; // no overlong forms
            if (c == 0xED) hi = 0x9F; // no surrogates
        } else if (c >= 0xF0 && c <= 0xF4) {
            len = 4;
            if (c == 0xF0) lo = 0x90;
            if (c == 0xF4) hi = 0x8F; // nothing above U+10FFFF
        } else {
            return i;
        }
        if (i + len > n) return i;
        if (s[i + 1] < lo || s[i + 1] > hi) return i;
        for (std::size_t k = 2; k < len; ++k)
            if (s[i + k] < 0x80 || s[i + k] > 0xBF) return i;
        i += len;
    }
    return n;
}

bool check_input(const std::string &text, std::uint32_t file, Diagnostics &diags,
                 const ParseLimits &limits, std::uint32_t &start) {
    start = 0;
    if (text.size() > limits.max_source_bytes || text.size() > 0xFFFFFFF0u) {
        diags.error("P010", Span{file, 0, 0},
                    fmt::format("source file of {} bytes is larger than the limit of {} bytes "
                                "(max_source_bytes)",
                                text.size(), limits.max_source_bytes));
        return false;
    }
    if (std::size_t nul = text.find('\0'); nul != std::string::npos) {
        auto at = static_cast<std::uint32_t>(nul);
        diags.error("P009", Span{file, at, at + 1},
                    "the file contains a NUL byte: it is a binary file, not source text");
        return false;
    }
    if (std::size_t bad = first_invalid_utf8(text); bad != text.size()) {
        auto at = static_cast<std::uint32_t>(bad);
        diags.error("P008", Span{file, at, at + 1},
                    fmt::format("invalid UTF-8: byte 0x{:02X} at offset {} (source files must be "
                                "UTF-8 encoded)",
                                static_cast<unsigned char>(text[bad]), bad));
        return false;
    }
    if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) start = 3;
    return true;
}

} // namespace lbrm::syntax
