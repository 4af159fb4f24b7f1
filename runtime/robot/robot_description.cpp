#include "runtime/robot/robot_description.hpp"

#include <fmt/format.h>

#include <cmath>

namespace lbrm::robot {

namespace {

Eigen::Isometry3d make_transform(const Eigen::Matrix3d& R, const Eigen::Vector3d& r) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = R;
    T.translation() = r;
    return T;
}

std::string rotation_problem(const Eigen::Matrix3d& R) {
    double orthogonality = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (!std::isfinite(orthogonality) || orthogonality > 1e-9)
        return fmt::format("is not orthonormal (|R'R - I| = {:g})", orthogonality);
    if (R.determinant() < 0) return "is a reflection (determinant -1), not a rotation";
    return "";
}

}  // namespace

Eigen::Isometry3d base_transform(const RobotDescription& robot) {
    return make_transform(robot.R_base, robot.r_base);
}

Eigen::Isometry3d link_transform(const Joint& joint) { return make_transform(joint.R, joint.r); }

Eigen::Isometry3d joint_motion(const Joint& joint, double q) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    if (joint.type == JointType::Revolute)
        T.linear() = Eigen::AngleAxisd(q, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    else
        T.translation() = Eigen::Vector3d(0, 0, q);
    return T;
}

std::vector<Eigen::Isometry3d> frames(const RobotDescription& robot, const Eigen::VectorXd& q) {
    std::vector<Eigen::Isometry3d> out;
    out.reserve(robot.dof() + 1);
    Eigen::Isometry3d T = base_transform(robot);
    for (std::size_t i = 0; i < robot.dof(); ++i) {
        T = T * joint_motion(robot.joints[i], q[static_cast<Eigen::Index>(i)]);
        out.push_back(T);
        T = T * link_transform(robot.joints[i]);
    }
    out.push_back(T);
    return out;
}

Eigen::Isometry3d forward_kinematics(const RobotDescription& robot, const Eigen::VectorXd& q) {
    return frames(robot, q).back();
}

std::string check(const RobotDescription& robot) {
    if (robot.joints.empty()) return "the robot has no joints";
    if (std::string p = rotation_problem(robot.R_base); !p.empty()) return "R_base " + p;
    for (std::size_t i = 0; i < robot.dof(); ++i) {
        const Joint& j = robot.joints[i];
        if (std::string p = rotation_problem(j.R); !p.empty())
            return fmt::format("R of joint {} ({}) {}", i + 1, j.name, p);
        if (!(j.mass >= 0)) return fmt::format("the mass of joint {} ({}) is negative", i + 1, j.name);
        if ((j.inertia - j.inertia.transpose()).cwiseAbs().maxCoeff() > 1e-12 * (1 + j.inertia.norm()))
            return fmt::format("the inertia of joint {} ({}) is not symmetric", i + 1, j.name);
        if (j.limits.q_min && j.limits.q_max && *j.limits.q_min > *j.limits.q_max)
            return fmt::format("joint {} ({}): lower limit {} above upper limit {}", i + 1, j.name,
                               *j.limits.q_min, *j.limits.q_max);
    }
    return "";
}

}  // namespace lbrm::robot
