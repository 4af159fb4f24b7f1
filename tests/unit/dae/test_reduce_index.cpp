// Index reduction through reduce(): the pendulum (index 3), two rigidly coupled inertias
// (index 2) under every stateSelect, and the failures (index over the limit, a derivative that is
// not known, stateSelect that cannot be honoured).
#include "reduce_support.hpp"

using namespace reduce_test;

namespace {

const char* kPendulum = R"(
model Pendulum
  parameter Real L = 1 "length";
  parameter Real m = 1 "mass";
  parameter Real g = 9.81;
  Real x(start = 0.6, fixed = true, stateSelect = %X%), y(start = -0.8);
  Real vx(start = 0, fixed = true, stateSelect = %X%), vy(start = 0);
  Real lambda "rod force per length";
equation
  der(x) = vx;
  der(y) = vy;
  m * der(vx) = -lambda * x;
  m * der(vy) = -lambda * y - m * g;
  x ^ 2 + y ^ 2 = L ^ 2;
end Pendulum;
)";

std::string with(std::string text, const std::string& key, const std::string& value) {
    for (std::size_t p; (p = text.find(key)) != std::string::npos;) text.replace(p, key.size(), value);
    return text;
}

const char* kCoupled = R"(
model Coupled
  parameter Real J1 = 0.1, J2 = 2, ratio = 10;
  Real phi1(stateSelect = %S1%), w1(stateSelect = %S1%);
  Real phi2(stateSelect = %S2%), w2(stateSelect = %S2%);
  Real tau "gear torque on the first inertia";
equation
  der(phi1) = w1;
  der(phi2) = w2;
  J1 * der(w1) = 1 - tau;
  J2 * der(w2) = ratio * tau;
  phi1 = ratio * phi2;
end Coupled;
)";

Reduced coupled(const std::string& s1, const std::string& s2) {
    return reduce_source(with(with(kCoupled, "%S1%", "StateSelect." + s1), "%S2%", "StateSelect." + s2),
                         "Coupled");
}

// Runs the blocks with the states at `values` and returns the worst DAE residual.
double residual_at(const Reduced& r, const std::vector<double>& values) {
    Evaluator ev(*r.dae);
    for (std::size_t k = 0; k < r.dae->states.size(); ++k) ev.set(r.dae->states[k], values[k]);
    REQUIRE(ev.run(r.dae->blocks));
    return ev.worst_residual();
}

}  // namespace

TEST_CASE("the Cartesian pendulum: index 3, two states, two dummy derivatives") {
    Reduced r = reduce_source(with(kPendulum, "%X%", "StateSelect.default"), "Pendulum");
    INFO(r.messages);
    REQUIRE(r.dae);
    const dae::Dae& d = *r.dae;
    // The constraint differentiated twice, the velocity equations once (Pantelides' matching).
    int once = 0, twice = 0;
    for (const auto& eq : d.equations) {
        once += eq.order == 1 ? 1 : 0;
        twice += eq.order == 2 ? 1 : 0;
    }
    CHECK(once == 3);
    CHECK(twice == 1);
    CHECK(d.equations.size() == 9);
    REQUIRE(d.states.size() == 2);
    // One position and the matching velocity are the states; the others' derivatives are dummies.
    auto states = r.names(d.states);
    const bool x_pair = states == std::vector<std::string>{"x", "vx"};
    const bool y_pair = states == std::vector<std::string>{"y", "vy"};
    CHECK((x_pair || y_pair));
    CHECK(r.names(d.dummy_derivatives) == (x_pair ? std::vector<std::string>{"der(y)", "der(vy)"}
                                                   : std::vector<std::string>{"der(x)", "der(vx)"}));
    CHECK(r.role("lambda") == dae::Role::Algebraic);
    // Numerically: any state values on the circle's domain give a point where all equations,
    // the differentiated constraints too, hold.
    CHECK(residual_at(r, {x_pair ? 0.6 : -0.8, 0.3}) < 1e-8);
    // The choice of x or y is made with the Jacobian at the start point: reported as such.
    CHECK(r.has_code("G013"));
    CHECK(contains(r.text_of("G013"), "`der("));
}

