// Lowering (lang/dae/lower.hpp): models from source text through the front end, then the
// equation system checked by evaluating residuals at chosen points against the hand-derived
// equations, and the R0xx diagnostics.
#include "lang/dae/lower.hpp"
#include "lang/expr/evaluate.hpp"
#include "lang/flatten/flatten.hpp"
#include "lang/symbolic/evaluate.hpp"

#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <map>
#include <sstream>
#include <string>

using namespace lbrm;

namespace {

struct Lowered {
    std::optional<dae::EquationSystem> sys;
    std::string diags;
    bool flattened = false;
};

Lowered lower_source(const std::string& text, const std::string& cls) {
    syntax::SourceManager sources;
    syntax::Diagnostics diags(sources);
    library::Library lib(sources, diags);
    lib.add_embedded("test.lbr", text);
    Lowered r;
    auto m = flatten::flatten_class(lib, cls, diags);
    if (m) {
        r.flattened = true;
        r.sys = dae::lower(std::move(*m), diags);
    }
    std::ostringstream d;
    diags.render(d);
    r.diags = d.str();
    return r;
}

bool has(const std::string& hay, const std::string& needle) {
    return hay.find(needle) != std::string::npos;
}

std::int32_t symbol(const dae::EquationSystem& s, const std::string& name) {
    for (std::size_t i = 0; i < s.symbols.size(); ++i)
        if (s.symbols[i].name == name) return static_cast<std::int32_t>(i);
    return -1;
}

/// Evaluates nodes with symbol values given by name (others 0); user calls are interpreted by
/// the compile-time evaluator on the system's functions.
struct Point {
    const dae::EquationSystem& sys;
    std::vector<double> values;
    double time = 0;
    explicit Point(const dae::EquationSystem& s) : sys(s), values(s.symbols.size(), 0.0) {}
    Point& set(const std::string& name, double v) {
        auto k = symbol(sys, name);
        REQUIRE_MESSAGE(k >= 0, name);
        values[static_cast<std::size_t>(k)] = v;
        return *this;
    }
    double operator()(symbolic::NodeId n) const {
        symbolic::EvalPoint at;
        at.symbols = values;
        at.time = time;
        at.call = [this](std::int32_t f, std::span<const double> args) {
            struct Ctx : expr::EvalContext {
                const flat::FlatModel& m;
                explicit Ctx(const flat::FlatModel& mm) : m(mm) {}
                std::optional<expr::Value> variable(std::int32_t, syntax::Span) override {
                    return std::nullopt;
                }
                const std::vector<flat::Function>& functions() const override {
                    return m.functions;
                }
                const std::vector<flat::EnumType>& enums() const override { return m.enums; }
            } ctx(sys.model);
            // arguments: scalars, or arrays of the declared (constant) sizes of the inputs
            const auto& fn = sys.model.functions[static_cast<std::size_t>(f)];
            std::vector<expr::Value> in;
            std::size_t pos = 0;
            for (auto slot : fn.inputs) {
                const auto& local = fn.locals[static_cast<std::size_t>(slot)];
                std::vector<std::int64_t> dims;
                for (const auto& d : local.dims) {
                    auto v = expr::try_evaluate(*d, ctx);
                    dims.push_back(v ? v->as_integer() : 1);
                }
                std::int64_t count = expr::element_count(dims);
                std::vector<expr::Value> el;
                for (std::int64_t k = 0; k < count; ++k) {
                    double x = args[pos++];
                    el.push_back(local.type == flat::ScalarType::Real
                                     ? expr::Value::real(x)
                                     : local.type == flat::ScalarType::Boolean
                                           ? expr::Value::boolean(x != 0)
                                           : expr::Value::integer(static_cast<std::int64_t>(x)));
                }
                in.push_back(dims.empty() ? el[0] : expr::Value::from_elements(el, dims));
            }
            syntax::SourceManager sm;
            syntax::Diagnostics quiet(sm);
            auto outs = expr::call_function(f, in, ctx, quiet, {});
            std::vector<double> flat_out;
            if (outs)
                for (const auto& o : *outs)
                    for (std::int64_t k = 0; k < o.element_count(); ++k)
                        flat_out.push_back(o.as_real(k));
            return flat_out;
        };
        // outputs come concatenated: output o starts after the elements of outputs < o
        at.output_offset = [this](std::int32_t f, std::int32_t output) -> std::int64_t {
            const auto& fn = sys.model.functions[static_cast<std::size_t>(f)];
            std::int64_t offset = 0;
            for (std::int32_t o = 0; o < output; ++o) {
                const auto& local = fn.locals[static_cast<std::size_t>(fn.outputs[static_cast<std::size_t>(o)])];
                std::int64_t count = 1;
                for (const auto& d : local.dims) {
                    auto v = d ? d->value : nullptr;
                    count *= v ? v->as_integer() : 1;
                }
                offset += count;
            }
            return offset;
        };
        return symbolic::evaluate(sys.dag, n, at);
    }
};

}  // namespace

