// Algebraic loops through reduce(): a linear loop becomes a Linear block of its torn size with
// the right matrix, a nonlinear loop a Residual block torn to one variable, and the failures
// (a singular linear loop, a discrete variable that cannot be solved for).
#include "reduce_support.hpp"

using namespace reduce_test;

namespace {

const dae::Block* largest_block(const dae::Dae& d) {
    const dae::Block* best = nullptr;
    for (const auto& b : d.blocks)
        if (!best || b.symbols.size() > best->symbols.size()) best = &b;
    return best;
}

}  // namespace

TEST_CASE("a cyclic linear loop of three is a Linear block torn to one variable") {
    // Non-integer coefficients and three symbols per equation: nothing here is an alias.
    Reduced r = reduce_source(R"(model Lin
  Real x(start = 1, fixed = true);
  Real a, b, c;
equation
  der(x) = -sin(a);
  a = x - 0.5 * c;
  b = 1.5 * a;
  c + 0.5 * b = 1;
end Lin;
)",
                               "Lin");
    INFO(r.messages);
    REQUIRE(r.dae);
    const dae::Block* loop = largest_block(*r.dae);
    REQUIRE(loop);
    CHECK(loop->kind == dae::BlockKind::Linear);
    CHECK(loop->symbols.size() == 3);
    REQUIRE(loop->tearing.size() == 1);
    CHECK(loop->inner.size() == 2);
    REQUIRE(loop->matrix.size() == 1);
    // The matrix is d residual / d tearing through the assignments: a constant here. Its value
    // depends on which variable was torn, so check it against the residual's difference.
    Evaluator ev(*r.dae);
    ev.set(r.symbol("x"), 0.7);
    const auto z = loop->tearing[0];
    ev.set(z, 0.0);
    const double r0 = ev.residuals(*loop)(0);
    ev.set(z, 1.0);
    const double r1 = ev.residuals(*loop)(0);
    CHECK(ev.eval(loop->matrix[0]) == doctest::Approx(r1 - r0));
    // Solving: 0.625 c = 1 - 0.75 x.
    ev.set(r.symbol("x"), 0.7);
    REQUIRE(ev.run(r.dae->blocks));
    CHECK(ev.get(r.symbol("c")) == doctest::Approx(0.76));
    CHECK(ev.get(r.symbol("a")) == doctest::Approx(0.32));
    CHECK(ev.worst_residual() < 1e-12);
    // The Jacobian through the Linear block (constant matrix): a = 1.6 x - 0.8, so
    // d(der(x) + sin(a))/dx = 1.6 cos(a).
    REQUIRE(r.dae->jacobian.size() == 1);
    const auto& e = r.dae->jacobian[0];
    CHECK(!e.numeric);
    REQUIRE(e.d_y != symbolic::kNoNode);
    CHECK(ev.eval(e.d_y) == doctest::Approx(1.6 * std::cos(0.32)));
}

TEST_CASE("a dense linear loop is a Linear block with a matrix of its torn size") {
    Reduced r = reduce_source(R"(model Dense
  Real x(start = 1, fixed = true);
  Real a, b, c;
equation
  der(x) = -sin(a);
  a + b + c = x;
  a - b - 2 * c = 0;
  a + 2 * b - c = 1;
end Dense;
)",
                               "Dense");
    INFO(r.messages);
    REQUIRE(r.dae);
    const dae::Block* loop = largest_block(*r.dae);
    REQUIRE(loop);
    CHECK(loop->kind == dae::BlockKind::Linear);
    CHECK(loop->symbols.size() == 3);
    CHECK(loop->tearing.size() == 2);
    CHECK(loop->matrix.size() == loop->tearing.size() * loop->tearing.size());
    Evaluator ev(*r.dae);
    ev.set(r.symbol("x"), 2.0);
    REQUIRE(ev.run(r.dae->blocks));
    CHECK(ev.worst_residual() < 1e-12);
}

TEST_CASE("a nonlinear loop is a Residual block torn to one algebraic component") {
    Reduced r = reduce_source(R"(model NonLin
  Real x(start = 0.5, fixed = true);
  Real a(start = 1), b, c;
equation
  der(x) = -sin(a);
  a = 0.5 * sin(c) + x;
  b = a ^ 2;
  c = 0.5 * b - 1;
end NonLin;
)",
                               "NonLin");
    INFO(r.messages);
    REQUIRE(r.dae);
    const dae::Block* loop = largest_block(*r.dae);
    REQUIRE(loop);
    CHECK(loop->kind == dae::BlockKind::Residual);
    CHECK(loop->nonlinear);
    CHECK(loop->symbols.size() == 3);
    REQUIRE(loop->tearing.size() == 1);
    CHECK(r.dae->algebraic_components == loop->tearing);
    Evaluator ev(*r.dae);
    ev.set(r.symbol("x"), 0.5);
    REQUIRE(ev.run(r.dae->blocks));
    CHECK(ev.worst_residual() < 1e-10);
    // The Jacobian has a column for the algebraic component.
    bool algebraic_column = false;
    for (const auto& e : r.dae->jacobian) algebraic_column = algebraic_column || e.column == 1;
    CHECK(algebraic_column);
}

TEST_CASE("a linear loop whose constant matrix is singular is an error naming its equations") {
    Reduced r = reduce_source(R"(model SingularLoop
  Real x(start = 1, fixed = true);
  Real a, b, c;
equation
  der(x) = -sin(a);
  a + b + c = x;
  2 * a + 2 * b + 2 * c = 3;
  a - b - c = 0;
end SingularLoop;
)",
                               "SingularLoop");
    INFO(r.messages);
    CHECK(!r.dae);
    CHECK(r.has_code("G041"));
    CHECK(contains(r.text_of("G041"), "singular linear system"));
    CHECK(contains(r.text_of("G041"), "`a`, `b` and `c`"));
}

TEST_CASE("a discrete unknown that cannot be solved for explicitly is an error") {
    Reduced r = reduce_source(R"(model DiscreteSolve
  Integer n;
  Real x(start = 1, fixed = true);
equation
  n * n = 4;
  der(x) = -n * x;
end DiscreteSolve;
)",
                               "DiscreteSolve");
    INFO(r.messages);
    CHECK(!r.dae);
    CHECK(r.has_code("G040"));
    CHECK(contains(r.text_of("G040"), "`n`"));
}

TEST_CASE("a state derivative inside an algebraic loop is a tearing variable the integrator gives") {
    Reduced r = reduce_source(R"(model Implicit
  Real x(start = 1, fixed = true);
  Real y;
equation
  der(x) + sin(y) = 0;
  y = 2 * der(x) + x;
end Implicit;
)",
                               "Implicit");
    INFO(r.messages);
    REQUIRE(r.dae);
    const dae::Block* loop = largest_block(*r.dae);
    REQUIRE(loop);
    CHECK(loop->kind == dae::BlockKind::Residual);
    CHECK(loop->symbols.size() == 2);
    CHECK(r.names(loop->tearing) == std::vector<std::string>{"der(x)"});
    CHECK(r.names(loop->inner.empty() ? std::vector<std::int32_t>{}
                                      : std::vector<std::int32_t>{loop->inner[0].symbol}) ==
          std::vector<std::string>{"y"});
    CHECK(r.dae->algebraic_components.empty());
    Evaluator ev(*r.dae);
    ev.set(r.symbol("x"), 3.0);
    REQUIRE(ev.run(r.dae->blocks));
    CHECK(ev.worst_residual() < 1e-10);
}
