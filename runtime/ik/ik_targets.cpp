#include "runtime/ik/ik_targets.hpp"

#include <fmt/format.h>

#include <cmath>
#include <random>

namespace lbrm::ik {

std::optional<TargetSet> parse_target_set(const std::string& name) {
    if (name == "random") return TargetSet::Random;
    if (name == "singular") return TargetSet::Singular;
    if (name == "unreachable") return TargetSet::Unreachable;
    return std::nullopt;
}

const char* target_set_name(TargetSet set) {
    switch (set) {
    case TargetSet::Random: return "random";
    case TargetSet::Singular: return "singular";
    case TargetSet::Unreachable: return "unreachable";
    }
    return "?";
}

double reach_from_shoulder(const robot::RobotDescription& robot) {
    // joint i's origin is the input marker of joint i; the frames() poses are the outputs,
    // which share the origin (a revolute joint turns about its marker's z axis)
    double reach = 0;
    for (std::size_t i = 1; i < robot.dof(); ++i) reach += robot.joints[i].r.norm();
    return reach;
}

double unreachable_bound(const robot::RobotDescription& robot, const Eigen::Vector3d& target) {
    const Eigen::Isometry3d base = robot::base_transform(robot);
    const Eigen::Vector3d axis = base.linear().col(2);
    const Eigen::Vector3d r1 = robot.dof() >= 1 ? robot.joints[0].r : Eigen::Vector3d::Zero();
    // joint 2's origin is base * Rz(q1) * r1: a circle about joint 1's axis
    const Eigen::Vector3d center = base.translation() + axis * r1.z();
    const double radius = std::hypot(r1.x(), r1.y());
    const Eigen::Vector3d d = target - center;
    const double along = d.dot(axis);
    const double radial = (d - along * axis).norm();
    return std::hypot(along, radial - radius) - reach_from_shoulder(robot);
}

Eigen::VectorXd mid_limits(const robot::RobotDescription& robot) {
    Eigen::VectorXd q(static_cast<Eigen::Index>(robot.dof()));
    for (std::size_t j = 0; j < robot.dof(); ++j) {
        const auto& l = robot.joints[j].limits;
        q[static_cast<Eigen::Index>(j)] = l.q_min && l.q_max ? 0.5 * (*l.q_min + *l.q_max) : 0.0;
    }
    return q;
}

std::optional<std::vector<Target>> make_targets(const robot::RobotDescription& robot,
                                                const TargetOptions& options, std::string& error) {
    for (const robot::Joint& j : robot.joints)
        if (!j.limits.q_min || !j.limits.q_max) {
            error = fmt::format("joint `{}` has no limits: no range to draw joint values from",
                                j.name);
            return std::nullopt;
        }
    if (options.set == TargetSet::Singular) {
        if (options.elbow < 1 || static_cast<std::size_t>(options.elbow) > robot.dof()) {
            error = fmt::format("the singular set zeroes joint {}, which the arm does not have",
                                options.elbow);
            return std::nullopt;
        }
        const auto& l = robot.joints[static_cast<std::size_t>(options.elbow - 1)].limits;
        if (!(*l.q_min <= 0 && 0 <= *l.q_max)) {
            error = fmt::format("the singular set zeroes joint {}, but 0 is outside its limits",
                                options.elbow);
            return std::nullopt;
        }
    }
    if (options.set == TargetSet::Unreachable && robot.dof() < 2) {
        error = "the unreachable set needs a joint 2 (its shoulder)";
        return std::nullopt;
    }
    std::mt19937_64 rng(options.seed);
    std::vector<Target> out;
    out.reserve(static_cast<std::size_t>(std::max(options.count, 0)));
    for (int i = 0; i < options.count; ++i) {
        Target t;
        t.q.resize(static_cast<Eigen::Index>(robot.dof()));
        for (std::size_t j = 0; j < robot.dof(); ++j) {
            const auto& l = robot.joints[j].limits;
            t.q[static_cast<Eigen::Index>(j)] = *l.q_min + unit_draw(rng) * (*l.q_max - *l.q_min);
        }
        if (options.set == TargetSet::Singular) t.q[options.elbow - 1] = 0;
        std::vector<Eigen::Isometry3d> frames = robot::frames(robot, t.q);
        t.pose = frames.back();
        t.shoulder = robot.dof() >= 2 ? frames[1].translation() : frames[0].translation();
        if (options.set == TargetSet::Unreachable) {
            Eigen::Vector3d arm = t.pose.translation() - t.shoulder;
            double length = arm.norm();
            if (length < 1e-9) {
                error = fmt::format("unreachable set: target {} has the flange at the shoulder", i + 1);
                return std::nullopt;
            }
            t.pose.translation() = t.shoulder + arm * (options.distance / length);
        }
        out.push_back(std::move(t));
    }
    return out;
}

}  // namespace lbrm::ik
