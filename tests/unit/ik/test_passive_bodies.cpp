// The passive chain of bodies (Lbrm.IK.PassiveBodyChain, method passive-bodies): the model
// text carries the robot's masses; the LBR 3 and the iiwa reach random reachable targets
// (checked with robot::forward_kinematics, independently of the solver's judgement); a
// target out of reach ends at least as close as the massless chain gets (within 2 %); ROKVISS
// (2 joints) reaches a pose it can reach and gets as close as the massless chain to one it
// cannot; the same query gives the same answer, bit for bit; and the model is the arm's
// multibody model (states: joint angles and speeds).
#include "runtime/ik/ik_solver.hpp"
#include "runtime/ik/ik_targets.hpp"
#include "tests/unit/ik/ik_support.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>

using namespace lbrm;
using ik_test::Workspace;
using ik_test::independent_error;
using ik_test::make_solver;

namespace {

ik::IkSettings bodies(int max_attempts = 50) {
    ik::IkSettings s;
    s.method = ik::IkMethod::PassiveBodies;
    s.max_attempts = max_attempts;
    return s;
}

/// Both chains' potential over the pose error, per unit spring stiffness k (L = 0.5 m, the
/// default of both): translation |dp|^2 / 2, rotation L^2 (1 - cos angle).
double chain_energy(const Eigen::Isometry3d& target, const Eigen::Isometry3d& reached) {
    const double L = 0.5;
    const double cos_angle =
        std::clamp(((target.linear() * reached.linear().transpose()).trace() - 1) / 2, -1.0, 1.0);
    return 0.5 * (target.translation() - reached.translation()).squaredNorm() +
           L * L * (1 - cos_angle);
}

/// `count` flange poses of random joint vectors solved from the mid-limit seed: every one
/// converges, reproduces its target within 1e-5 per component and keeps the limits.
void solve_reachable(const std::string& file, int count, std::uint64_t seed) {
    Workspace ws;
    const robot::RobotDescription robot = ws.robot(file);
    REQUIRE(robot.dof() == 7);
    std::unique_ptr<ik::IkSolver> solver = make_solver(ws, robot, bodies(), "__bodies_reach");
    std::mt19937_64 rng(seed);
    const Eigen::VectorXd seed_q = ik::mid_limits(robot);
    for (int k = 0; k < count; ++k) {
        const Eigen::VectorXd q_drawn = ik_test::random_q(robot, rng);
        const Eigen::Isometry3d target = robot::forward_kinematics(robot, q_drawn);
        ik::IkSolution s = solver->solve(target, seed_q);
        CAPTURE(k);
        ik_test::check_reached(robot, target, q_drawn, s);
        CHECK(s.steps > 0);
    }
}

}  // namespace

TEST_CASE("passive-bodies: its name, its class, and the masses in the model text") {
    REQUIRE(ik::parse_method("passive-bodies"));
    CHECK(*ik::parse_method("passive-bodies") == ik::IkMethod::PassiveBodies);
    CHECK(std::string(ik::method_name(ik::IkMethod::PassiveBodies)) == "passive-bodies");
    CHECK(std::string(ik::method_class(ik::IkMethod::PassiveBodies)) == "Lbrm.IK.PassiveBodyChain");
    CHECK_FALSE(ik::parse_method("bodies"));
    robot::RobotDescription arm = ik_test::four_joint_arm();
    arm.joints[1].mass = 2.5;
    arm.joints[1].r_cm = Eigen::Vector3d(0, 0.2, 0);
    arm.joints[1].inertia = Eigen::Vector3d(0.03, 0.01, 0.04).asDiagonal();
    const std::string text = ik::ik_model_text(arm, ik::IkMethod::PassiveBodies, "B", {"tau = 0.1"});
    CAPTURE(text);
    CHECK(ik_test::contains(text, "extends Lbrm.IK.PassiveBodyChain("));
    CHECK(ik_test::contains(text, "m = {0, 2.5, 0, 0}"));
    CHECK(ik_test::contains(text, "{0, 0.2, 0}"));
    CHECK(ik_test::contains(text, "{{0.03, 0, 0}, {0, 0.01, 0}, {0, 0, 0.04}}"));
    CHECK(ik_test::contains(text, "tau = 0.1"));
    // the massless chain's text has no masses (PassiveChain has no such parameters)
    const std::string massless = ik::ik_model_text(arm, ik::IkMethod::Passive, "P");
    CHECK_FALSE(ik_test::contains(massless, "r_CM"));
}

