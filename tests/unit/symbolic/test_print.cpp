// Printing: golden strings for the canonical forms, minimal parentheses.
#include "lang/symbolic/print.hpp"

#include <doctest/doctest.h>

#include <string>

using namespace lbrm::symbolic;

namespace {

struct Names {
    PrintNames names;
    Names() {
        names.symbol = [](std::int32_t s) { return std::string(1, static_cast<char>('x' + s)); };
        names.function = [](std::int32_t f) { return "F" + std::to_string(f); };
    }
};

}  // namespace

TEST_CASE("print: sums, products, powers with minimal parentheses") {
    Dag d;
    Names n;
    const NodeId x = d.symbol(0), y = d.symbol(1), z = d.symbol(2);
    auto show = [&](NodeId e) { return to_string(d, e, n.names); };
    const NodeId two = d.constant(2), three = d.constant(3);
    CHECK(show(d.add(x, y)) == "x + y");
    CHECK(show(d.sub(x, y)) == "x - y");
    CHECK(show(d.sub(y, x)) == "y - x");           // a positive term first
    CHECK(show(d.neg(x)) == "-x");
    CHECK(show(d.sub(d.neg(x), y)) == "-y - x");  // -y exists first (above): order by id
    CHECK(show(d.add(x, three)) == "x + 3");       // the constant last
    CHECK(show(d.sub(x, three)) == "x - 3");
    CHECK(show(d.mul(two, x)) == "2 * x");
    CHECK(show(d.sub(x, d.mul(two, y))) == "x - 2 * y");
    CHECK(show(d.mul(d.add(x, y), z)) == "z * (x + y)");
    CHECK(show(d.mul(two, d.add(x, y))) == "2 * x + 2 * y");  // distributed
    CHECK(show(d.div(x, y)) == "x / y");
    CHECK(show(d.div(d.one(), x)) == "1 / x");
    CHECK(show(d.div(x, d.mul(y, z))) == "x / (y * z)");
    CHECK(show(d.div(x, d.pow(y, two))) == "x / y^2");
    CHECK(show(d.div(d.neg(x), y)) == "-x / y");
    CHECK(show(d.div(x, d.add(y, z))) == "x / (y + z)");
    CHECK(show(d.div(x, d.constant(4))) == "0.25 * x");
    CHECK(show(d.pow(x, two)) == "x^2");
    CHECK(show(d.pow(x, d.constant(0.5))) == "x^0.5");
    CHECK(show(d.pow(d.add(x, y), two)) == "(x + y)^2");
    CHECK(show(d.pow(x, y)) == "x^y");
    CHECK(show(d.pow(x, d.add(y, z))) == "x^(y + z)");
    CHECK(show(d.pow(d.pow(x, y), z)) == "(x^y)^z");
    CHECK(show(d.pow(d.constant(-2), x)) == "(-2)^x");
    CHECK(show(d.pow(x, d.neg(y))) == "x^(-y)");
    CHECK(show(d.mul(x, d.neg(d.pow(y, two)))) == "-x * y^2");
    CHECK(show(d.constant(0.1)) == "0.1");
    CHECK(show(d.constant(-1.5)) == "-1.5");
    CHECK(show(d.constant(1e20)) == "1e+20");
    CHECK(show(d.sub(d.mul(x, y), d.div(z, x))) == "x * y - z / x");
}

