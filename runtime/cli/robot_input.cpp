#include "runtime/cli/robot_input.hpp"

#include "runtime/robot/model_robot.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>

namespace lbrm::cli {

OptionSpec arm_option() {
    return {"arm", 0, "PATH", false,
            "the arm (a SerialArm component) when the model has several: `robot.arm`"};
}

std::optional<ModelRobot> load_robot(ModelSession& session, const std::optional<std::string>& arm) {
    syntax::Diagnostics& diags = session.diagnostics();
    std::optional<std::string> cls = session.load();
    if (!cls) return std::nullopt;
    std::vector<std::string> arms = robot::find_arms(session.library(), diags, *cls);
    if (diags.has_errors()) return std::nullopt;
    auto listed = [&]() {
        std::string text;
        for (const std::string& a : arms) text += (text.empty() ? "`" : ", `") + a + "`";
        return text;
    };
    std::string path;
    if (arm) {
        if (std::find(arms.begin(), arms.end(), *arm) == arms.end()) {
            diags.error("L080", {}, fmt::format("`{}` has no arm `{}`", *cls, *arm));
            if (!arms.empty()) diags.note({}, "its arms: " + listed());
            return std::nullopt;
        }
        path = *arm;
    } else if (arms.empty()) {
        diags.error("L080", {},
                    fmt::format("`{}` has no arm: no component extends {} (nor does the class)",
                                *cls, robot::serial_arm_class));
        return std::nullopt;
    } else if (arms.size() > 1) {
        diags.error("L080", {}, fmt::format("`{}` has {} arms", *cls, arms.size()));
        diags.note({}, "choose one with `--arm PATH`: " + listed());
        return std::nullopt;
    } else {
        path = arms[0];
    }
    std::string error;
    std::optional<robot::RobotDescription> robot =
        robot::describe_arm(session.library(), diags, *cls, path, error);
    if (!robot) {
        if (!error.empty()) diags.error("L081", {}, error);
        return std::nullopt;
    }
    return ModelRobot{std::move(*robot), path};
}

std::optional<Eigen::VectorXd> parse_joint_vector(const std::string& text, std::size_t n,
                                                  std::string& error) {
    std::vector<double> values;
    std::size_t pos = 0;
    while (pos <= text.size()) {
        std::size_t comma = text.find(',', pos);
        std::string item = text.substr(pos, comma == std::string::npos ? comma : comma - pos);
        char* end = nullptr;
        double v = std::strtod(item.c_str(), &end);
        while (end && (*end == ' ' || *end == '\t')) ++end;
        if (item.find_first_not_of(" \t") == std::string::npos || !end || *end != '\0' ||
            !std::isfinite(v)) {
            error = fmt::format("`{}` is not a number (joint values are written `q1,q2,...`)",
                                item);
            return std::nullopt;
        }
        values.push_back(v);
        if (comma == std::string::npos) break;
        pos = comma + 1;
    }
    if (values.size() != n) {
        error = fmt::format("{} joint values given, the arm has {} joints", values.size(), n);
        return std::nullopt;
    }
    return Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(n));
}

}  // namespace lbrm::cli
