// solve::linearize on models whose state matrix is known by hand: x' = -k x; mass-spring-
// dampers (the roots of m s^2 + d s + c); algebraic variables (a nonlinear one, whose slope at
// the point sets A; the index-3 pendulum, whose rod force stays an algebraic component of the
// DAE and is eliminated by the linearization); a point reached by a run (--at); the refusal of
// a model without states.
#include "runtime/solve/linearize.hpp"
#include "tests/unit/solve/simulate_support.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <complex>

using namespace lbrm;
using solve_test::simulate_source;

namespace {

struct Linearized {
    solve_test::Simulation sim;
    std::optional<solve::Linearization> lin;
    std::string message;
};

Linearized linearize_source(const std::string& text, const std::string& cls, double at = 0,
                            solve::SimulationOptions options = {}) {
    Linearized out{simulate_source(text, cls, options), std::nullopt, {}};
    options.tolerance = 1e-10;
    out.lin = solve::linearize(*out.sim.dae, *out.sim.cm, options, at, *out.sim.diags, out.message);
    return out;
}

Eigen::Index state_index(const solve::Linearization& lin, const std::string& name) {
    auto it = std::find(lin.states.begin(), lin.states.end(), name);
    REQUIRE_MESSAGE(it != lin.states.end(), "no state " << name);
    return it - lin.states.begin();
}

}  // namespace

TEST_CASE("linearize: x' = -k x has the one eigenvalue -k") {
    Linearized r = linearize_source(R"(model Decay
  parameter Real k = 0.7;
  Real x(start = 2, fixed = true);
equation
  der(x) = -k * x;
end Decay;
)", "Decay");
    REQUIRE_MESSAGE(r.lin, r.message);
    REQUIRE(r.lin->states == std::vector<std::string>{"x"});
    REQUIRE(r.lin->A.rows() == 1);
    CHECK(r.lin->A(0, 0) == doctest::Approx(-0.7).epsilon(1e-6));
    REQUIRE(r.lin->eigenvalues.size() == 1);
    CHECK(r.lin->eigenvalues[0].real() == doctest::Approx(-0.7).epsilon(1e-6));
    CHECK(r.lin->eigenvalues[0].imag() == 0);
    CHECK(r.lin->eigenvectors(0, 0) == std::complex<double>(1, 0));
    CHECK(r.lin->time == 0);
}

