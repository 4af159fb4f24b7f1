// Alias elimination (lang/dae/alias.hpp) on models flattened from source text.
//
// The central check is an invariant, independent of how classes were formed: at a point where
// every representative takes a random value and every alias the value its Alias entry gives,
// each removed equation holds exactly, each kept equation has the value its original had, and no
// kept equation, initial equation, when-clause or assertion refers to an eliminated symbol.
#include "lang/dae/alias.hpp"
#include "lang/dae/lower.hpp"
#include "lang/flatten/flatten.hpp"
#include "lang/symbolic/evaluate.hpp"

#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <random>
#include <sstream>
#include <string>

using namespace lbrm;

namespace {

struct Eliminated {
    std::optional<dae::EquationSystem> sys;
    dae::AliasResult result;
    std::vector<symbolic::NodeId> before;  // the residuals before elimination
    std::string diags;
    bool errors = false;
};

Eliminated eliminate(const std::string& text, const std::string& cls) {
    syntax::SourceManager sources;
    syntax::Diagnostics diags(sources);
    library::Library lib(sources, diags);
    lib.add_embedded("test.lbr", text);
    Eliminated r;
    auto m = flatten::flatten_class(lib, cls, diags);
    if (m) r.sys = dae::lower(std::move(*m), diags);
    if (r.sys) {
        for (const auto& eq : r.sys->equations) r.before.push_back(eq.residual);
        std::size_t errors = diags.error_count();
        r.result = dae::eliminate_aliases(*r.sys, diags);
        r.errors = diags.error_count() != errors;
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
    FAIL("no symbol " << name);
    return -1;
}

/// x = sign * representative + offset (representative -1: the constant offset).
struct Relation {
    std::int32_t representative = -1;
    double sign = 1, offset = 0;
};

Relation relation(const Eliminated& e, const std::string& name) {
    std::int32_t s = symbol(*e.sys, name);
    for (const auto& a : e.result.aliases)
        if (a.symbol == s) return {a.representative, a.sign, a.value};
    return {s, 1, 0};
}

std::string name_of(const Eliminated& e, std::int32_t s) {
    return s < 0 ? "(constant)" : e.sys->symbols[static_cast<std::size_t>(s)].name;
}

/// The invariant of the file comment, at `trials` random points.
void check_invariant(const Eliminated& e, int trials = 3) {
    const auto& sys = *e.sys;
    const std::size_t n = sys.symbols.size();
    std::vector<char> aliased(n, 0);
    for (const auto& a : e.result.aliases) {
        REQUIRE(a.symbol >= 0);
        CHECK_MESSAGE(!aliased[static_cast<std::size_t>(a.symbol)], "aliased twice");
        aliased[static_cast<std::size_t>(a.symbol)] = 1;
    }
    for (const auto& a : e.result.aliases)
        if (a.representative >= 0)
            CHECK_MESSAGE(!aliased[static_cast<std::size_t>(a.representative)],
                          name_of(e, a.symbol) << " -> " << name_of(e, a.representative)
                                               << " is itself an alias");
    // every symbol of root, those under pre() too
    auto refers_to_alias = [&](symbolic::NodeId root) {
        std::vector<symbolic::NodeId> stack{root};
        while (!stack.empty()) {
            auto id = stack.back();
            stack.pop_back();
            const auto& node = sys.dag.node(id);
            if (node.kind == symbolic::Kind::Symbol && aliased[static_cast<std::size_t>(node.symbol)])
                return true;
            for (auto c : sys.dag.children(id)) stack.push_back(c);
        }
        return false;
    };
    for (const auto& eq : sys.equations) CHECK(!refers_to_alias(eq.residual));
    for (const auto& eq : sys.initial_equations) CHECK(!refers_to_alias(eq.residual));
    for (const auto& w : sys.whens)
        for (const auto& b : w.branches) {
            CHECK(!refers_to_alias(b.condition));
            for (const auto& [s, v] : b.assignments) CHECK(!refers_to_alias(v));
        }
    for (const auto& a : sys.assertions) CHECK(!refers_to_alias(a.condition));
    CHECK(e.before.size() == sys.equations.size() + static_cast<std::size_t>(e.result.removed_equations));

    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(0.5, 2.0);
    for (int t = 0; t < trials; ++t) {
        std::vector<double> v(n, 0.0);
        for (std::size_t s = 0; s < n; ++s) v[s] = aliased[s] ? 0.0 : u(rng);
        for (const auto& a : e.result.aliases)
            v[static_cast<std::size_t>(a.symbol)] =
                a.representative < 0 ? a.value
                                     : a.sign * v[static_cast<std::size_t>(a.representative)] +
                                           a.value;
        symbolic::EvalPoint at;
        at.symbols = v;
        at.time = 0.3;
        // originals in order: each either a kept equation (same value) or removed (zero)
        std::size_t k = 0;
        std::int32_t zero = 0;
        for (auto r : e.before) {
            double before = symbolic::evaluate(sys.dag, r, at);
            if (k < sys.equations.size()) {
                double after = symbolic::evaluate(sys.dag, sys.equations[k].residual, at);
                if (std::abs(after - before) <= 1e-9 * (1 + std::abs(before)) &&
                    !(std::abs(before) <= 1e-12 && std::abs(after) > 1e-12)) {
                    ++k;
                    continue;
                }
            }
            CHECK_MESSAGE(std::abs(before) <= 1e-9, "a removed equation does not hold");
            ++zero;
        }
        CHECK(k == sys.equations.size());
        CHECK(zero == e.result.removed_equations);
    }
}

const char* const kCircuit = R"(
connector Pin
  Real v;
  flow Real i;
end Pin;
partial model TwoPin
  Pin p, n;
  Real v, i;
equation
  v = p.v - n.v;
  0 = p.i + n.i;
  i = p.i;
end TwoPin;
model Resistor
  extends TwoPin;
  parameter Real R = 100;
equation
  v = R * i;
end Resistor;
model Capacitor
  extends TwoPin;
  parameter Real C = 1e-3;
equation
  i = C * der(v);
end Capacitor;
model Source
  extends TwoPin;
equation
  v = sin(time);
end Source;
model Ground
  Pin p;
equation
  p.v = 0;
end Ground;
model RC
  Resistor r;
  Capacitor c;
  Source s;
  Ground g;
equation
  connect(s.p, r.p);
  connect(r.n, c.p);
  connect(c.n, s.n);
  connect(s.n, g.p);
end RC;
)";

}  // namespace

