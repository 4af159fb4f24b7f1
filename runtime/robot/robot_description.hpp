// A serial robot as the seed's IK description table gives it: per joint its type, the distance
// vector and rotation matrix from its output frame to the next joint's input marker, and the
// mass properties moving with it; joint limits where the model has them. Every export (IK
// table, URDF, VRML97, glTF) is written from this one description, and forward kinematics is
// computed from it the same way for all, so they cannot disagree.
//
// Conventions (those of Lbrm.Robots.Arms.SerialArm):
// - frame_a is where the arm is mounted; joint 1's input marker is at r_base, with axes R_base
//   (columns), in frame_a.
// - joint i turns (revolute) or slides (prismatic) about / along the z axis of its input
//   marker; its output frame is the input marker turned by q_i about z (or moved q_i along z).
// - r[i], R[i]: joint i's output frame to the next input marker (joint i + 1's, or the flange
//   frame_b after the last joint), in joint i's output frame.
// - m[i], r_cm[i], inertia[i]: the body moving with joint i (its output frame's coordinates;
//   the inertia tensor about the center of mass).
#pragma once

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

namespace lbrm::robot {

enum class JointType { Revolute, Prismatic };

struct JointLimits {
    std::optional<double> q_min, q_max;  ///< rad (or m for prismatic joints)
    std::optional<double> speed;         ///< rad/s (m/s)
    std::optional<double> effort;        ///< N.m (N)
};

struct Joint {
    std::string name;  ///< `joint1`, or the URDF's name
    JointType type = JointType::Revolute;
    Eigen::Vector3d r = Eigen::Vector3d::Zero();
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    double mass = 0;
    Eigen::Vector3d r_cm = Eigen::Vector3d::Zero();
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
    JointLimits limits;
};

struct RobotDescription {
    std::string name;
    Eigen::Vector3d r_base = Eigen::Vector3d::Zero();
    Eigen::Matrix3d R_base = Eigen::Matrix3d::Identity();
    std::vector<Joint> joints;

    std::size_t dof() const { return joints.size(); }
};

/// The input marker of joint 1 in frame_a.
Eigen::Isometry3d base_transform(const RobotDescription& robot);
/// The fixed part of joint i: its output frame to the next input marker.
Eigen::Isometry3d link_transform(const Joint& joint);
/// The motion of a joint at value q: about or along z.
Eigen::Isometry3d joint_motion(const Joint& joint, double q);

/// The output frame of every joint in frame_a at joint values q (q.size() == dof()), then the
/// flange (frame_b) last: dof() + 1 poses.
std::vector<Eigen::Isometry3d> frames(const RobotDescription& robot, const Eigen::VectorXd& q);
/// The flange (frame_b) in frame_a.
Eigen::Isometry3d forward_kinematics(const RobotDescription& robot, const Eigen::VectorXd& q);

/// A problem that makes the description unusable (a rotation matrix that is not orthonormal
/// to 1e-9 or not right-handed, negative mass, inertia not symmetric), or "".
std::string check(const RobotDescription& robot);

}  // namespace lbrm::robot
