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
    std::vector<double> pre_values;  ///< pre(x); empty = the current values
    bool initial = false;            ///< evaluate as at initialization (initial() true)
    explicit Point(const dae::EquationSystem& s) : sys(s), values(s.symbols.size(), 0.0) {}
    Point& set(const std::string& name, double v) {
        auto k = symbol(sys, name);
        REQUIRE_MESSAGE(k >= 0, name);
        values[static_cast<std::size_t>(k)] = v;
        return *this;
    }
    Point& set_pre(const std::string& name, double v) {
        auto k = symbol(sys, name);
        REQUIRE_MESSAGE(k >= 0, name);
        if (pre_values.empty()) pre_values = values;
        pre_values[static_cast<std::size_t>(k)] = v;
        return *this;
    }
    double operator()(symbolic::NodeId n) const {
        symbolic::EvalPoint at;
        at.symbols = values;
        at.pre_symbols = pre_values;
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
        return symbolic::evaluate(sys.dag, n, at, initial);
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
    {
        // an assert inside a when-equation: checked only when its branch fires
        REQUIRE(r.sys);
        const auto& s = *r.sys;
        REQUIRE(s.assertions.size() == 1);
        Point p(s);
        p.set("n", 150);
        CHECK(p(s.assertions[0].condition) == 1.0);  // no event: holds
        p.initial = true;                            // initial() fires the clause
        CHECK(p(s.assertions[0].condition) == 0.0);
        p.set("n", 5);
        CHECK(p(s.assertions[0].condition) == 1.0);
    }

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

TEST_CASE("when-statements: a when-clause whose later statements see the earlier assignments") {
    auto r = lower_source(R"(
model M
  Real x;
  Real d(start = 0);
  Real e;
  Integer k(start = 0);
equation
  x = time;
algorithm
  when x > 1 then
    d := pre(d) + 1;
    e := d * 2;
    if x > 3 then
      k := pre(k) + 10;
      e := e + 1;
    end if;
  elsewhen x < -1 then
    k := 7;
  end when;
end M;
)",
                          "M");
    INFO(r.diags);
    REQUIRE(r.sys);
    const auto& s = *r.sys;
    CHECK(s.equations.size() == 1);  // x = time; the algorithm is the when-clause only
    for (const char* v : {"d", "e", "k"})
        CHECK(s.symbols[static_cast<std::size_t>(symbol(s, v))].kind == dae::SymbolKind::Discrete);
    REQUIRE(s.whens.size() == 1);
    const auto& w = s.whens[0];
    REQUIRE(w.branches.size() == 2);
    const auto& b0 = w.branches[0];
    REQUIRE(b0.assignments.size() == 3);
    CHECK(b0.assignments[0].first == symbol(s, "d"));
    CHECK(b0.assignments[1].first == symbol(s, "e"));
    CHECK(b0.assignments[2].first == symbol(s, "k"));
    CHECK(b0.spans.size() == 3);
    // the values are closed forms over pre() and x: the current d, e, k do not matter
    for (double x : {2.0, 4.0}) {
        Point p(s);
        p.set("x", x).set("d", 100).set("e", -50).set("k", 33);
        p.set_pre("d", 5).set_pre("k", 2);
        const double d = 5 + 1, e = d * 2 + (x > 3 ? 1 : 0), k = x > 3 ? 2 + 10 : 2;
        CHECK(p(b0.assignments[0].second) == doctest::Approx(d));
        CHECK(p(b0.assignments[1].second) == doctest::Approx(e));
        CHECK(p(b0.assignments[2].second) == doctest::Approx(k));
        CHECK(p(b0.condition) == 1.0);
    }
    REQUIRE(w.branches[1].assignments.size() == 1);
    CHECK(w.branches[1].assignments[0].first == symbol(s, "k"));
    CHECK(Point(s)(w.branches[1].assignments[0].second) == 7.0);
}

