// Flattening: small models in, flat text and diagnostics out (lookup, modifiers, arrays,
// connections, balance, limits).
#include "lang/flatten/flatten.hpp"

#include <doctest/doctest.h>

#include <sstream>
#include <string>

using namespace lbrm;

namespace {

struct Result {
    bool ok = false;
    std::string flat;
    std::string diags;
    flatten::ModelCounts counts;
};

Result run(const std::string& text, const std::string& cls, flatten::FlattenLimits limits = {}) {
    syntax::SourceManager sources;
    syntax::Diagnostics diags(sources);
    library::Library lib(sources, diags);
    lib.add_embedded("test.lbr", text);
    Result r;
    auto m = flatten::flatten_class(lib, cls, diags, limits);
    std::ostringstream d;
    diags.render(d);
    r.diags = d.str();
    if (m) {
        r.ok = true;
        std::ostringstream out;
        flatten::print_flat(*m, out);
        r.flat = out.str();
        r.counts = flatten::count(*m);
    }
    return r;
}

bool has(const std::string& hay, const std::string& needle) {
    return hay.find(needle) != std::string::npos;
}

}  // namespace

TEST_CASE("a first-order model flattens") {
    auto r = run(R"(
model M
  parameter Real k = 2 "gain";
  Real x(start = 1, fixed = true);
equation
  der(x) = -k * x;
end M;
)",
                 "M");
    INFO(r.diags);
    REQUIRE(r.ok);
    CHECK(has(r.flat, "class M\n"));
    CHECK(has(r.flat, "parameter Real k = 2 \"gain\";"));
    CHECK(has(r.flat, "Real x(start = 1, fixed = true);"));
    CHECK(has(r.flat, "der(x) = -k * x;"));
    CHECK(r.counts.unknowns == 1);
    CHECK(r.counts.equations == 1);
    CHECK(r.counts.states == 1);
    CHECK(r.counts.parameters == 1);
}

TEST_CASE("components, modifiers and extends") {
    auto r = run(R"(
model Base
  parameter Real k = 1;
  Real y;
equation
  y = k;
end Base;
model Gain
  extends Base(k = 3);
end Gain;
model Top
  Gain g(k = 5);
  Gain h;
end Top;
)",
                 "Top");
    INFO(r.diags);
    REQUIRE(r.ok);
    CHECK(has(r.flat, "parameter Real g.k = 5;"));
    CHECK(has(r.flat, "parameter Real h.k = 3;"));
    CHECK(has(r.flat, "g.y = g.k;"));
}

TEST_CASE("unknown names are reported with a hint") {
    auto r = run(R"(
model Revolute
end Revolute;
model M
  Revolut j;
end M;
)",
                 "M");
    CHECK(!r.ok);
    CHECK(has(r.diags, "unknown class `Revolut`"));
    CHECK(has(r.diags, "did you mean `Revolute`?"));
    auto r2 = run("model M Real x; equation x = y; end M;", "M");
    CHECK(!r2.ok);
    CHECK(has(r2.diags, "unknown variable `y`"));
}

TEST_CASE("modification of a missing element") {
    auto r = run(R"(
block Gain
  parameter Real g = 1;
end Gain;
model M
  Gain gain(k = 2);
end M;
)",
                 "M");
    CHECK(!r.ok);
    CHECK(has(r.diags, "modified element `k` not found in `Gain`"));
}

TEST_CASE("arrays, for-equations and structural parameters") {
    auto r = run(R"(
model M
  Real x[n];
  parameter Integer n = 3;
equation
  for i in 1:n loop
    x[i] = i;
  end for;
end M;
)",
                 "M");
    INFO(r.diags);
    REQUIRE(r.ok);
    CHECK(has(r.flat, "Real x[3];"));
    CHECK(has(r.flat, "x[2] = 2;"));
    CHECK(r.counts.equations == 3);
}

