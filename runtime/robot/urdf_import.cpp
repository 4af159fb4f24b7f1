#include "runtime/robot/urdf_import.hpp"

#include <console_bridge/console.h>
#include <fmt/format.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace lbrm::robot {

namespace {

// urdfdom reports why a file does not parse through console_bridge (to stderr by default); the
// importer collects the errors instead, so the first one can go into its own message.
class CollectingOutput : public console_bridge::OutputHandler {
public:
    void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
        if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors.push_back(text);
    }
    std::vector<std::string> errors;
};

class ScopedOutput {
public:
    explicit ScopedOutput(console_bridge::OutputHandler* handler) {
        console_bridge::useOutputHandler(handler);
    }
    ~ScopedOutput() { console_bridge::restorePreviousOutputHandler(); }
    ScopedOutput(const ScopedOutput&) = delete;
    ScopedOutput& operator=(const ScopedOutput&) = delete;
};

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    const urdf::Rotation& q = pose.rotation;
    T.linear() = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
    return T;
}

/// The mass properties of one body as they are merged: mass, center of mass and the inertia
/// about it, in the body's frame.
struct MassProperties {
    double mass = 0;
    Eigen::Vector3d com = Eigen::Vector3d::Zero();
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

/// The inertia of a point mass m at offset d from the reference point (parallel axis theorem).
Eigen::Matrix3d steiner(double m, const Eigen::Vector3d& d) {
    return m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
}

/// `a` and `b` as one rigid body.
MassProperties combine(const MassProperties& a, const MassProperties& b) {
    MassProperties out;
    out.mass = a.mass + b.mass;
    if (out.mass > 0) out.com = (a.mass * a.com + b.mass * b.com) / out.mass;
    out.inertia = a.inertia + steiner(a.mass, a.com - out.com) + b.inertia +
                  steiner(b.mass, b.com - out.com);
    return out;
}

/// The inertial of a link, in the frame `body_to_link` maps the link frame into.
MassProperties link_mass(const urdf::Link& link, const Eigen::Isometry3d& body_to_link) {
    MassProperties out;
    if (!link.inertial) return out;
    const urdf::Inertial& in = *link.inertial;
    Eigen::Isometry3d body_to_inertial = body_to_link * to_isometry(in.origin);
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const Eigen::Matrix3d& R = body_to_inertial.linear();
    out.mass = in.mass;
    out.com = body_to_inertial.translation();
    out.inertia = R * I * R.transpose();
    out.inertia = (out.inertia + out.inertia.transpose()) / 2;  // exactly symmetric
    return out;
}

void collect_leaves(const urdf::Link& link, std::vector<std::string>& out) {
    if (link.child_links.empty()) out.push_back(link.name);
    for (const urdf::LinkSharedPtr& child : link.child_links) collect_leaves(*child, out);
}

std::string joined(const std::vector<std::string>& names) {
    std::string out;
    for (const std::string& n : names) out += (out.empty() ? "`" : ", `") + n + "`";
    return out;
}

ImportResult failure(const char* code, std::string message) {
    ImportResult r;
    r.code = code;
    r.error = std::move(message);
    return r;
}

}  // namespace

Eigen::Matrix3d rotation_from_z(const Eigen::Vector3d& axis) {
    const double x = axis.x(), y = axis.y(), z = axis.z();
    const double s2 = x * x + y * y;
    if (s2 == 0) {
        if (z > 0) return Eigen::Matrix3d::Identity();
        return Eigen::Vector3d(1, -1, -1).asDiagonal();  // half turn about x
    }
    // Rodrigues' formula for the turn about e_z x axis, with 1 / (1 + z) written as
    // (1 - z) / (x^2 + y^2) for axes near -e_z, where 1 + z cancels.
    const double k = z >= 0 ? 1 / (1 + z) : (1 - z) / s2;
    Eigen::Matrix3d A;
    A << 1 - k * x * x, -k * x * y, x,  //
        -k * x * y, 1 - k * y * y, y,   //
        -x, -y, z;
    return A;
}