TEST_CASE("when-statements: vector conditions, several in one section, checks after them") {
    auto r = lower_source(R"(
model M
  Real x = 2 * time;
  Integer n(start = 0, fixed = true);
  Boolean close(start = false, fixed = true);
algorithm
  when {x > 0.1, time > 0.1} then
    n := pre(n) + 1;
  end when;
  when n >= 2 then
    close := true;
  elsewhen n >= 1 then
    close := false;
    reinit(x, 0);
  end when;
  if terminal() then
    assert(n == 3, "count");
  end if;
end M;
)",
                          "M");
    INFO(r.diags);
    REQUIRE(r.sys);
    const auto& s = *r.sys;
    REQUIRE(s.whens.size() == 2);
    CHECK(s.dag.node(s.whens[0].branches[0].condition).kind == symbolic::Kind::Or);
    // the second when-statement reads the n the first one may just have assigned
    Point p(s);
    p.set("n", 2).set_pre("n", 1);
    CHECK(p(s.whens[1].branches[0].condition) == 1.0);
    CHECK(s.whens[1].branches[1].reinits.size() == 1);
    // the if-statement of asserts: an assertion guarded by terminal()
    REQUIRE(s.assertions.size() == 1);
    CHECK(p(s.assertions[0].condition) == 1.0);  // not terminal: holds

    // a variable of two when-statements, and a read before the when-statement that assigns it
    r = lower_source(R"(
model M
  discrete Real y;
algorithm
  when time > 1 then
    y := 1;
  end when;
  when time > 2 then
    y := 2;
  end when;
end M;
)",
                     "M");
    CHECK(!r.sys);
    CHECK(has(r.diags, "unsupported: `y` is assigned in two when-statements in one algorithm "
                       "section [R001]"));
    r = lower_source(R"(
model M
  discrete Real y;
  Real z;
algorithm
  z := 2 * y;
  when time > 1 then
    y := 1;
  end when;
end M;
)",
                     "M");
    CHECK(!r.sys);
    CHECK(has(r.diags, "unsupported: `y` is read here before a later when-statement of the same "
                       "algorithm section assigns it [R001]"));
    r = lower_source(R"(
model M
  discrete Real y;
algorithm
  when time > 1 then
    when time > 2 then
      y := 1;
    end when;
  end when;
end M;
)",
                     "M");
    CHECK(!r.sys);
}

TEST_CASE("terminate in when-equations and when-statements; assert-only algorithms") {
    auto r = lower_source(R"(
model M
  Real x(start = 0, fixed = true);
  Real y(start = 1, fixed = true);
equation
  der(x) = y;
  der(y) = -x;
  when y < 0 then
    terminate("ground");
  end when;
algorithm
  when x > 0.5 then
    if x > 2 then
      terminate("far");
    end if;
  end when;
end M;
)",
                          "M");
    INFO(r.diags);
    REQUIRE(r.sys);
    const auto& s = *r.sys;
    REQUIRE(s.whens.size() == 2);
    REQUIRE(s.whens[0].branches[0].terminations.size() == 1);
    const auto& t0 = s.whens[0].branches[0].terminations[0];
    CHECK(t0.condition == symbolic::kNoNode);
    REQUIRE(t0.message);
    CHECK(t0.span.valid());
    REQUIRE(s.whens[1].branches[0].terminations.size() == 1);
    const auto& t1 = s.whens[1].branches[0].terminations[0];
    REQUIRE(t1.condition != symbolic::kNoNode);
    Point p(s);
    p.set("x", 3);
    CHECK(p(t1.condition) == 1.0);
    p.set("x", 1);
    CHECK(p(t1.condition) == 0.0);

    // an algorithm that assigns nothing: empty branches and guarded asserts
    r = lower_source(R"(
model M
  Real x = time;
  parameter Integer i = 4;
algorithm
  if i == 4 then
  end if;
  assert(x > -1, "low");
  if x > 5 then
    assert(x < 10, "high");
  elseif x < 0 then
  else
    assert(x < 4, "mid");
  end if;
end M;
)",
                     "M");
    INFO(r.diags);
    REQUIRE(r.sys);
    REQUIRE(r.sys->assertions.size() == 3);
    Point q(*r.sys);
    const auto& as = r.sys->assertions;
    for (double x : {-0.5, 3.0, 4.5, 7.0, 12.0}) {
        q.set("x", x);
        CHECK(q(as[0].condition) == (x > -1 ? 1.0 : 0.0));
        CHECK(q(as[1].condition) == (x > 5 && !(x < 10) ? 0.0 : 1.0));
        CHECK(q(as[2].condition) == (x <= 5 && x >= 0 && !(x < 4) ? 0.0 : 1.0));
    }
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

