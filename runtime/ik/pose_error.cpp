#include "runtime/ik/pose_error.hpp"

namespace lbrm::ik {

PoseError pose_error(const Eigen::Isometry3d& target, const Eigen::Isometry3d& reached) {
    PoseError e;
    e.head<3>() = target.translation() - reached.translation();
    Eigen::AngleAxisd turn(Eigen::Matrix3d(target.linear() * reached.linear().transpose()));
    e.tail<3>() = turn.angle() * turn.axis();
    return e;
}

bool within(const PoseError& e, double tolerance) {
    return (e.array().abs() <= tolerance).all();
}

Eigen::Matrix3d roll_pitch_yaw(double roll, double pitch, double yaw) {
    return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
}

}  // namespace lbrm::ik
