// IkSolver on the example robots: reachable targets (the flange poses of random joint vectors)
// solved by both methods, checked with robot::forward_kinematics independently of the solver's
// own judgement; repeatable answers; the passive chain's closest configuration for targets it
// cannot reach (ROKVISS's 6D target against a grid search, the iiwa stretched toward a target
// 2 m away); a singular seed moved off first (Lagrange); the Lagrange method's refusal of arms
// with fewer than 6 joints; and an IK class
// without the variables the solver sets (L100).
#include "runtime/ik/ik_solver.hpp"
#include "runtime/ik/ik_targets.hpp"
#include "tests/unit/ik/ik_support.hpp"
#include "tests/unit/temp_dir.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <random>

using namespace lbrm;
using ik_test::Workspace;
using ik_test::independent_error;
using ik_test::make_solver;

namespace {

/// Solves `count` flange poses of random joint vectors from the mid-limit seed; every one must
/// converge, reproduce its target within 1e-5 per component and keep the limits.
void solve_reachable(const robot::RobotDescription& robot, ik::IkMethod method, int count,
                     std::uint64_t seed) {
    Workspace ws;
    ik::IkSettings settings;
    settings.method = method;
    std::unique_ptr<ik::IkSolver> solver =
        make_solver(ws, robot, settings, std::string("__ik_") + ik::method_name(method));
    std::mt19937_64 rng(seed);
    const Eigen::VectorXd seed_q = ik::mid_limits(robot);
    for (int k = 0; k < count; ++k) {
        const Eigen::VectorXd q_drawn = ik_test::random_q(robot, rng);
        const Eigen::Isometry3d target = robot::forward_kinematics(robot, q_drawn);
        ik::IkSolution s = solver->solve(target, seed_q);
        CAPTURE(ik::method_name(method));
        CAPTURE(k);
        ik_test::check_reached(robot, target, q_drawn, s);
        CHECK(s.attempts >= 1);
        CHECK(s.attempts <= settings.max_attempts);
    }
}

/// The passive chain's potential over the pose error, per unit spring stiffness k: translation
/// |dp|^2 / 2, rotation L^2 (1 - cos angle) (its gradient is the chain's spring wrench J'K e).
double chain_energy(const Eigen::Isometry3d& target, const Eigen::Isometry3d& reached, double L) {
    const double cos_angle =
        std::clamp(((target.linear() * reached.linear().transpose()).trace() - 1) / 2, -1.0, 1.0);
    return 0.5 * (target.translation() - reached.translation()).squaredNorm() +
           L * L * (1 - cos_angle);
}

}  // namespace

TEST_CASE("LBR 3: random reachable targets, both methods, from the mid-limit seed") {
    Workspace ws;
    const robot::RobotDescription lbr3 = ws.robot("examples/lbr3/Lbr3Symmetric.lbr");
    REQUIRE(lbr3.dof() == 7);
    solve_reachable(lbr3, ik::IkMethod::Lagrange, 6, 11);
    solve_reachable(lbr3, ik::IkMethod::Passive, 6, 11);
}

TEST_CASE("iiwa 14: random reachable targets, both methods, from the mid-limit seed") {
    Workspace ws;
    const robot::RobotDescription iiwa = ws.robot("examples/robots/iiwa14.lbr");
    REQUIRE(iiwa.dof() == 7);
    solve_reachable(iiwa, ik::IkMethod::Lagrange, 6, 23);
    solve_reachable(iiwa, ik::IkMethod::Passive, 6, 23);
}

TEST_CASE("Lagrange, iiwa 14: the stretched mid-limit seed is moved off its singularity first") {
    // From the seed itself the homotopy's first attempt failed at every target (dh/dq loses
    // rank where its path starts); moved 0.1 rad off, most targets are solved at once.
    Workspace ws;
    const robot::RobotDescription iiwa = ws.robot("examples/robots/iiwa14.lbr");
    ik::IkSettings settings;
    std::unique_ptr<ik::IkSolver> solver = make_solver(ws, iiwa, settings, "__ik_singular_seed");
    int first = 0;
    for (const ik::Target& t : ik_test::random_targets(iiwa, 12, 5)) {
        ik::IkSolution s = solver->solve(t.pose, ik::mid_limits(iiwa));
        CHECK(s.converged);
        first += s.attempts == 1;
    }
    CHECK(first >= 8);
}

