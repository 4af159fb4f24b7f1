// Derivatives of user functions (lang/symbolic/function_derivative.hpp): functions flattened from
// small models are derived, and the derived functions, run by the compile-time interpreter, are
// compared with central finite differences of the original at random points and directions;
// the `derivative` annotation's calling convention is checked exactly; failures give reasons.
#include "lang/symbolic/function_derivative.hpp"

#include "lang/expr/builder.hpp"
#include "lang/expr/evaluate.hpp"
#include "lang/expr/print.hpp"
#include "lang/expr/types.hpp"
#include "lang/flatten/flatten.hpp"

#include <doctest/doctest.h>

#include <pthread.h>

#include <cmath>
#include <random>
#include <sstream>
#include <string>

using namespace lbrm;
using expr::Value;

namespace {

std::optional<flat::FlatModel> flatten_text(const std::string& text, const std::string& cls,
                                            std::string& messages) {
    syntax::SourceManager sources;
    syntax::Diagnostics diags(sources);
    library::Library lib(sources, diags);
    lib.add_embedded("test.lbr", text);
    auto m = flatten::flatten_class(lib, cls, diags);
    std::ostringstream out;
    diags.render(out);
    messages = out.str();
    return m;
}

std::int32_t function_named(const flat::FlatModel& m, const std::string& name) {
    for (std::size_t i = 0; i < m.functions.size(); ++i)
        if (m.functions[i].name == name) return static_cast<std::int32_t>(i);
    return -1;
}

std::string function_text(const flat::FlatModel& m, std::int32_t f) {
    if (f < 0) return "(none)";
    std::ostringstream out;
    const flat::Function& fn = m.functions[static_cast<std::size_t>(f)];
    expr::FlatNames names(m, &fn);
    expr::print_function(out, fn, names, 0);
    return out.str();
}

class Types : public expr::TypeContext {
public:
    explicit Types(const flat::FlatModel& m) : m_(m) {}
    expr::ExprType variable(std::int32_t) override { return expr::ExprType::real(); }
    const std::vector<flat::Function>& functions() const override { return m_.functions; }
    const std::vector<flat::EnumType>& enums() const override { return m_.enums; }

private:
    const flat::FlatModel& m_;
};

/// The flattener's checks of a function body, on a derived function: "" when it passes.
std::string type_errors(const flat::FlatModel& m, std::int32_t f) {
    syntax::SourceManager sources;
    syntax::Diagnostics diags(sources);
    Types types(m);
    expr::check_function(m.functions[static_cast<std::size_t>(f)], types, diags);
    std::ostringstream out;
    diags.render(out);
    return out.str();
}

class Ctx : public expr::EvalContext {
public:
    explicit Ctx(const flat::FlatModel& m) : m_(m) {}
    std::optional<Value> variable(std::int32_t, syntax::Span) override { return std::nullopt; }
    const std::vector<flat::Function>& functions() const override { return m_.functions; }
    const std::vector<flat::EnumType>& enums() const override { return m_.enums; }

private:
    const flat::FlatModel& m_;
};

std::vector<Value> call(const flat::FlatModel& m, std::int32_t f, const std::vector<Value>& args,
                        std::string& messages) {
    syntax::SourceManager sources;
    syntax::Diagnostics diags(sources);
    Ctx ctx(m);
    auto r = expr::call_function(f, args, ctx, diags, syntax::Span{});
    std::ostringstream out;
    diags.render(out);
    messages += out.str();
    return r ? *r : std::vector<Value>{};
}

/// x + s * dx, elementwise, for Real values (others unchanged).
Value shifted(const Value& x, const Value& dx, double s) {
    if (x.type != flat::ScalarType::Real) return x;
    Value r = x;
    for (std::size_t i = 0; i < r.reals.size(); ++i) r.reals[i] += s * dx.reals[i];
    return r;
}

/// A random direction of x's shape (Real), zero for non-Real.
Value direction(const Value& x, std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-1, 1);
    Value d = Value::filled(Value::real(0), x.dims);
    if (x.type == flat::ScalarType::Real)
        for (auto& v : d.reals) v = u(rng);
    return d;
}

