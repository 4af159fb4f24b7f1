#include "runtime/robot/urdf_export.hpp"

#include "runtime/robot/shapes.hpp"

#include <fmt/format.h>

#include <cmath>
#include <set>

namespace lbrm::robot {

namespace {

std::string num(double x) {
    if (x == 0) return "0";  // also for -0
    return fmt::format("{:.17g}", x);
}

std::string triple(const Eigen::Vector3d& v) {
    return fmt::format("{} {} {}", num(v.x()), num(v.y()), num(v.z()));
}

std::string xml_escaped(const std::string& text) {
    std::string out;
    for (char c : text) {
        switch (c) {
        case '&': out += "&amp;"; break;
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '"': out += "&quot;"; break;
        default: out += c;
        }
    }
    return out;
}

std::string origin(const Eigen::Vector3d& r, const Eigen::Matrix3d& R) {
    return fmt::format("<origin xyz=\"{}\" rpy=\"{}\"/>", triple(r), triple(rpy_from_rotation(R)));
}

std::string visual(const Shape& s) {
    std::string geometry;
    switch (s.kind) {
    case ShapeKind::Cylinder:
        geometry = fmt::format("<cylinder radius=\"{}\" length=\"{}\"/>", num(s.size.x()),
                               num(s.size.z()));
        break;
    case ShapeKind::Box: geometry = fmt::format("<box size=\"{}\"/>", triple(s.size)); break;
    case ShapeKind::Sphere: geometry = fmt::format("<sphere radius=\"{}\"/>", num(s.size.x())); break;
    }
    return fmt::format(
        "    <visual name=\"{0}\">\n"
        "      {1}\n"
        "      <geometry>{2}</geometry>\n"
        "      <material name=\"{0}\"><color rgba=\"{3} 1\"/></material>\n"
        "    </visual>\n",
        s.name, origin(s.transform.translation(), s.transform.linear()), geometry,
        triple(s.color));
}

std::string inertial(const Joint& j) {
    const Eigen::Matrix3d& I = j.inertia;
    return fmt::format(
        "    <inertial>\n"
        "      <origin xyz=\"{}\" rpy=\"0 0 0\"/>\n"
        "      <mass value=\"{}\"/>\n"
        "      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>\n"
        "    </inertial>\n",
        triple(j.r_cm), num(j.mass), num(I(0, 0)), num(I(0, 1)), num(I(0, 2)), num(I(1, 1)),
        num(I(1, 2)), num(I(2, 2)));
}

/// The joints' names in the URDF: the description's where they are usable and unique.
std::vector<std::string> joint_names(const RobotDescription& robot) {
    std::set<std::string> seen = {"flange_joint"};
    std::vector<std::string> out;
    for (std::size_t i = 0; i < robot.dof(); ++i) {
        std::string name = robot.joints[i].name;
        if (name.empty() || seen.count(name)) name = fmt::format("joint{}", i + 1);
        while (seen.count(name)) name += "_";
        seen.insert(name);
        out.push_back(name);
    }
    return out;
}

}  // namespace

Eigen::Vector3d rpy_from_rotation(const Eigen::Matrix3d& R) {
    // yaw from the first column, then the remaining Ry(pitch) Rx(roll) = Rz(-yaw) R: roll from
    // its second row, which stays accurate where cos(pitch) -> 0 and yaw is ill-defined.
    const double yaw = std::atan2(R(1, 0), R(0, 0));
    const Eigen::Matrix3d rest = Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()) * R;
    const double pitch = std::atan2(-rest(2, 0), rest(0, 0));
    const double roll = std::atan2(-rest(1, 2), rest(1, 1));
    return Eigen::Vector3d(roll, pitch, yaw);
}

std::string write_urdf(const RobotDescription& robot, const UrdfExportOptions& opts) {
    const std::size_t n = robot.dof();
    std::vector<Shape> shapes;
    if (opts.visuals) shapes = robot_shapes(robot);
    auto link = [&](const std::string& name, int frame, const Joint* body) {
        std::string out = fmt::format("  <link name=\"{}\">\n", name);
        if (body && (body->mass > 0 || !body->inertia.isZero(0))) out += inertial(*body);
        for (const Shape& s : shapes)
            if (s.frame == frame) out += visual(s);
        return out + "  </link>\n";
    };
    const std::vector<std::string> names = joint_names(robot);

    std::string out = "<?xml version=\"1.0\"?>\n";
    out += "<!-- written by lbrm from its description table: joint i turns about the z axis of "
           "link i, its output frame -->\n";
    out += fmt::format("<robot name=\"{}\">\n",
                       xml_escaped(robot.name.empty() ? "robot" : robot.name));
    out += link("base_link", -1, nullptr);
    for (std::size_t i = 0; i < n; ++i) {
        const Joint& j = robot.joints[i];
        const std::string parent = i == 0 ? "base_link" : fmt::format("link{}", i);
        const Eigen::Vector3d r = i == 0 ? robot.r_base : robot.joints[i - 1].r;
        const Eigen::Matrix3d R = i == 0 ? robot.R_base : robot.joints[i - 1].R;
        const bool angle_limits = j.limits.q_min && j.limits.q_max;
        const char* type = j.type == JointType::Prismatic ? "prismatic"
                           : angle_limits                 ? "revolute"
                                                          : "continuous";
        out += fmt::format("  <joint name=\"{}\" type=\"{}\">\n", xml_escaped(names[i]), type);
        out += fmt::format("    <parent link=\"{}\"/>\n    <child link=\"link{}\"/>\n", parent,
                           i + 1);
        out += fmt::format("    {}\n    <axis xyz=\"0 0 1\"/>\n", origin(r, R));
        const std::string motion_limits =
            fmt::format("effort=\"{}\" velocity=\"{}\"", num(j.limits.effort.value_or(0)),
                        num(j.limits.speed.value_or(0)));
        if (j.type == JointType::Prismatic || angle_limits)
            out += fmt::format("    <limit lower=\"{}\" upper=\"{}\" {}/>\n",
                               num(j.limits.q_min.value_or(0)), num(j.limits.q_max.value_or(0)),
                               motion_limits);
        else if (j.limits.effort || j.limits.speed)
            out += fmt::format("    <limit {}/>\n", motion_limits);
        out += "  </joint>\n";
        out += link(fmt::format("link{}", i + 1), static_cast<int>(i), &j);
    }
    if (n > 0) {
        out += "  <joint name=\"flange_joint\" type=\"fixed\">\n";
        out += fmt::format("    <parent link=\"link{}\"/>\n    <child link=\"flange\"/>\n", n);
        out += fmt::format("    {}\n", origin(robot.joints.back().r, robot.joints.back().R));
        out += "  </joint>\n";
        out += "  <link name=\"flange\"/>\n";
    }
    out += "</robot>\n";
    return out;
}

}  // namespace lbrm::robot
