// Syntax diagnostics: every P code with its message and location, error recovery (several errors
// per file), input checks; and the grammar analysis (no rule can loop without consuming input).
#include "parse_helpers.hpp"

#include "lang/syntax/error_messages.hpp"
#include "lang/syntax/input_check.hpp"

#include <doctest/doctest.h>
#include <tao/pegtl/contrib/analyze.hpp>

#include <fstream>
#include <set>

using lbrm::syntax::ParseLimits;
using lbrm::syntax::test::parse;
using lbrm::syntax::test::parse_expr;

namespace {

std::string codes(const lbrm::syntax::test::Parsed &p) {
    std::string s;
    for (const std::string &c : p.codes())
        s += (s.empty() ? "" : " ") + c;
    return s;
}

/// The first diagnostic rendered on one line: "line:col: message [code]".
std::string first(const std::string &text, ParseLimits limits = {}) {
    auto p = parse(text, limits);
    if (p->diags->all().empty()) return "no error";
    const auto &d = p->diags->all().front();
    auto lc = p->sources.file(p->file).line_col(d.span.begin);
    return std::to_string(lc.line) + ":" + std::to_string(lc.column) + ": " + d.message + " [" +
           d.code + "]";
}

} // namespace

TEST_CASE("the grammar has no rule that can loop without consuming input") {
    CHECK(tao::pegtl::analyze<lbrm::syntax::grammar::stored_definition>(1) == 0);
    CHECK(tao::pegtl::analyze<lbrm::syntax::grammar::expression_input>(1) == 0);
}

TEST_CASE("messages of the P codes") {
    // P001: a rule's message and what was found
    CHECK(first("model M Real x end M;") ==
          "1:16: expected `;` after the declaration, found keyword `end` [P001]");
    CHECK(first("model M equation x = ; end M;") ==
          "1:22: expected an expression after `=`, found `;` [P001]");
    CHECK(first("model M equation x = 1 end M;") ==
          "1:24: expected `;` after the equation, found keyword `end` [P001]");
    CHECK(first("model M Real x = a ^ b ^ c; end M;") ==
          "1:24: `^` is not associative: write `(a^b)^c` or `a^(b^c)`, found `^` [P001]");
    // P002: missing end, with a note at the opening
    {
        auto p = parse("package P\n  model A\n    Real x;\nend P;\n");
        CHECK(codes(*p) == "P002");
        REQUIRE(p->diags->all().size() == 1);
        const auto &d = p->diags->all()[0];
        CHECK(d.message == "missing `end A;` for class `A`, found keyword `end`");
        REQUIRE(d.notes.size() == 1);
        CHECK(d.notes[0].message == "class `A` opened");
        CHECK(p->sources.file(p->file).line_col(d.notes[0].span.begin).line == 2);
        CHECK(p->rendered().find("note: class `A` opened at test.mo:2:9") != std::string::npos);
        // P's end still closes P
        REQUIRE(p->def.classes.size() == 1);
        CHECK(p->def.classes[0]->elements.size() == 1);
    }
    CHECK(first("model M\n  Real x;\n") ==
          "3:1: missing `end M;` for class `M`, found end of file [P002]");
    // P003: end name mismatch
    CHECK(first("model M\nend N;") == "2:5: `end N` does not match the name of class `M` [P003]");
    // P004, P005, P019: unterminated tokens point at their opening
    CHECK(first("model M\n  String s = \"abc;\nend M;\n") ==
          "2:14: unterminated string: `\"` without a closing `\"` [P004]");
    CHECK(first("model M /* comment\n Real x; end M;") ==
          "1:9: unterminated comment: `/*` without `*/` [P005]");
    CHECK(first("model M Real 'a b; end M;") ==
          "1:14: unterminated quoted identifier: `'` without a closing `'` [P019]");
    // P006: keyword as a name
    CHECK(first("model M Real end; end M;") ==
          "1:14: `end` is a reserved keyword and cannot be used as a name [P006]");
    CHECK(first("model model end model;") ==
          "1:7: `model` is a reserved keyword and cannot be used as a name [P006]");
    // P007: invalid character
    CHECK(first("model M Real x = 1 $ 2; end M;") ==
          "1:20: invalid character `$` in the source [P007]");
    // P014, P015, P016, P017, P018, P020, P021
    CHECK(
        first("model M String s = \"a\\qb\"; end M;") ==
        "1:22: invalid escape sequence `\\q` in a string; valid are \\' \\\" \\? \\\\ \\a \\b \\f "
        "\\n \\r \\t \\v [P014]");
    CHECK(first("model M Integer i = 9223372036854775808; end M;") ==
          "1:21: integer literal `9223372036854775808` is too large (the largest Integer is "
          "9223372036854775807); write `9223372036854775808.0` for a Real [P015]");
    CHECK(first("model M Real x = 1e+; end M;") ==
          "1:18: malformed number `1e+`: expected digits in the exponent [P016]");
    CHECK(first("model M Real x = 1e999; end M;") ==
          "1:18: real literal `1e999` is out of range [P016]");
    CHECK(first("model M Real x = f(a = 1, 2); end M;") ==
          "1:27: positional argument after the named argument `a`; positional arguments come "
          "first [P017]");
    CHECK(first("model M equation x + 1; end M;") ==
          "1:18: an equation needs `=` (only a function call may stand alone, e.g. `assert(...)`) "
          "[P018]");
    CHECK(first("model M Real x = .5; end M;") ==
          "1:18: a real literal needs a digit before the point: write `0.5`, not `.5` [P020]");
    CHECK(first("function f algorithm x = 1; end f;") ==
          "1:24: expected `:=` in an assignment, found `=` (`=` is for equations) [P021]");
}

