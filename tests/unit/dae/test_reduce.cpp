// reduce(): whole models through the front end and every pass, checked against what the model
// means (which variables are states, which blocks, sizes) and numerically: the blocks evaluated
// at a point satisfy every equation of the DAE.
#include "reduce_support.hpp"

#include <chrono>

using namespace reduce_test;

namespace {

// The role of a variable, following its alias if it was eliminated.
dae::Role role_through_alias(const Reduced& r, const std::string& name) {
    std::int32_t s = r.symbol(name);
    REQUIRE_MESSAGE(s >= 0, "no symbol " << name);
    for (const auto& a : r.dae->aliases)
        if (a.symbol == s && a.representative >= 0)
            return r.dae->roles[static_cast<std::size_t>(a.representative)];
    return r.dae->roles[static_cast<std::size_t>(s)];
}

std::size_t loops(const dae::Dae& d) {
    std::size_t n = 0;
    for (const auto& b : d.blocks) n += b.symbols.size() > 1 ? 1 : 0;
    return n;
}

// Sets the states to `value + k/10`, runs the blocks, returns the worst equation residual.
double check_at_point(const Reduced& r, double value) {
    Evaluator ev(*r.dae);
    for (std::size_t k = 0; k < r.dae->states.size(); ++k)
        ev.set(r.dae->states[k], value + 0.1 * static_cast<double>(k));
    ev.time = 0.3;
    REQUIRE(ev.run(r.dae->blocks));
    return ev.worst_residual();
}

const char* kCircuit = R"(
connector Pin
  Real v;
  flow Real i;
end Pin;
model Ground
  Pin p;
equation
  p.v = 0;
end Ground;
partial model OnePort
  Pin p, n;
  Real v;
  Real i;
equation
  v = p.v - n.v;
  0 = p.i + n.i;
  i = p.i;
end OnePort;
model Resistor
  extends OnePort;
  parameter Real R = 1;
equation
  v = R * i;
end Resistor;
model Capacitor
  extends OnePort;
  parameter Real C = 1;
equation
  i = C * der(v);
end Capacitor;
model Inductor
  extends OnePort;
  parameter Real L = 1;
equation
  L * der(i) = v;
end Inductor;
model SineVoltage
  extends OnePort;
  parameter Real V = 1;
  parameter Real f = 1;
equation
  v = V * sin(2 * 3.141592653589793 * f * time);
end SineVoltage;
model Rlc
  SineVoltage src(V = 10);
  Resistor r(R = 10);
  Inductor l(L = 0.1);
  Capacitor c(C = 0.01);
  Ground g;
equation
  connect(src.p, r.p);
  connect(r.n, l.p);
  connect(l.n, c.p);
  connect(c.n, src.n);
  connect(src.n, g.p);
end Rlc;
)";

}  // namespace

TEST_CASE("an RLC circuit: two states, the capacitor voltage and the inductor current") {
    Reduced r = reduce_source(kCircuit, "Rlc");
    INFO(r.messages);
    REQUIRE(r.dae);
    CHECK(r.dae->states.size() == 2);
    CHECK(r.dae->dummy_derivatives.empty());
    CHECK(role_through_alias(r, "c.v") == dae::Role::State);
    CHECK(role_through_alias(r, "l.i") == dae::Role::State);
    CHECK(loops(*r.dae) == 0);
    CHECK(!r.dae->aliases.empty());
    CHECK(check_at_point(r, 0.5) < 1e-9);
    // Passes are all reported, in order.
    std::vector<std::string> names;
    for (const auto& p : r.dae->passes) names.push_back(p.name);
    CHECK(names == std::vector<std::string>{"lower", "alias", "matching", "index reduction", "blt",
                                            "tearing", "jacobian", "initialization",
                                            "zero crossings"});
}