/// Checks f's derivative against central finite differences at `x` in `trials` random
/// directions: every Real output's derivative, elementwise. Returns the number of compared
/// output elements (0 on a failure, with messages in INFO).
int check_derivative(flat::FlatModel& m, symbolic::FunctionDeriver& deriver, std::int32_t f,
                     const std::vector<Value>& x, int trials = 3, double h = 1e-5,
                     double tol = 1e-6) {
    std::string why;
    const symbolic::FunctionDerivative* fd = deriver.derive(f, why);
    INFO("derive: ", why);
    REQUIRE(fd != nullptr);
    INFO("derived:\n", function_text(m, fd->function));
    CHECK(type_errors(m, fd->function) == "");
    std::mt19937 rng(1234);
    int compared = 0;
    for (int t = 0; t < trials; ++t) {
        std::vector<Value> dirs;
        for (const auto& v : x) dirs.push_back(direction(v, rng));
        const flat::Function& g = m.functions[static_cast<std::size_t>(fd->function)];
        std::vector<Value> args(g.inputs.size(), Value::real(0));
        for (std::size_t i = 0; i < x.size(); ++i) {
            args[i] = x[i];
            if (fd->derivative_input[i] >= 0)
                args[static_cast<std::size_t>(fd->derivative_input[i])] = dirs[i];
        }
        std::string msg;
        auto dout = call(m, fd->function, args, msg);
        std::vector<Value> xp, xm;
        for (std::size_t i = 0; i < x.size(); ++i) {
            xp.push_back(shifted(x[i], dirs[i], h));
            xm.push_back(shifted(x[i], dirs[i], -h));
        }
        auto yp = call(m, f, xp, msg);
        auto ym = call(m, f, xm, msg);
        INFO("evaluation: ", msg);
        REQUIRE(!dout.empty());
        REQUIRE(yp.size() == fd->output_of.size());
        REQUIRE(ym.size() == yp.size());
        for (std::size_t o = 0; o < yp.size(); ++o) {
            if (yp[o].type != flat::ScalarType::Real) {
                CHECK(fd->output_of[o] == -1);
                continue;
            }
            REQUIRE(fd->output_of[o] >= 0);
            const Value& d = dout[static_cast<std::size_t>(fd->output_of[o])];
            REQUIRE(d.dims == yp[o].dims);
            for (std::int64_t k = 0; k < yp[o].element_count(); ++k) {
                double fdiff = (yp[o].as_real(k) - ym[o].as_real(k)) / (2 * h);
                double exact = d.as_real(k);
                INFO("output ", o, " element ", k, ": derived ", exact, " vs difference ", fdiff);
                CHECK(std::fabs(exact - fdiff) <= tol * std::max(1.0, std::fabs(fdiff)));
                ++compared;
            }
        }
    }
    return compared;
}

Value vec(std::vector<double> xs) {
    std::vector<Value> e;
    for (double x : xs) e.push_back(Value::real(x));
    auto n = static_cast<std::int64_t>(xs.size());
    return Value::from_elements(e, {n});
}

Value mat(std::int64_t rows, std::int64_t cols, std::vector<double> xs) {
    std::vector<Value> e;
    for (double x : xs) e.push_back(Value::real(x));
    return Value::from_elements(e, {rows, cols});
}

struct Flat {
    flat::FlatModel m;
    explicit Flat(const std::string& text, const std::string& cls = "M") {
        std::string messages;
        auto r = flatten_text(text, cls, messages);
        INFO(messages);
        REQUIRE(r.has_value());
        m = std::move(*r);
    }
    std::int32_t fn(const std::string& name) const {
        std::int32_t f = function_named(m, name);
        REQUIRE(f >= 0);
        return f;
    }
};

}  // namespace

