// The construction kit's catalog: the records of Lbrm.Robots.Kit (and of any package given)
// that are parts a robot is assembled from, with the properties `lbrm parts` lists and
// `lbrm assemble` checks, read from the records' own parameter values.
#pragma once

#include "lang/library/library.hpp"
#include "lang/syntax/diagnostics.hpp"

#include <Eigen/Dense>

#include <optional>
#include <string>
#include <vector>

namespace lbrm::robot {

enum class PartKind { Drive, Link, Bracket, Flange, Wrist };

const char* kind_name(PartKind k);
std::optional<PartKind> kind_by_name(const std::string& name);

struct KitPart {
    std::string name;       ///< `DriveLarge`
    std::string qualified;  ///< `Lbrm.Robots.Kit.DriveLarge`
    PartKind kind = PartKind::Link;
    std::string description;
    double mass = 0;                               ///< kg (a wrist: its parts together)
    Eigen::Vector3d r = Eigen::Vector3d::Zero();   ///< input to output marker
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    std::string family;  ///< links: `Symmetric` or `Asymmetric`
    std::string shape;   ///< links: `L`, `C`, `S`
    // drive units
    double phi_max = 0, w_max = 0, tau_max = 0, ratio = 0;
};

/// The qualified name of the package of the kit's parts.
inline constexpr const char* kit_package = "Lbrm.Robots.Kit";

/// Every part of `package` (records extending Kit.Component, and Kit.Wrist), in the package's
/// order; the generic records Component, Link and DriveUnit are not parts.
std::vector<KitPart> read_catalog(library::Library& lib, syntax::Diagnostics& diags,
                                  const std::string& package = kit_package);

}  // namespace lbrm::robot
