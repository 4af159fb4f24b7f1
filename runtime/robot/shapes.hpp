// What every graphics export (VRML97, glTF) draws and plays: the robot's visual shapes, derived
// from its geometry alone (the parts carry no shape parameters yet), and a motion to animate.
//
// The shapes, for a description with reach L = |r_base| + sum |r_i| (1 m if that is 0) and a
// link radius rho = clamp(0.03 L, 0.01 m, 0.1 m):
// - a base plate at frame_a: a box 6 rho x 6 rho x rho under the mounting plane (z in [-rho, 0]);
// - a cylinder of radius rho along r_base, from frame_a's origin to joint 1's input marker;
// - per joint i a drive: a cylinder of radius 1.6 rho and length 4 rho centered on the joint's
//   output frame origin, along its z axis (the joint axis); a prismatic joint's drive is a box
//   2.4 rho x 2.4 rho x 4 rho instead, so the two kinds look different;
// - per joint i a link: a cylinder of radius rho from its output frame origin along r_i, to the
//   next input marker; an offset shorter than 1e-9 L makes no link shape;
// - a sphere of radius 1.2 rho at the flange (frame_b).
// Every shape is centered on its own origin with its axis along its local z; `transform` places
// it in the frame it moves with. The list is a function of the description only (no q).
#pragma once

#include "runtime/robot/robot_description.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

namespace lbrm::robot {

enum class ShapeKind { Cylinder, Box, Sphere };

struct Shape {
    std::string name;  ///< `base_plate`, `joint3_drive`, `link3`, ...: unique, [A-Za-z0-9_]
    ShapeKind kind = ShapeKind::Cylinder;
    /// The frame the shape moves with: -1 for frame_a (the base), i for joint i's output frame
    /// (0-based, frames(robot, q)[i]), dof() for the flange frame_b (frames(robot, q).back()).
    int frame = -1;
    /// The shape's center and axes (its axis is the local z) in that frame.
    Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
    /// m: Cylinder (radius, radius, length), Box (edge x, y, z), Sphere (radius, radius, radius).
    Eigen::Vector3d size = Eigen::Vector3d::Zero();
    Eigen::Vector3d color = Eigen::Vector3d::Ones();  ///< linear RGB in [0, 1]
};

/// The shapes of `robot` by the rule above, base first, then per joint its drive and its link,
/// the flange last.
std::vector<Shape> robot_shapes(const RobotDescription& robot);

/// The reach L of the rule above: |r_base| + sum |r_i|, or 1 if that is 0, m.
double reach(const RobotDescription& robot);
/// The link radius rho of the rule above, m.
double link_radius(const RobotDescription& robot);

/// Joint values over time, as a result file gives them: times[k] and q[k] (dof() values) for
/// each output instant k; at an event two instants share a time (before and after).
struct Motion {
    std::vector<double> times;       ///< s, non-decreasing
    std::vector<Eigen::VectorXd> q;  ///< rad or m, one vector of dof() values per time
};

/// A problem that makes `motion` unusable for `robot` (sizes that differ, fewer than two
/// distinct times, times that decrease, values that are not finite), or "".
std::string check_motion(const RobotDescription& robot, const Motion& motion);

/// Writes an export's bytes to `path`, atomically (a temporary beside it, renamed over it when
/// complete); false with `error` naming the file and the system's reason.
bool write_scene_file(const std::string& path, const std::string& bytes, std::string& error);

/// What an export checks first: check(robot), q of dof() finite values, check_motion(); or "".
std::string check_scene(const RobotDescription& robot, const Eigen::VectorXd& q,
                        const std::optional<Motion>& motion);

}  // namespace lbrm::robot