TEST_CASE("linearize: a mass-spring-damper's eigenvalues are the roots of m s^2 + d s + c") {
    auto msd = [](const std::string& parameters) {
        return "model MSD\n  parameter Real " + parameters + R"(;
  Real x(start = 0.1, fixed = true), v(start = 0, fixed = true);
equation
  der(x) = v;
  m * der(v) = -c * x - d * v;
end MSD;
)";
    };
    SUBCASE("underdamped: a complex pair") {
        Linearized r = linearize_source(msd("m = 2, d = 0.6, c = 5"), "MSD");
        REQUIRE_MESSAGE(r.lin, r.message);
        REQUIRE(r.lin->eigenvalues.size() == 2);
        const double m = 2, d = 0.6, c = 5;
        const std::complex<double> root =
            (-d + std::sqrt(std::complex<double>(d * d - 4 * m * c))) / (2 * m);
        for (Eigen::Index k = 0; k < 2; ++k) {
            const std::complex<double> s = r.lin->eigenvalues[k];
            CAPTURE(s);
            CHECK(s.real() == doctest::Approx(root.real()).epsilon(1e-5));
            CHECK(std::abs(s.imag()) == doctest::Approx(root.imag()).epsilon(1e-5));
            // the characteristic polynomial vanishes there
            CHECK(std::abs(m * s * s + d * s + c) < 1e-4);
        }
        CHECK(r.lin->eigenvalues[0].imag() == doctest::Approx(-r.lin->eigenvalues[1].imag()));
        // A in the order of the states
        const Eigen::Index ix = state_index(*r.lin, "x"), iv = state_index(*r.lin, "v");
        CHECK(r.lin->A(ix, ix) == doctest::Approx(0).epsilon(1e-6));
        CHECK(r.lin->A(ix, iv) == doctest::Approx(1).epsilon(1e-6));
        CHECK(r.lin->A(iv, ix) == doctest::Approx(-c / m).epsilon(1e-6));
        CHECK(r.lin->A(iv, iv) == doctest::Approx(-d / m).epsilon(1e-6));
        // each eigenvector solves A v = s v, its largest component 1
        for (Eigen::Index k = 0; k < 2; ++k) {
            const Eigen::VectorXcd vec = r.lin->eigenvectors.col(k);
            CHECK((r.lin->A.cast<std::complex<double>>() * vec - r.lin->eigenvalues[k] * vec).norm() < 1e-5);
            CHECK(vec.cwiseAbs().maxCoeff() == doctest::Approx(1));
        }
    }
    SUBCASE("overdamped: s = -1 and -4, slowest first, with their modes") {
        Linearized r = linearize_source(msd("m = 1, d = 5, c = 4"), "MSD");
        REQUIRE_MESSAGE(r.lin, r.message);
        REQUIRE(r.lin->eigenvalues.size() == 2);
        CHECK(r.lin->eigenvalues[0].real() == doctest::Approx(-1).epsilon(1e-5));
        CHECK(r.lin->eigenvalues[1].real() == doctest::Approx(-4).epsilon(1e-5));
        CHECK(r.lin->eigenvalues[0].imag() == 0);
        CHECK(r.lin->eigenvalues[1].imag() == 0);
        // the mode of s: v = s x
        const Eigen::Index ix = state_index(*r.lin, "x"), iv = state_index(*r.lin, "v");
        for (Eigen::Index k = 0; k < 2; ++k) {
            const std::complex<double> ratio = r.lin->eigenvectors(iv, k) / r.lin->eigenvectors(ix, k);
            CHECK(ratio.real() == doctest::Approx(r.lin->eigenvalues[k].real()).epsilon(1e-5));
        }
        CHECK(std::abs(r.lin->eigenvectors(iv, 1)) == doctest::Approx(1));  // (-1/4, 1)
        CHECK(std::abs(r.lin->eigenvectors(ix, 1)) == doctest::Approx(0.25).epsilon(1e-5));
    }
}

TEST_CASE("linearize: algebraic variables, at the point's slope") {
    // y + y^3 = x: at x = 2, y = 1 and dy/dx = 1 / (1 + 3 y^2) = 1/4, so der(x) = -y gives
    // A = -1/4; z = 3 y - x is one more algebraic variable, der(w) = z - w couples through it:
    // dz/dx = 3/4 - 1 = -1/4. (The reduction solves y and z inside the residual, so A comes
    // from its Jacobian alone; the pendulum below keeps an algebraic DAE component.)
    Linearized r = linearize_source(R"(model Algebraic
  Real x(start = 2, fixed = true), w(start = 0, fixed = true);
  Real y(start = 1), z;
equation
  y + y ^ 3 = x;
  z = 3 * y - x;
  der(x) = -y;
  der(w) = z - w;
end Algebraic;
)", "Algebraic");
    REQUIRE_MESSAGE(r.lin, r.message);
    REQUIRE(r.lin->states.size() == 2);
    CHECK(std::find(r.lin->states.begin(), r.lin->states.end(), "y") == r.lin->states.end());
    CHECK(std::find(r.lin->states.begin(), r.lin->states.end(), "z") == r.lin->states.end());
    const Eigen::Index ix = state_index(*r.lin, "x"), iw = state_index(*r.lin, "w");
    CHECK(r.lin->A(ix, ix) == doctest::Approx(-0.25).epsilon(1e-5));
    CHECK(r.lin->A(ix, iw) == doctest::Approx(0).scale(1).epsilon(1e-6));
    CHECK(r.lin->A(iw, ix) == doctest::Approx(-0.25).epsilon(1e-5));
    CHECK(r.lin->A(iw, iw) == doctest::Approx(-1).epsilon(1e-5));
    // triangular: the eigenvalues are the diagonal, -1/4 first (the slower)
    CHECK(r.lin->eigenvalues[0].real() == doctest::Approx(-0.25).epsilon(1e-5));
    CHECK(r.lin->eigenvalues[1].real() == doctest::Approx(-1).epsilon(1e-5));
}

