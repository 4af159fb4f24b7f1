// The robot a robot command works on (`lbrm export`, `lbrm fk`): the model's SerialArm, chosen
// with `--arm PATH` when it has several, as a RobotDescription; and joint vectors typed on the
// command line.
#pragma once

#include "runtime/cli/model_session.hpp"
#include "runtime/robot/robot_description.hpp"

#include <optional>
#include <string>

namespace lbrm::cli {

struct ModelRobot {
    robot::RobotDescription robot;
    std::string arm;  ///< its component path ("" when the class is the arm)
};

/// Loads the session's file and describes its arm; nullopt after an error (reported into the
/// session's diagnostics: L080 no or several arms, L081 no usable description table).
std::optional<ModelRobot> load_robot(ModelSession& session, const std::optional<std::string>& arm);

/// `q1,q2,...` with exactly `n` numbers; nullopt with `error` set otherwise.
std::optional<Eigen::VectorXd> parse_joint_vector(const std::string& text, std::size_t n,
                                                  std::string& error);

/// The robot commands' own options: --arm PATH.
OptionSpec arm_option();

}  // namespace lbrm::cli
