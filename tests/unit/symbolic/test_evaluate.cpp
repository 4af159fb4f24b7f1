// Numeric evaluation: elementary functions with Modelica meaning, domain errors as NaN, events
// outside an event, pre values, user calls with several outputs, evaluate_all.
#include "lang/symbolic/evaluate.hpp"

#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <vector>

using namespace lbrm::symbolic;

TEST_CASE("evaluate: arithmetic, functions, conditions") {
    Dag d;
    const NodeId x = d.symbol(0), y = d.symbol(1);
    const std::array<double, 2> v{3, -2};
    EvalPoint at;
    at.symbols = v;
    at.time = 0.5;
    auto value = [&](NodeId e) { return evaluate(d, e, at); };
    CHECK(value(d.add(x, y)) == 1);
    CHECK(value(d.div(x, y)) == -1.5);
    CHECK(value(d.pow(x, d.constant(2))) == 9);
    CHECK(value(d.mul(d.time(), x)) == 1.5);
    CHECK(value(d.fn(Fn::Mod, x, y)) == doctest::Approx(-1));  // 3 - floor(-1.5)*(-2)
    CHECK(value(d.fn(Fn::Rem, x, y)) == doctest::Approx(1));   // 3 - trunc(-1.5)*(-2)
    CHECK(value(d.fn(Fn::Div, x, y)) == -1);
    CHECK(value(d.fn(Fn::Integer, y)) == -2);
    CHECK(value(d.fn(Fn::Sign, y)) == -1);
    CHECK(value(d.fn(Fn::Max, x, y)) == 3);
    CHECK(value(d.fn(Fn::Atan2, y, x)) == doctest::Approx(std::atan2(-2.0, 3.0)));
    const NodeId semi[3] = {y, d.constant(10), d.constant(100)};
    CHECK(value(d.fn(Fn::SemiLinear, semi)) == -200);
    CHECK(value(d.fn(Fn::Homotopy, x, y)) == 3);
    CHECK(value(d.if_then_else(d.compare(Cmp::Gt, x, y), x, y)) == 3);
    const NodeId ops[2] = {d.compare(Cmp::Gt, x, y), d.compare(Cmp::Lt, x, d.zero())};
    CHECK(value(d.logical_and(ops)) == 0);
    CHECK(value(d.logical_or(ops)) == 1);
    CHECK(value(d.logical_not(ops[1])) == 1);
    // Domain errors give NaN (or an infinity), never raise.
    CHECK(std::isnan(value(d.fn(Fn::Sqrt, y))));
    CHECK(std::isnan(value(d.fn(Fn::Log, y))));
    CHECK(std::isnan(value(d.fn(Fn::Asin, x))));
    CHECK(std::isnan(value(d.fn(Fn::Mod, x, d.zero()))));
    CHECK(std::isinf(value(d.div(x, d.zero()))));
    CHECK(std::isnan(value(d.symbol(7))));  // no value given
}

TEST_CASE("evaluate: events and pre") {
    Dag d;
    const NodeId x = d.symbol(0);
    const std::array<double, 1> now{2}, before{1};
    EvalPoint at;
    at.symbols = now;
    const NodeId pre_x = d.event(EventOp::Pre, std::span(&x, 1));
    CHECK(evaluate(d, pre_x, at) == 2);  // unset: the current value
    at.pre_symbols = before;
    CHECK(evaluate(d, pre_x, at) == 1);
    CHECK(evaluate(d, d.sub(x, pre_x), at) == 1);
    CHECK(evaluate(d, d.event(EventOp::Initial, {}), at) == 0);
    CHECK(evaluate(d, d.event(EventOp::Initial, {}), at, true) == 1);
    const NodeId b = d.compare(Cmp::Gt, x, d.zero());
    CHECK(evaluate(d, d.event(EventOp::Edge, std::span(&b, 1)), at) == 0);
    CHECK(evaluate(d, d.event(EventOp::Change, std::span(&x, 1)), at) == 0);
}

TEST_CASE("evaluate: user calls with array arguments and several outputs") {
    Dag d;
    const NodeId x = d.symbol(0), y = d.symbol(1);
    const std::array<double, 2> v{2, 5};
    int calls = 0;
    EvalPoint at;
    at.symbols = v;
    // F(a[2], s) = ({a1*s, a2*s}, a1 + a2): outputs concatenated, output 1 starts at 2.
    at.call = [&](std::int32_t f, std::span<const double> args) -> std::vector<double> {
        ++calls;
        REQUIRE(f == 0);
        REQUIRE(args.size() == 3);
        return {args[0] * args[2], args[1] * args[2], args[0] + args[1]};
    };
    at.output_offset = [](std::int32_t, std::int32_t output) -> std::int64_t {
        return output == 0 ? 0 : 2;
    };
    const NodeId elements[2] = {x, y};
    const std::int64_t dims[1] = {2};
    const NodeId args[2] = {d.array(dims, elements), d.constant(10)};
    const NodeId first = d.call(0, 0, 0, args), second = d.call(0, 0, 1, args),
                 sum = d.call(0, 1, 0, args);
    CHECK(evaluate(d, first, at) == 20);
    CHECK(evaluate(d, second, at) == 50);
    CHECK(evaluate(d, sum, at) == 7);
    // One evaluation shares a call between its outputs.
    calls = 0;
    const NodeId roots[3] = {first, second, d.add(sum, first)};
    std::array<double, 3> out{};
    evaluate_all(d, roots, at, out);
    CHECK(out == std::array<double, 3>{20, 50, 27});
    CHECK(calls == 1);
    // Without a call hook, calls are NaN.
    EvalPoint bare;
    bare.symbols = v;
    CHECK(std::isnan(evaluate(d, first, bare)));
}
