// Random robots for the export tests: rotations, chains of 1..8 joints (some prismatic, some
// with zero offsets), joint vectors. Deterministic for a given generator state.
#pragma once

#include "runtime/robot/robot_description.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <random>
#include <string>

namespace lbrm::robot::test {

inline Eigen::Matrix3d random_rotation(std::mt19937& rng) {
    std::normal_distribution<double> g;
    return Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
}

/// A random chain of 1..8 joints named `name`; with `half_turns`, every third link rotation
/// is a half turn (axis-angle's hard case) instead of a random one.
inline RobotDescription random_robot(std::mt19937& rng, const std::string& name = "random",
                                     bool half_turns = false) {
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    RobotDescription robot;
    robot.name = name;
    robot.r_base = Eigen::Vector3d(u(rng), u(rng), u(rng));
    robot.R_base = random_rotation(rng);
    int n = std::uniform_int_distribution<int>(1, 8)(rng);
    for (int i = 0; i < n; ++i) {
        Joint j;
        j.name = "j" + std::to_string(i);
        j.type = rng() % 4 == 0 ? JointType::Prismatic : JointType::Revolute;
        j.r = rng() % 5 == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(u(rng), u(rng), u(rng));
        j.R = half_turns && i % 3 == 2
                  ? Eigen::Matrix3d(Eigen::AngleAxisd(M_PI, Eigen::Vector3d(1, 1, 0).normalized()))
                  : random_rotation(rng);
        robot.joints.push_back(j);
    }
    return robot;
}

inline Eigen::VectorXd random_q(std::mt19937& rng, std::size_t n) {
    std::uniform_real_distribution<double> u(-M_PI, M_PI);
    Eigen::VectorXd q(static_cast<Eigen::Index>(n));
    for (auto& x : q) x = u(rng);
    return q;
}

}  // namespace lbrm::robot::test