TEST_CASE("errors: when-equation target not a variable (R004), terminate outside when (R001)") {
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
algorithm
  if x > 1 then
    terminate("done");
  end if;
end M;
)",
                     "M");
    CHECK(r.flattened);
    CHECK(!r.sys);
    CHECK(has(r.diags, "unsupported: `terminate` outside a when-statement [R001]"));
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

TEST_CASE("Strings known at compile time fold; one that changes at run time is R001") {
    auto r = lower_source(R"(
model M
  parameter String p = "ab";
  String u;
  String t;
  String s = p + "c";
  Real x;
equation
  u = t + "!";
  t = s + "d";
  x = time;
  assert(t == "abcd", "t");
  assert(u <> "abcd!", "u");
end M;
)",
                          "M");
    INFO(r.diags);
    REQUIRE(r.sys);
    const auto& s = *r.sys;
    CHECK(s.equations.size() == 1);  // x = time
    for (const char* v : {"u", "t", "s"}) CHECK(symbol(s, v) < 0);
    std::map<std::string, std::string> folded;
    for (const auto& pv : s.parameters)
        if (pv.value.type == flat::ScalarType::String)
            folded[s.model.variables[static_cast<std::size_t>(pv.flat_variable)].name] =
                pv.value.strings.at(0);
    CHECK(folded["s"] == "abc");
    CHECK(folded["t"] == "abcd");
    CHECK(folded["u"] == "abcd!");
    REQUIRE(s.assertions.size() == 2);
    CHECK(s.dag.is_constant(s.assertions[0].condition));
    CHECK(Point(s)(s.assertions[0].condition) == 1.0);
    CHECK(Point(s)(s.assertions[1].condition) == 0.0);

    r = lower_source(R"(
model M
  Real x = time;
  String label;
equation
  label = String(x);
end M;
)",
                     "M");
    CHECK(r.flattened);
    CHECK(!r.sys);
    CHECK(has(r.diags, "unsupported: the String variable `label` changes at run time (its value "
                       "is not known at compile time) [R001]"));
}

TEST_CASE("algorithms: an array target goes through a temporary of the synthesized function") {
    auto r = lower_source(R"(
function join
  input Integer a[:];
  input Integer b[:];
  output Integer r[size(a, 1) + size(b, 1)];
algorithm
  r := cat(1, a, b);
end join;
model M
  Integer a[2];
  Integer b[1];
  Integer x[3];
equation
  a[1] = 1;
  a[2] = 2;
  b[1] = 7;
algorithm
  x := join(a, b);
end M;
)",
                          "M");
    INFO(r.diags);
    REQUIRE(r.sys);
    const auto& s = *r.sys;
    REQUIRE(s.equations.size() == 6);
    Point p(s);
    p.set("a[1]", 1).set("a[2]", 2).set("b[1]", 7);
    const double want[] = {1, 2, 7};
    for (int k = 0; k < 3; ++k) {
        // residual x[k] - $algorithm(...)[k] with x = 0
        INFO(k);
        CHECK(p(s.equations[static_cast<std::size_t>(3 + k)].residual) == doctest::Approx(-want[k]));
    }
}

TEST_CASE("tuple equations the flattener folded to a constant") {
    // `(x, ) = f(2)` keeps only the first output: x = 4
    auto r = lower_source(R"(
function f
  input Real u;
  output Real a;
  output Real b;
algorithm
  a := 2 * u;
  b := 3 * u;
end f;
model M
  Real x;
  Real y;
equation
  (x, ) = f(2);
  y = time;
end M;
)",
                          "M");
    INFO(r.diags);
    REQUIRE(r.sys);
    Point p(*r.sys);
    p.set("x", 4);
    CHECK(p(r.sys->equations[0].residual) == doctest::Approx(0.0));
    p.set("x", 5);
    CHECK(p(r.sys->equations[0].residual) == doctest::Approx(1.0));
}
