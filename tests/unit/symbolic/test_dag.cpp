// Canonical form and hash-consing of the expression DAG, collect_symbols, substitute.
#include "lang/symbolic/dag.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <vector>

using namespace lbrm::symbolic;

namespace {

struct Fixture {
    Dag d;
    NodeId x = d.symbol(0), y = d.symbol(1), z = d.symbol(2);
    NodeId c(double v) { return d.constant(v); }
};

}  // namespace

TEST_CASE("hash-consing: same structure gives the same id") {
    Fixture f;
    auto& d = f.d;
    CHECK(d.symbol(0) == f.x);
    CHECK(d.constant(2.5) == d.constant(2.5));
    CHECK(d.constant(-0.0) == d.zero());
    CHECK(d.constant(std::nan("")) == d.constant(std::numeric_limits<double>::quiet_NaN()));
    CHECK(d.time() == d.time());
    CHECK(d.fn(Fn::Sin, f.x) == d.fn(Fn::Sin, f.x));
    CHECK(d.fn(Fn::Sin, f.x) != d.fn(Fn::Cos, f.x));
    const NodeId a = d.mul(d.fn(Fn::Sin, f.x), d.add(f.y, f.c(1)));
    const std::size_t size = d.size();
    const NodeId b = d.mul(d.fn(Fn::Sin, f.x), d.add(f.y, f.c(1)));
    CHECK(a == b);
    CHECK(d.size() == size);  // nothing new
    const NodeId args[2] = {f.x, f.y};
    CHECK(d.call(3, 0, 0, args) == d.call(3, 0, 0, args));
    CHECK(d.call(3, 0, 0, args) != d.call(3, 1, 0, args));
    CHECK(d.call(3, 0, 0, args) != d.call(3, 0, 1, args));
    const std::int64_t dims2[1] = {2}, dims12[2] = {1, 2};
    CHECK(d.array(dims2, args) == d.array(dims2, args));
    CHECK(d.array(dims2, args) != d.array(dims12, args));
    CHECK(d.dims(d.array(dims12, args)).size() == 2);
}

TEST_CASE("sums: order independence, flattening, like terms, cancellation") {
    Fixture f;
    auto& d = f.d;
    CHECK(d.add(f.x, f.y) == d.add(f.y, f.x));
    CHECK(d.add(d.add(f.x, f.y), f.z) == d.add(f.x, d.add(f.y, f.z)));
    CHECK(d.node(d.add(d.add(f.x, f.y), f.z)).count == 3);
    CHECK(d.sub(f.x, f.x) == d.zero());
    CHECK(d.add(d.mul(f.c(2), f.x), d.mul(f.c(3), f.x)) == d.mul(f.c(5), f.x));
    CHECK(d.add(f.x, f.x) == d.mul(f.c(2), f.x));
    CHECK(d.add(f.c(2), f.c(3)) == f.c(5));
    CHECK(d.add(f.x, d.zero()) == f.x);
    CHECK(d.add(std::span<const NodeId>{}) == d.zero());
    // A constant term is the first child.
    const NodeId s = d.add(f.x, f.c(4));
    CHECK(d.children(s)[0] == f.c(4));
    // Products as like terms: 2*x*y - x*y*2 = 0, x*y + y*x = 2*x*y.
    const NodeId xy = d.mul(f.x, f.y);
    CHECK(d.sub(d.mul(f.c(2), xy), d.mul(xy, f.c(2))) == d.zero());
    CHECK(d.add(xy, d.mul(f.y, f.x)) == d.mul(f.c(2), xy));
    // A sum minus itself cancels term by term (c * sum distributes).
    const NodeId sum = d.add(f.x, d.fn(Fn::Sin, f.y));
    CHECK(d.sub(sum, sum) == d.zero());
    CHECK(d.neg(d.neg(sum)) == sum);
}