TEST_CASE("a resistor-capacitor circuit: pin voltages and currents form alias classes") {
    auto e = eliminate(kCircuit, "RC");
    INFO(e.diags);
    REQUIRE(e.sys);
    CHECK(!e.errors);
    check_invariant(e);
    // potentials: the source's plus side, the capacitor's (a state) and the ground
    auto v1 = relation(e, "r.p.v");
    CHECK(relation(e, "s.p.v").representative == v1.representative);
    CHECK(relation(e, "s.v").representative == v1.representative);
    auto cv = symbol(*e.sys, "c.v");
    for (const char* n : {"c.p.v", "r.n.v"}) {
        auto r = relation(e, n);
        CHECK_MESSAGE(r.representative == cv, n << " -> " << name_of(e, r.representative));
        CHECK(r.sign == 1.0);
    }
    for (const char* n : {"g.p.v", "c.n.v", "s.n.v", "g.p.i"}) {
        auto r = relation(e, n);
        CHECK_MESSAGE(r.representative == -1, n);
        CHECK(r.offset == 0.0);
    }
    // one loop current I: r.i = r.p.i = c.p.i = c.i = s.n.i = I, the others -I
    auto i = relation(e, "r.i");
    REQUIRE(i.representative >= 0);
    for (const char* n : {"r.p.i", "c.p.i", "c.i", "s.n.i"}) {
        auto r = relation(e, n);
        CHECK_MESSAGE(r.representative == i.representative, n);
        CHECK_MESSAGE(r.sign == i.sign, n);
    }
    for (const char* n : {"r.n.i", "c.n.i", "s.p.i", "s.i"}) {
        auto r = relation(e, n);
        CHECK_MESSAGE(r.representative == i.representative, n);
        CHECK_MESSAGE(r.sign == -i.sign, n);
    }
    // left: r.v = r.p.v - r.n.v, r.v = R i, i = C der(c.v), s.v = sin(time)
    CHECK(e.sys->equations.size() == 4);
}

