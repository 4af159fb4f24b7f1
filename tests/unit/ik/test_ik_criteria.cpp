// The Lagrange method's sampled joint-speed and joint-acceleration criteria
// (Lbrm.IK.SampledCriteria) through IkSolver: the history a query gives is the q_last and
// q_last2 the model minimizes with, checked by the optimality of the answer (the whole
// criterion's gradient normal to the self-motion, computed here from forward kinematics), and a
// model whose sampled weights are zero answers the same bits whatever the history.
#include "runtime/ik/flange_jacobian.hpp"
#include "runtime/ik/ik_solver.hpp"
#include "runtime/ik/ik_targets.hpp"
#include "tests/unit/ik/ik_support.hpp"

#include <Eigen/SVD>
#include <doctest/doctest.h>

using namespace lbrm;
using ik_test::Workspace;

namespace {

/// The unit vector spanning the null space of the flange's Jacobian at q (a 7-joint arm).
Eigen::VectorXd self_motion(const robot::RobotDescription& robot, const Eigen::VectorXd& q) {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(ik::flange_jacobian(robot, q), Eigen::ComputeFullV);
    return svd.matrixV().col(q.size() - 1);
}

std::unique_ptr<ik::IkSolver> solver_with(Workspace& ws, const robot::RobotDescription& robot,
                                          const std::vector<std::string>& modifications,
                                          const std::string& name) {
    ik::IkSettings settings;
    settings.modifications = modifications;
    return ik_test::make_solver(ws, robot, settings, name);
}

Eigen::VectorXd vec(std::initializer_list<double> v) {
    Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
    Eigen::Index k = 0;
    for (double x : v) out[k++] = x;
    return out;
}

}  // namespace

TEST_CASE("IkSolver, Lagrange: the history is the acceleration criterion's q_last and q_last2") {
    Workspace ws;
    const robot::RobotDescription robot = ws.robot("examples/lbr3/Lbr3Symmetric.lbr");
    REQUIRE(robot.dof() == 7);
    // P_q = identity about the seed plus the acceleration criterion with W / T_s^4 = 1: both
    // terms count alike
    constexpr double T = 0.01, W = 1e-8;
    std::unique_ptr<ik::IkSolver> solver =
        solver_with(ws, robot, {"P_qdd = 1e-8 * identity(7)", "T_s = 0.01"}, "__ik_criteria");
    REQUIRE(solver->has_history());
    const Eigen::VectorXd seed = vec({0, 0.3, 0, -1.2, 0, 0.6, 0});
    // the arm moved by d in the last sample: the acceleration criterion wants it to go on
    const Eigen::VectorXd d = vec({0.01, -0.02, 0.03, 0.01, -0.01, 0.02, 0.01});
    const ik::IkHistory history{seed, seed - d};
    const Eigen::Isometry3d target =
        robot::forward_kinematics(robot, seed + vec({0.005, 0.01, 0, -0.01, 0, 0.005, 0}));
    auto gradient = [&](const Eigen::VectorXd& q, const ik::IkHistory& h) -> Eigen::VectorXd {
        return 2 * (q - seed) + 2 * W * (q - 2 * h.last + h.before_last) / (T * T * T * T);
    };

    ik::IkSolution with = solver->solve(target, seed, &history);
    REQUIRE(with.converged);
    const Eigen::VectorXd n = self_motion(robot, with.q);
    const Eigen::VectorXd g = gradient(with.q, history);
    CAPTURE(g.transpose());
    // optimal for the history given: no self-motion lowers the criterion (the limits far away)
    CHECK(std::abs(n.dot(g)) < 1e-6 * g.norm());
    // and not for the arm at rest at the seed (what a query without a history means)
    const ik::IkHistory at_rest{seed, seed};
    CHECK(std::abs(n.dot(gradient(with.q, at_rest))) > 0.05 * gradient(with.q, at_rest).norm());

    ik::IkSolution without = solver->solve(target, seed);
    REQUIRE(without.converged);
    const Eigen::VectorXd n0 = self_motion(robot, without.q);
    CHECK(std::abs(n0.dot(gradient(without.q, at_rest))) < 1e-6 * gradient(without.q, at_rest).norm());
    // the two answers differ along the self-motion, the acceleration criterion's way: on along d
    CHECK((with.q - without.q).norm() > 1e-3);
    CHECK((with.q - without.q).dot(d) > 0);
    CHECK(with.error.cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("IkSolver, Lagrange: with the sampled weights zero the history changes no bit") {
    Workspace ws;
    const robot::RobotDescription robot = ws.robot("examples/lbr3/Lbr3Symmetric.lbr");
    std::unique_ptr<ik::IkSolver> solver = solver_with(ws, robot, {}, "__ik_no_criteria");
    REQUIRE(solver->has_history());
    const Eigen::VectorXd seed = vec({0, 0.3, 0, -1.2, 0, 0.6, 0});
    const Eigen::Isometry3d target =
        robot::forward_kinematics(robot, seed + vec({0.005, 0.01, 0, -0.01, 0, 0.005, 0}));
    const ik::IkHistory history{seed + vec({0.1, 0, 0, 0, 0, 0, 0}), seed - vec({0, 0.2, 0, 0, 0, 0, 0})};
    ik::IkSolution a = solver->solve(target, seed, &history);
    ik::IkSolution b = solver->solve(target, seed);
    REQUIRE(a.converged);
    CHECK(a.q == b.q);
    CHECK(a.newton_iterations == b.newton_iterations);
}