TEST_CASE("the same query twice gives the same q, bit for bit") {
    Workspace ws;
    const robot::RobotDescription iiwa = ws.robot("examples/robots/iiwa14.lbr");
    for (ik::IkMethod method : {ik::IkMethod::Lagrange, ik::IkMethod::Passive}) {
        CAPTURE(ik::method_name(method));
        ik::IkSettings settings;
        settings.method = method;
        std::unique_ptr<ik::IkSolver> solver =
            make_solver(ws, iiwa, settings, std::string("__twice_") + ik::method_name(method));
        const std::vector<ik::Target> targets = ik_test::random_targets(iiwa, 4, 3);
        // an unreachable target too: every attempt runs, restarts included
        Eigen::Isometry3d far = targets[0].pose;
        far.translation() = targets[0].shoulder + Eigen::Vector3d(1.2, 0.4, 0.3);
        std::vector<Eigen::Isometry3d> poses;
        for (const ik::Target& t : targets) poses.push_back(t.pose);
        poses.push_back(far);
        std::vector<ik::IkSolution> first;
        for (const Eigen::Isometry3d& p : poses) first.push_back(solver->solve(p, ik::mid_limits(iiwa)));
        // in another order, so nothing left over from the query before can matter
        for (std::size_t i = poses.size(); i-- > 0;) {
            CAPTURE(i);
            ik::IkSolution again = solver->solve(poses[i], ik::mid_limits(iiwa));
            CHECK(again.q == first[i].q);
            CHECK(again.error == first[i].error);
            CHECK(again.attempts == first[i].attempts);
            CHECK(again.steps == first[i].steps);
            CHECK(again.converged == first[i].converged);
        }
        CHECK_FALSE(first.back().converged);
        // it spent its attempts or its steps
        CHECK((first.back().attempts == settings.max_attempts ||
               first.back().steps >= settings.step_budget));
    }
}

