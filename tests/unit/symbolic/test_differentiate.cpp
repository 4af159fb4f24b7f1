// Symbolic derivatives checked against central finite differences on thousands of random
// expressions, plus the rules that need exact answers (chain rule through calls, failures).
#include "lang/symbolic/differentiate.hpp"

#include "lang/symbolic/evaluate.hpp"
#include "lang/symbolic/print.hpp"
#include "random_expression.hpp"

#include <doctest/doctest.h>

#include <array>
#include <cmath>

using namespace lbrm::symbolic;
using namespace lbrm::symbolic::test;

namespace {

// Symbol values: 0..3 the continuous variables, 4..7 their derivatives, 8 the discrete one.
using Values = std::array<double, kSymbols>;

double eval_at(const Dag& d, NodeId e, const Values& v, double t) {
    return evaluate(d, e, point(v, t));
}

// Central difference with Richardson's check: the estimate at h and h/2 must agree, or the
// point is too close to a kink, a discontinuity or a singularity to judge (nullopt).
template <class F>
std::optional<double> central_difference(F f, double scale) {
    const double h = 1e-4 * scale;
    const double d1 = (f(h) - f(-h)) / (2 * h);
    const double d2 = (f(h / 2) - f(-h / 2)) / h;
    if (!std::isfinite(d1) || !std::isfinite(d2)) return std::nullopt;
    // Richardson extrapolation: error O(h^4) instead of O(h^2).
    const double d = (4 * d2 - d1) / 3;
    if (std::fabs(d1 - d2) > 1e-3 * std::max(1.0, std::fabs(d))) return std::nullopt;
    return d;
}

bool close(double a, double b) {
    return std::fabs(a - b) <= 1e-5 * std::max({1.0, std::fabs(a), std::fabs(b)});
}

struct Tally {
    int checked = 0, skipped = 0, failed_to_derive = 0;
};

}  // namespace

TEST_CASE("time derivatives agree with finite differences on random expressions") {
    Dag d;
    FakeFunctions rules;
    RandomExpression gen(d, 20261212);
    Tally tally;
    std::unordered_map<NodeId, NodeId> memo;  // shared across expressions, as index reduction does
    for (int k = 0; k < 3000; ++k) {
        const NodeId e = gen.make(5);
        const Derivative de = time_derivative(d, e, rules, &memo);
        if (!de) {
            ++tally.failed_to_derive;
            continue;
        }
        for (int p = 0; p < 3; ++p) {
            Values v{};
            for (int i = 0; i < kContinuous; ++i) {
                v[i] = gen.uniform(-2, 2);
                v[i + kContinuous] = gen.uniform(-2, 2);
            }
            v[kDiscrete] = gen.uniform(-2, 2);
            const double t = gen.uniform(-2, 2);
            const double symbolic = eval_at(d, de.node, v, t);
            // Along the trajectory x_i(t + h) = x_i + h * der(x_i).
            auto along = [&](double h) {
                Values w = v;
                for (int i = 0; i < kContinuous; ++i) w[i] += h * v[i + kContinuous];
                return eval_at(d, e, w, t + h);
            };
            const auto numeric = central_difference(along, 1.0);
            if (!numeric || !std::isfinite(symbolic) || std::fabs(*numeric) > 1e6) {
                ++tally.skipped;
                continue;
            }
            ++tally.checked;
            if (!close(symbolic, *numeric)) {
                FAIL_CHECK("expression " << k << ": d/dt symbolic " << symbolic << " vs numeric "
                                         << *numeric);
            }
        }
    }
    MESSAGE("time derivative: checked " << tally.checked << ", skipped " << tally.skipped);
    CHECK(tally.failed_to_derive == 0);
    CHECK(tally.checked > 6000);  // the test must not pass by skipping
}

