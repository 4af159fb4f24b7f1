// The IK benchmark's target sets, after the TRAC-IK protocol: joint vectors drawn uniformly
// within the limits, their flange poses as targets, solved from the mid-limit seed. The draws
// are those of tests/bench/ik_targets.hpp (the orocos-kdl peer), so both solve the same poses:
//   rng = std::mt19937_64(seed); u = (rng() >> 11) * 2^-53; q_j = lower_j + u (upper_j - lower_j)
//   random       the pose of q
//   singular     q drawn the same way, then q_elbow = 0 (the stretched elbow), then its pose
//   unreachable  the random pose with its position moved along shoulder -> flange to
//                `distance` m from the shoulder (the origin of joint 2), orientation kept
#pragma once

#include "runtime/robot/robot_description.hpp"

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace lbrm::ik {

enum class TargetSet { Random, Singular, Unreachable };

/// One draw in [0, 1) from the top 53 bits (portable, unlike std::uniform_real_distribution):
/// the targets' draws, and the IK solver's restarts.
inline double unit_draw(std::mt19937_64& rng) {
    return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

std::optional<TargetSet> parse_target_set(const std::string& name);
const char* target_set_name(TargetSet set);

struct Target {
    Eigen::VectorXd q;          ///< the joint vector drawn
    Eigen::Isometry3d pose;     ///< the flange target in frame_a
    Eigen::Vector3d shoulder;   ///< origin of joint 2 at q
};

struct TargetOptions {
    TargetSet set = TargetSet::Random;
    int count = 1000;
    std::uint64_t seed = 1;
    int elbow = 4;           ///< 1-based joint zeroed in the singular set
    double distance = 1.5;   ///< of the unreachable targets from the shoulder (m)
};

/// The set, or nullopt with `error` set (a joint without limits, an elbow outside the arm or
/// whose 0 is outside its limits, fewer than 2 joints for the unreachable set).
std::optional<std::vector<Target>> make_targets(const robot::RobotDescription& robot,
                                                const TargetOptions& options, std::string& error);

/// Upper bound on the distance from joint 2's origin to the flange: the distances between
/// successive joint origins after joint 2, and to the flange.
double reach_from_shoulder(const robot::RobotDescription& robot);

/// A lower bound on the distance any configuration leaves to the point `target`: its distance
/// from the circle joint 2's origin (the shoulder) runs on as joint 1 turns (the iiwa's sits
/// 0.44 mm off joint 1's axis), less reach_from_shoulder.
double unreachable_bound(const robot::RobotDescription& robot, const Eigen::Vector3d& target);

/// The mid-limit seed.
Eigen::VectorXd mid_limits(const robot::RobotDescription& robot);

}  // namespace lbrm::ik