TEST_CASE("a first-order model: symbols, a folded parameter, der(x) as a symbol") {
    auto r = lower_source(R"(
model M
  parameter Real k = 2;
  Real x(start = 1, fixed = true, nominal = 10, min = -5, max = 5);
equation
  der(x) = -k * x;
end M;
)",
                          "M");
    INFO(r.diags);
    REQUIRE(r.sys);
    const auto& s = *r.sys;
    auto x = symbol(s, "x");
    auto dx = symbol(s, "der(x)");
    REQUIRE(x >= 0);
    REQUIRE(dx >= 0);
    CHECK(symbol(s, "k") == -1);  // folded
    REQUIRE(s.parameters.size() == 1);
    CHECK(s.parameters[0].value.as_real() == 2.0);
    CHECK(s.symbols[static_cast<std::size_t>(x)].kind == dae::SymbolKind::Unknown);
    CHECK(s.symbols[static_cast<std::size_t>(x)].derivative == dx);
    CHECK(s.symbols[static_cast<std::size_t>(dx)].kind == dae::SymbolKind::Derivative);
    CHECK(s.symbols[static_cast<std::size_t>(dx)].derivative_of == x);
    CHECK(s.symbols[static_cast<std::size_t>(x)].start == 1.0);
    CHECK(s.symbols[static_cast<std::size_t>(x)].fixed);
    CHECK(s.symbols[static_cast<std::size_t>(x)].nominal == 10.0);
    CHECK(s.symbols[static_cast<std::size_t>(x)].min == -5.0);
    CHECK(s.symbols[static_cast<std::size_t>(x)].max == 5.0);
    REQUIRE(s.equations.size() == 1);
    CHECK(s.equations[0].source == 0);
    CHECK(s.equations[0].span.valid());
    Point p(s);
    p.set("x", 1.5).set("der(x)", 0.25);
    CHECK(std::abs(p(s.equations[0].residual)) == doctest::Approx(0.25 + 2 * 1.5));
}

TEST_CASE("parameters: chains fold, fixed = false stays symbolic, a missing value warns R007") {
    auto r = lower_source(R"(
model M
  parameter Real a = 2;
  parameter Real b = a * 3;
  parameter Integer n = 4;
  parameter Real c(fixed = false, start = 0.5);
  parameter Real d = c + b;
  parameter Real e;
  Real y;
initial equation
  c = 1.25;
equation
  y = b + n + d + e;
end M;
)",
                          "M");
    INFO(r.diags);
    REQUIRE(r.sys);
    const auto& s = *r.sys;
    CHECK(has(r.diags, "[R007]"));
    CHECK(symbol(s, "a") == -1);
    CHECK(symbol(s, "b") == -1);
    auto c = symbol(s, "c");
    auto d = symbol(s, "d");
    REQUIRE(c >= 0);
    REQUIRE(d >= 0);
    CHECK(s.symbols[static_cast<std::size_t>(c)].kind == dae::SymbolKind::Parameter);
    CHECK(!s.symbols[static_cast<std::size_t>(c)].fixed);
    CHECK(s.symbols[static_cast<std::size_t>(c)].start == 0.5);
    CHECK(s.symbols[static_cast<std::size_t>(d)].kind == dae::SymbolKind::Parameter);
    // the initial equations: c = 1.25 and the binding d = c + 6
    REQUIRE(s.initial_equations.size() == 2);
    Point p(s);
    p.set("c", 2).set("d", 1).set("y", 100);
    double r0 = p(s.initial_equations[0].residual), r1 = p(s.initial_equations[1].residual);
    CHECK(std::abs(r0) + std::abs(r1) == doctest::Approx(std::abs(1 - 8.0) + std::abs(2 - 1.25)));
    REQUIRE(s.equations.size() == 1);
    CHECK(std::abs(p(s.equations[0].residual)) == doctest::Approx(100 - (6 + 4 + 1 + 0)));
}

