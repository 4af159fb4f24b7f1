// `lbrm ik --trajectory FILE`: the IK as a controller runs it, a pose command sampled at a
// fixed period, each sample solved from the previous sample's solution (so the Lagrange
// criterion (q - q_seed)' P_q (q - q_seed) is a joint-speed criterion in sampled form), with the
// solutions of the last two samples as the history of the sampled joint-speed and
// joint-acceleration criteria (P_qd, P_qdd). Reports the cost per sample and the sampled joint
// motion.
#pragma once

#include "runtime/ik/ik_solver.hpp"

#include <array>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace lbrm::cli {

/// A pose command: rows of time, x, y, z, roll, pitch, yaw (times increasing).
struct PoseCommand {
    std::vector<double> time;
    std::vector<std::array<double, 6>> pose;
};

/// Reads a CSV file of such rows (`#` lines and one non-numeric header line are skipped);
/// nullopt with `error` naming the line.
std::optional<PoseCommand> read_pose_command(const std::string& path, std::string& error);

/// The command linearly interpolated at t (held beyond its ends).
std::array<double, 6> pose_at(const PoseCommand& command, double t);

/// The sampled joint motion of a run: qd_k = (q_k - q_k-1) / T, qdd_k = (q_k - 2 q_k-1 + q_k-2)
/// / T^2 over the solutions (from the second, the third): the RMS of their Euclidean norms and
/// their largest components; and the RMS of their self-motion parts, projected onto the null
/// space of the flange's Jacobian at q_k-1 (the part the pose command leaves to the criteria:
/// the rest follows the command). Zeros for too short a run.
struct JointMotion {
    double rms_speed = 0, max_speed = 0, rms_acceleration = 0, max_acceleration = 0;
    double rms_self_speed = 0, rms_self_acceleration = 0;
};
JointMotion joint_motion(const robot::RobotDescription& robot, const std::vector<Eigen::VectorXd>& q,
                         double period);

/// Solves the command at every multiple of `period` from its first time to its last, starting
/// from `seed` (at rest there: the first history), each sample with the last two solutions as
/// its history; prints the statistics (with the dynamic criteria's drive power and base
/// reaction where the model has them) and a last `ik-online:` line; each sample's joint angles
/// go to `each` (if given) as CSV rows `time,q1,...,converged`.
void run_trajectory(std::ostream& out, ik::IkSolver& solver, const PoseCommand& command,
                    double period, const Eigen::VectorXd& seed, std::ostream* each);

}  // namespace lbrm::cli
