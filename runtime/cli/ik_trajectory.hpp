// `lbrm ik --trajectory FILE`: the IK as a controller runs it, a pose command sampled at a
// fixed period, each sample solved from the previous sample's solution (so the Lagrange
// criterion (q - q_seed)' P_q (q - q_seed) is the joint-speed criterion in sampled form). Reports
// the cost per sample.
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

/// Solves the command at every multiple of `period` from its first time to its last, starting
/// from `seed`; prints the statistics and a last `ik-online:` line; each sample's joint angles
/// go to `each` (if given) as CSV rows `time,q1,...,converged`.
void run_trajectory(std::ostream& out, ik::IkSolver& solver, const PoseCommand& command,
                    double period, const Eigen::VectorXd& seed, std::ostream* each);

}  // namespace lbrm::cli