TEST_CASE("ROKVISS (2 joints), passive: the closest configuration to a 6D target it cannot reach") {
    Workspace ws;
    const robot::RobotDescription rokviss = ws.robot("examples/rokviss/Rokviss.lbr");
    REQUIRE(rokviss.dof() == 2);
    ik::IkSettings settings;
    settings.method = ik::IkMethod::Passive;
    std::unique_ptr<ik::IkSolver> solver = make_solver(ws, rokviss, settings, "__rokviss_passive");
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.translation() = Eigen::Vector3d(0.3, 0.2, 0.3);
    target.linear() = ik::roll_pitch_yaw(0.5, 0.4, 0.3);
    ik::IkSolution s = solver->solve(target, ik::mid_limits(rokviss));
    CHECK_FALSE(s.converged);
    REQUIRE(s.q.size() == 2);
    CHECK(ik_test::within_limits(rokviss, s.q));
    CHECK(s.within_limits);
    // the chain's own measure (k L^2 rotational against k translational stiffness, L = 0.5 m)
    const double L = 0.5;
    auto energy = [&](double q1, double q2) {
        return chain_energy(target, robot::forward_kinematics(rokviss, Eigen::Vector2d(q1, q2)), L);
    };
    auto distance = [&](double q1, double q2) {
        return (target.translation() -
                robot::forward_kinematics(rokviss, Eigen::Vector2d(q1, q2)).translation()).norm();
    };
    const double lo1 = *rokviss.joints[0].limits.q_min, hi1 = *rokviss.joints[0].limits.q_max;
    const double lo2 = *rokviss.joints[1].limits.q_min, hi2 = *rokviss.joints[1].limits.q_max;
    // a grid over both joints (0.01 rad), then a finer one about its best point
    double best = 1e300, b1 = 0, b2 = 0, near = 1e300;
    for (double q1 = lo1; q1 <= hi1; q1 += 0.01)
        for (double q2 = lo2; q2 <= hi2; q2 += 0.01) {
            const double v = energy(q1, q2);
            if (v < best) best = v, b1 = q1, b2 = q2;
            near = std::min(near, distance(q1, q2));
        }
    for (double q1 = b1 - 0.01; q1 <= b1 + 0.01; q1 += 1e-4)
        for (double q2 = b2 - 0.01; q2 <= b2 + 0.01; q2 += 1e-4)
            if (const double v = energy(q1, q2); v < best) best = v, b1 = q1, b2 = q2;
    const double found = energy(s.q[0], s.q[1]);
    CAPTURE(s.q.transpose());
    CAPTURE(b1);
    CAPTURE(b2);
    CAPTURE(found);
    CAPTURE(best);
    CHECK(best > 1e-3);  // the target is out of reach indeed
    CHECK(found <= best + 1e-6);
    CHECK(std::abs(s.q[0] - b1) < 5e-4);
    CHECK(std::abs(s.q[1] - b2) < 5e-4);
    // a minimum of the chain's energy: no direction lowers it
    for (double h : {1e-3, -1e-3}) {
        CHECK(energy(s.q[0] + h, s.q[1]) >= found - 1e-12);
        CHECK(energy(s.q[0], s.q[1] + h) >= found - 1e-12);
    }
    // the position alone: the closest any configuration gets is 0.12 m; the weighted optimum
    // gives up some of it for the orientation (0.2 m), not much more
    CHECK(distance(s.q[0], s.q[1]) < near + 0.1);
    // the reported error is the one of the answer
    CHECK((s.error - ik::pose_error(target, robot::forward_kinematics(rokviss, s.q))).norm() < 1e-15);

    // a position ROKVISS can reach, with the orientation it has there: converges
    const Eigen::Vector2d q_reach(0.7, -1.1);
    ik::IkSolution r = solver->solve(robot::forward_kinematics(rokviss, q_reach), ik::mid_limits(rokviss));
    CHECK(r.converged);
    CHECK(independent_error(robot::forward_kinematics(rokviss, q_reach),
                            robot::forward_kinematics(rokviss, r.q)).cwiseAbs().maxCoeff() <= 1e-5);
}

TEST_CASE("Lagrange needs 6 joints: ROKVISS is refused") {
    // LagrangeBase's initial assert(n >= 6) holds for all times or never: translation refuses
    // the model (the CLI refuses before, with L102: test_ik_commands.cpp)
    Workspace ws;
    const robot::RobotDescription rokviss = ws.robot("examples/rokviss/Rokviss.lbr");
    ik::IkSettings settings;
    settings.method = ik::IkMethod::Lagrange;
    std::unique_ptr<ik::IkSolver> solver =
        ik::IkSolver::create(*ws.lib, rokviss, settings, *ws.diags, "__rokviss_lagrange");
    CHECK_FALSE(solver);
    bool refused = false;
    for (const auto& d : ws.diags->all())
        if (d.code == "F009" && ik_test::contains(d.message, "at least 6 joints")) refused = true;
    CAPTURE(ws.rendered());
    CHECK(refused);
}