TEST_CASE("a = -b chains: signs compose along the chain, the state is the representative") {
    auto e = eliminate(R"(
model M
  Real x1, x2, x3, x4, x5, x6;
equation
  der(x3) = -x3;
  x1 = -x2;
  x2 = -x3;
  x3 + x4 = 0;
  x4 = x5;
  x6 = -x5;
end M;
)",
                       "M");
    INFO(e.diags);
    REQUIRE(e.sys);
    check_invariant(e);
    CHECK(e.result.removed_equations == 5);
    const auto x3 = symbol(*e.sys, "x3");
    const std::pair<const char*, double> expected[] = {
        {"x1", 1}, {"x2", -1}, {"x4", -1}, {"x5", -1}, {"x6", 1}};
    for (const auto& entry : expected) {
        const char* n = entry.first;
        auto r = relation(e, n);
        CHECK_MESSAGE(r.representative == x3, n);
        CHECK_MESSAGE(r.sign == entry.second, n);
        CHECK(r.offset == 0.0);
    }
    REQUIRE(e.sys->equations.size() == 1);  // der(x3) = -x3
}

TEST_CASE("constant aliases and constant offsets") {
    auto e = eliminate(R"(
model M
  Real a, b, c, d, f, g, h;
equation
  a = 3;
  b = a;
  c = b + 2;
  d = -c;
  f = sin(time);
  g = f + 1.5;
  h = 2 - g;
end M;
)",
                       "M");
    INFO(e.diags);
    REQUIRE(e.sys);
    check_invariant(e);
    const std::pair<const char*, double> constants[] = {{"a", 3}, {"b", 3}, {"c", 5}, {"d", -5}};
    for (const auto& entry : constants) {
        const char* n = entry.first;
        auto r = relation(e, n);
        CHECK_MESSAGE(r.representative == -1, n);
        CHECK_MESSAGE(r.offset == entry.second, n);
    }
    // f, g, h: one class; the shortest-name tie goes to the first symbol, f
    auto f = symbol(*e.sys, "f");
    auto g = relation(e, "g"), h = relation(e, "h");
    CHECK(g.representative == f);
    CHECK(g.sign == 1.0);
    CHECK(g.offset == 1.5);
    CHECK(h.representative == f);
    CHECK(h.sign == -1.0);
    CHECK(h.offset == 0.5);
    CHECK(e.sys->equations.size() == 1);  // f = sin(time)
}

TEST_CASE("contradicting signs in a cycle keep one equation") {
    auto e = eliminate(R"(
model M
  Real a, b, c;
equation
  a = b;
  a = -b;
  c = a + time;
end M;
)",
                       "M");
    INFO(e.diags);
    REQUIRE(e.sys);
    check_invariant(e);
    // a = b removed; a = -b becomes 2 b = 0 and stays for the solver
    CHECK(e.result.removed_equations == 1);
    REQUIRE(e.sys->equations.size() == 2);
    // one of a, b represents the other
    auto rep = relation(e, "a").representative;
    CHECK(rep == relation(e, "b").representative);
    REQUIRE(rep >= 0);
    std::vector<double> v(e.sys->symbols.size(), 0.0);
    v[static_cast<std::size_t>(rep)] = 1.25;
    symbolic::EvalPoint at;
    at.symbols = v;
    CHECK(std::abs(symbolic::evaluate(e.sys->dag, e.sys->equations[0].residual, at)) ==
          doctest::Approx(2.5));
}

