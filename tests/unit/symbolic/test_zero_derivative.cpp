// The chain rule through a call whose `derivative` annotation declares an input zeroDerivative
// (Modelica 12.7.1): the annotation holds only while that argument does not vary. With a
// constant argument the annotation's function is called; with a varying one the function's
// algorithm is differentiated instead, checked here against central finite differences of the
// original call run by the compile-time interpreter; when the algorithm cannot be
// differentiated, the derivative fails with the reason.
#include "lang/symbolic/differentiate.hpp"
#include "lang/symbolic/evaluate.hpp"
#include "lang/symbolic/function_derivative.hpp"

#include "lang/expr/evaluate.hpp"
#include "lang/flatten/flatten.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <sstream>
#include <string>

using namespace lbrm;
using namespace lbrm::symbolic;

namespace {

const char* const kModel = R"(
function f_der
  input Real x;
  input Real k;
  input Real dx;
  output Real dy;
algorithm
  dy := 2 * k * x * dx;
end f_der;
function f
  input Real x;
  input Real k;
  output Real y;
algorithm
  y := k * x ^ 2;
  annotation(derivative(zeroDerivative = k) = f_der);
end f;
function g_der
  input Real x;
  input Real v[2];
  input Real dx;
  output Real dy = 0;
algorithm
  for e in v loop
    dy := dy + e * dx;
  end for;
end g_der;
function g
  input Real x;
  input Real v[2];
  output Real y = 0;
algorithm
  for e in v loop
    y := y + e * x;
  end for;
  annotation(derivative(zeroDerivative = v) = g_der);
end g;
model M
  Real r = f(time, 2) + g(time, {1, 2});
end M;
)";

flat::FlatModel flatten_model() {
    syntax::SourceManager sources;
    syntax::Diagnostics diags(sources);
    library::Library lib(sources, diags);
    lib.add_embedded("test.lbr", kModel);
    auto m = flatten::flatten_class(lib, "M", diags);
    std::ostringstream out;
    diags.render(out);
    INFO(out.str());
    REQUIRE(m.has_value());
    return std::move(*m);
}

std::int32_t function_named(const flat::FlatModel& m, const std::string& name) {
    for (std::size_t i = 0; i < m.functions.size(); ++i)
        if (m.functions[i].name == name) return static_cast<std::int32_t>(i);
    return -1;
}

// Symbols: 0 = x, 1 = k (continuous, der(s) = s + 2), 4 = a discrete k.
constexpr std::int32_t kX = 0, kK = 1, kDiscreteK = 4;

/// Rules over a FunctionDeriver, overriding the zeroDerivative hooks as real rules must.
class Rules : public DerivativeRules {
public:
    explicit Rules(flat::FlatModel& m) : deriver_(m) {}
    std::optional<std::int32_t> time_derivative(std::int32_t s) override {
        if (s < 2) return s + 2;
        return std::nullopt;
    }
    const FunctionDerivative* function_derivative(std::int32_t f, std::string& why) override {
        return deriver_.derive(f, why);
    }
    bool is_discrete(std::int32_t s) const override { return s == kDiscreteK; }
    bool needs_zero_derivative(std::int32_t f, std::size_t k) override {
        return deriver_.needs_zero_derivative(f, k);
    }
    const FunctionDerivative* function_derivative_for_call(std::int32_t f,
                                                           const std::vector<bool>& nonzero,
                                                           std::string& why) override {
        return deriver_.derive_for_call(f, nonzero, why);
    }

private:
    FunctionDeriver deriver_;
};

class Ctx : public expr::EvalContext {
public:
    explicit Ctx(const flat::FlatModel& m) : m_(m) {}
    std::optional<expr::Value> variable(std::int32_t, syntax::Span) override { return std::nullopt; }
    const std::vector<flat::Function>& functions() const override { return m_.functions; }
    const std::vector<flat::EnumType>& enums() const override { return m_.enums; }

private:
    const flat::FlatModel& m_;
};

/// Evaluates `root` with calls of scalar-argument functions run by the interpreter.
double value(const Dag& dag, NodeId root, const flat::FlatModel& m, std::span<const double> at) {
    EvalPoint p;
    p.symbols = at;
    p.call = [&m](std::int32_t f, std::span<const double> args) {
        syntax::SourceManager sources;
        syntax::Diagnostics diags(sources);
        Ctx ctx(m);
        std::vector<expr::Value> in;
        for (double a : args) in.push_back(expr::Value::real(a));
        auto r = expr::call_function(f, in, ctx, diags, syntax::Span{});
        std::vector<double> out;
        if (r)
            for (const auto& v : *r) out.push_back(v.as_real());
        return out;
    };
    return evaluate(dag, root, p);
}

/// Does `root` call function `f` somewhere?
bool calls(const Dag& dag, NodeId root, std::int32_t f) {
    std::vector<NodeId> stack{root};
    while (!stack.empty()) {
        const NodeId id = stack.back();
        stack.pop_back();
        if (dag.node(id).kind == Kind::Call && dag.node(id).function == f) return true;
        for (NodeId c : dag.children(id)) stack.push_back(c);
    }
    return false;
}

}  // namespace