TEST_CASE("linearize: the index-3 pendulum, its rod force an algebraic component of the DAE") {
    // x = L sin(phi): der(vx) = -g x sqrt(L^2 - x^2) / L^2 - x vx^2 / (L^2 - x^2), so at rest
    // at x = 0.6 (L = 1) A = [0, 1; -g (L^2 - 2 x^2) / (L^2 sqrt(L^2 - x^2)), 0]
    Linearized r = linearize_source(R"(model Pendulum
  parameter Real L = 1, m = 1, g = 9.81;
  Real x(start = 0.6, fixed = true), y(start = -0.8);
  Real vx(start = 0, fixed = true), vy(start = 0);
  Real lambda "rod force per length";
equation
  der(x) = vx;
  der(y) = vy;
  m * der(vx) = -lambda * x;
  m * der(vy) = -lambda * y - m * g;
  x ^ 2 + y ^ 2 = L ^ 2;
end Pendulum;
)", "Pendulum");
    REQUIRE_MESSAGE(r.lin, r.message);
    // the DAE the linearization works on keeps an algebraic component (the rod force's tearing
    // variable): it is eliminated there, not by the reduction
    const auto& yp = r.sim.cm->yp_symbols;
    CHECK(std::count_if(yp.begin(), yp.end(), [](auto s) { return s < 0; }) >= 1);
    REQUIRE(r.lin->states.size() == 2);
    const Eigen::Index ix = state_index(*r.lin, "x"), iv = state_index(*r.lin, "vx");
    const double g = 9.81, x = 0.6, slope = -g * (1 - 2 * x * x) / std::sqrt(1 - x * x);
    CHECK(r.lin->A(ix, ix) == doctest::Approx(0).scale(1).epsilon(1e-6));
    CHECK(r.lin->A(ix, iv) == doctest::Approx(1).epsilon(1e-6));
    CHECK(r.lin->A(iv, ix) == doctest::Approx(slope).epsilon(1e-5));
    CHECK(r.lin->A(iv, iv) == doctest::Approx(0).scale(1).epsilon(1e-5));
    // an undamped oscillation: +-i sqrt(-slope)
    for (Eigen::Index k = 0; k < 2; ++k) {
        CHECK(std::abs(r.lin->eigenvalues[k].real()) < 1e-5);
        CHECK(std::abs(r.lin->eigenvalues[k].imag()) == doctest::Approx(std::sqrt(-slope)).epsilon(1e-5));
    }
}

TEST_CASE("linearize --at: about the point a run reaches") {
    // x' = -x^2 from 1: x = 1 / (1 + t), A = -2 x: -2 at the start, -1 at t = 1
    const char* text = R"(model Quadratic
  Real x(start = 1, fixed = true);
equation
  der(x) = -x ^ 2;
end Quadratic;
)";
    Linearized start = linearize_source(text, "Quadratic", 0);
    REQUIRE_MESSAGE(start.lin, start.message);
    CHECK(start.lin->A(0, 0) == doctest::Approx(-2).epsilon(1e-5));
    solve::SimulationOptions o;
    o.tolerance = 1e-10;
    Linearized later = linearize_source(text, "Quadratic", 1, o);
    REQUIRE_MESSAGE(later.lin, later.message);
    CHECK(later.lin->time == doctest::Approx(1));
    CHECK(later.lin->A(0, 0) == doctest::Approx(-1).epsilon(1e-5));
}

TEST_CASE("linearize: a model without states cannot be linearized") {
    Linearized r = linearize_source(R"(model OnlyAlgebraic
  Real y, z;
equation
  y = 2 * time + 1;
  z + z ^ 3 = y;
end OnlyAlgebraic;
)", "OnlyAlgebraic");
    CHECK_FALSE(r.lin);
    CHECK(r.message.find("no states") != std::string::npos);
}
