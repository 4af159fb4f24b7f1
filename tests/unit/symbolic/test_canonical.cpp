// The canonical form preserves values: random expressions are built twice, once through the
// Dag's constructors and once as plain double arithmetic at fixed points, and must agree. And
// algebraic identities hold by construction on random subexpressions.
#include "lang/symbolic/dag.hpp"
#include "lang/symbolic/evaluate.hpp"
#include "lang/symbolic/print.hpp"
#include "random_expression.hpp"

#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

using namespace lbrm::symbolic;

namespace {

constexpr int kPoints = 4;
using Values = std::array<double, kPoints>;

struct Built {
    NodeId node;
    Values value;  // at each point
};

// Builds an expression through the Dag and, alongside, its value by direct arithmetic.
class Twin {
public:
    Twin(Dag& d, std::uint64_t seed) : d_(d), rng_(seed) {
        for (int p = 0; p < kPoints; ++p)
            for (int s = 0; s < 3; ++s) at_[s][p] = uniform(-2, 2);
    }

    Built make(int depth) {
        if (depth == 0 || pick(5) == 0) return leaf();
        const Built a = make(depth - 1);
        const Built b = make(depth - 1);
        switch (pick(14)) {
        case 0: return binary(d_.add(a.node, b.node), a, b, [](double x, double y) { return x + y; });
        case 1: return binary(d_.sub(a.node, b.node), a, b, [](double x, double y) { return x - y; });
        case 2: case 3:
            return binary(d_.mul(a.node, b.node), a, b, [](double x, double y) { return x * y; });
        case 4: return binary(d_.div(a.node, b.node), a, b, [](double x, double y) { return x / y; });
        case 5: {
            const double k = static_cast<double>(pick(7)) - 3;
            return unary(d_.pow(a.node, d_.constant(k)), a, [k](double x) { return std::pow(x, k); });
        }
        case 6: return unary(d_.neg(a.node), a, [](double x) { return -x; });
        case 7:  // sin of a huge argument depends on its last bits: not comparable
            return unary(d_.fn(Fn::Sin, a.node), a,
                         [](double x) { return std::fabs(x) > 1e4 ? std::nan("") : std::sin(x); });
        case 8: return unary(d_.fn(Fn::Exp, a.node), a, [](double x) { return std::exp(x); });
        case 9: {  // n-ary: a + b + a*b - a
            const NodeId terms[4] = {a.node, b.node, d_.mul(a.node, b.node), d_.neg(a.node)};
            return binary(d_.add(terms), a, b, [](double x, double y) { return x + y + x * y - x; });
        }
        case 10: {  // n-ary product with repeats: a * b * a / b
            const NodeId factors[4] = {a.node, b.node, a.node, d_.pow(b.node, d_.constant(-1))};
            return binary(d_.mul(factors), a, b, [](double x, double y) { return x * y * x / y; });
        }
        case 11:
            return binary(d_.pow(d_.mul(a.node, b.node), d_.constant(2)), a, b,
                          [](double x, double y) { return (x * y) * (x * y); });
        case 12:
            return binary(d_.fn(Fn::Atan2, a.node, b.node), a, b,
                          // the Dag has one zero, +0 (x - x is 0, not -0)
                          [](double x, double y) { return std::atan2(x == 0 ? 0.0 : x, y); });
        default:
            return binary(d_.if_then_else(d_.compare(Cmp::Lt, a.node, b.node), a.node, b.node), a,
                          b, [](double x, double y) { return x < y ? x : y; });
        }
    }

    const std::array<Values, 3>& points() const { return at_; }

private:
    Built leaf() {
        if (pick(3) == 0) {
            const double c = static_cast<double>(pick(9)) - 4;
            Values v;
            v.fill(c);
            return {d_.constant(c), v};
        }
        const auto s = static_cast<std::int32_t>(pick(3));
        return {d_.symbol(s), at_[static_cast<std::size_t>(s)]};
    }
    template <class F>
    Built unary(NodeId n, const Built& a, F f) {
        Built r{n, {}};
        for (int p = 0; p < kPoints; ++p) r.value[p] = poison(f(a.value[p]));
        if (getenv("TWIN_DEBUG")) check_step(r, a, a);
        return r;
    }
    template <class F>
    Built binary(NodeId n, const Built& a, const Built& b, F f) {
        Built r{n, {}};
        for (int p = 0; p < kPoints; ++p) {
            const bool bad = std::isnan(a.value[p]) || std::isnan(b.value[p]);
            r.value[p] = bad ? std::nan("") : poison(f(a.value[p], b.value[p]));
        }
        if (getenv("TWIN_DEBUG")) check_step(r, a, b);
        return r;
    }
    // With TWIN_DEBUG=1 in the environment, every construction step is compared, to report the
    // first operation that disagrees (the root check above only says which expression).
    void check_step(const Built& r, const Built& a, const Built& b) {
        for (int p = 0; p < kPoints; ++p) {
            const std::array<double, 3> symbols{at_[0][p], at_[1][p], at_[2][p]};
            EvalPoint at;
            at.symbols = symbols;
            const double got = evaluate(d_, r.node, at);
            if (std::isfinite(r.value[p]) && std::fabs(r.value[p]) < 1e6 &&
                !(std::fabs(got - r.value[p]) <= 1e-7 * std::max(1.0, std::fabs(r.value[p])))) {
                std::printf("MISMATCH %g vs %g\n a=%s (%g)\n b=%s (%g)\n r=%s\n", got, r.value[p],
                            to_string(d_, a.node, {}).c_str(), a.value[p],
                            to_string(d_, b.node, {}).c_str(), b.value[p],
                            to_string(d_, r.node, {}).c_str());
                return;
            }
        }
    }
    // A non-finite intermediate (0/0, or 1/0 whose sign depends on a signed zero the Dag does
    // not keep) poisons everything above it, even an if that would not select it: the Dag may
    // legitimately cancel it (x*y*x/y is x^2), so such samples are not comparable.
    static double poison(double v) { return std::isfinite(v) ? v : std::nan(""); }
    std::uint32_t pick(std::uint32_t n) { return static_cast<std::uint32_t>(rng_() % n); }
    double uniform(double lo, double hi) {
        return lo + (hi - lo) * (static_cast<double>(rng_() >> 11) * 0x1.0p-53);
    }