TEST_CASE("messages of the limit and input codes") {
    ParseLimits limits;
    limits.max_identifier_bytes = 8;
    limits.max_literal_bytes = 10;
    limits.max_source_bytes = 100;
    CHECK(first("model M Real abcdefgh; end M;", limits) == "no error");
    CHECK(first("model M Real abcdefghi; end M;", limits) ==
          "1:14: identifier of 9 bytes is longer than the limit of 8 bytes (max_identifier_bytes) "
          "[P012]");
    CHECK(first("model M String s = \"0123456789\"; end M;", limits) == "no error");
    CHECK(first("model M String s = \"01234567890\"; end M;", limits) ==
          "1:20: string literal longer than the limit of 10 bytes (max_literal_bytes) [P011]");
    CHECK(first("model M Real x = 1234567890; end M;", limits) == "no error");
    CHECK(first("model M Real x = 12345678901; end M;", limits) ==
          "1:18: number literal longer than the limit of 10 bytes (max_literal_bytes) [P011]");
    CHECK(first("model M Real x = ((1)); end M;", ParseLimits{64u << 20, 3, 1u << 20, 1024}) ==
          "no error");
    CHECK(first("model M Real x = (((1))); end M;", ParseLimits{64u << 20, 3, 1u << 20, 1024}) ==
          "1:20: nesting deeper than the limit of 3 levels (max_nesting) [P013]");
    CHECK(first(std::string(100, ' '), limits) == "no error");
    CHECK(first(std::string(101, ' '), limits) ==
          "1:1: source file of 101 bytes is larger than the limit of 100 bytes "
          "(max_source_bytes) [P010]");
    CHECK(first(std::string("model M\0 end M;", 15)) ==
          "1:8: the file contains a NUL byte: it is a binary file, not source text [P009]");
    CHECK(first("model M \"caf\xC3\xA9\" Real x; end M;") == "no error");
    CHECK(first("model M\n  \"caf\xE9\" Real x; end M;") ==
          "2:7: invalid UTF-8: byte 0xE9 at offset 14 (source files must be UTF-8 encoded) [P008]");
}

TEST_CASE("UTF-8 validation follows RFC 3629") {
    using lbrm::syntax::first_invalid_utf8;
    CHECK(first_invalid_utf8("plain") == 5);
    CHECK(first_invalid_utf8("\xE2\x82\xAC \xF0\x9F\x98\x80") == 8); // euro sign, emoji
    CHECK(first_invalid_utf8("a\xC0\xAF") == 1);                     // overlong
    CHECK(first_invalid_utf8("ab\xED\xA0\x80") == 2);                // surrogate
    CHECK(first_invalid_utf8("\xF4\x90\x80\x80") == 0);              // above U+10FFFF
    CHECK(first_invalid_utf8("x\xE2\x82") == 1);                     // truncated
    CHECK(first_invalid_utf8("\x80") == 0);                          // lone continuation
}

TEST_CASE("a binary file gives one error") {
    std::string bin;
    for (int i = 0; i < 4096; ++i)
        bin += static_cast<char>((i * 7919) & 0xFF);
    auto p = parse(bin);
    CHECK(p->diags->error_count() == 1);
    CHECK((p->codes()[0] == "P008" || p->codes()[0] == "P009"));
}