TEST_CASE("scalar functions: elementary builtins, powers, quotients, reassigned locals") {
    Flat t(R"(
function f
  input Real x;
  input Real a;
  output Real y;
protected
  Real u;
  Real w = a * x;
algorithm
  u := sin(x) * exp(-a * x) + x ^ 3 / (1 + a ^ 2) + sqrt(x) * log(a) + atan2(x, a);
  u := u * u + cos(w) - tan(x / 4) + asin(x / 3) + acos(a / 4) + atan(x * a);
  y := u + sinh(x) * cosh(a) - tanh(x) + log10(x + a) + abs(x - a) + x ^ a + 2 ^ x;
  y := y / (1 + w ^ 2) + max(x, a) * min(x, 2 * a) + mod(x * 3, a) - rem(x * 5, a);
end f;
model M
  Real r = f(time + 0.5, 1.5);
end M;
)");
    symbolic::FunctionDeriver d(t.m);
    std::int32_t f = t.fn("f");
    CHECK(check_derivative(t.m, d, f, {Value::real(0.7), Value::real(1.3)}) == 3);
    CHECK(check_derivative(t.m, d, f, {Value::real(1.9), Value::real(0.6)}) == 3);
    // the convention: inputs, then one derivative per Real input; one output per Real output
    std::string why;
    const auto* fd = d.derive(f, why);
    REQUIRE(fd);
    CHECK(fd->derivative_input == std::vector<std::int32_t>{2, 3});
    CHECK(fd->output_of == std::vector<std::int32_t>{0});
    const flat::Function& g = t.m.functions[static_cast<std::size_t>(fd->function)];
    CHECK(g.name == "f.$der");
    CHECK(g.inputs.size() == 4);
    CHECK(g.outputs.size() == 1);
    // derived once: a second request returns the same function
    CHECK(d.derive(f, why) == fd);
    CHECK(function_named(t.m, "f.$der") == fd->function);
}

TEST_CASE("arrays: matrix products, transpose, cross, elementwise operators, reductions, cat") {
    Flat t(R"(
function g
  input Real q[3];
  input Real A[3, 3];
  output Real y[3];
  output Real s;
  output Real B[3, 3];
protected
  Real v[3];
  Integer i1 = 1;
  Integer i2 = 2;
  Integer i3 = 3;
algorithm
  v := A * q + cross(q, {1, 2, 3}) + transpose(A) * (q .* q);
  y := v ./ (1 .+ q .^ 2) - 2 * skew(q) * v / 3;
  s := q * v + sum(A .* A) + sum(q[i] * A[i, i] for i in 1:3) + sqrt(v * v);
  B := A * A ^ 2 + outerProduct(q, v) + diagonal(q) + symmetric(A);
  B[i2, :] := {q[i1] * v[i2], exp(q[i3]), s};
  y[i1] := y[i1] + sum({q[i] ^ 2 for i in 1:3}) + scalar({{v[i1]}});
  y := cat(1, y[i1:i2], {sum(vector(A * q))});
end g;
model M
  Real y[3];
  Real s;
  Real B[3, 3];
equation
  (y, s, B) = g({time, 1, 2}, {{1, 2, 3}, {4, 5, 6}, {7, 8, 10}});
end M;
)");
    symbolic::FunctionDeriver d(t.m);
    std::int32_t g = t.fn("g");
    auto q = vec({0.3, -0.8, 1.1});
    auto A = mat(3, 3, {0.5, -0.2, 0.1, 0.7, 1.2, -0.4, 0.3, 0.9, -1.0});
    CHECK(check_derivative(t.m, d, g, {q, A}) == 3 * (3 + 1 + 9));
}