    Dag& d_;
    std::mt19937_64 rng_;
    std::array<Values, 3> at_{};
};

}  // namespace

TEST_CASE("canonical construction preserves values on random expressions") {
    Dag d;
    Twin twin(d, 4242);
    int checked = 0, skipped = 0;
    for (int k = 0; k < 4000; ++k) {
        const Built e = twin.make(5);
        for (int p = 0; p < kPoints; ++p) {
            const std::array<double, 3> symbols{twin.points()[0][p], twin.points()[1][p],
                                                twin.points()[2][p]};
            EvalPoint at;
            at.symbols = symbols;
            const double got = evaluate(d, e.node, at);
            const double want = e.value[p];
            // Values near a pole or of huge size lose digits differently in the two orders.
            if (!std::isfinite(want) || std::fabs(want) > 1e6) {
                ++skipped;
                continue;
            }
            ++checked;
            if (!(std::fabs(got - want) <= 1e-7 * std::max(1.0, std::fabs(want))))
                FAIL_CHECK("expression " << k << " point " << p << ": " << got << " vs " << want
                                         << "\n  " << to_string(d, e.node, {}));
        }
    }
    MESSAGE("checked " << checked << ", skipped " << skipped);
    CHECK(checked > 10000);
}

// Do all constants of e have few bits (multiples of 1/64 up to 64)? Then products and sums
// of them are exact and identities must hold to the bit; other constants (1/3, exp(1)) round
// differently in different orders, a floating-point fact, not a canonical-form failure.
bool exact_constants(const Dag& d, NodeId e) {
    std::vector<NodeId> stack{e};
    while (!stack.empty()) {
        const NodeId id = stack.back();
        stack.pop_back();
        if (auto v = d.constant_value(id)) {
            if (std::fabs(*v) > 64 || *v * 64 != std::floor(*v * 64)) return false;
        }
        // 1/0 kept unfolded: inf * 0 has no algebra to check
        if (d.node(id).kind == Kind::Pow && d.constant_value(d.children(id)[0]) == 0.0)
            return false;
        for (NodeId c : d.children(id)) stack.push_back(c);
    }
    return true;
}

TEST_CASE("identities hold by construction on random subexpressions") {
    Dag d;
    lbrm::symbolic::test::RandomExpression gen(d, 5);
    const lbrm::symbolic::PrintNames names;
    int exact = 0;
    for (int k = 0; k < 3000; ++k) {
        const NodeId a = gen.make(3), b = gen.make(3), c = gen.make(2);
        INFO("a = " << to_string(d, a, names));
        INFO("b = " << to_string(d, b, names));
        // Exact whatever the constants.
        CHECK(d.sub(a, a) == d.zero());
        CHECK(d.add(a, b) == d.add(b, a));
        CHECK(d.mul(a, b) == d.mul(b, a));
        CHECK(d.add(d.add(a, b), c) == d.add(a, d.add(b, c)));
        CHECK(d.neg(d.neg(a)) == a);
        if (!exact_constants(d, a) || !exact_constants(d, b) || !exact_constants(d, c)) continue;
        ++exact;
        CHECK(d.mul(d.mul(a, b), c) == d.mul(a, d.mul(b, c)));
        CHECK(d.add(d.mul(d.constant(2), a), d.mul(d.constant(3), a)) ==
              d.mul(d.constant(5), a));
        CHECK(d.sub(d.add(a, b), b) == a);
        if (!d.is_constant(a)) {
            CHECK(d.div(a, a) == d.one());
            CHECK(d.mul(a, d.pow(a, d.constant(2))) == d.pow(a, d.constant(3)));
            CHECK(d.div(d.mul(a, b), a) == b);
        }
    }
    MESSAGE("exact-constant cases " << exact);
    CHECK(exact > 1000);
}