TEST_CASE("zeroDerivative: a constant argument uses the annotation, a varying one the algorithm") {
    flat::FlatModel m = flatten_model();
    const std::int32_t f = function_named(m, "f");
    const std::int32_t f_der = function_named(m, "f_der");
    REQUIRE(f >= 0);
    REQUIRE(f_der >= 0);
    Rules rules(m);
    Dag dag;
    const NodeId x = dag.symbol(kX);
    // sin(f(x, k)) + x * f(x, 3): a varying k in one call, a constant in the other
    const NodeId varying_args[2] = {x, dag.symbol(kK)};
    const NodeId constant_args[2] = {x, dag.constant(3)};
    const NodeId discrete_args[2] = {x, dag.symbol(kDiscreteK)};
    const NodeId varying = dag.call(f, 0, 0, varying_args);
    const NodeId fixed = dag.call(f, 0, 0, constant_args);
    const NodeId discrete = dag.call(f, 0, 0, discrete_args);
    const NodeId root = dag.add(dag.fn(Fn::Sin, varying), dag.mul(x, fixed));

    // the calls with a k that does not vary between events use f_der, and no f.$der is made
    {
        const Derivative d = time_derivative(dag, dag.add(fixed, discrete), rules);
        INFO(d.failure);
        REQUIRE(d);
        CHECK(calls(dag, d.node, f_der));
        CHECK(function_named(m, "f.$der") < 0);
    }

    const Derivative dt = time_derivative(dag, root, rules);
    INFO(dt.failure);
    REQUIRE(dt);
    const std::int32_t f_alg = function_named(m, "f.$der");
    REQUIRE(f_alg >= 0);
    CHECK(calls(dag, dt.node, f_alg));  // the varying call
    CHECK(calls(dag, dt.node, f_der));  // the constant one

    const double h = 1e-6;
    const double points[][4] = {{0.7, 1.3, 0.4, -2.1}, {-1.2, 0.5, 1.5, 0.8}, {2.0, -0.3, 0, 1}};
    for (const auto& p : points) {
        // x, k at (x0, k0) moving with (dx, dk): symbols x, k, der(x), der(k), discrete k
        const double at[5] = {p[0], p[1], p[2], p[3], 0.9};
        const double plus[5] = {p[0] + h * p[2], p[1] + h * p[3], 0, 0, 0.9};
        const double minus[5] = {p[0] - h * p[2], p[1] - h * p[3], 0, 0, 0.9};
        const double fd = (value(dag, root, m, plus) - value(dag, root, m, minus)) / (2 * h);
        const double exact = value(dag, dt.node, m, at);
        INFO("x ", p[0], " k ", p[1], ": derivative ", exact, " vs difference ", fd);
        CHECK(std::isfinite(exact));
        CHECK(exact == doctest::Approx(fd).epsilon(1e-6));

        // the partial derivative in k (a Jacobian entry) differentiates the algorithm too
        const Derivative dk = partial_derivative(dag, root, kK, rules);
        REQUIRE(dk);
        const double kp[5] = {p[0], p[1] + h, 0, 0, 0.9};
        const double km[5] = {p[0], p[1] - h, 0, 0, 0.9};
        const double fdk = (value(dag, root, m, kp) - value(dag, root, m, km)) / (2 * h);
        CHECK(value(dag, dk.node, m, at) == doctest::Approx(fdk).epsilon(1e-6));
        // and the ignored-zeroDerivative answer (2*k*x*dx only) would differ here
        if (p[3] != 0)
            CHECK(std::fabs(exact - (std::cos(p[1] * p[0] * p[0]) * 2 * p[1] * p[0] * p[2] +
                                     p[2] * 3 * p[0] * p[0] + p[0] * 6 * p[0] * p[2])) > 1e-3);
    }
}

TEST_CASE("zeroDerivative: a varying argument when the algorithm cannot be differentiated fails") {
    flat::FlatModel m = flatten_model();
    const std::int32_t g = function_named(m, "g");
    REQUIRE(g >= 0);
    Rules rules(m);
    Dag dag;
    const NodeId x = dag.symbol(kX);
    const std::int64_t dims[1] = {2};
    const NodeId constant_v[2] = {dag.constant(1), dag.constant(2)};
    const NodeId varying_v[2] = {dag.symbol(kK), dag.constant(2)};
    const NodeId ok_args[2] = {x, dag.array(dims, constant_v)};
    const NodeId bad_args[2] = {x, dag.array(dims, varying_v)};

    const Derivative ok = time_derivative(dag, dag.call(g, 0, 0, ok_args), rules);
    INFO(ok.failure);
    CHECK(ok);
    const Derivative bad = time_derivative(dag, dag.call(g, 0, 0, bad_args), rules);
    CHECK_FALSE(bad);
    CHECK(bad.failure ==
          "input `v` is zeroDerivative in the derivative annotation of `g` but varies here, and the "
          "algorithm cannot be differentiated: cannot differentiate `g`: unsupported: a for loop "
          "over values that vary with the inputs");
    // held fixed in a partial derivative in x, v does not vary: the annotation applies
    const Derivative dx = partial_derivative(dag, dag.call(g, 0, 0, bad_args), kX, rules);
    INFO(dx.failure);
    CHECK(dx);
}