TEST_CASE("iiwa, passive: a target 2 m from the shoulder pulls the arm straight toward it") {
    Workspace ws;
    const robot::RobotDescription iiwa = ws.robot("examples/robots/iiwa14.lbr");
    ik::IkSettings settings;
    settings.method = ik::IkMethod::Passive;
    settings.max_attempts = 3;  // it cannot converge: every attempt runs to its end
    std::unique_ptr<ik::IkSolver> solver = make_solver(ws, iiwa, settings, "__iiwa_far");
    // the arm stretched (q4 = q6 = 0) points its flange along shoulder -> flange; the target is
    // there at 2 m, with the stretched flange's axes
    Eigen::VectorXd q_straight(7);
    q_straight << 0.4, 0.9, -0.3, 0, 0.5, 0, 0.2;
    const std::vector<Eigen::Isometry3d> frames = robot::frames(iiwa, q_straight);
    const Eigen::Vector3d shoulder = frames[1].translation();
    const Eigen::Vector3d direction = (frames.back().translation() - shoulder).normalized();
    Eigen::Isometry3d target = frames.back();
    target.translation() = shoulder + 2.0 * direction;
    const double reach = ik::reach_from_shoulder(iiwa);
    CHECK(reach == doctest::Approx(0.946).epsilon(1e-3));
    const double bound = 2.0 - reach;
    ik::IkSolution s = solver->solve(target, ik::mid_limits(iiwa));
    CHECK_FALSE(s.converged);
    CHECK(ik_test::within_limits(iiwa, s.q));
    const Eigen::Vector3d reached = robot::forward_kinematics(iiwa, s.q).translation();
    const double left = (target.translation() - reached).norm();
    CAPTURE(s.q.transpose());
    CAPTURE(left);
    CAPTURE(bound);
    // a lower bound but for the shoulder's own motion: joint 2's origin is 0.44 mm off joint
    // 1's axis, so it moves with q1 (twice that at most)
    const double wobble = 2 * std::hypot(iiwa.joints[0].r.x(), iiwa.joints[0].r.y());
    CHECK(wobble < 1e-3);
    CHECK(left >= bound - wobble);
    CHECK(left <= 1.02 * bound);
    CHECK(s.error.head<3>().norm() == doctest::Approx(left).epsilon(1e-12));
    // stretched: the elbow and the wrist nearly straight
    CHECK(std::abs(s.q[3]) < 0.1);
    CHECK(std::abs(s.q[5]) < 0.1);
}

TEST_CASE("an IK class without the variables the solver sets: L100") {
    // a stand-in Lbrm.IK package whose PassiveChain has no q_seed
    lbrm::test::TempDir dir("ik_l100");
    dir.write("Lbrm/package.lbr", "package Lbrm\nend Lbrm;\n");
    dir.write("Lbrm/IK/package.lbr", "within Lbrm;\npackage IK\nend IK;\n");
    dir.write("Lbrm/IK/PassiveChain.lbr",
              "within Lbrm.IK;\nmodel PassiveChain\n"
              "  parameter Integer n = 1;\n"
              "  parameter Real r_base[3] = {0, 0, 0};\n"
              "  parameter Real R_base[3, 3] = identity(3);\n"
              "  parameter Real r[n, 3];\n  parameter Real R[n, 3, 3];\n"
              "  parameter Real q_min[n];\n  parameter Real q_max[n];\n"
              "  input Real p_target[3];\n  input Real T_target[3, 3];\n"
              "  Real q[n](each start = 0, each fixed = true);\n"
              "equation\n  der(q) = -q + fill(p_target[1] + T_target[1, 1], n);\n"
              "end PassiveChain;\n");
    syntax::SourceManager sources;
    syntax::Diagnostics diags(sources);
    library::Library lib(sources, diags);
    lib.add_directory(dir.path.string());
    robot::RobotDescription one;
    one.name = "One";
    one.joints.push_back(ik_test::joint("j1", {0, 0, 1}, Eigen::Matrix3d::Identity(), -1, 1));
    ik::IkSettings settings;
    settings.method = ik::IkMethod::Passive;
    std::unique_ptr<ik::IkSolver> solver = ik::IkSolver::create(lib, one, settings, diags);
    std::ostringstream text;
    diags.render(text);
    CAPTURE(text.str());
    CHECK_FALSE(solver);
    bool l100 = false;
    for (const auto& d : diags.all())
        if (d.code == "L100") {
            l100 = true;
            CHECK(ik_test::contains(d.message, "q_seed[1]"));
            CHECK(ik_test::contains(d.message, "Lbrm.IK.PassiveChain"));
        }
    CHECK(l100);
}
