// VRML97 (ISO/IEC 14772-1:1997), the seed's graphics export: the robot's shapes (shapes.hpp)
// in nested Transform nodes that follow the kinematic chain of robot_description.hpp, and, given
// a motion, its animation with interpolators, so any VRML97 browser plays a run.
//
//   Transform (rotation -90 deg about x: VRML's +y is up, the robot's +z is)
//    `- DEF frame_a Transform           the base shapes
//       `- DEF base Transform           translation r_base, rotation R_base
//          `- DEF joint1 Transform      rotation 0 0 1 q_1 (prismatic: translation 0 0 q_1)
//             |- shapes of joint 1's output frame
//             `- DEF joint1_link Transform  translation r_1, rotation R_1
//                `- DEF joint2 ...             `- DEF jointn_link (= frame_b, the flange)
//
// A VRML Transform maps x to translation + rotation * x, as the description's transforms do;
// rotations are axis-angle, every number has 17 significant digits. Shapes are Cylinder, Box and
// Sphere with a Material's diffuseColor; a VRML Cylinder's axis is its y, so its Transform turns
// y onto the shape's z first. A Viewpoint looks at the arm from 2.5 reaches in front (its -y).
//
// With a motion: DEF clock TimeSensor { cycleInterval = the motion's duration, loop TRUE }, per
// joint DEF joint<i>_path OrientationInterpolator (revolute: keyValue 0 0 1 q) or
// PositionInterpolator (prismatic: 0 0 q), keys (t - t_first) / duration, and the ROUTEs
// clock.fraction_changed -> joint<i>_path.set_fraction and joint<i>_path.value_changed ->
// joint<i>.set_rotation (set_translation). VRML keys may repeat, so an event's two rows are
// both kept: the interpolator jumps there. An OrientationInterpolator turns the short way
// between keys, as glTF viewers do: a joint must turn less than half a turn between two rows.
#pragma once

#include "runtime/robot/robot_description.hpp"
#include "runtime/robot/shapes.hpp"

#include <optional>
#include <string>

namespace lbrm::robot {

/// The .wrl text for `robot` at joint values `q`, animated along `motion` if given. nullopt
/// with `error` set for what check_scene() refuses.
std::optional<std::string> write_vrml(const RobotDescription& robot, const Eigen::VectorXd& q,
                                      const std::optional<Motion>& motion, std::string& error);

/// Writes `path` (the text of write_vrml). False with `error` naming the file and the reason.
bool save_vrml(const std::string& path, const RobotDescription& robot, const Eigen::VectorXd& q,
               const std::optional<Motion>& motion, std::string& error);

}  // namespace lbrm::robot