TEST_CASE("products: coefficients, merged powers, x/x") {
    Fixture f;
    auto& d = f.d;
    CHECK(d.mul(f.x, f.y) == d.mul(f.y, f.x));
    CHECK(d.mul(f.x, d.pow(f.x, f.c(2))) == d.pow(f.x, f.c(3)));
    CHECK(d.mul(f.x, f.x) == d.pow(f.x, f.c(2)));
    CHECK(d.div(f.x, f.x) == d.one());
    CHECK(d.div(d.mul(f.x, f.y), d.mul(f.y, f.x)) == d.one());
    CHECK(d.div(d.pow(f.x, f.c(3)), f.x) == d.pow(f.x, f.c(2)));
    CHECK(d.mul(f.c(0), f.x) == d.zero());
    CHECK(d.mul(f.c(1), f.x) == f.x);
    CHECK(d.mul(f.c(2), f.c(3)) == f.c(6));
    CHECK(d.div(f.x, f.c(4)) == d.mul(f.c(0.25), f.x));
    const NodeId p = d.mul(f.c(3), d.mul(f.y, f.x));
    CHECK(d.node(p).kind == Kind::Mul);
    CHECK(d.children(p)[0] == f.c(3));
    CHECK(d.node(p).count == 3);
    // (x*y)^2 distributes for an integer exponent; (x*y)^0.5 does not.
    CHECK(d.pow(d.mul(f.x, f.y), f.c(2)) == d.mul(d.pow(f.x, f.c(2)), d.pow(f.y, f.c(2))));
    const NodeId r = d.pow(d.mul(f.x, f.y), f.c(0.5));
    CHECK(d.node(r).kind == Kind::Pow);
    CHECK(d.mul(r, r) == d.mul(f.x, f.y));
}

TEST_CASE("powers") {
    Fixture f;
    auto& d = f.d;
    CHECK(d.pow(f.x, d.zero()) == d.one());
    CHECK(d.pow(f.x, d.one()) == f.x);
    CHECK(d.pow(f.c(2), f.c(10)) == f.c(1024));
    CHECK(d.pow(d.pow(f.x, f.y), f.c(2)) == d.pow(f.x, d.mul(f.c(2), f.y)));
    CHECK(d.pow(d.pow(f.x, f.c(3)), f.c(2)) == d.pow(f.x, f.c(6)));
    CHECK(d.pow(d.one(), f.y) == d.one());
    // (x^2)^0.5 is |x|, not x: not merged.
    CHECK(d.pow(d.pow(f.x, f.c(2)), f.c(0.5)) != f.x);
}

TEST_CASE("folding never raises: non-finite results keep the node") {
    Fixture f;
    auto& d = f.d;
    const NodeId log0 = d.fn(Fn::Log, d.zero());
    CHECK(d.node(log0).kind == Kind::Fn);
    const NodeId inv0 = d.div(d.one(), d.zero());
    CHECK_FALSE(d.is_constant(inv0));
    CHECK(d.node(inv0).kind == Kind::Pow);
    CHECK_FALSE(d.is_constant(d.fn(Fn::Sqrt, f.c(-1))));
    CHECK_FALSE(d.is_constant(d.fn(Fn::Asin, f.c(2))));
    CHECK_FALSE(d.is_constant(d.fn(Fn::Mod, f.c(1), d.zero())));
    CHECK_FALSE(d.is_constant(d.pow(f.c(-8), f.c(1.0 / 3))));
    CHECK_FALSE(d.is_constant(d.fn(Fn::Exp, f.c(1000))));
    CHECK_FALSE(d.is_constant(d.mul(f.c(1e300), f.c(1e300))));
    // Finite ones fold.
    CHECK(d.fn(Fn::Log, d.one()) == d.zero());
    CHECK(d.fn(Fn::Sqrt, f.c(9)) == f.c(3));
    CHECK(d.fn(Fn::Atan2, d.one(), d.one()) == f.c(std::atan2(1.0, 1.0)));
    CHECK(d.fn(Fn::Mod, f.c(-7), f.c(3)) == f.c(2));
    CHECK(d.fn(Fn::Rem, f.c(-7), f.c(3)) == f.c(-1));
    CHECK(d.fn(Fn::Div, f.c(-7), f.c(3)) == f.c(-2));
    CHECK(d.fn(Fn::Smooth, f.x, f.c(4)) == f.c(4));
}

TEST_CASE("conditions and logic fold") {
    Fixture f;
    auto& d = f.d;
    CHECK(d.if_then_else(d.one(), f.x, f.y) == f.x);
    CHECK(d.if_then_else(d.zero(), f.x, f.y) == f.y);
    const NodeId cond = d.compare(Cmp::Gt, f.x, f.y);
    CHECK(d.if_then_else(cond, f.z, f.z) == f.z);
    CHECK(d.node(d.if_then_else(cond, f.x, f.y)).kind == Kind::If);
    CHECK(d.compare(Cmp::Lt, f.c(1), f.c(2)) == d.one());
    CHECK(d.compare(Cmp::Ge, f.c(1), f.c(2)) == d.zero());
    CHECK(d.logical_not(d.logical_not(cond)) == cond);
    CHECK(d.logical_not(d.one()) == d.zero());
    const NodeId c2 = d.compare(Cmp::Lt, f.z, d.zero());
    const NodeId and_ops[3] = {cond, d.one(), c2};
    const NodeId and_rev[2] = {c2, cond};
    CHECK(d.logical_and(and_ops) == d.logical_and(and_rev));
    const NodeId with_false[2] = {cond, d.zero()};
    CHECK(d.logical_and(with_false) == d.zero());
    const NodeId with_true[2] = {cond, d.one()};
    CHECK(d.logical_or(with_true) == d.one());
    CHECK(d.logical_or(with_false) == cond);
    const NodeId twice[2] = {cond, cond};
    CHECK(d.logical_or(twice) == cond);
    const NodeId c5 = f.c(5);
    CHECK(d.event(EventOp::Pre, std::span(&c5, 1)) == c5);
    CHECK(d.event(EventOp::Change, std::span(&c5, 1)) == d.zero());
}

