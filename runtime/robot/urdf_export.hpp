// Writing a RobotDescription as URDF, for ROS tools (RViz, MoveIt, KDL) and other simulators.
//
// Links `base_link` (frame_a), `link1` .. `linkN` (link i is joint i's output frame) and
// `flange` (frame_b, fixed to linkN by the joint `flange_joint`). Joint i goes from the
// previous link to link i with its origin at the input marker (r_base/R_base for joint 1,
// r[i-1]/R[i-1] after that) and the axis 0 0 1, as SerialArm turns it. Its type is revolute
// when both angle limits are known, else continuous (prismatic stays prismatic; URDF requires
// lower/upper there, and an unknown one is written as 0); velocity and effort are written as
// given, 0 when unknown (URDF requires both attributes; urdf_import reads 0 back as unknown).
// Each link carries its body's inertial (origin at r_cm, the inertia about it in the link's
// axes) and the visual shapes of runtime/robot/shapes.hpp (the same as the VRML97 and glTF
// exports: a drive cylinder along each joint axis, a rod along each link offset r, ...).
// Numbers are written with 17 significant digits, rotations as rpy angles extracted so that
// they reproduce the matrix to rounding even next to pitch = +-90 degrees.
#pragma once

#include "runtime/robot/robot_description.hpp"

#include <string>

namespace lbrm::robot {

struct UrdfExportOptions {
    bool visuals = true;  ///< the shapes of shapes.hpp as <visual> elements
};

/// The URDF text of `robot`, which must be valid (check(robot) == "").
std::string write_urdf(const RobotDescription& robot, const UrdfExportOptions& opts = {});

/// URDF's rpy of a rotation matrix: (roll, pitch, yaw) with R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Vector3d rpy_from_rotation(const Eigen::Matrix3d& R);

}  // namespace lbrm::robot