ImportResult read_urdf_text(const std::string& xml, const std::string& origin,
                            const ImportOptions& opts) {
    CollectingOutput log;
    urdf::ModelInterfaceSharedPtr model;
    {
        ScopedOutput scope(&log);
        model = urdf::parseURDF(xml);
    }
    if (!model) {
        std::string why = log.errors.empty() ? "not a valid URDF robot" : log.errors.front();
        return failure(urdf_unreadable_code, fmt::format("{}: not a URDF robot: {}", origin, why));
    }

    // The chain: base -> tip through the tree.
    urdf::LinkConstSharedPtr base =
        opts.base.empty() ? model->getRoot() : model->getLink(opts.base);
    if (!base)
        return failure(urdf_chain_code, fmt::format("{}: no link `{}`", origin, opts.base));
    std::string tip_name = opts.tip;
    if (tip_name.empty()) {
        std::vector<std::string> leaves;
        collect_leaves(*base, leaves);
        if (leaves.size() != 1 || leaves.front() == base->name)
            return failure(urdf_chain_code,
                           leaves.front() == base->name
                               ? fmt::format("{}: link `{}` has no child links", origin, base->name)
                               : fmt::format("{}: the tree below `{}` branches into the leaves {}; "
                                             "choose the tip link",
                                             origin, base->name, joined(leaves)));
        tip_name = leaves.front();
    }
    urdf::LinkConstSharedPtr tip = model->getLink(tip_name);
    if (!tip) return failure(urdf_chain_code, fmt::format("{}: no link `{}`", origin, tip_name));
    std::vector<urdf::JointSharedPtr> path;  // tip -> base, reversed below
    for (urdf::LinkConstSharedPtr link = tip; link != base; link = link->getParent()) {
        if (!link->parent_joint)
            return failure(urdf_chain_code, fmt::format("{}: link `{}` is not below link `{}`",
                                                        origin, tip_name, base->name));
        path.push_back(link->parent_joint);
    }
    std::reverse(path.begin(), path.end());

    RobotDescription robot;
    robot.name = model->getName();
    ImportResult result;
    // from the current frame (frame_a, then each joint's output frame) to the current link's
    Eigen::Isometry3d to_link = Eigen::Isometry3d::Identity();
    MassProperties body;
    std::vector<std::string> massless, mimics;
    auto close_body = [&]() {
        if (robot.joints.empty()) return;  // the links before joint 1 stay with frame_a
        Joint& j = robot.joints.back();
        j.mass = body.mass;
        j.r_cm = body.com;
        j.inertia = body.inertia;
        if (!(body.mass > 0)) massless.push_back(j.name);
    };
    for (const urdf::JointSharedPtr& uj : path) {
        urdf::LinkConstSharedPtr child = model->getLink(uj->child_link_name);
        const Eigen::Isometry3d joint_origin = to_isometry(uj->parent_to_joint_origin_transform);
        if (uj->type == urdf::Joint::FIXED) {
            to_link = to_link * joint_origin;
            if (!robot.joints.empty()) body = combine(body, link_mass(*child, to_link));
            continue;
        }
        JointType type;
        switch (uj->type) {
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS: type = JointType::Revolute; break;
        case urdf::Joint::PRISMATIC: type = JointType::Prismatic; break;
        case urdf::Joint::FLOATING:
            return failure(urdf_joint_code,
                           fmt::format("{}: unsupported: floating joint `{}`", origin, uj->name));
        case urdf::Joint::PLANAR:
            return failure(urdf_joint_code,
                           fmt::format("{}: unsupported: planar joint `{}`", origin, uj->name));
        default:
            return failure(urdf_joint_code,
                           fmt::format("{}: joint `{}` of unknown type", origin, uj->name));
        }
        Eigen::Vector3d axis(uj->axis.x, uj->axis.y, uj->axis.z);
        const double norm = axis.norm();
        if (!(norm > 1e-12) || !std::isfinite(norm))
            return failure(urdf_joint_code,
                           fmt::format("{}: joint `{}` has the axis ({} {} {}), not a direction",
                                       origin, uj->name, axis.x(), axis.y(), axis.z()));
        Eigen::Isometry3d A = Eigen::Isometry3d::Identity();
        A.linear() = rotation_from_z(axis / norm);
        const Eigen::Isometry3d marker = to_link * joint_origin * A;
        if (robot.joints.empty()) {
            robot.r_base = marker.translation();
            robot.R_base = marker.linear();
        } else {
            close_body();
            robot.joints.back().r = marker.translation();
            robot.joints.back().R = marker.linear();
        }
        Joint j;
        j.name = uj->name;
        j.type = type;
        if (uj->limits) {
            if (uj->type != urdf::Joint::CONTINUOUS) {
                j.limits.q_min = uj->limits->lower;
                j.limits.q_max = uj->limits->upper;
            }
            if (uj->limits->velocity > 0) j.limits.speed = uj->limits->velocity;
            if (uj->limits->effort > 0) j.limits.effort = uj->limits->effort;
        }
        if (uj->mimic) mimics.push_back(fmt::format("`{}` (of `{}`)", uj->name, uj->mimic->joint_name));
        robot.joints.push_back(std::move(j));
        to_link = A.inverse();
        body = link_mass(*child, to_link);
    }
    if (robot.joints.empty())
        return failure(urdf_chain_code, fmt::format("{}: no movable joint between link `{}` and "
                                                    "link `{}`",
                                                    origin, base->name, tip_name));
    close_body();
    robot.joints.back().r = to_link.translation();
    robot.joints.back().R = to_link.linear();

    if (!massless.empty())
        result.warnings.push_back(fmt::format(
            "{}: the bodies moving with {} have mass 0 (their links have no <inertial>); the "
            "model needs masses before it can be simulated",
            origin, massless.size() == robot.dof() ? "every joint" : "joints " + joined(massless)));
    if (!mimics.empty())
        result.warnings.push_back(fmt::format(
            "{}: mimic joints {} are imported as independent joints", origin,
            [&] {
                std::string s;
                for (const std::string& m : mimics) s += (s.empty() ? "" : ", ") + m;
                return s;
            }()));
    if (std::string problem = check(robot); !problem.empty())
        return failure(urdf_joint_code, fmt::format("{}: {}", origin, problem));
    result.robot = std::move(robot);
    return result;
}

ImportResult read_urdf(const std::string& path, const ImportOptions& opts) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        return failure(urdf_unreadable_code, fmt::format("cannot read `{}`: it is a folder", path));
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return failure(urdf_unreadable_code, fmt::format("cannot read `{}`: {}", path,
                                                         std::strerror(errno)));
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad())
        return failure(urdf_unreadable_code, fmt::format("cannot read `{}`: I/O error", path));
    return read_urdf_text(text.str(), path, opts);
}

std::optional<RobotDescription> import_urdf(const std::string& path, const ImportOptions& opts,
                                            std::string& error) {
    ImportResult r = read_urdf(path, opts);
    if (!r.robot) error = r.error;
    return std::move(r.robot);
}

}  // namespace lbrm::robot