TEST_CASE("broadcasting, linspace, fill, noEvent, smooth, homotopy, constant loops, asserts") {
    Flat t(R"(
function b
  input Real x;
  input Real v[3];
  output Real w[3];
  output Real s = 0;
protected
  Real c[3] = {1, 2, 3};
algorithm
  assert(x > -10, "x too small");
  w := x .+ c;
  w := w .* (c .- x) + linspace(x, 2 * x, 3) + fill(x ^ 2, 3) - 2 .^ v;
  w := w + v ./ x + c ./ (1 + x ^ 2) + x ./ (c .+ 1);
  for t in {0.5, 1.5} loop
    s := s + noEvent(x * t) + smooth(1, t * v * v);
  end for;
  s := s + homotopy(x * x, x) + sum(c .^ x);
end b;
model M
  Real w[3];
  Real s;
equation
  (w, s) = b(time + 1, {time, 1, 2});
end M;
)");
    symbolic::FunctionDeriver d(t.m);
    CHECK(check_derivative(t.m, d, t.fn("b"), {Value::real(0.8), vec({0.2, -0.4, 1.3})}) == 12);
    CHECK(check_derivative(t.m, d, t.fn("b"), {Value::real(-1.7), vec({2.2, 0.4, -1.3})}) == 12);
    // c never varies with the inputs: no companion for it (activity analysis)
    const flat::Function& g = t.m.functions[static_cast<std::size_t>(function_named(t.m, "b.$der"))];
    for (const auto& v : g.locals) CHECK(v.name != "$der.c");
    CHECK(g.locals.size() == 2 + 2 + 2 + 4);  // x, v, their derivatives, $der.w, $der.s, w, s, c, t
}

TEST_CASE("loops: for with an accumulator, while (Newton), break and return") {
    Flat t(R"(
function poly
  input Real x[:];
  input Real c;
  output Real s = 0;
protected
  Integer n = size(x, 1);
algorithm
  for i in 1:n loop
    s := s + c * x[i] ^ i;
    if s > 100 then
      break;
    end if;
  end for;
end poly;
function root
  input Real x;
  output Real y;
protected
  Integer k = 0;
algorithm
  y := x;
  while abs(y * y - x) > 1e-14 loop
    y := (y + x / y) / 2;
    k := k + 1;
    if k > 100 then
      return;
    end if;
  end while;
end root;
model M
  Real a = poly({time, 2, 3}, 1.5);
  Real b = root(time + 2);
end M;
)");
    symbolic::FunctionDeriver d(t.m);
    CHECK(check_derivative(t.m, d, t.fn("poly"), {vec({0.4, 1.2, -0.7, 0.9}), Value::real(1.5)}) ==
          3);
    // the break is taken (s > 100): the derivative follows the same path
    CHECK(check_derivative(t.m, d, t.fn("poly"), {vec({3, 4, 5, 6}), Value::real(2)}) == 3);
    // forward mode through the converged iteration gives d sqrt(x) = 1 / (2 sqrt(x))
    CHECK(check_derivative(t.m, d, t.fn("root"), {Value::real(2.5)}) == 3);
    std::string why, msg;
    const auto* fd = d.derive(t.fn("root"), why);
    REQUIRE(fd);
    auto r = call(t.m, fd->function, {Value::real(4), Value::real(1)}, msg);
    INFO(msg);
    REQUIRE(r.size() == 1);
    CHECK(r[0].as_real() == doctest::Approx(0.25).epsilon(1e-12));
}

TEST_CASE("if statements and if-expressions follow the branch taken") {
    Flat t(R"(
function pw
  input Real x;
  input Real y;
  output Real z;
algorithm
  if x > 0 then
    z := x ^ 2 * y;
  elseif x > -1 then
    z := sin(x) + y;
  else
    z := -x;
  end if;
  z := z + (if y > 1 then y ^ 3 else 2);
end pw;
model M
  Real r = pw(time, 2);
end M;
)");
    symbolic::FunctionDeriver d(t.m);
    std::int32_t f = t.fn("pw");
    for (double x : {0.8, -0.5, -2.0})
        for (double y : {0.5, 1.7}) {
            CAPTURE(x);
            CAPTURE(y);
            CHECK(check_derivative(t.m, d, f, {Value::real(x), Value::real(y)}, 2) == 2);
        }
}