TEST_CASE("passive-bodies: the model is the arm's bodies, its states the joint angles and speeds") {
    Workspace ws;
    const robot::RobotDescription iiwa = ws.robot("examples/robots/iiwa14.lbr");
    std::unique_ptr<ik::IkSolver> solver = make_solver(ws, iiwa, bodies(), "__bodies_states");
    const dae::Dae& d = solver->dae();
    int states = 0;
    bool has_bodies = false;
    for (std::size_t s = 0; s < d.system.symbols.size(); ++s) {
        if (d.roles[s] == dae::Role::State) ++states;
        if (d.system.symbols[s].name.rfind("arm.body[7].", 0) == 0) has_bodies = true;
    }
    // second order: 7 angles and 7 speeds (the massless chain has the 7 angles only)
    CHECK(states == 14);
    CHECK(has_bodies);
}

TEST_CASE("passive-bodies, LBR 3: random reachable targets from the mid-limit seed") {
    solve_reachable("examples/lbr3/Lbr3Symmetric.lbr", 5, 11);
}

TEST_CASE("passive-bodies, iiwa 14: random reachable targets from the mid-limit seed") {
    solve_reachable("examples/robots/iiwa14.lbr", 5, 23);
}

TEST_CASE("passive-bodies, iiwa: a target 2 m from the shoulder ends at least as close as the massless chain") {
    Workspace ws;
    const robot::RobotDescription iiwa = ws.robot("examples/robots/iiwa14.lbr");
    // the stretched arm (q4 = q6 = 0) points its flange along shoulder -> flange; the target is
    // there at 2 m, with the stretched flange's axes
    Eigen::VectorXd q_straight(7);
    q_straight << 0.4, 0.9, -0.3, 0, 0.5, 0, 0.2;
    const std::vector<Eigen::Isometry3d> frames = robot::frames(iiwa, q_straight);
    const Eigen::Vector3d shoulder = frames[1].translation();
    const Eigen::Vector3d direction = (frames.back().translation() - shoulder).normalized();
    Eigen::Isometry3d target = frames.back();
    target.translation() = shoulder + 2.0 * direction;
    const double bound = 2.0 - ik::reach_from_shoulder(iiwa);
    const double wobble = 2 * std::hypot(iiwa.joints[0].r.x(), iiwa.joints[0].r.y());

    std::unique_ptr<ik::IkSolver> with_bodies = make_solver(ws, iiwa, bodies(3), "__bodies_far");
    ik::IkSettings massless_settings;
    massless_settings.method = ik::IkMethod::Passive;
    massless_settings.max_attempts = 3;
    std::unique_ptr<ik::IkSolver> massless = make_solver(ws, iiwa, massless_settings, "__massless_far");
    const ik::IkSolution b = with_bodies->solve(target, ik::mid_limits(iiwa));
    const ik::IkSolution m = massless->solve(target, ik::mid_limits(iiwa));
    CHECK_FALSE(b.converged);
    CHECK(ik_test::within_limits(iiwa, b.q));
    const double left_b = (target.translation() - robot::forward_kinematics(iiwa, b.q).translation()).norm();
    const double left_m = (target.translation() - robot::forward_kinematics(iiwa, m.q).translation()).norm();
    CAPTURE(b.q.transpose());
    CAPTURE(m.q.transpose());
    CAPTURE(left_b);
    CAPTURE(left_m);
    CAPTURE(bound);
    CHECK(left_b >= bound - wobble);
    CHECK(left_b <= 1.02 * left_m);
    CHECK(left_b <= 1.02 * bound);
    // stretched: the elbow and the wrist nearly straight
    CHECK(std::abs(b.q[3]) < 0.1);
    CHECK(std::abs(b.q[5]) < 0.1);
    CHECK(b.error.head<3>().norm() == doctest::Approx(left_b).epsilon(1e-12));
}

