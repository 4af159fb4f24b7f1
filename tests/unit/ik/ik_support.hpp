// Helpers of the IK tests: a library with the stdlib's source folder, robots read from the
// example models (their description tables and limits, as `lbrm ik` reads them), hand-made
// arms, and random joint vectors within the limits.
#pragma once

#include "lang/library/library.hpp"
#include "lang/syntax/diagnostics.hpp"
#include "runtime/ik/ik_model.hpp"
#include "runtime/ik/ik_solver.hpp"
#include "runtime/ik/ik_targets.hpp"
#include "runtime/robot/model_robot.hpp"
#include "runtime/robot/robot_description.hpp"

#include <doctest/doctest.h>

#include <memory>
#include <random>
#include <sstream>
#include <string>

namespace ik_test {

using namespace lbrm;

/// A library that holds the stdlib (its source folder) and whatever robots are read into it.
/// Each IkSolver::create adds a class, so give each solver of one Workspace its own name.
struct Workspace {
    std::unique_ptr<syntax::SourceManager> sources = std::make_unique<syntax::SourceManager>();
    std::unique_ptr<syntax::Diagnostics> diags = std::make_unique<syntax::Diagnostics>(*sources, 200);
    std::unique_ptr<library::Library> lib = std::make_unique<library::Library>(*sources, *diags);

    Workspace() { lib->add_directory(LBRM_SOURCE_DIR "/stdlib"); }

    std::string rendered() const {
        std::ostringstream out;
        diags->render(out);
        return out.str();
    }

    /// The single arm of the first class of `rel` (a path under the source folder).
    robot::RobotDescription robot(const std::string& rel) {
        const std::string path = LBRM_SOURCE_DIR "/" + rel;
        REQUIRE_MESSAGE(lib->add_file(path), rendered());
        std::vector<std::string> classes = lib->classes_of_file(path);
        REQUIRE(!classes.empty());
        std::vector<std::string> arms = robot::find_arms(*lib, *diags, classes.front());
        REQUIRE_MESSAGE(arms.size() == 1, rendered());
        std::string error;
        std::optional<robot::RobotDescription> r =
            robot::describe_arm(*lib, *diags, classes.front(), arms.front(), error);
        REQUIRE_MESSAGE(r, error << rendered());
        return *r;
    }
};

inline bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

/// A revolute joint turning about z, then r, R to the next marker.
inline robot::Joint joint(const std::string& name, Eigen::Vector3d r, Eigen::Matrix3d R,
                          std::optional<double> lo, std::optional<double> hi) {
    robot::Joint j;
    j.name = name;
    j.r = r;
    j.R = R;
    j.limits.q_min = lo;
    j.limits.q_max = hi;
    return j;
}

/// Rx(+90 deg) as a marker rotation: the next joint's axis perpendicular to this one's.
inline Eigen::Matrix3d quarter_x() {
    Eigen::Matrix3d R;
    R << 1, 0, 0, 0, 0, -1, 0, 1, 0;
    return R;
}

/// A hand-made 4-joint arm with limits (base lifted, so the shoulder is not the origin).
inline robot::RobotDescription four_joint_arm() {
    robot::RobotDescription r;
    r.name = "Four";
    r.r_base = Eigen::Vector3d(0.1, -0.2, 0.05);
    r.joints.push_back(joint("j1", {0, 0, 0.3}, quarter_x(), -2.5, 2.5));
    r.joints.push_back(joint("j2", {0, 0.4, 0}, Eigen::Matrix3d::Identity(), -1.5, 2.0));
    r.joints.push_back(joint("j3", {0, 0.35, 0}, quarter_x(), -2.0, 2.0));
    r.joints.push_back(joint("j4", {0, 0, 0.1}, Eigen::Matrix3d::Identity(), -3.0, 3.0));
    return r;
}

/// Joint vectors drawn uniformly within the limits (std::uniform_real_distribution is fine here:
/// these tests only need some spread, not the benchmark's portable draws).
inline Eigen::VectorXd random_q(const robot::RobotDescription& robot, std::mt19937_64& rng,
                                double shrink = 1.0) {
    Eigen::VectorXd q(static_cast<Eigen::Index>(robot.dof()));
    for (std::size_t j = 0; j < robot.dof(); ++j) {
        const double lo = ik::lower_limit(robot.joints[j]), hi = ik::upper_limit(robot.joints[j]);
        const double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo) * shrink;
        std::uniform_real_distribution<double> u(mid - half, mid + half);
        q[static_cast<Eigen::Index>(j)] = u(rng);
    }
    return q;
}

