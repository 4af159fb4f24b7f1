// The robot of an lbr model: its Lbrm.Robots.Arms.SerialArm components (or the class itself
// when it extends SerialArm), read as a RobotDescription from the model's own parameter values
// (with every modification applied, as flattening evaluates them). The exports and `lbrm fk`
// start from here, so what they describe is what `lbrm run` simulates.
#pragma once

#include "lang/library/library.hpp"
#include "lang/syntax/diagnostics.hpp"
#include "runtime/robot/robot_description.hpp"

#include <optional>
#include <string>
#include <vector>

namespace lbrm::robot {

/// The qualified name of the class every robot extends.
inline constexpr const char* serial_arm_class = "Lbrm.Robots.Arms.SerialArm";

/// The component paths of the SerialArms in class `class_name` ("" when the class is one
/// itself), searched through components up to a few levels deep, in declaration order.
std::vector<std::string> find_arms(library::Library& lib, syntax::Diagnostics& diags,
                                   const std::string& class_name);

/// The description of arm `path` of class `class_name` (`path` "" = the class itself). Joint
/// limits come from a DrivenArm's phi_max, w_max and tau_max when it has them. nullopt with
/// `error` set (or diagnostics reported) when the parameters have no values.
std::optional<RobotDescription> describe_arm(library::Library& lib, syntax::Diagnostics& diags,
                                             const std::string& class_name,
                                             const std::string& path, std::string& error);

}  // namespace lbrm::robot