TEST_CASE("der of an expression is expanded by time differentiation") {
    auto r = lower_source(R"(
model M
  Real x, y;
equation
  der(x) = 1;
  y = der(x * x + sin(time));
end M;
)",
                          "M");
    INFO(r.diags);
    REQUIRE(r.sys);
    const auto& s = *r.sys;
    REQUIRE(s.equations.size() == 2);
    Point p(s);
    p.set("x", 0.7).set("der(x)", 0.3).set("y", 5);
    p.time = 0.4;
    // y - (2 x der(x) + cos(t))
    CHECK(std::abs(p(s.equations[1].residual)) ==
          doctest::Approx(std::abs(5 - (2 * 0.7 * 0.3 + std::cos(0.4)))));
}

TEST_CASE("if-equations with a non-parameter condition: one residual per position") {
    auto r = lower_source(R"(
model M
  Real x, y, z;
equation
  x = sin(time);
  if x > 0 then
    y = x;
    z = 1;
  elseif x > -0.5 then
    y = -x;
    z = 2;
  else
    y = 0;
    z = 3;
  end if;
end M;
)",
                          "M");
    INFO(r.diags);
    REQUIRE(r.sys);
    const auto& s = *r.sys;
    REQUIRE(s.equations.size() == 3);
    CHECK(s.equations[1].source == 1);
    CHECK(s.equations[2].source == 1);
    Point p(s);
    p.set("y", 10).set("z", 10);
    for (double x : {0.3, -0.2, -0.9}) {
        p.set("x", x);
        double y = x > 0 ? x : x > -0.5 ? -x : 0;
        double z = x > 0 ? 1 : x > -0.5 ? 2 : 3;
        CHECK(std::abs(p(s.equations[1].residual)) == doctest::Approx(std::abs(10 - y)));
        CHECK(std::abs(p(s.equations[2].residual)) == doctest::Approx(std::abs(10 - z)));
    }
}

TEST_CASE("when-equations: assignments, reinit, discrete Reals, vector conditions") {
    auto r = lower_source(R"(
model M
  Real x(start = 1, fixed = true);
  Real level;
  Integer n(start = 0);
equation
  der(x) = -1;
  when x < 0.5 then
    n = pre(n) + 1;
    level = x;
    reinit(x, 1);
  elsewhen time > 10 then
    n = 0;
    level = 0;
  end when;
  when {initial(), sample(0, 0.1)} then
    assert(n < 100, "too many");
  end when;
end M;
)",
                          "M");
    INFO(r.diags);
    // an assert inside a when-equation is left out (R001)
    CHECK(!r.sys);
    CHECK(has(r.diags, "[R001]"));

    r = lower_source(R"(
model M
  Real x(start = 1, fixed = true);
  Real level;
  Integer n(start = 0);
  Boolean tick;
equation
  der(x) = -1;
  when x < 0.5 then
    n = pre(n) + 1;
    level = x;
    reinit(x, 1);
  elsewhen time > 10 then
    n = 0;
    level = 0;
  end when;
  when {initial(), sample(0, 0.1)} then
    tick = not pre(tick);
  end when;
end M;
)",
                     "M");
    INFO(r.diags);
    REQUIRE(r.sys);
    const auto& s = *r.sys;
    CHECK(s.equations.size() == 1);  // der(x) = -1 only
    REQUIRE(s.whens.size() == 2);
    const auto& w = s.whens[0];
    REQUIRE(w.branches.size() == 2);
    CHECK(!w.initial);
    CHECK(w.branches[0].assignments.size() == 2);
    CHECK(w.branches[0].reinits.size() == 1);
    CHECK(w.branches[0].spans.size() == 3);
    CHECK(w.branches[0].reinits[0].first == symbol(s, "x"));
    CHECK(w.branches[1].assignments.size() == 2);
    auto level = symbol(s, "level");
    auto n = symbol(s, "n");
    CHECK(s.symbols[static_cast<std::size_t>(level)].kind == dae::SymbolKind::Discrete);
    CHECK(s.symbols[static_cast<std::size_t>(n)].kind == dae::SymbolKind::Discrete);
    CHECK(s.symbols[static_cast<std::size_t>(symbol(s, "x"))].kind == dae::SymbolKind::Unknown);
    Point p(s);
    p.set("x", 0.4);
    CHECK(p(w.branches[0].condition) == 1.0);
    p.set("x", 0.6);
    CHECK(p(w.branches[0].condition) == 0.0);
    // {initial(), sample(...)}: an Or of the two instants, marked as an initial clause
    const auto& w2 = s.whens[1];
    CHECK(w2.initial);
    CHECK(s.dag.node(w2.branches[0].condition).kind == symbolic::Kind::Or);
    CHECK(s.dag.children(w2.branches[0].condition).size() == 2);
}

