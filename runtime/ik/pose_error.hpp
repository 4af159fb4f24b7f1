// How far a reached flange pose is from the target, as the TRAC-IK benchmark measures it
// (KDL::diff): the position difference and the rotation vector from the reached axes to the
// target's, both in frame_a. Success is every component within a tolerance.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Geometry>

namespace lbrm::ik {

using PoseError = Eigen::Matrix<double, 6, 1>;

/// {target.p - reached.p, rotation vector of target.R * reached.R'} (m, rad).
PoseError pose_error(const Eigen::Isometry3d& target, const Eigen::Isometry3d& reached);

/// True when every component is within `tolerance`.
bool within(const PoseError& e, double tolerance);

/// R = Rz(yaw) Ry(pitch) Rx(roll): the convention of `lbrm fk` and `lbrm ik --target`.
Eigen::Matrix3d roll_pitch_yaw(double roll, double pitch, double yaw);

}  // namespace lbrm::ik