TEST_CASE("copies and moves keep interning working") {
    Fixture f;
    const NodeId s = f.d.add(f.x, f.d.fn(Fn::Cos, f.y));
    Dag moved = std::move(f.d);
    CHECK(moved.add(moved.symbol(0), moved.fn(Fn::Cos, moved.symbol(1))) == s);
    Dag copy = moved;
    CHECK(copy.add(copy.symbol(0), copy.fn(Fn::Cos, copy.symbol(1))) == s);
    CHECK(copy.size() == moved.size());
    Dag assigned;
    assigned = copy;
    CHECK(assigned.fn(Fn::Cos, assigned.symbol(1)) == copy.fn(Fn::Cos, copy.symbol(1)));
}

TEST_CASE("collect_symbols: distinct, first-seen order, pre(x) does not count") {
    Fixture f;
    auto& d = f.d;
    const NodeId pre_z = d.event(EventOp::Pre, std::span(&f.z, 1));
    const NodeId e = d.add(d.mul(f.y, d.fn(Fn::Sin, f.y)), d.add(pre_z, f.x));
    std::vector<std::int32_t> out;
    collect_symbols(d, e, out);
    CHECK(out.size() == 2);
    CHECK(std::count(out.begin(), out.end(), 0) == 1);
    CHECK(std::count(out.begin(), out.end(), 1) == 1);
    // First-seen order follows the children order of the canonical form.
    std::vector<std::int32_t> out2;
    collect_symbols(d, d.fn(Fn::Atan2, f.y, f.x), out2);
    CHECK(out2 == std::vector<std::int32_t>{1, 0});
}

TEST_CASE("substitute rebuilds canonically, shares, and maps pre") {
    Fixture f;
    auto& d = f.d;
    // x + y with y := -x is 0.
    const NodeId e = d.add(f.x, f.y);
    const NodeId minus_x = d.neg(f.x);
    CHECK(substitute(d, e, [&](std::int32_t s) { return s == 1 ? minus_x : kNoNode; }) ==
          d.zero());
    // Untouched expressions keep their id.
    const NodeId g = d.fn(Fn::Sin, d.mul(f.x, f.z));
    CHECK(substitute(d, g, [](std::int32_t) { return kNoNode; }) == g);
    // Shared subexpressions are rebuilt once: replace() sees each symbol once.
    NodeId shared = d.fn(Fn::Exp, f.x);
    NodeId chain = shared;
    for (int i = 0; i < 50; ++i) chain = d.add(d.mul(chain, shared), d.fn(Fn::Cos, chain));
    int calls = 0;
    const NodeId swapped = substitute(d, chain, [&](std::int32_t s) {
        ++calls;
        return s == 0 ? f.y : kNoNode;
    });
    CHECK(calls == 1);
    CHECK(swapped != chain);
    // pre(x) with x := 2*y becomes 2*pre(y).
    const NodeId pre_x = d.event(EventOp::Pre, std::span(&f.x, 1));
    const NodeId pre_y = d.event(EventOp::Pre, std::span(&f.y, 1));
    CHECK(substitute(d, d.add(pre_x, f.z),
                     [&](std::int32_t s) { return s == 0 ? d.mul(f.c(2), f.y) : kNoNode; }) ==
          d.add(d.mul(f.c(2), pre_y), f.z));
}

TEST_CASE("n-ary sums scale: 200,000 terms in one call, like terms merged") {
    Dag d;
    std::vector<NodeId> terms;
    for (int i = 0; i < 200000; ++i)
        terms.push_back(d.mul(d.constant(i % 7 + 1), d.symbol(i % 100000)));
    const NodeId s = d.add(terms);
    CHECK(d.node(s).count == 100000);
    std::vector<std::int32_t> symbols;
    collect_symbols(d, s, symbols);
    CHECK(symbols.size() == 100000);
    // Substitute every symbol by its negation: sum of the two is 0.
    const NodeId negated = substitute(d, s, [&](std::int32_t k) { return d.neg(d.symbol(k)); });
    CHECK(d.add(s, negated) == d.zero());
}