TEST_CASE("attributes merge into the representative") {
    auto e = eliminate(R"(
model M
  Real x(start = 1, stateSelect = StateSelect.prefer);
  Real y(start = -4, fixed = true, min = -10, max = 2, nominal = 5);
  Real z(min = -1);
equation
  der(x) = -x;
  y = -x;
  z = x - 1;
end M;
)",
                       "M");
    INFO(e.diags);
    REQUIRE(e.sys);
    CHECK(!e.errors);
    check_invariant(e);
    const auto& x = e.sys->symbols[static_cast<std::size_t>(symbol(*e.sys, "x"))];
    // the fixed start of y wins: x = -y = 4, fixed
    REQUIRE(x.start);
    CHECK(*x.start == 4.0);
    CHECK(x.fixed);
    // y in [-10, 2] gives x in [-2, 10]; z = x - 1 >= -1 gives x >= 0
    REQUIRE(x.min);
    REQUIRE(x.max);
    CHECK(*x.min == 0.0);
    CHECK(*x.max == 10.0);
    CHECK(x.nominal == 5.0);
    CHECK(x.state_select == graph::StatePriority::Prefer);
    CHECK(!has(e.diags, "[G021]"));  // x's start 1 differs, but the fixed one wins silently

    // two different non-fixed starts: a warning, the representative's own start is kept
    e = eliminate(R"(
model M
  Real a(start = 1), b(start = 2);
equation
  a = sin(time);
  b = a;
end M;
)",
                  "M");
    INFO(e.diags);
    REQUIRE(e.sys);
    CHECK(!e.errors);
    CHECK(has(e.diags, "[G021]"));
    CHECK(e.sys->symbols[static_cast<std::size_t>(symbol(*e.sys, "a"))].start == 1.0);
}

TEST_CASE("attribute conflicts: G020, G022, G023") {
    auto e = eliminate(R"(
model M
  Real a(start = 1, fixed = true), b(start = 2, fixed = true);
equation
  der(a) = 1;
  a = b;
end M;
)",
                       "M");
    CHECK(e.errors);
    CHECK(has(e.diags, "[G020]"));
    CHECK(has(e.diags, "different fixed start values"));

    e = eliminate(R"(
model M
  Real a(min = 0, max = 1), b(min = 2);
equation
  a = sin(time);
  a = b;
end M;
)",
                  "M");
    CHECK(e.errors);
    CHECK(has(e.diags, "[G022]"));

    e = eliminate(R"(
model M
  Real a(start = 1, fixed = true), b;
equation
  a = 2;
  b = a;
end M;
)",
                  "M");
    CHECK(e.errors);
    CHECK(has(e.diags, "[G023]"));
}

TEST_CASE("the representative: a state, then stateSelect, then public, then the shorter name") {
    auto e = eliminate(R"(
model M
  Real longname, s;
  Real p(stateSelect = StateSelect.avoid), q;
  Real pub;
protected
  Real hidden;
public
  Real w;
equation
  der(longname) = -longname;
  s = longname;
  p = q;
  q = sin(time);
  hidden = pub;
  pub = cos(time);
  w = der(longname);
end M;
)",
                       "M");
    INFO(e.diags);
    REQUIRE(e.sys);
    check_invariant(e);
    CHECK(relation(e, "s").representative == symbol(*e.sys, "longname"));
    CHECK(relation(e, "p").representative == symbol(*e.sys, "q"));
    CHECK(relation(e, "hidden").representative == symbol(*e.sys, "pub"));
    // an algebraic variable equal to a derivative becomes that derivative
    CHECK(relation(e, "w").representative == symbol(*e.sys, "der(longname)"));
}

TEST_CASE("states: der(y) follows y, derivative anchors never take a state, no cycles") {
    auto e = eliminate(R"(
model M
  Real x, y, u;
equation
  der(x) = u;
  der(y) = -y;
  x = y;
end M;
)",
                       "M");
    INFO(e.diags);
    REQUIRE(e.sys);
    check_invariant(e);
    auto rx = relation(e, "x"), ry = relation(e, "y");
    // one of the two states represents the other, and der of the eliminated one follows
    const bool x_rep = rx.representative == symbol(*e.sys, "x");
    auto eliminated = x_rep ? "y" : "x";
    auto kept = x_rep ? "x" : "y";
    CHECK((x_rep ? ry : rx).representative == symbol(*e.sys, kept));
    auto d = relation(e, std::string("der(") + eliminated + ")");
    CHECK(d.representative == symbol(*e.sys, std::string("der(") + kept + ")"));

    // x = der(y), y = der(x): eliminating either into a derivative would be a cycle
    e = eliminate(R"(
model M
  Real x, y;
equation
  x = der(y);
  y = der(x);
end M;
)",
                  "M");
    INFO(e.diags);
    REQUIRE(e.sys);
    check_invariant(e);
    CHECK(e.result.removed_equations == 0);
    CHECK(e.sys->equations.size() == 2);
}

