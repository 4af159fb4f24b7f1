// The seed's IK description table as files other tools read: JSON (one object) and CSV (one
// row per joint, the base first). Numbers are written with 17 significant digits, so a reader
// gets the same doubles back.
#pragma once

#include "runtime/robot/robot_description.hpp"

#include <string>

namespace lbrm::robot {

/// {"model", "arm", "n", "base": {"r", "R"}, "joints": [{"name", "type", "r", "R", "mass",
/// "r_cm", "inertia", "limits": {"q_min", "q_max", "speed", "effort"}}]}; R and inertia as
/// lists of rows; limits the model does not give are left out.
std::string write_ik_json(const RobotDescription& robot, const std::string& arm);

/// Header `joint,type,r_x,r_y,r_z,R_11,...,R_33,mass,r_cm_x,...,I_11,...,I_33,q_min,q_max,
/// speed,effort`; the first row is `base` (type `base`, r_base and R_base, no mass); empty
/// fields for limits not given.
std::string write_ik_csv(const RobotDescription& robot);

}  // namespace lbrm::robot