/// `count` targets of the benchmark's random set (ik::make_targets) with generator seed `seed`.
inline std::vector<ik::Target> random_targets(const robot::RobotDescription& robot, int count,
                                              std::uint64_t seed) {
    ik::TargetOptions o;
    o.count = count;
    o.seed = seed;
    std::string error;
    auto targets = ik::make_targets(robot, o, error);
    REQUIRE_MESSAGE(targets, error);
    return *targets;
}

/// Each joint within its limits (those it has).
inline bool within_limits(const robot::RobotDescription& robot, const Eigen::VectorXd& q) {
    for (std::size_t j = 0; j < robot.dof(); ++j) {
        const auto& l = robot.joints[j].limits;
        const double v = q[static_cast<Eigen::Index>(j)];
        if ((l.q_min && v < *l.q_min) || (l.q_max && v > *l.q_max)) return false;
    }
    return true;
}

/// The pose error computed here, not by ik::pose_error: position difference and the rotation
/// vector of R_target R_reached' to second order (its skew part); a large turn counts as 1e9.
inline Eigen::Matrix<double, 6, 1> independent_error(const Eigen::Isometry3d& target,
                                                     const Eigen::Isometry3d& reached) {
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = target.translation() - reached.translation();
    const Eigen::Matrix3d D = target.linear() * reached.linear().transpose();
    e.tail<3>() = 0.5 * Eigen::Vector3d(D(2, 1) - D(1, 2), D(0, 2) - D(2, 0), D(1, 0) - D(0, 1));
    if (D.trace() < 2.9) e.tail<3>().setConstant(1e9);  // certainly not a match
    return e;
}

/// The checks of a solved reachable target (drawn as the flange pose of q_drawn): converged,
/// the pose reproduced within 1e-5 per component by an independent forward kinematics, the
/// limits held, and the error it reports the one of its answer.
inline void check_reached(const robot::RobotDescription& robot, const Eigen::Isometry3d& target,
                          const Eigen::VectorXd& q_drawn, const ik::IkSolution& s) {
    CAPTURE(robot.name);
    CAPTURE(q_drawn.transpose());
    CAPTURE(s.failure);
    CAPTURE(s.attempts);
    CHECK(s.converged);
    REQUIRE(s.q.size() == q_drawn.size());
    const auto e = independent_error(target, robot::forward_kinematics(robot, s.q));
    CAPTURE(e.transpose());
    CHECK(e.cwiseAbs().maxCoeff() <= 1e-5);
    CHECK(within_limits(robot, s.q));
    CHECK(s.within_limits);
    CHECK((s.error - ik::pose_error(target, robot::forward_kinematics(robot, s.q))).norm() < 1e-15);
}

/// An IkSolver for `robot` in the workspace's library (each with its own class `name`).
inline std::unique_ptr<ik::IkSolver> make_solver(Workspace& ws, const robot::RobotDescription& robot,
                                                 const ik::IkSettings& settings, const std::string& name) {
    std::unique_ptr<ik::IkSolver> s = ik::IkSolver::create(*ws.lib, robot, settings, *ws.diags, name);
    REQUIRE_MESSAGE(s, ws.rendered());
    return s;
}

}  // namespace ik_test