TEST_CASE("recovery: independent errors are all reported") {
    auto p = parse(R"(model M
  Real x = ;
  Real y
  Real z;
  parameter Real k(min = ) = 1;
equation
  x = 1 +;
  y = 2;
  z = ;
end M;
model N
  Real q;
end N;
)");
    CHECK(codes(*p) == "P001 P001 P001 P001 P001");
    std::vector<std::uint32_t> lines;
    for (const auto &d : p->diags->all())
        lines.push_back(p->sources.file(p->file).line_col(d.span.begin).line);
    CHECK(lines == std::vector<std::uint32_t>{2, 4, 5, 7, 9});
    // `Real y` lacks its `;` at the end of the line: reported at the token found instead, with a
    // note at the end of line 3
    REQUIRE(p->diags->all().size() == 5);
    REQUIRE(p->diags->all()[1].notes.size() == 1);
    CHECK(p->diags->all()[1].notes[0].message == "the previous line ends without `;`");
    CHECK(p->sources.file(p->file).line_col(p->diags->all()[1].notes[0].span.begin).line == 3);
    REQUIRE(p->def.classes.size() == 2);
    // y is kept
    REQUIRE(p->def.classes[0]->elements.size() == 2);
    CHECK(p->def.classes[0]->elements[0]->name.text == "y");
    CHECK(p->def.classes[0]->equations.at(0).equations.size() == 1); // y = 2
    CHECK(p->def.classes[1]->elements.size() == 1);
}

TEST_CASE("recovery inside nested blocks keeps the structure") {
    auto p = parse(R"(model M
equation
  if a > then
    x = 1;
  else
    x = 2;
  end if;
  for i in 1:3 loop
    y[i] = ;
  end for;
  z = 3;
end M;
)");
    CHECK(codes(*p) == "P001 P001");
    const auto &eqs = p->def.classes.at(0)->equations.at(0).equations;
    REQUIRE(eqs.size() == 2);
    CHECK(eqs[0].kind == lbrm::ast::EquationKind::For);
    CHECK(eqs[1].kind == lbrm::ast::EquationKind::Equal);
}

TEST_CASE("recovery at the top level and stray ends") {
    auto p = parse("model A Real x; end A;\n+ garbage;\nmodel B Real y; end B;\n");
    CHECK(codes(*p) == "P001");
    CHECK(p->def.classes.size() == 2);
    auto q = parse("model M\nequation\n  x = 1;\n  end if;\n  y = 2;\nend M;\n");
    CHECK(codes(*q) == "P001");
    CHECK(q->diags->all().at(0).message == "`end if` without an open `if`");
    REQUIRE(q->def.classes.at(0)->equations.size() == 1);
    CHECK(q->def.classes.at(0)->equations[0].equations.size() == 2);
    auto r = parse("model M\nequation\n  else\n  y = 2;\nend M;\n");
    CHECK(codes(*r) == "P001");
}

TEST_CASE("the diagnostics cap holds") {
    std::string text = "model M\n";
    for (int i = 0; i < 500; ++i)
        text += "  Real x" + std::to_string(i) + " = ;\n";
    text += "end M;\n";
    lbrm::syntax::SourceManager sources;
    auto file = sources.add("t.mo", text);
    lbrm::syntax::Diagnostics diags(sources, 50);
    lbrm::syntax::parse_file(sources, file, diags);
    CHECK(diags.error_count() == 500);
    CHECK(diags.all().size() == 50);
}

TEST_CASE("every P code in the registry is exercised by this file") {
    std::ifstream reg(std::string(LBRM_SOURCE_DIR) + "/lang/syntax/diagnostic_codes.def");
    std::ifstream self(__FILE__);
    REQUIRE(reg);
    REQUIRE(self);
    std::string r((std::istreambuf_iterator<char>(reg)), {});
    std::string s((std::istreambuf_iterator<char>(self)), {});
    std::size_t n = 0;
    for (std::size_t at = r.find("DIAG(P"); at != std::string::npos;
         at = r.find("DIAG(P", at + 1)) {
        std::string c = r.substr(at + 5, 4);
        ++n;
        INFO(c);
        CHECK(s.find("[" + c + "]") != std::string::npos);
    }
    CHECK(n >= 21);
}