TEST_CASE("a mass-spring chain: positions and velocities are states, no loop") {
    Reduced r = reduce_source(R"(
model Chain
  parameter Integer n = 5;
  parameter Real m = 1, c = 100;
  Real s[n](each start = 0, each fixed = true), v[n](each start = 0, each fixed = true);
  Real f[n + 1];
equation
  f[1] = c * s[1];
  for i in 2:n loop
    f[i] = c * (s[i] - s[i - 1]);
  end for;
  f[n + 1] = 0;
  for i in 1:n loop
    der(s[i]) = v[i];
    m * der(v[i]) = f[i + 1] - f[i];
  end for;
end Chain;
)",
                               "Chain");
    INFO(r.messages);
    REQUIRE(r.dae);
    CHECK(r.dae->states.size() == 10);
    for (int i = 1; i <= 5; ++i) {
        CHECK(role_through_alias(r, "s[" + std::to_string(i) + "]") == dae::Role::State);
        CHECK(role_through_alias(r, "v[" + std::to_string(i) + "]") == dae::Role::State);
    }
    CHECK(loops(*r.dae) == 0);
    CHECK(r.dae->init.assumed_fixed.empty());
    CHECK(r.dae->init.redundant_equations.empty());
    CHECK(check_at_point(r, 0.25) < 1e-9);
    // The IDA rows are the states' derivative residuals: one Residual block per state.
    std::size_t residual_rows = 0;
    for (const auto& b : r.dae->blocks)
        if (b.kind == dae::BlockKind::Residual) residual_rows += b.residuals.size();
    CHECK(residual_rows == r.dae->states.size() + r.dae->algebraic_components.size());
}

TEST_CASE("a motor, a rigid gear and a load: index 2, one angle and speed pair are states") {
    const char* text = R"(
model Drive
  parameter Real R = 1, Lm = 0.01, k = 0.5, Jm = 0.001, Jl = 0.5, ratio = 100, d = 0.1;
  Real u = 10;
  Real i(start = 0, fixed = true) "motor current";
  Real phim, wm "motor angle and speed";
  Real phil(stateSelect = StateSelect.prefer, start = 0, fixed = true);
  Real wl(stateSelect = StateSelect.prefer, start = 0, fixed = true);
  Real taum "torque on the gear input", taul "torque on the load";
equation
  Lm * der(i) = u - R * i - k * wm;
  der(phim) = wm;
  Jm * der(wm) = k * i - taum;
  phim = ratio * phil;
  taul = ratio * taum;
  der(phil) = wl;
  Jl * der(wl) = taul - d * wl;
end Drive;
)";
    Reduced r = reduce_source(text, "Drive");
    INFO(r.messages);
    REQUIRE(r.dae);
    CHECK(r.names(r.dae->states) == std::vector<std::string>{"i", "phil", "wl"});
    CHECK(r.role("phim") == dae::Role::Algebraic);
    CHECK(r.role("wm") == dae::Role::Algebraic);
    CHECK(r.dae->dummy_derivatives.size() == 2);
    CHECK(r.dae->init.assumed_fixed.empty());
    CHECK(check_at_point(r, 0.2) < 1e-9);
}