TEST_CASE("the pendulum honours stateSelect = prefer on x and vx") {
    Reduced r = reduce_source(with(kPendulum, "%X%", "StateSelect.prefer"), "Pendulum");
    INFO(r.messages);
    REQUIRE(r.dae);
    CHECK(r.names(r.dae->states) == std::vector<std::string>{"x", "vx"});
    CHECK(r.role("y") == dae::Role::Algebraic);
    CHECK(r.role("der(y)") == dae::Role::DummyDerivative);
    CHECK(residual_at(r, {0.6, 0.2}) < 1e-8);
}

TEST_CASE("the pendulum with stateSelect = avoid on x and vx takes y and vy") {
    Reduced r = reduce_source(with(kPendulum, "%X%", "StateSelect.avoid"), "Pendulum");
    INFO(r.messages);
    REQUIRE(r.dae);
    CHECK(r.names(r.dae->states) == std::vector<std::string>{"y", "vy"});
    CHECK(residual_at(r, {-0.8, 0.2}) < 1e-8);
}

TEST_CASE("two rigidly coupled inertias: one angle and speed pair, by stateSelect") {
    SUBCASE("prefer on the second") {
        Reduced r = coupled("default", "prefer");
        INFO(r.messages);
        REQUIRE(r.dae);
        CHECK(r.names(r.dae->states) == std::vector<std::string>{"phi2", "w2"});
        CHECK(r.names(r.dae->dummy_derivatives) == std::vector<std::string>{"der(phi1)", "der(w1)"});
        CHECK(residual_at(r, {0.3, -1.5}) < 1e-9);
    }
    SUBCASE("no stateSelect: the angle and speed of one inertia, not a mix of both") {
        Reduced r = coupled("default", "default");
        INFO(r.messages);
        REQUIRE(r.dae);
        const auto states = r.names(r.dae->states);
        const bool second = states == std::vector<std::string>{"phi2", "w2"};
        const bool first = states == std::vector<std::string>{"phi1", "w1"};
        CHECK((first || second));
        CHECK(residual_at(r, {0.3, -1.5}) < 1e-9);
    }
    SUBCASE("prefer on the first") {
        Reduced r = coupled("prefer", "default");
        INFO(r.messages);
        REQUIRE(r.dae);
        CHECK(r.names(r.dae->states) == std::vector<std::string>{"phi1", "w1"});
        CHECK(residual_at(r, {0.3, -1.5}) < 1e-9);
    }
    SUBCASE("avoid on the first") {
        Reduced r = coupled("avoid", "default");
        INFO(r.messages);
        REQUIRE(r.dae);
        CHECK(r.names(r.dae->states) == std::vector<std::string>{"phi2", "w2"});
    }
    SUBCASE("avoid on the second") {
        Reduced r = coupled("default", "avoid");
        INFO(r.messages);
        REQUIRE(r.dae);
        CHECK(r.names(r.dae->states) == std::vector<std::string>{"phi1", "w1"});
        // The gear torque is computed, not iterated: the coupled system is linear in it.
        CHECK(r.role("tau") == dae::Role::Algebraic);
    }
    SUBCASE("always on both cannot be honoured") {
        Reduced r = coupled("always", "always");
        INFO(r.messages);
        REQUIRE(r.dae);
        CHECK(r.dae->states.size() == 2);
        CHECK(r.has_code("G014"));
        CHECK(contains(r.text_of("G014"), "stateSelect = always"));
        // The dummy named is a derivative, not the variable itself.
        CHECK(contains(r.text_of("G014"), "made `der("));
    }
}

TEST_CASE("stateSelect = never on a variable that must be a state is a warning") {
    Reduced r = reduce_source(R"(
model Never
  Real x(stateSelect = StateSelect.never, start = 1, fixed = true);
equation
  der(x) = -x;
end Never;
)",
                               "Never");
    INFO(r.messages);
    REQUIRE(r.dae);
    CHECK(r.has_code("G015"));
    CHECK(contains(r.text_of("G015"), "`x`"));
    CHECK(r.names(r.dae->states) == std::vector<std::string>{"x"});
}

TEST_CASE("a model of index above the differentiation limit is refused") {
    Reduced r = reduce_source(R"(
model DeepIndex
  parameter Integer n = 13;
  Real x[n];
equation
  x[1] = sin(time);
  for i in 1:n - 1 loop
    der(x[i]) = x[i + 1];
  end for;
end DeepIndex;
)",
                               "DeepIndex");
    INFO(r.messages);
    CHECK(!r.dae);
    CHECK(r.has_code("G010"));
    CHECK(contains(r.text_of("G010"), "index reduction failed"));
}