TEST_CASE("algorithms become a synthesized function and one residual per assigned variable") {
    auto r = lower_source(R"(
model M
  Real x, y, z;
equation
  x = time;
algorithm
  y := 2 * x;
  if y > 1 then
    z := y + der(x);
  else
    z := 0;
  end if;
end M;
)",
                          "M");
    INFO(r.diags);
    REQUIRE(r.sys);
    const auto& s = *r.sys;
    REQUIRE(s.equations.size() == 3);
    CHECK(s.equations[1].source == 1);
    CHECK(s.equations[2].source == 1);
    const auto& fn = s.model.functions.back();
    CHECK(fn.name == "$algorithm_0");
    CHECK(fn.inputs.size() == 2);  // x and der(x)
    CHECK(fn.outputs.size() == 2);  // y and z
    Point p(s);
    for (double x : {0.3, 0.8}) {
        p.set("x", x).set("der(x)", 0.5).set("y", 0).set("z", 0);
        double y = 2 * x, z = y > 1 ? y + 0.5 : 0;
        CHECK(std::abs(p(s.equations[1].residual)) == doctest::Approx(y));
        CHECK(std::abs(p(s.equations[2].residual)) == doctest::Approx(z));
    }
}

TEST_CASE("a when-statement in an algorithm is unsupported (R005)") {
    auto r = lower_source(R"(
model M
  Real x;
  discrete Real y;
equation
  x = time;
algorithm
  when x > 1 then
    y := x;
  end when;
end M;
)",
                          "M");
    CHECK(r.flattened);
    CHECK(!r.sys);
    CHECK(has(r.diags, "[R005]"));
    CHECK(has(r.diags, "unsupported: when-statement in an algorithm section"));
}

TEST_CASE("function calls: array arguments become Array nodes, array outputs one Call each") {
    auto r = lower_source(R"(
function norm2
  input Real v[3];
  output Real s;
algorithm
  s := v * v;
end norm2;
function split
  input Real a;
  input Real scale = 2;
  output Real p[2];
  output Real q;
algorithm
  p := {a, scale * a};
  q := -a;
end split;
model M
  Real x[3], s, p[2], q;
equation
  x = {time, 2 * time, 3};
  s = norm2(x);
  (p, q) = split(s);
end M;
)",
                          "M");
    INFO(r.diags);
    REQUIRE(r.sys);
    const auto& s = *r.sys;
    REQUIRE(s.equations.size() == 7);
    // s = norm2({x[1], x[2], x[3]}): the Call's argument is one Array of 3 symbols
    symbolic::NodeId call = symbolic::kNoNode;
    std::vector<symbolic::NodeId> stack{s.equations[3].residual};
    while (!stack.empty()) {
        auto n = stack.back();
        stack.pop_back();
        if (s.dag.node(n).kind == symbolic::Kind::Call) call = n;
        for (auto c : s.dag.children(n)) stack.push_back(c);
    }
    REQUIRE(call != symbolic::kNoNode);
    auto args = s.dag.children(call);
    REQUIRE(args.size() == 1);
    CHECK(s.dag.node(args[0]).kind == symbolic::Kind::Array);
    CHECK(s.dag.children(args[0]).size() == 3);
    Point p(s);
    p.set("x[1]", 1).set("x[2]", 2).set("x[3]", 3).set("s", 20);
    CHECK(std::abs(p(s.equations[3].residual)) == doctest::Approx(6));
    // (p, q) = split(s) with the default scale = 2: p = {s, 2 s}, q = -s
    p.set("p[1]", 0).set("p[2]", 0).set("q", 0);
    CHECK(std::abs(p(s.equations[4].residual)) == doctest::Approx(20));
    CHECK(std::abs(p(s.equations[5].residual)) == doctest::Approx(40));
    CHECK(std::abs(p(s.equations[6].residual)) == doctest::Approx(20));
}

