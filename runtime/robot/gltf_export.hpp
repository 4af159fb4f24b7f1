// glTF 2.0 (https://registry.khronos.org/glTF/specs/2.0/glTF-2.0.html), the format browsers and
// viewers read today: the robot's shapes (shapes.hpp) in its frames and, given a motion, an
// animation of its joints, as one self-contained .gltf (JSON, the buffer embedded as base64) or
// .glb (the same JSON and buffer in the binary container).
//
// The node hierarchy mirrors the kinematic chain of robot_description.hpp, one node per factor of
// frames(), so that composing the nodes' local transforms from `frame_a` down gives frames():
//
//   y_up                  rotation -90 deg about x: glTF's +y is up, the robot's +z is
//    `- frame_a            identity; the base shapes
//       `- base            base_transform(robot): r_base, R_base
//          `- joint1       joint_motion(joint 1, q_1): the one node the animation moves
//             |- joint1_link   link_transform(joint 1): r_1, R_1
//             |  `- joint2 ... `- jointn_link (= frame_b, the flange)
//             `- shapes of joint 1's output frame
//
// Every node is written as TRS (translation, rotation quaternion [x y z w]; glTF forbids a matrix
// on an animated node, and one form for all keeps them alike) with 17 significant digits, so the
// chain reproduces frames() to rounding. The fixed link transform has its own node, so a joint's
// animation channel (rotation for a revolute joint, translation for a prismatic one) replaces the
// joint's motion only. Node extras carry the joint's own name (`"extras": {"joint": "..."}`).
//
// Meshes (positions and normals in float32, as glTF requires) are the shapes triangulated: 32
// segments around a cylinder, 16 x 32 for a sphere. The animation has one LINEAR sampler per
// joint and a shared input of float32 times t - t_first. glTF needs strictly increasing inputs:
// where two instants have the same float32 time (an event's before and after rows), the later
// row is kept, so the pose after the event shows from the event's time on.
// Viewers turn a rotation channel the short way between keys (slerp), so a joint that turns by
// more than half a turn between two rows plays wrong: results sampled finer than that are fine.
#pragma once

#include "runtime/robot/robot_description.hpp"
#include "runtime/robot/shapes.hpp"

#include <optional>
#include <string>

namespace lbrm::robot {

/// The .gltf text for `robot` at joint values `q` (dof() values; the pose the nodes hold
/// without the animation), animated along `motion` if given. nullopt with `error` set for a
/// q of the wrong size or not finite, a description check() refuses, or a motion
/// check_motion() refuses.
std::optional<std::string> write_gltf(const RobotDescription& robot, const Eigen::VectorXd& q,
                                      const std::optional<Motion>& motion, std::string& error);

/// The same scene as a .glb (binary glTF: a JSON chunk and a BIN chunk).
std::optional<std::string> write_glb(const RobotDescription& robot, const Eigen::VectorXd& q,
                                     const std::optional<Motion>& motion, std::string& error);

/// Writes `path`, .gltf or .glb by its extension. False with `error` naming the file and the
/// reason otherwise.
bool save_gltf(const std::string& path, const RobotDescription& robot, const Eigen::VectorXd& q,
               const std::optional<Motion>& motion, std::string& error);

}  // namespace lbrm::robot