TEST_CASE("partial derivatives agree with finite differences on random expressions") {
    Dag d;
    FakeFunctions rules;
    RandomExpression gen(d, 7);
    Tally tally;
    for (int k = 0; k < 3000; ++k) {
        const NodeId e = gen.make(5);
        const auto s = static_cast<std::int32_t>(gen.pick(kContinuous));
        const Derivative de = partial_derivative(d, e, s, rules);
        if (!de) {
            ++tally.failed_to_derive;
            continue;
        }
        for (int p = 0; p < 3; ++p) {
            Values v{};
            for (double& x : v) x = gen.uniform(-2, 2);
            const double t = gen.uniform(-2, 2);
            const double symbolic = eval_at(d, de.node, v, t);
            auto along = [&](double h) {
                Values w = v;
                w[static_cast<std::size_t>(s)] += h;
                return eval_at(d, e, w, t);
            };
            const auto numeric = central_difference(along, 1.0);
            if (!numeric || !std::isfinite(symbolic) || std::fabs(*numeric) > 1e6) {
                ++tally.skipped;
                continue;
            }
            ++tally.checked;
            if (!close(symbolic, *numeric)) {
                FAIL_CHECK("expression " << k << ": d/dx" << s << " symbolic " << symbolic
                                         << " vs numeric " << *numeric);
            }
        }
    }
    MESSAGE("partial derivative: checked " << tally.checked << ", skipped " << tally.skipped);
    CHECK(tally.failed_to_derive == 0);
    CHECK(tally.checked > 6000);
}

TEST_CASE("exact rules: polynomials, chain rule through calls, array arguments") {
    Dag d;
    FakeFunctions rules;
    const NodeId x = d.symbol(0), y = d.symbol(1);
    // d/dx (x^3 + 2xy) = 3x^2 + 2y
    const NodeId e = d.add(d.pow(x, d.constant(3)), d.mul(d.constant(2), d.mul(x, y)));
    CHECK(partial_derivative(d, e, 0, rules).node ==
          d.add(d.mul(d.constant(3), d.pow(x, d.constant(2))), d.mul(d.constant(2), y)));
    CHECK(partial_derivative(d, e, 5, rules).node == d.zero());
    // d/dt f(x, y) = f_der(x, y, der(x), der(y))
    const NodeId args[2] = {x, y};
    const NodeId f = d.call(0, 0, 0, args);
    const NodeId dargs[4] = {x, y, d.symbol(4), d.symbol(5)};
    CHECK(time_derivative(d, f, rules).node == d.call(1, 0, 0, dargs));
    // Partial: derivative inputs 1 and 0.
    const NodeId pargs[4] = {x, y, d.one(), d.zero()};
    CHECK(partial_derivative(d, f, 0, rules).node == d.call(1, 0, 0, pargs));
    // An array argument's derivative input is the array of element derivatives.
    const std::int64_t dims[1] = {2};
    const NodeId v = d.array(dims, args);
    const NodeId g1 = d.call(2, 0, 1, std::span(&v, 1));
    const NodeId dv_elements[2] = {d.symbol(4), d.symbol(5)};
    const NodeId garg[2] = {v, d.array(dims, dv_elements)};
    CHECK(time_derivative(d, g1, rules).node == d.call(3, 0, 1, garg));
    // Output without derivative, and an Integer input that gets none.
    CHECK(time_derivative(d, d.call(2, 1, 0, std::span(&v, 1)), rules).node == d.zero());
    const NodeId hargs[2] = {x, d.symbol(kDiscrete)};
    const NodeId hd[3] = {x, d.symbol(kDiscrete), d.symbol(4)};
    CHECK(time_derivative(d, d.call(4, 0, 0, hargs), rules).node == d.call(5, 0, 0, hd));
    // A call whose arguments do not vary has derivative 0 (no derivative function needed).
    const NodeId constant_args[2] = {d.constant(1), d.symbol(kDiscrete)};
    CHECK(time_derivative(d, d.call(0, 0, 0, constant_args), rules).node == d.zero());
    // abs is piecewise: sign(x) * der(x); sign, floor have derivative 0.
    CHECK(time_derivative(d, d.fn(Fn::Abs, x), rules).node ==
          d.mul(d.fn(Fn::Sign, x), d.symbol(4)));
    CHECK(time_derivative(d, d.fn(Fn::Floor, x), rules).node == d.zero());
    // time, pre of a discrete variable, smooth
    CHECK(time_derivative(d, d.mul(d.constant(3), d.time()), rules).node == d.constant(3));
    const NodeId q = d.symbol(kDiscrete);
    CHECK(time_derivative(d, d.event(EventOp::Pre, std::span(&q, 1)), rules).node == d.zero());
    CHECK(time_derivative(d, d.fn(Fn::Smooth, d.constant(0), x), rules).node == d.symbol(4));
}