TEST_CASE("connections: potentials equal, flows sum to zero") {
    auto r = run(R"(
connector Pin
  Real v;
  flow Real i;
end Pin;
model R
  Pin p, n;
  parameter Real r = 1;
equation
  p.v - n.v = r * p.i;
  p.i + n.i = 0;
end R;
model Ground
  Pin p;
equation
  p.v = 0;
end Ground;
model Circuit
  R r1, r2;
  Ground g;
equation
  connect(r1.p, r2.p);
  connect(r1.n, g.p);
  connect(r2.n, g.p);
end Circuit;
)",
                 "Circuit");
    INFO(r.diags);
    REQUIRE(r.ok);
    CHECK(has(r.flat, "r1.p.v = r2.p.v;"));
    CHECK(has(r.flat, "r1.p.i + r2.p.i = 0"));
    CHECK(has(r.flat, "r1.n.i + r2.n.i + g.p.i = 0"));
}

TEST_CASE("balance check names the problem") {
    auto r = run("model M Real x; Real y; equation x = 1; end M;", "M");
    CHECK(!r.ok);
    CHECK(has(r.diags, "model `M` has 2 unknowns but 1 equations"));
    CHECK(has(r.diags, "`y`"));
}

TEST_CASE("limits: class recursion and flattened size") {
    auto r = run("model A A a; end A;", "A");
    CHECK(!r.ok);
    CHECK(has(r.diags, "recursive"));
    auto r2 = run("model M Real x[1000000000]; end M;", "M");
    CHECK(!r2.ok);
    CHECK(has(r2.diags, "limit"));
}

TEST_CASE("cyclic parameter bindings are reported") {
    auto r = run(R"(
model M
  parameter Integer a = b;
  parameter Integer b = a;
  Real x[a];
end M;
)",
                 "M");
    CHECK(!r.ok);
    CHECK(has(r.diags, "cyclic parameter binding"));
}

TEST_CASE("redeclare, inner/outer, conditional components") {
    auto r = run(R"(
model A
  Real x = 1;
end A;
model B
  Real x = 2;
  Real y = 3;
end B;
model Holder
  replaceable A m;
end Holder;
model World
  parameter Real g = 9.81;
end World;
model Body
  outer World world;
  Real f = world.g;
end Body;
model Top
  Holder h(redeclare B m);
  inner World world(g = 1.5);
  Body b;
  parameter Boolean use = false;
  A opt if use;
end Top;
)",
                 "Top");
    INFO(r.diags);
    REQUIRE(r.ok);
    CHECK(has(r.flat, "Real h.m.y;"));
    CHECK(has(r.flat, "parameter Real world.g = 1.5;"));
    CHECK(has(r.flat, "b.f = world.g;"));
    CHECK(!has(r.flat, "opt"));
}

TEST_CASE("functions are translated and evaluated for structure") {
    auto r = run(R"(
function twice
  input Integer n;
  output Integer m;
algorithm
  m := 2 * n;
end twice;
model M
  parameter Integer n = twice(2);
  Real x[n];
equation
  x = fill(1.0, n);
end M;
)",
                 "M");
    INFO(r.diags);
    REQUIRE(r.ok);
    CHECK(has(r.flat, "Real x[4];"));
    CHECK(r.counts.equations == 4);
}

TEST_CASE("modifiers: final and protected are enforced") {
    auto r = run(R"(
model A
  final parameter Real k = 1;
protected
  parameter Real p = 2;
end A;
model M
  A a(k = 2);
end M;
)",
                 "M");
    CHECK(!r.ok);
    CHECK(has(r.diags, "final"));
    auto r2 = run(R"(
model A
protected
  parameter Real p = 2;
end A;
model M
  A a(p = 3);
end M;
)",
                  "M");
    CHECK(!r2.ok);
    CHECK(has(r2.diags, "protected"));
}

TEST_CASE("connector compatibility is checked") {
    auto r = run(R"(
connector P
  Real v;
  flow Real i;
end P;
connector Q
  Real v;
  flow Real j;
end Q;
model M
  P p;
  Q q;
equation
  connect(p, q);
end M;
)",
                 "M");
    CHECK(!r.ok);
    CHECK(has(r.diags, "incompatible connectors `p` and `q`"));
}
