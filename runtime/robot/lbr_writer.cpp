#include "runtime/robot/lbr_writer.hpp"

#include "runtime/robot/lbr_literals.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>

namespace lbrm::robot {

namespace {

constexpr double unknown_limit = 1e60;  // Modelica.Constants.inf

/// A rotation matrix row by row; entries below 1e-15 are rounding noise of the rpy angles a
/// URDF gives (sin(3.1416) and the like multiplied through) and are written as 0, which moves
/// no frame by more than 1e-15 m per metre.
std::string rotation(const Eigen::Matrix3d& M) {
    Eigen::Matrix3d clean = M;
    for (Eigen::Index i = 0; i < 9; ++i)
        if (std::abs(clean(i)) < 1e-15) clean(i) = 0;
    return lbr_matrix(clean);
}

/// A comment-safe and string-safe rendering of a name from the input file.
std::string plain(const std::string& text) {
    std::string out;
    for (char c : text) out += (c == '"' || c == '\\' || c == '\n' || c == '\r') ? '_' : c;
    return out;
}

std::string limit_text(const std::optional<double>& v, const char* unit) {
    return v ? fmt::format("{} {}", lbr_number(*v), unit) : "none";
}

/// One array parameter, an element per line: `  parameter TYPE NAME[n...] = {\n    e1,  // c1\n`.
std::string array_parameter(const std::string& declaration, const std::vector<std::string>& items,
                            const std::vector<std::string>& comments,
                            const std::string& description) {
    std::string out = fmt::format("  parameter {} = {{\n", declaration);
    for (std::size_t i = 0; i < items.size(); ++i)
        out += fmt::format("    {}{}  // {}\n", items[i], i + 1 < items.size() ? "," : "",
                           comments[i]);
    out += fmt::format("  }} \"{}\";\n", description);
    return out;
}

}  // namespace

std::string model_identifier(const std::string& text) {
    std::string out;
    for (char c : text)
        out += std::isalnum(static_cast<unsigned char>(c)) || c == '_' ? c : '_';
    if (out.empty()) return "Robot";
    if (std::isdigit(static_cast<unsigned char>(out.front()))) return "R" + out;
    return out;
}

std::optional<std::string> write_lbr_model(const RobotDescription& robot,
                                           const LbrModelOptions& opts, std::string& error) {
    if (std::string problem = check(robot); !problem.empty()) {
        error = problem;
        return std::nullopt;
    }
    for (const Joint& j : robot.joints)
        if (j.type == JointType::Prismatic) {
            error = fmt::format("unsupported: prismatic joint `{}` (Lbrm.Robots.Arms.SerialArm "
                                "has revolute joints only)",
                                j.name);
            return std::nullopt;
        }
    const std::string name = model_identifier(opts.model_name);
    const std::size_t n = robot.dof();
    const std::string source = plain(opts.source.empty() ? robot.name : opts.source);

    std::vector<std::string> to_next(n), joint_only(n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::string here = plain(robot.joints[i].name);
        joint_only[i] = fmt::format("{}: {}", i + 1, here);
        to_next[i] = i + 1 < n ? fmt::format("{}: {} -> {}", i + 1, here,
                                             plain(robot.joints[i + 1].name))
                               : fmt::format("{}: {} -> frame_b (flange)", i + 1, here);
    }
    std::vector<std::string> r(n), R(n), m(n), r_cm(n), I(n), q_min(n), q_max(n), qd_max(n),
        tau_max(n), zeros(n, "0");
    for (std::size_t i = 0; i < n; ++i) {
        const Joint& j = robot.joints[i];
        r[i] = lbr_vector(j.r);
        R[i] = rotation(j.R);
        m[i] = lbr_number(j.mass);
        r_cm[i] = lbr_vector(j.r_cm);
        I[i] = lbr_matrix(j.inertia);
        q_min[i] = lbr_number(j.limits.q_min.value_or(-unknown_limit));
        q_max[i] = lbr_number(j.limits.q_max.value_or(unknown_limit));
        qd_max[i] = lbr_number(j.limits.speed.value_or(unknown_limit));
        tau_max[i] = lbr_number(j.limits.effort.value_or(unknown_limit));
    }

    std::string out;
    out += fmt::format(
        "// {}: an Lbrm.Robots.Arms.SerialArm written by `lbrm import` from\n"
        "// {}.\n"
        "// Joint i turns about the z axis of its input marker; r[i], R[i] lead from its output\n"
        "// frame to the next joint's input marker (to frame_b, the flange, after the last joint);\n"
        "// m, r_CM and I (about the center of mass) are the body moving with joint i, in its\n"
        "// output frame. The arm starts at rest at q_start and swings freely under gravity.\n"
        "//\n"
        "// Joint limits (SerialArm does not use them; q_min .. q_max below, 1e60: none given):\n",
        name, source);
    for (std::size_t i = 0; i < n; ++i) {
        const JointLimits& l = robot.joints[i].limits;
        out += fmt::format("//   {}: angle {} .. {}, speed {}, torque {}\n", joint_only[i],
                           l.q_min ? lbr_number(*l.q_min) : "none", l.q_max ? lbr_number(*l.q_max) : "none",
                           limit_text(l.speed, "rad/s"), limit_text(l.effort, "N.m"));
    }
    std::vector<std::string> massless;
    for (std::size_t i = 0; i < n; ++i)
        if (!(robot.joints[i].mass > 0)) massless.push_back(plain(robot.joints[i].name));
    if (!massless.empty()) {
        out += "//\n// The bodies of these joints have mass 0 (the source gives none); set m, r_CM and I\n"
               "// before simulating, since a massless arm is structurally singular:\n//  ";
        for (std::size_t k = 0; k < massless.size(); ++k)
            out += fmt::format(" {}{}", massless[k], k + 1 < massless.size() ? "," : "\n");
    }
    out += "//\n";
    out += "//   lbrm run THIS_FILE.lbr --stop-time 2\n";
    out += fmt::format("model {} \"imported from {}\"\n", name, source);
    out += fmt::format("  parameter Integer n = {} \"number of joints\";\n", n);
    out += fmt::format("  parameter Lbrm.Units.Length r_base[3] = {} \"frame_a to joint 1's input "
                       "marker, in frame_a\";\n",
                       lbr_vector(robot.r_base));
    out += fmt::format("  parameter Real R_base[3, 3] = {} \"axes of joint 1's input marker "
                       "(columns) in frame_a\";\n",
                       rotation(robot.R_base));
    out += array_parameter("Lbrm.Units.Length r[n, 3]", r, to_next,
                           "joint i's output frame to the next input marker");
    out += array_parameter("Real R[n, 3, 3]", R, to_next,
                           "axes of the next input marker (columns) in joint i's output frame");
    out += array_parameter("Lbrm.Units.Mass m[n]", m, joint_only, "mass moving with joint i");
    out += array_parameter("Lbrm.Units.Length r_CM[n, 3]", r_cm, joint_only,
                           "its center of mass in joint i's output frame");
    out += array_parameter("Lbrm.Units.Inertia I[n, 3, 3]", I, joint_only,
                           "its inertia about the center of mass, in joint i's output frame");
    out += array_parameter("Lbrm.Units.Angle q_min[n]", q_min, joint_only,
                           "lower angle limits (not used by SerialArm)");
    out += array_parameter("Lbrm.Units.Angle q_max[n]", q_max, joint_only,
                           "upper angle limits (not used by SerialArm)");
    out += array_parameter("Lbrm.Units.AngularVelocity qd_max[n]", qd_max, joint_only,
                           "speed limits (not used by SerialArm)");
    out += array_parameter("Lbrm.Units.Torque tau_max[n]", tau_max, joint_only,
                           "torque limits (not used by SerialArm)");
    out += array_parameter("Lbrm.Units.Angle q_start[n]", zeros, joint_only,
                           "joint angles at the start");
    out += "  inner Lbrm.Mechanics.World world(n = {0, 0, -1}) \"gravity along -z, as in URDF\";\n";
    out += "  Lbrm.Robots.Arms.SerialArm arm(n = n, r_base = r_base, R_base = R_base, r = r, "
           "R = R, m = m,\n"
           "    r_CM = r_CM, I = I, q_start = q_start, fixStart = true, useAxisFlange = false);\n";
    out += "equation\n";
    out += "  connect(world.frame_b, arm.frame_a);\n";
    out += fmt::format("end {};\n", name);
    return out;
}

}  // namespace lbrm::robot