TEST_CASE("index reduction that needs the derivative of an input fails with the equation") {
    Reduced r = reduce_source(R"(
model InputIndex
  input Real u;
  Real x1, x2;
equation
  x1 = sin(u);
  der(x1) = x2;
end InputIndex;
)",
                               "InputIndex");
    INFO(r.messages);
    CHECK(!r.dae);
    CHECK(r.has_code("R040"));
    CHECK(contains(r.text_of("R040"), "`u`"));
}

TEST_CASE("a second derivative written directly: x and der(x) are both states") {
    Reduced r = reduce_source(R"(
model Second
  Real x(start = 1, fixed = true);
equation
  der(der(x)) = -4 * x;
end Second;
)",
                               "Second");
    INFO(r.messages);
    REQUIRE(r.dae);
    const dae::Dae& d = *r.dae;
    CHECK(r.names(d.states) == std::vector<std::string>{"x", "der(x)"});
    // y'(x) gets its own symbol, tied to the state der(x) by an equation (first-order form).
    CHECK(r.names(d.derivatives) == std::vector<std::string>{"$der(x)", "der(der(x))"});
    CHECK(r.role("$der(x)") == dae::Role::StateDerivative);
    CHECK(r.role("der(x)") == dae::Role::State);
    Evaluator ev(d);
    ev.set(r.symbol("x"), 0.5);
    ev.set(r.symbol("der(x)"), 0.2);
    REQUIRE(ev.run(d.blocks));
    CHECK(ev.get(r.symbol("der(der(x))")) == doctest::Approx(-2.0));
    CHECK(ev.get(r.symbol("$der(x)")) == doctest::Approx(0.2));
    // Initialization: der(x) has no start value given, so it is assumed (a state).
    CHECK(r.names(d.init.assumed_fixed) == std::vector<std::string>{"der(x)"});
}

TEST_CASE("a pendulum started at its centre has no regular state selection") {
    // x = y = 0 at the start: the constraint's Jacobian (2x, 2y) vanishes, no selection is
    // regular there.
    Reduced r = reduce_source(R"(
model Centre
  Real x, y, vx, vy, lambda;
equation
  der(x) = vx;
  der(y) = vy;
  der(vx) = -lambda * x;
  der(vy) = -lambda * y - 9.81;
  x ^ 2 + y ^ 2 = 1;
end Centre;
)",
                               "Centre");
    INFO(r.messages);
    CHECK(!r.dae);
    CHECK(r.has_code("G012"));
}

TEST_CASE("an alias of the derivative of an algebraic variable is computed by index reduction") {
    // x2 = der(x1) is an alias equation; der(x1) then occurs in no equation, but x2 needs it:
    // the equation of x1 is differentiated.
    Reduced r = reduce_source(R"(
model DerAlias
  Real x1, x2;
equation
  x1 = sin(time);
  der(x1) = x2;
end DerAlias;
)",
                               "DerAlias");
    INFO(r.messages);
    REQUIRE(r.dae);
    CHECK(r.dae->states.empty());
    Evaluator ev(*r.dae);
    ev.time = 0.4;
    REQUIRE(ev.run(r.dae->blocks));
    CHECK(ev.alias_value(r.symbol("x2")) == doctest::Approx(std::cos(0.4)));
    CHECK(ev.get(r.symbol("der(x1)")) == doctest::Approx(std::cos(0.4)));
}

TEST_CASE("a function derived by lowering and again by index reduction is in the model once") {
    // der(f(x)) is expanded while lowering; f(x) = sin(time) is differentiated by Pantelides.
    Reduced r = reduce_source(R"(
model Dup
  function f
    input Real u;
    output Real v;
  algorithm
    v := u ^ 3 + u;
  end f;
  Real x(start = 0), y, z;
equation
  der(x) = y;
  f(x) = sin(time);
  z = der(f(x)) + y;
end Dup;
)",
                              "Dup");
    INFO(r.messages);
    REQUIRE(r.dae);
    int derived = 0;
    for (const auto& fn : r.dae->system.model.functions) derived += fn.name == "Dup.f.$der" ? 1 : 0;
    CHECK(derived == 1);
}
