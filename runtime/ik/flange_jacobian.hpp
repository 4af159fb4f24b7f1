// The flange's Jacobian of a robot description by forward differences of forward_kinematics,
// in pose_error's terms: column j is the change of {position, rotation vector} (frame_a) per
// unit of joint j. Accurate to about 1e-7: for the solver's singularity test and the
// statistics and checks around the IK (the IK models have theirs in closed form).
#pragma once

#include "runtime/robot/robot_description.hpp"

#include <Eigen/Dense>

namespace lbrm::ik {

/// The 6 x n Jacobian at q.
Eigen::MatrixXd flange_jacobian(const robot::RobotDescription& robot, const Eigen::VectorXd& q);

}  // namespace lbrm::ik
