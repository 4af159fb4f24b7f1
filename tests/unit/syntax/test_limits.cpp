// Limits (ParseLimits) at their boundaries, and input that is not text.
#include "parse_helpers.hpp"

#include "lang/syntax/input_check.hpp"

#include <doctest/doctest.h>

#include <chrono>
#include <iostream>

using lbrm::syntax::ParseLimits;
using lbrm::syntax::test::parse;
using lbrm::syntax::test::parse_expr;

namespace {

std::string parens(std::size_t depth) {
    return std::string(depth, '(') + "x" + std::string(depth, ')');
}

/// The codes of the diagnostics, space separated.
std::string codes_of(const lbrm::syntax::test::Parsed &p) {
    std::string s;
    for (const std::string &c : p.codes())
        s += (s.empty() ? "" : " ") + c;
    return s;
}

} // namespace

TEST_CASE("nesting depth: exactly the limit is accepted, one more is an error") {
    ParseLimits limits;
    limits.max_nesting = 50;
    auto at = parse_expr(parens(50), limits);
    CHECK(at->diags->error_count() == 0);
    CHECK(at->expr);
    auto over = parse_expr(parens(51), limits);
    CHECK(over->expr == nullptr);
    CHECK(codes_of(*over) == "P013");
    CHECK(over->rendered().find("max_nesting") != std::string::npos);
    // in a file, the class itself is one level
    auto in_class = parse("model M Real y = " + parens(49) + "; end M;", limits);
    CHECK(in_class->diags->error_count() == 0);
    auto over_class = parse("model M Real y = " + parens(50) + "; Real z = ; end M;", limits);
    CHECK(codes_of(*over_class) == "P013 P001");
}

TEST_CASE("nesting 100,000 deep is one error, not a stack overflow") {
    for (const char *open : {"(", "[", "{", "if c then "}) {
        std::string text = "model M Real y = ";
        for (int i = 0; i < 100000; ++i)
            text += open;
        text += "; end M;";
        auto p = parse(text);
        INFO(open);
        CHECK(codes_of(*p) == "P013");
    }
    std::string classes;
    for (int i = 0; i < 100000; ++i)
        classes += "model M" + std::to_string(i) + " ";
    auto p = parse(classes);
    REQUIRE(p->diags->error_count() >= 1);
    CHECK(p->codes().front() == "P013");
    auto e = parse_expr(std::string(100000, '('));
    CHECK(codes_of(*e) == "P013");
}

TEST_CASE("classes nested past the limit are skipped as a whole, with their ends") {
    ParseLimits limits;
    limits.max_nesting = 5;
    std::string text;
    for (int i = 0; i < 40; ++i)
        text += "model M" + std::to_string(i) + " type T" + std::to_string(i) + " = Real; ";
    for (int i = 39; i >= 0; --i)
        text += "end M" + std::to_string(i) + "; ";
    auto p = parse(text + "model N Real z = ; end N;", limits);
    CHECK(codes_of(*p) == "P013 P001"); // the limit, then the next class still parses
    REQUIRE(p->def.classes.size() == 2);
    CHECK(p->def.classes[0]->name.text == "M0");
    CHECK(p->def.classes[1]->name.text == "N");
}

TEST_CASE("the default nesting limit is reachable without exhausting the stack") {
    ParseLimits limits;
    std::string deep = "model M Real y = " + parens(limits.max_nesting - 1) + "; end M;";
    auto d = parse(deep, limits);
    INFO(d->rendered());
    CHECK(d->diags->error_count() == 0);
    std::string ifs = "model M Real y = ";
    for (std::size_t i = 0; i + 1 < limits.max_nesting; ++i)
        ifs += "if c then ";
    ifs += "1";
    for (std::size_t i = 0; i + 1 < limits.max_nesting; ++i)
        ifs += " else 2";
    CHECK(parse(ifs + "; end M;", limits)->diags->error_count() == 0);
}

TEST_CASE("expression depth: long operator chains are bounded") {
    ParseLimits limits;
    limits.max_expression_depth = 100;
    auto chain = [](int terms, const char *op) {
        std::string s = "x";
        for (int i = 1; i < terms; ++i)
            s += std::string(" ") + op + " x";
        return s;
    };
    CHECK(parse_expr(chain(101, "+"), limits)->diags->error_count() == 0); // 100 operators
    auto over = parse_expr(chain(102, "+"), limits);
    CHECK(codes_of(*over) == "P013");
    CHECK(over->rendered().find("max_expression_depth") != std::string::npos);
    CHECK(codes_of(*parse_expr(chain(102, "*"), limits)) == "P013");
    CHECK(codes_of(*parse_expr(chain(102, "and"), limits)) == "P013");
    CHECK(codes_of(*parse_expr(chain(102, "or"), limits)) == "P013");
    // brackets count too: 50 operators inside 50 calls
    std::string nested;
    for (int i = 0; i < 50; ++i)
        nested += "f(";
    nested += chain(51, "-");
    for (int i = 0; i < 50; ++i)
        nested += ")";
    CHECK(parse_expr(nested, limits)->diags->error_count() == 0);
    CHECK(codes_of(*parse_expr("f(" + nested + ")", limits)) == "P013");
    // the default limit: a 1,000,000-term sum is one error, and nothing deep is built
    std::string sum = "model M Real y = " + chain(1000000, "+") + "; end M;";
    CHECK(codes_of(*parse(sum)) == "P013");
}