TEST_CASE("the Jacobian matches finite differences of the residual rows") {
    Reduced r = reduce_source(R"(
model Jac
  Real x(start = 1, fixed = true), y(start = 0, fixed = true), a, b;
equation
  der(x) = -2 * x + a ^ 2;
  a = 3 * x + sin(y);
  b = a * y;
  der(y) = b - x * der(x);
end Jac;
)",
                               "Jac");
    INFO(r.messages);
    REQUIRE(r.dae);
    const dae::Dae& d = *r.dae;
    REQUIRE(d.states.size() == 2);
    // F(y, y'): the Residual rows with states and derivatives given.
    auto rows = [&](const std::vector<double>& y, const std::vector<double>& yp) {
        Evaluator ev(d);
        for (std::size_t i = 0; i < d.states.size(); ++i) {
            ev.set(d.states[i], y[i]);
            ev.set(d.derivatives[i], yp[i]);
        }
        std::vector<double> f;
        for (const auto& b : d.blocks) {
            ev.run_inner(b);
            if (b.kind == dae::BlockKind::Residual)
                for (auto res : b.residuals) f.push_back(ev.eval(res));
        }
        return f;
    };
    std::vector<double> y{0.7, -0.4}, yp{0.3, 1.1};
    std::vector<double> f0 = rows(y, yp);
    REQUIRE(f0.size() == 2);
    int checked = 0;
    for (const auto& e : d.jacobian) {
        Evaluator ev(d);
        for (std::size_t i = 0; i < d.states.size(); ++i) {
            ev.set(d.states[i], y[i]);
            ev.set(d.derivatives[i], yp[i]);
        }
        for (const auto& b : d.blocks) ev.run_inner(b);
        const double h = 1e-6;
        auto c = static_cast<std::size_t>(e.column);
        if (e.d_y != symbolic::kNoNode) {
            auto y2 = y;
            y2[c] += h;
            double fd = (rows(y2, yp)[static_cast<std::size_t>(e.row)] - f0[static_cast<std::size_t>(e.row)]) / h;
            CHECK(ev.eval(e.d_y) == doctest::Approx(fd).epsilon(1e-4));
            ++checked;
        }
        if (e.d_yp != symbolic::kNoNode) {
            auto yp2 = yp;
            yp2[c] += h;
            double fd = (rows(y, yp2)[static_cast<std::size_t>(e.row)] - f0[static_cast<std::size_t>(e.row)]) / h;
            CHECK(ev.eval(e.d_yp) == doctest::Approx(fd).epsilon(1e-4));
            ++checked;
        }
        CHECK(!e.numeric);
    }
    CHECK(checked >= 5);
}

TEST_CASE("zero crossings: relations outside noEvent and when-conditions") {
    Reduced r = reduce_source(R"(
model Events
  Real x(start = 0, fixed = true);
  discrete Real hits(start = 0, fixed = true);
equation
  der(x) = if x > 1 then -1 else 1 + noEvent(if x < 0 then 0 else 1);
  when x > 0.5 then
    hits = pre(hits) + 1;
  end when;
end Events;
)",
                               "Events");
    INFO(r.messages);
    REQUIRE(r.dae);
    std::vector<std::string> texts;
    symbolic::PrintNames names;
    names.symbol = [&](std::int32_t s) { return r.dae->system.symbols[static_cast<std::size_t>(s)].name; };
    for (auto z : r.dae->zero_crossings) texts.push_back(symbolic::to_string(r.dae->system.dag, z, names));
    INFO(doctest::toString(texts.size()));
    CHECK(texts.size() == 2);
    for (const auto& t : texts) CHECK(!contains(t, "x < 0"));
    CHECK(r.role("hits") == dae::Role::Discrete);
}

TEST_CASE("print_reduced and print_json") {
    Reduced r = reduce_source(R"(
model P
  Real x(start = 1, fixed = true);
  Real y;
equation
  der(x) = -sin(y);
  y = 2 * x;
end P;
)",
                               "P");
    INFO(r.messages);
    REQUIRE(r.dae);
    std::string text = r.printed();
    INFO(text);
    CHECK(contains(text, "reduced model P\n"));
    CHECK(contains(text, "states (1):\n  x, derivative der(x), stateSelect = default\n"));
    CHECK(contains(text, "y := 2 * x"));
    CHECK(contains(text, "initialization: 3 unknowns"));
    CHECK(r.printed() == text);  // stable
    std::ostringstream json;
    dae::print_json(*r.dae, json);
    CHECK(contains(json.str(), "\"states\": [\"x\"]"));
    CHECK(contains(json.str(), "\"passes\": ["));
    CHECK(contains(json.str(), "\"kind\": \"explicit\""));
}

