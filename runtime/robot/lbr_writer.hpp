// Writing a RobotDescription as an lbr model a user keeps editing: the description table as
// parameter arrays (one joint a line, commented with its name), an
// Lbrm.Robots.Arms.SerialArm built from them and mounted on the World (gravity along -z, the
// URDF convention). The arm starts at rest at q_start (fixStart = true) and has no drive
// flanges (useAxisFlange = false), so the model simulates as a free-swinging arm as written.
//
// SerialArm has no limit parameters: the joint limits are written as comments and as the
// arrays q_min, q_max, qd_max, tau_max for other tools; a limit the description does not give
// is written as +-1e60 (the value of Modelica.Constants.inf). Numbers are the shortest text
// that reads back as the same double, except rotation matrix entries below 1e-15, written as 0.
#pragma once

#include "runtime/robot/robot_description.hpp"

#include <optional>
#include <string>

namespace lbrm::robot {

struct LbrModelOptions {
    std::string model_name;  ///< a Modelica identifier (see model_identifier)
    std::string source;      ///< where the description came from, for the description string
};

/// Diagnostic code of a description the writer cannot express (a prismatic joint).
inline constexpr const char* lbr_unsupported_code = "L073";

/// The model text, or nullopt with `error` set: "unsupported: prismatic joint `x`
/// (Lbrm.Robots.Arms.SerialArm has revolute joints only)", or what check() finds.
std::optional<std::string> write_lbr_model(const RobotDescription& robot,
                                           const LbrModelOptions& opts, std::string& error);

/// `text` as a Modelica identifier: other characters become `_`, a leading digit gets an `R`
/// in front, "" becomes `Robot`.
std::string model_identifier(const std::string& text);

}  // namespace lbrm::robot
