#include "runtime/robot/shapes.hpp"

#include <fmt/format.h>

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <cmath>

namespace lbrm::robot {

namespace {

// colors: a dark base, gray links, orange drives (revolute) and blue drives (prismatic)
const Eigen::Vector3d kBaseColor(0.2, 0.2, 0.22);
const Eigen::Vector3d kLinkColor(0.7, 0.7, 0.72);
const Eigen::Vector3d kRevoluteColor(0.9, 0.45, 0.1);
const Eigen::Vector3d kPrismaticColor(0.15, 0.4, 0.85);
const Eigen::Vector3d kFlangeColor(0.35, 0.35, 0.38);

/// A cylinder of radius `radius` from `from` to `from + offset`, or nothing for a short offset.
void add_rod(std::vector<Shape>& out, std::string name, int frame, const Eigen::Vector3d& from,
             const Eigen::Vector3d& offset, double radius, double min_length,
             const Eigen::Vector3d& color) {
    double length = offset.norm();
    if (!(length >= min_length)) return;
    Shape s;
    s.name = std::move(name);
    s.kind = ShapeKind::Cylinder;
    s.frame = frame;
    s.transform.linear() =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), offset / length)
            .toRotationMatrix();
    s.transform.translation() = from + offset / 2;
    s.size = Eigen::Vector3d(radius, radius, length);
    s.color = color;
    out.push_back(std::move(s));
}

}  // namespace

double reach(const RobotDescription& robot) {
    double L = robot.r_base.norm();
    for (const Joint& j : robot.joints) L += j.r.norm();
    return L > 0 && std::isfinite(L) ? L : 1.0;
}

double link_radius(const RobotDescription& robot) {
    return std::clamp(0.03 * reach(robot), 0.01, 0.1);
}

std::vector<Shape> robot_shapes(const RobotDescription& robot) {
    const double L = reach(robot), rho = link_radius(robot), min_length = 1e-9 * L;
    std::vector<Shape> out;

    Shape plate;
    plate.name = "base_plate";
    plate.kind = ShapeKind::Box;
    plate.frame = -1;
    plate.transform.translation() = Eigen::Vector3d(0, 0, -rho / 2);
    plate.size = Eigen::Vector3d(6 * rho, 6 * rho, rho);
    plate.color = kBaseColor;
    out.push_back(plate);
    add_rod(out, "base_link", -1, Eigen::Vector3d::Zero(), robot.r_base, rho, min_length,
            kBaseColor);

    for (std::size_t i = 0; i < robot.dof(); ++i) {
        const Joint& j = robot.joints[i];
        const int frame = static_cast<int>(i);
        Shape drive;
        drive.name = fmt::format("joint{}_drive", i + 1);
        drive.frame = frame;
        if (j.type == JointType::Revolute) {
            drive.kind = ShapeKind::Cylinder;
            drive.size = Eigen::Vector3d(1.6 * rho, 1.6 * rho, 4 * rho);
            drive.color = kRevoluteColor;
        } else {
            drive.kind = ShapeKind::Box;
            drive.size = Eigen::Vector3d(2.4 * rho, 2.4 * rho, 4 * rho);
            drive.color = kPrismaticColor;
        }
        out.push_back(drive);
        add_rod(out, fmt::format("link{}", i + 1), frame, Eigen::Vector3d::Zero(), j.r, rho,
                min_length, kLinkColor);
    }

    if (robot.dof() > 0) {
        Shape flange;
        flange.name = "flange";
        flange.kind = ShapeKind::Sphere;
        flange.frame = static_cast<int>(robot.dof());
        flange.size = Eigen::Vector3d::Constant(1.2 * rho);
        flange.color = kFlangeColor;
        out.push_back(flange);
    }
    return out;
}

std::string check_motion(const RobotDescription& robot, const Motion& motion) {
    if (motion.times.size() != motion.q.size())
        return fmt::format("the motion has {} times but {} joint vectors", motion.times.size(),
                           motion.q.size());
    std::size_t distinct = 0;
    for (std::size_t k = 0; k < motion.times.size(); ++k) {
        double t = motion.times[k];
        if (!std::isfinite(t)) return fmt::format("time {} of the motion is not finite", k + 1);
        if (k > 0 && t < motion.times[k - 1])
            return fmt::format("the motion's time decreases at instant {} ({} after {})", k + 1, t,
                               motion.times[k - 1]);
        if (k == 0 || t > motion.times[k - 1]) ++distinct;
        if (static_cast<std::size_t>(motion.q[k].size()) != robot.dof())
            return fmt::format("instant {} of the motion has {} joint values, the robot {} joints",
                               k + 1, motion.q[k].size(), robot.dof());
        if (!motion.q[k].allFinite())
            return fmt::format("instant {} (t = {}) of the motion has a value that is not finite",
                               k + 1, t);
    }
    if (distinct < 2) return "the motion needs at least two distinct times";
    return "";
}

std::string check_scene(const RobotDescription& robot, const Eigen::VectorXd& q,
                        const std::optional<Motion>& motion) {
    if (std::string p = check(robot); !p.empty()) return p;
    if (!robot.r_base.allFinite()) return "r_base is not finite";
    for (std::size_t i = 0; i < robot.dof(); ++i)
        if (!robot.joints[i].r.allFinite())
            return fmt::format("r of joint {} ({}) is not finite", i + 1, robot.joints[i].name);
    if (static_cast<std::size_t>(q.size()) != robot.dof())
        return fmt::format("{} joint values for a robot with {} joints", q.size(), robot.dof());
    if (!q.allFinite()) return "a joint value is not finite";
    if (motion) return check_motion(robot, *motion);
    return "";
}

bool write_scene_file(const std::string& path, const std::string& bytes, std::string& error) {
    std::string tmp = fmt::format("{}.tmp-{}", path, static_cast<long>(::getpid()));
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (out) out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        if (out) out.close();
        if (!out) {
            error = fmt::format("cannot write `{}`: {}", path, std::strerror(errno));
            std::remove(tmp.c_str());
            return false;
        }
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        error = fmt::format("cannot write `{}`: {}", path, std::strerror(errno));
        std::remove(tmp.c_str());
        return false;
    }
    return true;
}

}  // namespace lbrm::robot
