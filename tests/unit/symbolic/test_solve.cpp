// linear_form, solvability and solve_for: exact forms on small cases, and on random linear
// equations the solution substituted back makes the residual vanish numerically.
#include "lang/symbolic/solve.hpp"

#include "lang/symbolic/evaluate.hpp"
#include "random_expression.hpp"

#include <doctest/doctest.h>

#include <array>
#include <cmath>

using namespace lbrm::symbolic;
using namespace lbrm::symbolic::test;

TEST_CASE("linear_form of small expressions") {
    Dag d;
    const NodeId x = d.symbol(0), y = d.symbol(1), z = d.symbol(2);
    // 3x + y*x - z = (3 + y) x + (-z)
    const NodeId e = d.sub(d.add(d.mul(d.constant(3), x), d.mul(y, x)), z);
    auto lf = linear_form(d, e, 0);
    REQUIRE(lf);
    CHECK(lf->coefficient == d.add(d.constant(3), y));
    CHECK(lf->rest == d.neg(z));
    // (x + y) * z: products with one dependent factor
    lf = linear_form(d, d.mul(d.add(x, y), z), 0);
    REQUIRE(lf);
    CHECK(lf->coefficient == z);
    CHECK(lf->rest == d.mul(y, z));
    // free of x: coefficient 0
    lf = linear_form(d, d.fn(Fn::Sin, y), 0);
    REQUIRE(lf);
    CHECK(lf->coefficient == d.zero());
    CHECK(lf->rest == d.fn(Fn::Sin, y));
    // pre(x) is not x
    lf = linear_form(d, d.add(x, d.event(EventOp::Pre, std::span(&x, 1))), 0);
    REQUIRE(lf);
    CHECK(lf->coefficient == d.one());
    // if with a free condition
    const NodeId c = d.compare(Cmp::Gt, y, d.zero());
    lf = linear_form(d, d.if_then_else(c, d.mul(d.constant(2), x), z), 0);
    REQUIRE(lf);
    CHECK(lf->coefficient == d.if_then_else(c, d.constant(2), d.zero()));
    CHECK(lf->rest == d.if_then_else(c, d.zero(), z));
    // not linear
    CHECK_FALSE(linear_form(d, d.mul(x, x), 0));
    CHECK_FALSE(linear_form(d, d.mul(x, d.fn(Fn::Sin, x)), 0));
    CHECK_FALSE(linear_form(d, d.fn(Fn::Sin, x), 0));
    CHECK_FALSE(linear_form(d, d.div(y, x), 0));
    CHECK_FALSE(linear_form(d, d.if_then_else(d.compare(Cmp::Gt, x, d.zero()), y, z), 0));
    CHECK_FALSE(linear_form(d, d.call(0, 0, 0, std::span(&x, 1)), 0));
}

TEST_CASE("solvability classes") {
    Dag d;
    const NodeId x = d.symbol(0), y = d.symbol(1), p = d.symbol(5);
    auto unknown = [](std::int32_t s) { return s < 5; };  // 5.. are parameters
    CHECK(solvability(d, d.sub(x, y), 0, unknown) == Solvability::Constant);
    CHECK(solvability(d, d.sub(y, d.one()), 0, unknown) == Solvability::None);
    CHECK(solvability(d, d.sub(d.mul(y, x), d.one()), 0, unknown) == Solvability::Variable);
    CHECK(solvability(d, d.sub(d.mul(p, x), y), 0, unknown) == Solvability::Parameter);
    CHECK(solvability(d, d.sub(d.mul(d.time(), x), y), 0, unknown) == Solvability::Variable);
    CHECK(solvability(d, d.sub(d.fn(Fn::Exp, x), y), 0, unknown) == Solvability::Nonlinear);
    // x - x cancels in the canonical form: x does not occur
    CHECK(solvability(d, d.add(d.sub(x, x), y), 0, unknown) == Solvability::None);
}

TEST_CASE("solve_for: exact and degenerate cases") {
    Dag d;
    const NodeId x = d.symbol(0), y = d.symbol(1);
    // 2x - 4y = 0 -> x = 2y
    CHECK(solve_for(d, d.sub(d.mul(d.constant(2), x), d.mul(d.constant(4), y)), 0) ==
          d.mul(d.constant(2), y));
    // x*y - 1 = 0 -> x = 1/y
    CHECK(solve_for(d, d.sub(d.mul(x, y), d.one()), 0) == d.pow(y, d.constant(-1)));
    CHECK_FALSE(solve_for(d, d.sub(y, d.one()), 0));       // x absent
    CHECK_FALSE(solve_for(d, d.sub(d.mul(x, x), y), 0));  // nonlinear
}

TEST_CASE("solve_for on random linear equations: substituting back gives 0") {
    Dag d;
    RandomExpression gen(d, 99);
    int checked = 0;
    for (int k = 0; k < 1000; ++k) {
        // residual = a * (x0 + b) * c + e - x0 * f, with a, b, c, e, f free of x0
        auto free_of_x0 = [&] {
            return substitute(d, gen.make(3), [&](std::int32_t s) {
                return s == 0 ? d.symbol(1) : kNoNode;
            });
        };
        const NodeId x = d.symbol(0);
        const NodeId a = free_of_x0(), b = free_of_x0(), c = free_of_x0(), e = free_of_x0(),
                     f = free_of_x0();
        const NodeId factors[3] = {a, d.add(x, b), c};
        const NodeId residual = d.sub(d.add(d.mul(factors), e), d.mul(x, f));
        const auto solution = solve_for(d, residual, 0);
        const bool degenerate = d.sub(d.mul(a, c), f) == d.zero();
        REQUIRE(solution.has_value() != degenerate);
        if (!solution) continue;
        const NodeId back =
            substitute(d, residual, [&](std::int32_t s) { return s == 0 ? *solution : kNoNode; });
        std::array<double, kSymbols> v{};
        for (double& value : v) value = gen.uniform(-2, 2);
        const EvalPoint at = point(v, gen.uniform(-2, 2));
        const double coefficient = evaluate(d, d.sub(d.mul(a, c), f), at);
        const double r = evaluate(d, back, at);
        const double scale = std::fabs(evaluate(d, *solution, at)) + 1;
        if (!std::isfinite(r) || std::fabs(coefficient) < 1e-3 || scale > 1e6) continue;
        ++checked;
        CHECK(std::fabs(r) <= 1e-8 * scale * std::max(1.0, 1 / std::fabs(coefficient)) * 100);
    }
    MESSAGE("checked " << checked);
    CHECK(checked > 500);
}
