#include "runtime/robot/ik_table.hpp"

#include <fmt/format.h>

namespace lbrm::robot {

namespace {

std::string number(double x) { return fmt::format("{:.17g}", x); }

std::string json_vector(const Eigen::Vector3d& v) {
    return fmt::format("[{}, {}, {}]", number(v[0]), number(v[1]), number(v[2]));
}

std::string json_matrix(const Eigen::Matrix3d& m) {
    return fmt::format("[{}, {}, {}]", json_vector(m.row(0).transpose()),
                       json_vector(m.row(1).transpose()), json_vector(m.row(2).transpose()));
}

std::string json_string(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        if (static_cast<unsigned char>(c) < 0x20) {
            out += fmt::format("\\u{:04x}", static_cast<unsigned char>(c));
            continue;
        }
        out += c;
    }
    return out + "\"";
}

const char* type_name(JointType t) { return t == JointType::Revolute ? "revolute" : "prismatic"; }

std::string csv_optional(const std::optional<double>& x) { return x ? number(*x) : ""; }

}  // namespace

std::string write_ik_json(const RobotDescription& robot, const std::string& arm) {
    std::string out = "{\n";
    out += fmt::format("  \"model\": {},\n  \"arm\": {},\n  \"n\": {},\n", json_string(robot.name),
                       json_string(arm), robot.dof());
    out += fmt::format("  \"base\": {{\"r\": {}, \"R\": {}}},\n  \"joints\": [\n",
                       json_vector(robot.r_base), json_matrix(robot.R_base));
    for (std::size_t i = 0; i < robot.dof(); ++i) {
        const Joint& j = robot.joints[i];
        std::string limits;
        auto add = [&](const char* key, const std::optional<double>& v) {
            if (!v) return;
            limits += fmt::format("{}\"{}\": {}", limits.empty() ? "" : ", ", key, number(*v));
        };
        add("q_min", j.limits.q_min);
        add("q_max", j.limits.q_max);
        add("speed", j.limits.speed);
        add("effort", j.limits.effort);
        out += fmt::format(
            "    {{\"name\": {}, \"type\": \"{}\", \"r\": {}, \"R\": {}, \"mass\": {}, "
            "\"r_cm\": {}, \"inertia\": {}, \"limits\": {{{}}}}}{}\n",
            json_string(j.name), type_name(j.type), json_vector(j.r), json_matrix(j.R),
            number(j.mass), json_vector(j.r_cm), json_matrix(j.inertia), limits,
            i + 1 < robot.dof() ? "," : "");
    }
    out += "  ]\n}\n";
    return out;
}

std::string write_ik_csv(const RobotDescription& robot) {
    std::string out = "joint,type,r_x,r_y,r_z";
    for (int a = 1; a <= 3; ++a)
        for (int b = 1; b <= 3; ++b) out += fmt::format(",R_{}{}", a, b);
    out += ",mass,r_cm_x,r_cm_y,r_cm_z";
    for (int a = 1; a <= 3; ++a)
        for (int b = 1; b <= 3; ++b) out += fmt::format(",I_{}{}", a, b);
    out += ",q_min,q_max,speed,effort\n";
    auto geometry = [](const Eigen::Vector3d& r, const Eigen::Matrix3d& R) {
        std::string s = fmt::format("{},{},{}", number(r[0]), number(r[1]), number(r[2]));
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) s += "," + number(R(a, b));
        return s;
    };
    out += "base,base," + geometry(robot.r_base, robot.R_base) + std::string(17, ',') + "\n";
    for (const Joint& j : robot.joints) {
        std::string name = j.name;
        if (name.find_first_of(",\"") != std::string::npos) name = "\"" + name + "\"";
        out += fmt::format("{},{},{},{},{},{},{}", name, type_name(j.type), geometry(j.r, j.R),
                           number(j.mass), number(j.r_cm[0]), number(j.r_cm[1]),
                           number(j.r_cm[2]));
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) out += "," + number(j.inertia(a, b));
        out += fmt::format(",{},{},{},{}\n", csv_optional(j.limits.q_min),
                           csv_optional(j.limits.q_max), csv_optional(j.limits.speed),
                           csv_optional(j.limits.effort));
    }
    return out;
}

}  // namespace lbrm::robot
