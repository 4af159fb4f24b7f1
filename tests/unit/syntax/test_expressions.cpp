// Expressions: precedence and associativity (Modelica 3.6 section 3.2), literals, spans.
#include "parse_helpers.hpp"

#include <doctest/doctest.h>

using lbrm::syntax::test::parse_expr;
using lbrm::syntax::test::show;

namespace {

std::string e(const std::string &text) {
    auto p = parse_expr(text);
    INFO(text << "\n" << p->rendered());
    CHECK(p->diags->error_count() == 0);
    return show(p->expr);
}

std::string error_code(const std::string &text) {
    auto p = parse_expr(text);
    INFO(text << "\n" << p->rendered());
    CHECK(p->expr == nullptr);
    return p->diags->all().empty() ? std::string("none") : p->diags->all().front().code;
}

} // namespace

TEST_CASE("precedence of arithmetic operators") {
    CHECK(e("a + b * c") == "(a + (b * c))");
    CHECK(e("a * b + c") == "((a * b) + c)");
    CHECK(e("a - b - c") == "((a - b) - c)");
    CHECK(e("a / b / c") == "((a / b) / c)");
    CHECK(e("a * b ^ c") == "(a * (b ^ c))");
    CHECK(e("a .* b .+ c ./ d .- e") == "(((a .* b) .+ (c ./ d)) .- e)");
    CHECK(e("a .^ 2") == "(a .^ 2)");
    CHECK(e("2 ^ (1 ^ 3)") == "(2 ^ (1 ^ 3))");
}

TEST_CASE("unary minus applies to the whole first term") {
    CHECK(e("-a * b") == "(-(a * b))");
    CHECK(e("-a ^ 2") == "(-(a ^ 2))");
    CHECK(e("-a + b") == "((-a) + b)");
    CHECK(e("+a") == "(+a)");
    CHECK(e("- a - b") == "((-a) - b)");
}

TEST_CASE("logical and relational operators") {
    CHECK(e("a < b and c >= d or not e") == "(((a < b) and (c >= d)) or (not e))");
    CHECK(e("a <> b") == "(a <> b)");
    CHECK(e("a == b + 1") == "(a == (b + 1))");
    CHECK(e("not a and b") == "((not a) and b)");
    CHECK(e("a or b or c") == "((a or b) or c)");
}

TEST_CASE("ranges, if-expressions, arrays and matrices") {
    CHECK(e("1:n") == "(1:n)");
    CHECK(e("1:2:n") == "(1:2:n)");
    CHECK(e("a + 1 : b * 2") == "((a + 1):(b * 2))");
    CHECK(e("if a then 1 elseif b then 2 else 3") == "(if a then 1 elseif b then 2 else 3)");
    CHECK(e("if a then if b then 1 else 2 else 3") == "(if a then (if b then 1 else 2) else 3)");
    CHECK(e("1 + (if a then 1 else 2)") == "(1 + (if a then 1 else 2))");
    CHECK(e("{1, 2, 3}") == "{1, 2, 3}");
    CHECK(e("{i * 2 for i in 1:n}") == "{(i * 2) for i in (1:n)}");
    CHECK(e("{a[i, j] for i in 1:2, j}") == "{a[i, j] for i in (1:2), j}");
    CHECK(e("[1, 2; 3, 4]") == "[1, 2; 3, 4]");
    CHECK(e("[a]") == "[a]");
    CHECK(e("{{1, 2}, {3, 4}}") == "{{1, 2}, {3, 4}}");
}

TEST_CASE("references, calls and subscripts") {
    CHECK(e("a.b[1].c") == "a.b[1].c");
    CHECK(e(".Modelica.Constants.pi") == ".Modelica.Constants.pi");
    CHECK(e("x[end]") == "x[end]");
    CHECK(e("x[:, 1]") == "x[:, 1]");
    CHECK(e("x[end - 1, 2:end]") == "x[(end - 1), (2:end)]");
    CHECK(e("f(x, y = 2, z = g(1))") == "f(x, y=2, z=g(1))");
    CHECK(e("f()") == "f()");
    CHECK(e("sum(x[i] for i in 1:n)") == "sum(x[i] for i in (1:n))");
    CHECK(e("der(x) + initial() + pure(f(1))") == "((der(x) + initial()) + pure(f(1)))");
    CHECK(e("f(function g(a = 1))") == "f(function g(a=1))");
    CHECK(e("f(x == 1)") == "f((x == 1))");
    CHECK(e("'quoted name' + 'a\\'b'") == "('quoted name' + 'a\\'b')");
}

TEST_CASE("literals") {
    auto p = parse_expr("1");
    REQUIRE(p->expr);
    CHECK(p->expr->kind == lbrm::ast::ExprKind::Integer);
    CHECK(p->expr->integer == 1);
    for (const char *real : {"1.0", "1e3", "1.", "2.5E-3", "1.e2"}) {
        auto q = parse_expr(real);
        REQUIRE(q->expr);
        CHECK(q->expr->kind == lbrm::ast::ExprKind::Real);
    }
    CHECK(parse_expr("2.5E-3")->expr->real == doctest::Approx(0.0025));
    auto s = parse_expr("\"a\\\"b\\\\c\\nd\\te\"");
    REQUIRE(s->expr);
    CHECK(s->expr->string == "a\"b\\c\nd\te");
    CHECK(e("true and false") == "(true and false)");
    CHECK(e("1.*x") == "(1 .* x)");
}

TEST_CASE("expression errors") {
    CHECK(error_code("a ^ b ^ c") == "P001");
    CHECK(error_code("a < b < c") == "P001");
    CHECK(error_code("a * -b") == "P001");
    CHECK(error_code(".5") == "P020");
    CHECK(error_code("1e") == "P016");
    CHECK(error_code("99999999999999999999") == "P015");
    CHECK(error_code("f(a = 1, 2)") == "P017");
    CHECK(error_code("\"abc") == "P004");
    CHECK(error_code("\"a\\qb\"") == "P014");
    CHECK(error_code("a $ b") == "P007");
    CHECK(error_code("()") == "P001");
    CHECK(error_code("if a then b") == "P001");
}

TEST_CASE("spans of expressions") {
    auto p = parse_expr("  a + b*c  ");
    REQUIRE(p->expr);
    CHECK(p->text(p->expr->span) == "a + b*c");
    CHECK(p->text(p->expr->args[1]->span) == "b*c");
    auto q = parse_expr("f(x, y = 1) /* c */");
    REQUIRE(q->expr);
    CHECK(q->text(q->expr->span) == "f(x, y = 1)");
    CHECK(q->text(q->expr->named[0].name.span) == "y");
    auto r = parse_expr("-x^2");
    REQUIRE(r->expr);
    CHECK(r->text(r->expr->span) == "-x^2");
    CHECK(r->text(r->expr->args[0]->span) == "x^2");
}