TEST_CASE("passive-bodies, ROKVISS (2 joints): a pose it can reach, and one it cannot") {
    Workspace ws;
    const robot::RobotDescription rokviss = ws.robot("examples/rokviss/Rokviss.lbr");
    REQUIRE(rokviss.dof() == 2);
    std::unique_ptr<ik::IkSolver> solver = make_solver(ws, rokviss, bodies(), "__rokviss_bodies");

    // a position ROKVISS can reach, with the orientation it has there: converges
    for (const Eigen::Vector2d& q_reach : {Eigen::Vector2d(0.7, -1.1), Eigen::Vector2d(-1.3, 0.4)}) {
        CAPTURE(q_reach.transpose());
        const Eigen::Isometry3d pose = robot::forward_kinematics(rokviss, q_reach);
        ik::IkSolution r = solver->solve(pose, ik::mid_limits(rokviss));
        CAPTURE(r.failure);
        CHECK(r.converged);
        REQUIRE(r.q.size() == 2);
        CHECK(independent_error(pose, robot::forward_kinematics(rokviss, r.q)).cwiseAbs().maxCoeff() <= 1e-5);
        CHECK(ik_test::within_limits(rokviss, r.q));
    }

    // a 6D target out of its reach: the closest configuration in the chains' measure, as
    // close as the massless chain's (both minimize the same spring energy)
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.translation() = Eigen::Vector3d(0.3, 0.2, 0.3);
    target.linear() = ik::roll_pitch_yaw(0.5, 0.4, 0.3);
    ik::IkSolution s = solver->solve(target, ik::mid_limits(rokviss));
    ik::IkSettings massless_settings;
    massless_settings.method = ik::IkMethod::Passive;
    std::unique_ptr<ik::IkSolver> massless = make_solver(ws, rokviss, massless_settings, "__rokviss_massless");
    ik::IkSolution m = massless->solve(target, ik::mid_limits(rokviss));
    CHECK_FALSE(s.converged);
    REQUIRE(s.q.size() == 2);
    CHECK(ik_test::within_limits(rokviss, s.q));
    const double found = chain_energy(target, robot::forward_kinematics(rokviss, s.q));
    const double reference = chain_energy(target, robot::forward_kinematics(rokviss, m.q));
    CAPTURE(s.q.transpose());
    CAPTURE(m.q.transpose());
    CAPTURE(found);
    CAPTURE(reference);
    CHECK(reference > 1e-3);  // out of reach indeed
    CHECK(found <= 1.02 * reference);
    // near the massless chain's answer (the same minimum: it lies within 5e-4 rad of a fine
    // grid search's, test_ik_solver.cpp), and no joint step of 0.01 rad lowers the energy
    CHECK((s.q - m.q).cwiseAbs().maxCoeff() < 2e-3);
    for (double h : {1e-2, -1e-2}) {
        CHECK(chain_energy(target, robot::forward_kinematics(rokviss, Eigen::Vector2d(s.q[0] + h, s.q[1]))) > found);
        CHECK(chain_energy(target, robot::forward_kinematics(rokviss, Eigen::Vector2d(s.q[0], s.q[1] + h))) > found);
    }
}

TEST_CASE("passive-bodies: the same query twice gives the same q, bit for bit") {
    Workspace ws;
    const robot::RobotDescription iiwa = ws.robot("examples/robots/iiwa14.lbr");
    ik::IkSettings settings = bodies(6);
    std::unique_ptr<ik::IkSolver> solver = make_solver(ws, iiwa, settings, "__bodies_twice");
    const std::vector<ik::Target> targets = ik_test::random_targets(iiwa, 3, 3);
    std::vector<Eigen::Isometry3d> poses;
    for (const ik::Target& t : targets) poses.push_back(t.pose);
    // an unreachable target too: every attempt runs, restarts included
    Eigen::Isometry3d far = targets[0].pose;
    far.translation() = targets[0].shoulder + Eigen::Vector3d(1.2, 0.4, 0.3);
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
    for (std::size_t i = 0; i + 1 < poses.size(); ++i) CHECK(first[i].converged);
    CHECK_FALSE(first.back().converged);
    CHECK((first.back().attempts == settings.max_attempts || first.back().steps >= settings.step_budget));
}
