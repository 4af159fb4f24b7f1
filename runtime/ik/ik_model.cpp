#include "runtime/ik/ik_model.hpp"

#include "runtime/robot/lbr_literals.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <numbers>

namespace lbrm::ik {

namespace {

using robot::lbr_matrix;
using robot::lbr_number;
using robot::lbr_vector;

/// Joints without limits get none: the stops sit far outside anything the chain reaches.
constexpr double kNoLimit = 1e3;

}  // namespace

const char* method_name(IkMethod method) {
    switch (method) {
    case IkMethod::Lagrange: return "lagrange";
    case IkMethod::Passive: return "passive";
    case IkMethod::PassiveBodies: return "passive-bodies";
    }
    return "?";
}

std::optional<IkMethod> parse_method(const std::string& name) {
    if (name == "lagrange") return IkMethod::Lagrange;
    if (name == "passive") return IkMethod::Passive;
    if (name == "passive-bodies") return IkMethod::PassiveBodies;
    return std::nullopt;
}

const char* method_class(IkMethod method) {
    switch (method) {
    case IkMethod::Lagrange: return "Lbrm.IK.LagrangeFromSeed";
    case IkMethod::Passive: return "Lbrm.IK.PassiveChain";
    case IkMethod::PassiveBodies: return "Lbrm.IK.PassiveBodyChain";
    }
    return "?";
}

double lower_limit(const robot::Joint& joint) {
    return joint.limits.q_min.value_or(-std::numbers::pi);
}

double upper_limit(const robot::Joint& joint) {
    return joint.limits.q_max.value_or(std::numbers::pi);
}

std::string ik_model_text(const robot::RobotDescription& robot, IkMethod method,
                          const std::string& name, const std::vector<std::string>& modifications) {
    std::vector<std::string> r, R, q_min, q_max, mass, r_cm, inertia;
    for (const robot::Joint& j : robot.joints) {
        r.push_back(lbr_vector(j.r));
        R.push_back(lbr_matrix(j.R));
        mass.push_back(lbr_number(j.mass));
        r_cm.push_back(lbr_vector(j.r_cm));
        inertia.push_back(lbr_matrix(j.inertia));
        q_min.push_back(lbr_number(j.limits.q_min.value_or(-kNoLimit)));
        q_max.push_back(lbr_number(j.limits.q_max.value_or(kNoLimit)));
    }
    std::string text = fmt::format("model {} \"the {} IK of {}\"\n", name, method_name(method),
                                   robot.name);
    text += fmt::format("  extends {}(\n    n = {},\n    r_base = {},\n    R_base = {},\n",
                        method_class(method), robot.dof(), lbr_vector(robot.r_base), lbr_matrix(robot.R_base));
    text += fmt::format("    r = {{{}}},\n    R = {{{}}},\n", fmt::join(r, ", "), fmt::join(R, ", "));
    text += fmt::format("    q_min = {{{}}},\n    q_max = {{{}}}", fmt::join(q_min, ", "),
                        fmt::join(q_max, ", "));
    if (method != IkMethod::Passive)  // the chain of bodies, and Lagrange's dynamic criteria
        text += fmt::format(",\n    m = {{{}}},\n    r_CM = {{{}}},\n    I = {{{}}}", fmt::join(mass, ", "),
                            fmt::join(r_cm, ", "), fmt::join(inertia, ", "));
    for (const std::string& m : modifications) text += fmt::format(",\n    {}", m);
    text += fmt::format(");\nend {};\n", name);
    return text;
}

}  // namespace lbrm::ik