TEST_CASE("variables assigned in when-clauses are never eliminated") {
    auto e = eliminate(R"(
model M
  Integer n(start = 0);
  Integer m, k;
  Real x;
equation
  x = time;
  when x > 1 then
    n = pre(n) + 1;
  end when;
  m = n;
  k = 2 * pre(m) + n;
end M;
)",
                       "M");
    INFO(e.diags);
    REQUIRE(e.sys);
    check_invariant(e);
    CHECK(relation(e, "m").representative == symbol(*e.sys, "n"));
    CHECK(relation(e, "n").representative == symbol(*e.sys, "n"));
}

TEST_CASE("scale: a chain of 100,000 alias equations") {
    // built directly on the equation system: x0 = time, x_k = -x_{k-1} (+ every 7th an offset)
    constexpr std::int32_t n = 100'000;
    dae::EquationSystem sys;
    for (std::int32_t k = 0; k <= n; ++k) {
        dae::Symbol s;
        s.name = "x" + std::to_string(k);
        sys.symbols.push_back(s);
    }
    auto& dag = sys.dag;
    dae::ScalarEquation first;
    first.residual = dag.sub(dag.symbol(0), dag.time());
    sys.equations.push_back(first);
    for (std::int32_t k = 1; k <= n; ++k) {
        dae::ScalarEquation eq;
        symbolic::NodeId rhs = dag.neg(dag.symbol(k - 1));
        if (k % 7 == 0) rhs = dag.add(rhs, dag.constant(1));
        // reversed order for half of them, so the unions do not follow the chain
        eq.residual = k % 2 ? dag.sub(dag.symbol(k), rhs) : dag.sub(rhs, dag.symbol(k));
        sys.equations.push_back(eq);
    }
    syntax::SourceManager sources;
    syntax::Diagnostics diags(sources);
    auto t0 = std::chrono::steady_clock::now();
    auto result = dae::eliminate_aliases(sys, diags);
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    MESSAGE("alias elimination of " << n << " chained equations: " << seconds << " s");
    CHECK(result.removed_equations == n);
    REQUIRE(sys.equations.size() == 1);
    // x_k = (-1)^k x0 + offsets: check against the recurrence
    std::vector<double> value(static_cast<std::size_t>(n) + 1);
    value[0] = 0.75;
    for (std::int32_t k = 1; k <= n; ++k)
        value[static_cast<std::size_t>(k)] = -value[static_cast<std::size_t>(k - 1)] + (k % 7 == 0 ? 1 : 0);
    std::vector<double> sym(static_cast<std::size_t>(n) + 1, 0.0);
    REQUIRE(result.aliases.size() == static_cast<std::size_t>(n));
    std::vector<char> is_alias(static_cast<std::size_t>(n) + 1, 0);
    for (const auto& a : result.aliases) is_alias[static_cast<std::size_t>(a.symbol)] = 1;
    std::int32_t rep = -1;
    for (std::int32_t k = 0; k <= n; ++k)
        if (!is_alias[static_cast<std::size_t>(k)]) rep = k;
    REQUIRE(rep >= 0);
    sym[static_cast<std::size_t>(rep)] = value[static_cast<std::size_t>(rep)];
    double worst = 0;
    for (const auto& a : result.aliases) {
        REQUIRE(a.representative == rep);
        double v = a.sign * sym[static_cast<std::size_t>(rep)] + a.value;
        worst = std::max(worst, std::abs(v - value[static_cast<std::size_t>(a.symbol)]));
    }
    CHECK(worst <= 1e-9);
}