TEST_CASE("print: functions, conditions, logic, events, calls, arrays") {
    Dag d;
    Names n;
    const NodeId x = d.symbol(0), y = d.symbol(1), z = d.symbol(2);
    auto show = [&](NodeId e) { return to_string(d, e, n.names); };
    CHECK(show(d.fn(Fn::Sqrt, d.add(x, y))) == "sqrt(x + y)");
    CHECK(show(d.fn(Fn::Atan2, y, x)) == "atan2(y, x)");
    CHECK(show(d.fn(Fn::NoEvent, d.fn(Fn::Abs, x))) == "noEvent(abs(x))");
    CHECK(show(d.time()) == "time");
    CHECK(show(d.mul(d.constant(3), d.time())) == "3 * time");
    const NodeId lt = d.compare(Cmp::Lt, x, y);
    CHECK(show(lt) == "x < y");
    CHECK(show(d.compare(Cmp::Ne, d.add(x, z), y)) == "x + z <> y");
    const NodeId cond = d.if_then_else(lt, x, y);
    CHECK(show(cond) == "if x < y then x else y");
    CHECK(show(d.add(cond, z)) == "z + (if x < y then x else y)");
    CHECK(show(d.mul(d.constant(2), cond)) == "2 * (if x < y then x else y)");
    CHECK(show(d.sub(z, cond)) == "z - (if x < y then x else y)");
    CHECK(show(d.if_then_else(lt, x, d.if_then_else(d.compare(Cmp::Gt, z, x), y, z))) ==
          "if x < y then x elseif z > x then y else z");
    const NodeId ge = d.compare(Cmp::Ge, z, d.zero());
    const NodeId both[2] = {lt, ge};
    CHECK(show(d.logical_and(both)) == "x < y and z >= 0");
    const NodeId either[2] = {d.logical_and(both), d.logical_not(ge)};
    CHECK(show(d.logical_or(either)) == "x < y and z >= 0 or not z >= 0");
    const NodeId any[2] = {lt, ge};
    const NodeId nested[2] = {d.logical_or(any), d.compare(Cmp::Eq, x, z)};
    CHECK(show(d.logical_and(nested)) == "(x < y or z >= 0) and x == z");
    CHECK(show(d.logical_not(d.logical_and(both))) == "not (x < y and z >= 0)");
    CHECK(show(d.event(EventOp::Pre, std::span(&x, 1))) == "pre(x)");
    CHECK(show(d.event(EventOp::Initial, {})) == "initial()");
    const NodeId args[2] = {x, d.add(y, d.one())};
    CHECK(show(d.call(4, 0, 0, args)) == "F4(x, y + 1)");
    CHECK(show(d.call(4, 0, 2, args)) == "F4(x, y + 1)[3]");
    CHECK(show(d.call(4, 1, 0, args)) == "F4(x, y + 1).out2");
    const NodeId four[4] = {x, y, z, d.one()};
    const std::int64_t dims22[2] = {2, 2}, dims4[1] = {4};
    CHECK(show(d.call(1, 0, 0, std::vector<NodeId>{d.array(dims22, four)})) ==
          "F1({{x, y}, {z, 1}})");
    CHECK(show(d.call(1, 0, 0, std::vector<NodeId>{d.array(dims4, four)})) ==
          "F1({x, y, z, 1})");
    n.names.output = [](std::int32_t, std::int32_t) { return std::string("tau"); };
    n.names.output_is_array = [](std::int32_t, std::int32_t) { return true; };
    CHECK(show(d.call(4, 1, 0, args)) == "F4(x, y + 1).tau[1]");
    PrintNames unnamed;
    CHECK(to_string(d, d.add(x, d.call(7, 0, 0, std::span(&y, 1))), unnamed) == "s0 + f7(s1)");
}

TEST_CASE("print: a 200,000-level chain prints in linear time") {
    Dag d;
    const NodeId x = d.symbol(0);
    NodeId e = x;
    for (int k = 0; k < 200000; ++k) e = d.fn(Fn::Sin, d.add(e, d.one()));
    const std::string s = to_string(d, e, {});
    CHECK(s.size() == 200000 * std::string("sin( + 1)").size() + 2);
    CHECK(s.starts_with("sin(sin(sin("));
    CHECK(s.find("sin(sin(s0 + 1) + 1) + 1)") != std::string::npos);
    CHECK(s.ends_with(") + 1) + 1)"));
}