TEST_CASE("nested calls: derived recursively, multiple outputs, Integer and Boolean inputs") {
    Flat t(R"(
function inner_f
  input Real x;
  input Integer n;
  output Real y;
  output Real z;
  output Integer m;
algorithm
  y := x ^ n;
  z := exp(x) * n;
  m := 2 * n;
end inner_f;
function vecf
  input Real v[2];
  output Real w[2];
protected
  Integer i1 = 1;
  Integer i2 = 2;
algorithm
  w := {v[i1] * v[i2], v[i1] + sin(v[i2])};
end vecf;
function outer_f
  input Real x;
  input Integer n;
  input Boolean flip;
  output Real r;
  output Integer k;
protected
  Real a;
  Real b;
  Real w[2];
  Integer i1 = 1;
  Integer i2 = 2;
algorithm
  (a, b, k) := inner_f(x, n);
  w := vecf({a, b});
  r := inner_f(w[i1] + w[i2], 2) + (if flip then -a else a);
  (, b) := inner_f(2.0, n);
  r := r + b;
end outer_f;
model M
  Real r;
  Integer k;
equation
  (r, k) = outer_f(time, 3, true);
end M;
)");
    symbolic::FunctionDeriver d(t.m);
    std::int32_t f = t.fn("outer_f");
    CHECK(check_derivative(t.m, d, f, {Value::real(0.6), Value::integer(3), Value::boolean(true)}) ==
          3);
    CHECK(check_derivative(t.m, d, f, {Value::real(-0.4), Value::integer(2), Value::boolean(false)}) ==
          3);
    std::string why;
    const auto* fd = d.derive(f, why);
    REQUIRE(fd);
    // no derivatives for the Integer and Boolean inputs, nor for the Integer output
    CHECK(fd->derivative_input == std::vector<std::int32_t>{3, -1, -1});
    CHECK(fd->output_of == std::vector<std::int32_t>{0, -1});
    // inner was derived as part of outer
    CHECK(function_named(t.m, "inner_f.$der") >= 0);
    CHECK(function_named(t.m, "vecf.$der") >= 0);
}

TEST_CASE("a derived function can be derived again (second derivatives)") {
    Flat t(R"(
function f
  input Real x;
  output Real y;
algorithm
  y := x ^ 3 * sin(x);
end f;
model M
  Real r = f(time);
end M;
)");
    symbolic::FunctionDeriver d(t.m);
    std::string why;
    const auto* fd = d.derive(t.fn("f"), why);
    REQUIRE(fd);
    std::int32_t f1 = fd->function;
    CHECK(check_derivative(t.m, d, f1, {Value::real(0.9), Value::real(1.0)}) == 3);
    // d/dt f'(x(t), x'(t)) with x = t: f''(x) x'^2 + f'(x) x''
    const auto* fd2 = d.derive(f1, why);
    REQUIRE(fd2);
    std::string msg;
    double x = 0.9;
    auto r = call(t.m, fd2->function, {Value::real(x), Value::real(1), Value::real(1), Value::real(0)},
                  msg);
    INFO(msg);
    REQUIRE(r.size() == 1);
    double f2 = 6 * x * std::sin(x) + 6 * x * x * std::cos(x) - x * x * x * std::sin(x);
    CHECK(r[0].as_real() == doctest::Approx(f2).epsilon(1e-12));
}