TEST_CASE("assertions, and an initial assert guarded by initial()") {
    auto r = lower_source(R"(
model M
  Real x;
equation
  x = time;
  assert(x < 10, "x too large");
initial equation
  assert(x > -1, "x too small at the start");
end M;
)",
                          "M");
    INFO(r.diags);
    REQUIRE(r.sys);
    const auto& s = *r.sys;
    REQUIRE(s.assertions.size() == 2);
    Point p(s);
    p.set("x", 11);
    CHECK(p(s.assertions[0].condition) == 0.0);
    p.set("x", -5);
    CHECK(p(s.assertions[0].condition) == 1.0);
    // outside initialization the initial assert holds whatever x is
    CHECK(p(s.assertions[1].condition) == 1.0);
    symbolic::EvalPoint at;
    at.symbols = p.values;
    CHECK(symbolic::evaluate(s.dag, s.assertions[1].condition, at, true) == 0.0);
}

TEST_CASE("errors: Boolean equation that is no assignment (R002), if without else (R003)") {
    auto r = lower_source(R"(
model M
  Boolean a, b, c, d;
equation
  a = time > 1;
  b = time > 2;
  c = time > 3;
  a or b = c and d;
end M;
)",
                          "M");
    CHECK(r.flattened);
    CHECK(!r.sys);
    CHECK(has(r.diags, "[R002]"));

    r = lower_source(R"(
model M
  Real x, y;
equation
  x = time;
  der(y) = x;
initial equation
  if x > 0 then
    y = 1;
  end if;
end M;
)",
                     "M");
    CHECK(r.flattened);
    CHECK(!r.sys);
    CHECK(has(r.diags, "[R003]"));
}

TEST_CASE("errors: when-equation target not a variable (R004), terminate (R001)") {
    auto r = lower_source(R"(
model M
  Real x;
  discrete Real y;
equation
  x = time;
  when x > 1 then
    2 * y = x;
  end when;
end M;
)",
                          "M");
    CHECK(r.flattened);
    CHECK(!r.sys);
    CHECK(has(r.diags, "[R004]"));

    r = lower_source(R"(
model M
  Real x;
equation
  x = time;
  when x > 1 then
    terminate("done");
  end when;
end M;
)",
                     "M");
    CHECK(r.flattened);
    CHECK(!r.sys);
    CHECK(has(r.diags, "[R001]"));
    CHECK(has(r.diags, "unsupported: `terminate`"));
}

TEST_CASE("der of an expression that cannot be differentiated (R006)") {
    auto r = lower_source(R"(
impure function noise
  input Real u;
  output Real y;
algorithm
  y := u;
end noise;
model M
  Real x, y;
equation
  x = time;
  y = der(noise(x));
end M;
)",
                          "M");
    INFO(r.diags);
    CHECK(r.flattened);
    CHECK(!r.sys);
    CHECK(has(r.diags, "[R006]"));
}

TEST_CASE("scale: lowering a generated model of 10,000 equations (timing as a message)") {
    auto t0 = std::chrono::steady_clock::now();
    syntax::SourceManager sources;
    syntax::Diagnostics diags(sources);
    library::Library lib(sources, diags);
    lib.add_embedded("test.lbr", R"(
model M
  parameter Integer n = 10000;
  parameter Real k[n] = fill(2, n);
  Real x[n];
equation
  x[1] = sin(time);
  for i in 2:n loop
    x[i] = k[i] * x[i - 1] + der(x[i - 1]);
  end for;
end M;
)");
    auto m = flatten::flatten_class(lib, "M", diags);
    INFO([&] {
        std::ostringstream d;
        diags.render(d);
        return d.str();
    }());
    REQUIRE(m);
    auto t1 = std::chrono::steady_clock::now();
    auto sys = dae::lower(std::move(*m), diags);
    auto t2 = std::chrono::steady_clock::now();
    REQUIRE(sys);
    MESSAGE("flatten " << std::chrono::duration<double>(t1 - t0).count() << " s, lower "
                       << std::chrono::duration<double>(t2 - t1).count() << " s for "
                       << sys->equations.size() << " equations");
    CHECK(sys->equations.size() == 10000);
    CHECK(sys->symbols.size() == 10000 + 9999);  // x[i] and der(x[1..n-1])
}