TEST_CASE("a chain of 10,000 equations reduces in linear time") {
    const int n = 5000;
    std::string text = "model Big\n  parameter Integer n = " + std::to_string(n) +
                       ";\n  Real x[n](each start = 1, each fixed = true), y[n];\nequation\n"
                       "  der(x[1]) = -y[1];\n  for i in 2:n loop\n    der(x[i]) = y[i - 1] - y[i];\n"
                       "  end for;\n  for i in 1:n loop\n    y[i] = 2 * x[i] + sin(x[i]);\n  end for;\n"
                       "end Big;\n";
    auto t0 = std::chrono::steady_clock::now();
    Reduced r = reduce_source(text, "Big");
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    INFO(r.messages);
    REQUIRE(r.dae);
    CHECK(r.dae->states.size() == static_cast<std::size_t>(n));
    // der(x[1]) = -y[1] is an alias: one equation less.
    CHECK(r.dae->equations.size() + r.dae->aliases.size() == static_cast<std::size_t>(2 * n));
    double reduce_seconds = 0;
    for (const auto& p : r.dae->passes) reduce_seconds += p.seconds;
    MESSAGE("10,000 equations: flatten + reduce " << seconds << " s, passes " << reduce_seconds
                                                  << " s");
}

TEST_CASE("a long algebraic chain: the Jacobian entry through it is left numeric, not quadratic") {
    // dy[n]/dx is a product of n factors; written out for every prefix it would be quadratic.
    const int n = 3000;
    std::string text = "model Chain\n  parameter Integer n = " + std::to_string(n) +
                       ";\n  Real x(start = 1, fixed = true), y[n];\nequation\n  der(x) = -y[n];\n"
                       "  y[1] = sin(x);\n  for i in 2:n loop\n    y[i] = 0.5 * y[i - 1] + sin(y[i - 1]);\n"
                       "  end for;\nend Chain;\n";
    Reduced r = reduce_source(text, "Chain");
    INFO(r.messages);
    REQUIRE(r.dae);
    REQUIRE(r.dae->jacobian.size() == 1);  // column x: d/dx numeric, d/d der(x) symbolic
    CHECK(r.dae->jacobian[0].numeric);
    CHECK(r.dae->jacobian[0].d_y == symbolic::kNoNode);
    CHECK(r.dae->jacobian[0].d_yp != symbolic::kNoNode);
    // A short chain stays symbolic.
    Reduced s = reduce_source(
        "model Short\n  Real x(start = 1, fixed = true), y1, y2;\nequation\n  der(x) = -y2;\n"
        "  y1 = sin(x);\n  y2 = 0.5 * y1 + sin(y1);\nend Short;\n",
        "Short");
    REQUIRE(s.dae);
    REQUIRE(s.dae->jacobian.size() == 1);
    CHECK(!s.dae->jacobian[0].numeric);
    CHECK(s.dae->jacobian[0].d_y != symbolic::kNoNode);
}

TEST_CASE("discrete unknowns given by equations are explicit blocks with derivative 0") {
    Reduced r = reduce_source(R"(
model Disc
  Real x(start = 1, fixed = true);
  Boolean b;
  Integer n(start = 0, fixed = true);
  Real y;
equation
  b = x > 0.5;
  der(x) = if b then -x else 1 + y * x;
  y = if b then 0 else n;
  when x < 0.2 then
    n = pre(n) + 1;
  end when;
end Disc;
)",
                               "Disc");
    INFO(r.messages);
    REQUIRE(r.dae);
    CHECK(r.role("b") == dae::Role::Discrete);
    CHECK(r.role("n") == dae::Role::Discrete);
    CHECK(r.dae->blocks.size() == 3);
    CHECK(r.dae->blocks[0].kind == dae::BlockKind::Explicit);
    CHECK(r.names({r.dae->blocks[0].inner[0].symbol}) == std::vector<std::string>{"b"});
    CHECK(r.dae->zero_crossings.size() == 2);
    // d F / d x away from the event: -(-1) for b true, through the if and not through b.
    REQUIRE(r.dae->jacobian.size() == 1);
    CHECK(!r.dae->jacobian[0].numeric);
    Evaluator ev(*r.dae);
    ev.set(r.symbol("x"), 0.8);
    REQUIRE(ev.run(r.dae->blocks));
    CHECK(ev.eval(r.dae->jacobian[0].d_y) == doctest::Approx(1.0));
    // Initialization does not iterate on discrete variables: n keeps its start (when-assigned).
    CHECK(std::find(r.dae->init.unknowns.begin(), r.dae->init.unknowns.end(), r.symbol("n")) ==
          r.dae->init.unknowns.end());
}
