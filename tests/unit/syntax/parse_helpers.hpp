// Shared helpers of the syntax unit tests: parse a string, print an expression as a
// fully parenthesized string, collect the diagnostic codes.
#pragma once

#include "lang/syntax/parser.hpp"

#include <sstream>
#include <string>
#include <vector>

namespace lbrm::syntax::test {

struct Parsed {
    SourceManager sources;
    std::uint32_t file = 0;
    std::unique_ptr<Diagnostics> diags;
    ast::StoredDefinition def;
    ast::ExprPtr expr;

    std::vector<std::string> codes() const {
        std::vector<std::string> out;
        for (const Diagnostic &d : diags->all())
            out.push_back(d.code);
        return out;
    }
    std::string rendered() const {
        std::ostringstream os;
        diags->render(os);
        return os.str();
    }
    /// The source text a span covers.
    std::string text(Span s) const {
        return sources.file(file).text().substr(s.begin, s.end - s.begin);
    }
    const ast::ClassDef &cls(std::size_t i = 0) const { return *def.classes.at(i); }
};

inline std::unique_ptr<Parsed> parse(const std::string &text, ParseLimits limits = {}) {
    auto p = std::make_unique<Parsed>();
    p->file = p->sources.add("test.mo", text);
    p->diags = std::make_unique<Diagnostics>(p->sources, 100);
    p->def = parse_file(p->sources, p->file, *p->diags, limits);
    return p;
}

inline std::unique_ptr<Parsed> parse_expr(const std::string &text, ParseLimits limits = {}) {
    auto p = std::make_unique<Parsed>();
    p->file = p->sources.add("expr", text);
    p->diags = std::make_unique<Diagnostics>(p->sources, 100);
    p->expr = parse_expression(p->sources, p->file, *p->diags, limits);
    return p;
}

/// Fully parenthesized form of an expression, to check precedence: `(a + (b * c))`.
std::string show(const ast::ExprPtr &e);

} // namespace lbrm::syntax::test