TEST_CASE("derivative annotation: the calling convention and agreement with f") {
    Flat t(R"(
function f_der
  input Real x;
  input Real k;
  input Integer n;
  input Real tab[2];
  input Real dx;
  output Real dy;
  output Real dz;
algorithm
  dy := 2 * k * x * dx + tab[n - 2] * dx;
  dz := n * dx;
end f_der;
function f
  input Real x;
  input Real k;
  input Integer n;
  input Real tab[2];
  output Real y;
  output Integer m;
  output Real z;
algorithm
  y := k * x ^ 2 + tab[n - 2] * x + tab[n - 1];
  m := n;
  z := n * x;
  annotation(derivative(zeroDerivative = k, noDerivative = tab) = f_der);
end f;
function user
  input Real x;
  input Real k;
  output Real y;
algorithm
  y := f(x * k, 3.0, 3, {1, 1});
end user;
function varying
  input Real x;
  input Real k;
  output Real y;
algorithm
  y := f(x, k, 3, {1, 1});
end varying;
model M
  Real r = f(time, 2, 3, {1, 2});
  Real s = user(time, 2);
  Real v = varying(time, 2);
end M;
)");
    symbolic::FunctionDeriver d(t.m);
    std::int32_t f = t.fn("f");
    const flat::Function& fn = t.m.functions[static_cast<std::size_t>(f)];
    REQUIRE(fn.derivatives.size() == 1);
    CHECK(fn.derivatives[0].function == t.fn("f_der"));
    CHECK(fn.derivatives[0].order == 1);
    CHECK(fn.derivatives[0].zero_derivative == std::vector<std::string>{"k"});
    CHECK(fn.derivatives[0].no_derivative == std::vector<std::string>{"tab"});
    std::string why;
    const auto* fd = d.derive(f, why);
    INFO(why);
    REQUIRE(fd);
    CHECK(fd->function == t.fn("f_der"));
    // x is input 0, its derivative input 4; k zeroDerivative, n Integer, tab noDerivative: none
    CHECK(fd->derivative_input == std::vector<std::int32_t>{4, -1, -1, -1});
    // outputs: y -> dy (0), m Integer (-1), z -> dz (1)
    CHECK(fd->output_of == std::vector<std::int32_t>{0, -1, 1});
    CHECK(d.needs_zero_derivative(f, 1));
    CHECK_FALSE(d.needs_zero_derivative(f, 0));
    // f_der(x, k, n, tab, dx) against the difference of f in x
    double x = 0.7, h = 1e-5;
    auto args = [&](double xv) {
        return std::vector<Value>{Value::real(xv), Value::real(2.5), Value::integer(3),
                                  vec({1.5, -0.5})};
    };
    std::string msg;
    auto with_dx = args(x);
    with_dx.push_back(Value::real(1));
    auto dr = call(t.m, fd->function, with_dx, msg);
    auto yp = call(t.m, f, args(x + h), msg);
    auto ym = call(t.m, f, args(x - h), msg);
    INFO(msg);
    REQUIRE(dr.size() == 2);
    REQUIRE(yp.size() == 3);
    CHECK(dr[0].as_real() == doctest::Approx((yp[0].as_real() - ym[0].as_real()) / (2 * h)));
    CHECK(dr[1].as_real() == doctest::Approx((yp[2].as_real() - ym[2].as_real()) / (2 * h)));

    // a call with a constant k uses the annotation (no f.$der), through the chain rule in x * k
    CHECK(check_derivative(t.m, d, t.fn("user"), {Value::real(0.8), Value::real(1.7)}) == 3);
    CHECK(function_named(t.m, "f.$der") < 0);
    // a varying k rules the annotation out: f's algorithm is differentiated instead
    CHECK(check_derivative(t.m, d, t.fn("varying"), {Value::real(0.8), Value::real(1.7)}) == 3);
    CHECK(function_named(t.m, "f.$der") >= 0);
}

