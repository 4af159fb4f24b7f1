// A seeded random expression generator over the DAG's operators, and the fake user functions
// the generated calls use, with their derivatives and numeric implementations. Shared by the
// differentiation, printing and solving tests.
#pragma once

#include "lang/symbolic/dag.hpp"
#include "lang/symbolic/differentiate.hpp"
#include "lang/symbolic/evaluate.hpp"

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace lbrm::symbolic::test {

// Symbols: 0..3 continuous (der(s) = s + 4), 8 discrete (constant between events).
inline constexpr int kContinuous = 4;
inline constexpr std::int32_t kDiscrete = 8;
inline constexpr std::int32_t kSymbols = 9;

// User functions (indices into a pretend FlatModel::functions):
//   0: f(a, b) = a * sin(b)                       derivative 1: (a, b, da, db)
//   2: g(v[2]) = ({v1*v2, v1+v2}, 7)              derivative 3: (v, dv) -> {..}; output 1 has none
//   4: h(x, n: Integer) = n * x^2                 derivative 5: (x, n, dx)
//   6: k(x) = x, with no derivative
struct FakeFunctions : DerivativeRules {
    FunctionDerivative f_der{1, {2, 3}, {0}};
    FunctionDerivative g_der{3, {1}, {0, -1}};
    FunctionDerivative h_der{5, {2, -1}, {0}};

    std::optional<std::int32_t> time_derivative(std::int32_t s) override {
        if (s < kContinuous) return s + kContinuous;
        return std::nullopt;
    }
    const FunctionDerivative* function_derivative(std::int32_t f, std::string& why) override {
        switch (f) {
        case 0: return &f_der;
        case 2: return &g_der;
        case 4: return &h_der;
        default: why = "function `k` has no derivative"; return nullptr;
        }
    }
    bool is_discrete(std::int32_t s) const override { return s == kDiscrete; }

    static std::vector<double> call(std::int32_t f, std::span<const double> a) {
        switch (f) {
        case 0: return {a[0] * std::sin(a[1])};
        case 1: return {a[2] * std::sin(a[1]) + a[0] * std::cos(a[1]) * a[3]};
        case 2: return {a[0] * a[1], a[0] + a[1], 7};
        case 3: return {a[2] * a[1] + a[0] * a[3], a[2] + a[3]};
        case 4: return {a[1] * a[0] * a[0]};
        case 5: return {2 * a[1] * a[0] * a[2]};
        case 6: return {a[0]};
        default: return {};
        }
    }
    static std::int64_t output_offset(std::int32_t f, std::int32_t output) {
        return f == 2 && output == 1 ? 2 : output;
    }
};

inline EvalPoint point(std::span<const double> values, double t) {
    EvalPoint at;
    at.symbols = values;
    at.time = t;
    at.call = &FakeFunctions::call;
    at.output_offset = &FakeFunctions::output_offset;
    return at;
}

/// Random expressions of bounded depth. Domains are guarded about half of the time (log of
/// abs(e) + 0.1) so that many samples are finite; the rest are left raw and the tests skip
/// points where anything is not finite.
class RandomExpression {
public:
    explicit RandomExpression(Dag& dag, std::uint64_t seed) : d_(dag), rng_(seed) {}

    NodeId make(int depth) {
        if (depth <= 0 || pick(6) == 0) return leaf();
        const NodeId a = make(depth - 1);
        switch (pick(34)) {
        case 0: case 1: case 2: return d_.add(a, make(depth - 1));
        case 3: case 4: return d_.sub(a, make(depth - 1));
        case 5: case 6: case 7: return d_.mul(a, make(depth - 1));
        case 8: return d_.div(a, d_.add(d_.constant(2), d_.fn(Fn::Sin, make(depth - 1))));
        case 9: return d_.div(a, make(depth - 1));
        case 10: return d_.pow(a, d_.constant(static_cast<double>(pick(6)) - 2));
        case 11:  // variable exponent on a positive base
            return d_.pow(d_.add(d_.pow(a, d_.constant(2)), d_.constant(0.5)),
                          d_.mul(d_.constant(0.5), d_.fn(Fn::Sin, make(depth - 1))));
        case 12: return d_.fn(Fn::Sin, a);
        case 13: return d_.fn(Fn::Cos, a);
        case 14: return d_.fn(Fn::Exp, d_.fn(Fn::Sin, a));
        case 15: return d_.fn(Fn::Log, guard(a));
        case 16: return d_.fn(Fn::Sqrt, guard(a));
        case 17: return d_.fn(Fn::Atan2, a, make(depth - 1));
        case 18: return d_.fn(Fn::Tanh, a);
        case 19: return d_.fn(Fn::Abs, a);
        case 20: return d_.fn(Fn::Min, a, make(depth - 1));
        case 21: return d_.fn(Fn::Max, a, make(depth - 1));
        case 22: {
            const Cmp c = static_cast<Cmp>(pick(4));  // <, <=, >, >=
            const NodeId cond = d_.compare(c, a, make(depth - 1));
            return d_.if_then_else(cond, make(depth - 1), make(depth - 1));
        }
        case 23: return d_.fn(Fn::Atan, a);
        case 24: return d_.fn(Fn::Asin, d_.mul(d_.constant(0.5), d_.fn(Fn::Sin, a)));
        case 25: return d_.fn(Fn::Acos, d_.mul(d_.constant(0.5), d_.fn(Fn::Cos, a)));
        case 26: return d_.fn(Fn::Sinh, d_.fn(Fn::Sin, a));
        case 27: return d_.fn(Fn::Cosh, d_.fn(Fn::Cos, a));
        case 28: return d_.fn(Fn::Tan, d_.mul(d_.constant(0.5), d_.fn(Fn::Sin, a)));
        case 29: return d_.fn(Fn::NoEvent, a);
        case 30: return d_.fn(Fn::Homotopy, a, make(depth - 1));
        case 31: {
            const NodeId args[3] = {a, make(depth - 1), make(depth - 1)};
            return d_.fn(Fn::SemiLinear, args);
        }
        case 32: return d_.fn(Fn::Log10, guard(a));
        default: return user_call(a, make(depth - 1));
        }
    }

    std::uint32_t pick(std::uint32_t n) { return static_cast<std::uint32_t>(rng_() % n); }
    double uniform(double lo, double hi) {
        return lo + (hi - lo) * (static_cast<double>(rng_() >> 11) * 0x1.0p-53);
    }

private:
    NodeId leaf() {
        switch (pick(10)) {
        case 0: case 1: return d_.constant(std::round(uniform(-3, 3) * 4) / 4);
        case 2: return d_.time();
        case 3: return d_.event(EventOp::Pre, std::vector<NodeId>{d_.symbol(kDiscrete)});
        case 4: return d_.symbol(kDiscrete);
        default: return d_.symbol(static_cast<std::int32_t>(pick(kContinuous)));
        }
    }
    NodeId guard(NodeId a) {
        if (pick(2) == 0) return a;
        return d_.add(d_.fn(Fn::Abs, a), d_.constant(0.1));
    }
    NodeId user_call(NodeId a, NodeId b) {
        switch (pick(3)) {
        case 0: {
            const NodeId args[2] = {a, b};
            return d_.call(0, 0, 0, args);
        }
        case 1: {
            const NodeId elements[2] = {a, b};
            const std::int64_t dims[1] = {2};
            const NodeId v = d_.array(dims, elements);
            const std::int32_t output = static_cast<std::int32_t>(pick(2));
            const std::int32_t element = output == 0 ? static_cast<std::int32_t>(pick(2)) : 0;
            return d_.call(2, output, element, std::span<const NodeId>(&v, 1));
        }
        default: {
            const NodeId args[2] = {a, d_.constant(static_cast<double>(pick(3)) + 1)};
            return d_.call(4, 0, 0, args);
        }
        }
    }

    Dag& d_;
    std::mt19937_64 rng_;
};

}  // namespace lbrm::symbolic::test
