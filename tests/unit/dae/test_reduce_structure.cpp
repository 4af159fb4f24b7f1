// Structural diagnostics and the initialization problem: over- and under-determined models name
// the equations (with spans and instance paths) and the variables; initialization assumes start
// values (preferring states) or leaves out redundant equations, and says which.
#include "reduce_support.hpp"

using namespace reduce_test;

namespace {

// The 1-based line of a span in the test source.
std::uint32_t line_of(const Reduced& r, syntax::Span span) {
    if (!span.valid()) return 0;
    return r.sources->file(span.file).line_col(span.begin).line;
}

const syntax::Diagnostic* find(const Reduced& r, const std::string& code) {
    for (const auto& d : r.all())
        if (d.code == code) return &d;
    return nullptr;
}

}  // namespace

TEST_CASE("an over-determined variable and an under-determined one are named with their lines") {
    Reduced r = reduce_source(R"(model Top
  model Sub
    Real u;
  equation
    u ^ 2 = 1;
  end Sub;
  Sub s;
  Real w "has no equation";
equation
  s.u ^ 3 = 2;
end Top;
)",
                               "Top");
    INFO(r.messages);
    REQUIRE(r.flattened);
    CHECK(!r.dae);
    const syntax::Diagnostic* over = find(r, "G001");
    REQUIRE(over);
    CHECK(contains(over->message, "structurally singular (over-determined): 2 equations for the 1 "
                                  "variable `s.u` (1 equation too many)"));
    REQUIRE(over->notes.size() == 2);
    std::vector<std::uint32_t> lines{line_of(r, over->notes[0].span), line_of(r, over->notes[1].span)};
    std::sort(lines.begin(), lines.end());
    CHECK(lines == std::vector<std::uint32_t>{5, 10});
    bool in_sub = false;
    for (const auto& n : over->notes) in_sub = in_sub || contains(n.message, "in `s`");
    CHECK(in_sub);
    const syntax::Diagnostic* under = find(r, "G002");
    REQUIRE(under);
    CHECK(contains(under->message, "1 variable `w` has only 0 equations"));
    CHECK(line_of(r, under->span) == 8);
    bool unused = false;
    for (const auto& n : under->notes) unused = unused || contains(n.message, "`w` occurs in no equation");
    CHECK(unused);
}

TEST_CASE("two separate singular parts are two diagnostics each") {
    Reduced r = reduce_source(R"(model Two
  Real a, b, c, d, e, f;
equation
  a ^ 2 = 1;
  a ^ 3 = 1;
  b + c + sin(b) = 1;
  d ^ 2 = 4;
  d + sin(d) = 1;
  e * f = 1;
end Two;
)",
                               "Two");
    INFO(r.messages);
    CHECK(!r.dae);
    int over = 0, under = 0;
    for (const auto& diag : r.all()) {
        over += diag.code == "G001" ? 1 : 0;
        under += diag.code == "G002" ? 1 : 0;
    }
    CHECK(over == 2);
    CHECK(under == 2);  // {b, c} and {e, f}
    CHECK(contains(r.messages, "`d`"));
    CHECK(contains(r.messages, "`b` and `c`"));
}

TEST_CASE("an equation left without unknowns is over-determined") {
    Reduced r = reduce_source(R"(model Singular
  Real x, y, z;
equation
  x = 1;
  2 * x = time;
  der(z) = -z;
end Singular;
)",
                               "Singular");
    INFO(r.messages);
    CHECK(!r.dae);
    CHECK(r.has_code("G001"));
    CHECK(contains(r.text_of("G001"), "structurally singular"));
    // Named as written, with what is left of it as a note.
    CHECK(contains(r.text_of("G001"), "equation `2 * x = time` has no unknowns left"));
    CHECK(contains(r.messages, "after folding parameters and eliminating aliases it is `2 - time = 0`"));
    CHECK(r.has_code("G002"));
    CHECK(contains(r.text_of("G002"), "`y`"));
}

TEST_CASE("initialization under-determined: start values of states are assumed fixed") {
    Reduced r = reduce_source(R"(model Under
  Real x(start = 1, fixed = true);
  Real y(start = 2);
  Real z(start = 5) "algebraic: never the one assumed";
equation
  der(x) = -x + z;
  z = 3 * y;
  der(y) = x - y;
end Under;
)",
                               "Under");
    INFO(r.messages);
    REQUIRE(r.dae);
    CHECK(r.names(r.dae->init.assumed_fixed) == std::vector<std::string>{"y"});
    const syntax::Diagnostic* w = find(r, "G030");
    REQUIRE(w);
    CHECK(w->severity == syntax::Severity::Warning);
    CHECK(contains(w->message, "`y` (start = 2)"));
    // The initial values solve: x = 1, y = 2, z = 6, der(x) = 5, der(y) = -1.
    Evaluator ev(*r.dae);
    REQUIRE(ev.run(r.dae->init.blocks));
    CHECK(ev.get(r.symbol("z")) == doctest::Approx(6));
    CHECK(ev.get(r.symbol("der(x)")) == doctest::Approx(5));
    CHECK(ev.get(r.symbol("der(y)")) == doctest::Approx(-1));
}

TEST_CASE("initialization over-determined: the fixed start value is left out and named") {
    Reduced r = reduce_source(R"(model Over
  Real x(start = 1, fixed = true);
initial equation
  x = 1;
equation
  der(x) = -x;
end Over;
)",
                               "Over");
    INFO(r.messages);
    REQUIRE(r.dae);
    REQUIRE(r.dae->init.redundant_equations.size() == 1);
    const syntax::Diagnostic* w = find(r, "G031");
    REQUIRE(w);
    CHECK(w->severity == syntax::Severity::Warning);
    CHECK(contains(r.text_of("G031"), "left out the fixed start value of `x`"));
    CHECK(r.dae->init.assumed_fixed.empty());
}

TEST_CASE("initialization after index reduction: the pendulum with both positions fixed") {
    Reduced r = reduce_source(R"(model Pendulum
  Real x(start = 0.6, fixed = true), y(start = -0.8, fixed = true);
  Real vx(start = 0, fixed = true), vy(start = 0);
  Real lambda;
equation
  der(x) = vx;
  der(y) = vy;
  der(vx) = -lambda * x;
  der(vy) = -lambda * y - 9.81;
  x ^ 2 + y ^ 2 = 1;
end Pendulum;
)",
                               "Pendulum");
    INFO(r.messages);
    REQUIRE(r.dae);
    CHECK(r.has_code("G031"));
    CHECK(r.dae->init.redundant_equations.size() == 1);
    CHECK(r.dae->init.assumed_fixed.empty());
    Evaluator ev(*r.dae);
    REQUIRE(ev.run(r.dae->init.blocks));
    CHECK(ev.worst_residual() < 1e-8);
    CHECK(ev.get(r.symbol("x")) == doctest::Approx(0.6));
    CHECK(ev.get(r.symbol("vy")) == doctest::Approx(0).epsilon(1e-9));
}

TEST_CASE("a parameter with fixed = false is found by initialization") {
    Reduced r = reduce_source(R"(model Param
  parameter Real k(fixed = false, start = 1);
  Real x(start = 2, fixed = true);
initial equation
  der(x) = -4;
equation
  der(x) = -k * x;
end Param;
)",
                               "Param");
    INFO(r.messages);
    REQUIRE(r.dae);
    CHECK(r.dae->init.assumed_fixed.empty());
    Evaluator ev(*r.dae);
    REQUIRE(ev.run(r.dae->init.blocks));
    CHECK(ev.get(r.symbol("k")) == doctest::Approx(2));
}