TEST_CASE("derivative annotation of the wrong shape is a failure with the reason") {
    // flattening rejects such an annotation (F016, tests/lang/functions); the deriver guards
    // against flat models built otherwise: here the annotation is redirected after flattening
    Flat t(R"(
function bad_der
  input Real x;
  output Real dy;
algorithm
  dy := 2 * x;
end bad_der;
function f_der
  input Real x;
  input Real dx;
  output Real dy;
algorithm
  dy := 2 * x * dx;
end f_der;
function f
  input Real x;
  output Real y;
algorithm
  y := x ^ 2;
  annotation(derivative = f_der);
end f;
model M
  Real r = f(time);
  Real s = bad_der(time);
end M;
)");
    std::int32_t f = t.fn("f");
    REQUIRE(t.m.functions[static_cast<std::size_t>(f)].derivatives.size() == 1);
    t.m.functions[static_cast<std::size_t>(f)].derivatives[0].function = t.fn("bad_der");
    symbolic::FunctionDeriver d(t.m);
    std::string why;
    CHECK(d.derive(f, why) == nullptr);
    CHECK(why == "derivative `bad_der` of `f` has 1 inputs, expected 2 (the inputs of `f`, then "
                 "one derivative per Real input not declared noDerivative or zeroDerivative)");
    // the failure is remembered
    std::string again;
    CHECK(d.derive(f, again) == nullptr);
    CHECK(again == why);
}

TEST_CASE("failures: impure, recursive, varying loop range, product of an array") {
    Flat t(R"(
impure function imp
  input Real x;
  output Real y;
algorithm
  y := 2 * x;
end imp;
function uses_imp
  input Real x;
  output Real y;
algorithm
  y := imp(x) + 1;
end uses_imp;
function fact
  input Real x;
  input Integer n;
  output Real y;
algorithm
  y := if n <= 1 then x else x * fact(x, n - 1);
end fact;
function loop_over
  input Real v[3];
  output Real s = 0;
algorithm
  for e in v loop
    s := s + e;
  end for;
end loop_over;
function prod
  input Real v[3];
  output Real p;
algorithm
  p := product(v);
end prod;
function constant_calls
  input Real x;
  output Real y;
algorithm
  y := x + imp(2.0) + product({1.0, 2.0});
end constant_calls;
model M
  Real a = uses_imp(time);
  Real b = fact(time, 3);
  Real c = loop_over({time, 1, 2});
  Real d = prod({time, 1, 2});
  Real e = constant_calls(time);
end M;
)");
    symbolic::FunctionDeriver d(t.m);
    std::string why;
    CHECK(d.derive(t.fn("imp"), why) == nullptr);
    CHECK(why == "function `imp` is impure");
    CHECK(d.derive(t.fn("uses_imp"), why) == nullptr);
    CHECK(why == "cannot differentiate `uses_imp`: cannot differentiate the call of `imp`: "
                 "function `imp` is impure");
    CHECK(d.derive(t.fn("fact"), why) == nullptr);
    CHECK(why == "cannot differentiate `fact`: cannot differentiate the call of `fact`: `fact` is "
                 "recursive (calls itself through the functions being differentiated)");
    CHECK(d.derive(t.fn("loop_over"), why) == nullptr);
    CHECK(why == "cannot differentiate `loop_over`: unsupported: a for loop over values that vary "
                 "with the inputs");
    CHECK(d.derive(t.fn("prod"), why) == nullptr);
    CHECK(why == "cannot differentiate `prod`: unsupported: derivative of `product` of an array");
    // calls and products of constants have a zero derivative: nothing to differentiate
    CHECK(check_derivative(t.m, d, t.fn("constant_calls"), {Value::real(0.3)}) == 3);
    // a failed derivation appends nothing
    CHECK(function_named(t.m, "fact.$der") < 0);
    CHECK(function_named(t.m, "prod.$der") < 0);
}

