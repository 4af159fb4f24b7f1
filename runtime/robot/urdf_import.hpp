// Reading a URDF robot (liburdfdom) into a RobotDescription: the serial chain from a base link
// to a tip link, in the conventions of Lbrm.Robots.Arms.SerialArm.
//
// URDF and SerialArm place joints differently. A URDF joint has an origin (the child link's
// frame in the parent link's frame at q = 0) and an axis, any unit vector in that frame; a
// SerialArm joint turns about (slides along) the z axis of its input marker. The importer puts
// joint i's input marker at origin * A_i, where A_i is the minimal rotation taking e_z to the
// axis (a half turn about x for axis -z), so the child link frame is the joint's output frame
// times A_i^T. Fixed joints add their origin to the running transform; the links they carry
// merge into the body of the joint before them: masses add, the center of mass is the
// mass-weighted mean, the inertia tensors (turned into the body's frame) are moved to it by
// the parallel axis theorem. Links before the first movable joint stay with frame_a (the base
// link frame) and carry no body; the flange (frame_b) is the tip link's frame.
//
// Limits: revolute and prismatic joints keep lower/upper; continuous joints have none;
// velocity and effort are kept when positive (URDF requires both attributes, so 0 is what
// files write for "not given").
#pragma once

#include "runtime/robot/robot_description.hpp"

#include <optional>
#include <string>
#include <vector>

namespace lbrm::robot {

struct ImportOptions {
    std::string base;  ///< the link frame_a is fixed to; "" = the URDF's root link
    std::string tip;   ///< the link frame_b is fixed to; "" = the only leaf below base
};

/// Diagnostic codes of the import (lang/syntax/diagnostic_codes.def).
inline constexpr const char* urdf_unreadable_code = "L070";  ///< file unreadable or not URDF
inline constexpr const char* urdf_chain_code = "L071";       ///< base/tip unknown, no path, branches
inline constexpr const char* urdf_joint_code = "L072";       ///< floating/planar joint, zero axis
inline constexpr const char* urdf_massless_code = "L074";    ///< warning: bodies without mass

struct ImportResult {
    std::optional<RobotDescription> robot;
    std::string code;   ///< one of the codes above when robot is nullopt
    std::string error;  ///< "robot.urdf: unsupported: floating joint `x`", naming file and element
    /// Remarks that do not stop the import (code L074), e.g. bodies of mass 0.
    std::vector<std::string> warnings;
};

/// Reads the URDF file at `path`. The description's name is the URDF robot's name.
ImportResult read_urdf(const std::string& path, const ImportOptions& opts);
/// The same from URDF text; `origin` names it in messages (a file name).
ImportResult read_urdf_text(const std::string& xml, const std::string& origin,
                            const ImportOptions& opts);

/// read_urdf without the code and warnings: nullopt with `error` set on failure.
std::optional<RobotDescription> import_urdf(const std::string& path, const ImportOptions& opts,
                                            std::string& error);

/// The minimal rotation taking e_z to the unit vector `axis` (a half turn about x for -e_z):
/// the A of a joint's input marker.
Eigen::Matrix3d rotation_from_z(const Eigen::Vector3d& axis);

}  // namespace lbrm::robot