TEST_CASE("differentiation failures are reported, not crashed on") {
    Dag d;
    FakeFunctions rules;
    const NodeId x = d.symbol(0);
    const Derivative b = time_derivative(d, d.compare(Cmp::Lt, x, d.one()), rules);
    CHECK_FALSE(b);
    CHECK(b.failure == "der of a Boolean expression");
    const Derivative p = time_derivative(d, d.event(EventOp::Pre, std::span(&x, 1)), rules);
    CHECK_FALSE(p);
    CHECK(p.failure.find("pre") != std::string::npos);
    const Derivative k = time_derivative(d, d.mul(x, d.call(6, 0, 0, std::span(&x, 1))), rules);
    CHECK_FALSE(k);
    CHECK(k.failure == "function `k` has no derivative");
    // The condition of an if is not differentiated: no failure.
    const NodeId e = d.if_then_else(d.compare(Cmp::Lt, x, d.one()), d.mul(x, x), d.zero());
    CHECK(time_derivative(d, e, rules));
}

TEST_CASE("a 200,000-node chain: built, differentiated, substituted, printed, evaluated") {
    Dag d;
    FakeFunctions rules;
    const NodeId x = d.symbol(0);
    // e_{k+1} = sin(e_k) + x * 1e-3: 200,000 levels deep.
    NodeId e = x;
    const NodeId small = d.mul(d.constant(1e-3), x);
    for (int k = 0; k < 200000; ++k) e = d.add(d.fn(Fn::Sin, e), small);
    const Derivative dt = time_derivative(d, e, rules);
    REQUIRE(dt);
    const Derivative dx = partial_derivative(d, e, 0, rules);
    REQUIRE(dx);
    const NodeId y = d.symbol(1);
    const NodeId swapped = substitute(d, e, [&](std::int32_t s) { return s == 0 ? y : kNoNode; });
    // Printed (the substituted chain; its derivative as a tree is quadratic in size, the DAG
    // shares cos(e_k) and e_k).
    const std::string text = to_string(d, swapped, {});
    CHECK(text.starts_with("0.001 * s1 + sin(0.001 * s1 + sin("));
    CHECK(text.find("s0") == std::string::npos);
    CHECK(text.size() > 200000 * std::string("sin() + 0.001 * s1").size());
    Values v{};
    v[0] = 0.3;
    v[1] = 0.3;
    v[4] = 2;
    const double value = eval_at(d, e, v, 0);
    CHECK(eval_at(d, swapped, v, 0) == doctest::Approx(value));
    CHECK(eval_at(d, dt.node, v, 0) == doctest::Approx(2 * eval_at(d, dx.node, v, 0)));
    // Forward recurrence for de/dx: d_{k+1} = cos(e_k) d_k + 1e-3.
    double ek = 0.3, dk = 1;
    for (int k = 0; k < 200000; ++k) {
        dk = std::cos(ek) * dk + 1e-3;
        ek = std::sin(ek) + 3e-4;
    }
    CHECK(ek == doctest::Approx(value));
    CHECK(eval_at(d, dx.node, v, 0) == doctest::Approx(dk));
}