TEST_CASE("defaults: a call leaving an input to its default, initial values of locals") {
    Flat t(R"(
function h
  input Real x;
  input Real a = 2 * x;
  output Real y;
algorithm
  y := a * x;
end h;
function caller
  input Real x;
  output Real y;
protected
  Real acc[2] = {x, x ^ 2};
  Integer i1 = 1;
  Integer i2 = 2;
algorithm
  acc[i2] := acc[i2] + h(x);
  y := acc[i1] * acc[i2];
end caller;
model M
  Real r = caller(time);
end M;
)");
    symbolic::FunctionDeriver d(t.m);
    // y = x * (x^2 + 2 x^2) = 3 x^3
    CHECK(check_derivative(t.m, d, t.fn("caller"), {Value::real(1.3)}) == 3);
    std::string why, msg;
    const auto* fd = d.derive(t.fn("caller"), why);
    REQUIRE(fd);
    auto r = call(t.m, fd->function, {Value::real(2), Value::real(1)}, msg);
    INFO(msg);
    REQUIRE(r.size() == 1);
    CHECK(r[0].as_real() == doctest::Approx(36));
}

TEST_CASE("a very deep expression is differentiated without deep recursion") {
    // y := x * x + 1 * x + 2 * x + ... (8000 terms, a left-nested chain), built directly. The
    // derivation runs on a thread with a 256 KiB stack, which a recursion over the chain would
    // overflow; the chain itself is destroyed (recursively, by shared_ptr) on the main thread.
    constexpr int kTerms = 8000;
    flat::FlatModel m;
    flat::Function f;
    f.name = "deep";
    flat::FunctionVar x;
    x.name = "x";
    x.role = flat::FunctionVar::Role::Input;
    flat::FunctionVar y;
    y.name = "y";
    y.role = flat::FunctionVar::Role::Output;
    f.locals = {x, y};
    f.inputs = {0};
    f.outputs = {1};
    flat::ExprPtr e = expr::binary(flat::Op::Mul, expr::local(0), expr::local(0));
    for (int k = 1; k < kTerms; ++k)
        e = expr::binary(flat::Op::Add, e,
                         expr::binary(flat::Op::Mul, expr::real(k), expr::local(0)));
    flat::Statement s;
    s.kind = flat::StatementKind::Assign;
    s.lhs = expr::local(1);
    s.rhs = e;
    f.body.push_back(s);
    m.functions.push_back(f);

    struct Job {
        flat::FlatModel* m;
        symbolic::FunctionDeriver* d;
        const symbolic::FunctionDerivative* fd = nullptr;
        std::string why;
        std::int64_t adds = 0;
    };
    symbolic::FunctionDeriver d(m);
    Job job{&m, &d, nullptr, {}, 0};
    auto run = [](void* p) -> void* {
        auto* j = static_cast<Job*>(p);
        j->fd = j->d->derive(0, j->why);
        if (!j->fd) return nullptr;
        const flat::Function& g = j->m->functions[static_cast<std::size_t>(j->fd->function)];
        // count the Add nodes of d(y) iteratively
        std::vector<const flat::Expr*> stack{g.body[0].rhs.get()};
        while (!stack.empty()) {
            const flat::Expr* n = stack.back();
            stack.pop_back();
            if (n->kind == flat::ExprKind::Binary && n->op == flat::Op::Add) ++j->adds;
            for (const auto& a : n->args)
                if (a) stack.push_back(a.get());
        }
        return nullptr;
    };
    pthread_attr_t attr;
    pthread_attr_init(&attr);
    pthread_attr_setstacksize(&attr, 256 * 1024);
    pthread_t thread;
    REQUIRE(pthread_create(&thread, &attr, run, &job) == 0);
    pthread_join(thread, nullptr);
    pthread_attr_destroy(&attr);
    INFO(job.why);
    REQUIRE(job.fd);
    // d(y) = dx * x + x * dx + 1 * dx + ... : one Add per term
    CHECK(job.adds == kTerms);
    CHECK(m.functions[static_cast<std::size_t>(job.fd->function)].body.size() == 2);
}
