#include "runtime/ik/flange_jacobian.hpp"

#include "runtime/ik/pose_error.hpp"

namespace lbrm::ik {

Eigen::MatrixXd flange_jacobian(const robot::RobotDescription& robot, const Eigen::VectorXd& q) {
    const Eigen::Isometry3d at = robot::forward_kinematics(robot, q);
    Eigen::MatrixXd J(6, q.size());
    constexpr double h = 1e-7;
    for (Eigen::Index j = 0; j < q.size(); ++j) {
        Eigen::VectorXd moved = q;
        moved[j] += h;
        J.col(j) = pose_error(robot::forward_kinematics(robot, moved), at) / h;
    }
    return J;
}

}  // namespace lbrm::ik
