#include "runtime/robot/model_robot.hpp"

#include "runtime/robot/class_query.hpp"

#include <fmt/format.h>

#include <cmath>

#include <functional>

namespace lbrm::robot {

namespace {

/// Element (i, j, k) of a value of shape `dims` as a double (row-major).
double at(const expr::Value& v, std::int64_t flat) { return v.as_real(flat); }

bool has_shape(const expr::Value& v, std::vector<std::int64_t> dims) {
    return v.is_numeric() && v.dims == dims;
}

}  // namespace

std::vector<std::string> find_arms(library::Library& lib, syntax::Diagnostics& diags,
                                   const std::string& class_name) {
    sema::ClassTree tree(lib, diags);
    sema::ClassNode* root = tree.resolve_qualified(class_name);
    std::vector<std::string> arms;
    if (!root || !tree.elaborate(root)) return arms;
    if (extends_class(root, serial_arm_class)) return {""};
    std::function<void(sema::ClassNode*, const std::string&, int)> walk =
        [&](sema::ClassNode* cls, const std::string& prefix, int depth) {
            if (depth > 4) return;
            for (const sema::ElementEntry& e : cls->elements) {
                if (e.is_class || !e.element || e.element->kind != ast::ElementKind::Component)
                    continue;
                sema::ClassNode* type =
                    tree.lookup_class(e.scope ? e.scope : cls, e.element->type, false);
                if (!type || !tree.elaborate(type) ||
                    (type->restriction != ast::Restriction::Model &&
                     type->restriction != ast::Restriction::Block &&
                     type->restriction != ast::Restriction::Class))
                    continue;
                std::string path = prefix + e.name;
                if (extends_class(type, serial_arm_class)) {
                    if (e.element->dims.empty() && e.element->type_dims.empty())
                        arms.push_back(path);
                    continue;
                }
                walk(type, path + ".", depth + 1);
            }
        };
    walk(root, "", 0);
    return arms;
}

std::optional<RobotDescription> describe_arm(library::Library& lib, syntax::Diagnostics& diags,
                                             const std::string& class_name,
                                             const std::string& path, std::string& error) {
    std::string prefix = path.empty() ? "" : path + ".";
    std::vector<std::optional<expr::Value>> v =
        parameter_values(lib, class_name, prefix,
                  {"n", "jointType", "r_base", "R_base", "r", "R", "m", "r_CM", "I"}, diags);
    for (std::size_t i = 0; i < v.size(); ++i)
        if (!v[i]) {
            error = fmt::format("the parameters of arm `{}` of `{}` have no values",
                                path.empty() ? class_name : path, class_name);
            return std::nullopt;
        }
    std::int64_t n = v[0]->as_integer();
    if (n < 1 || !has_shape(*v[2], {3}) || !has_shape(*v[3], {3, 3}) ||
        !has_shape(*v[4], {n, 3}) || !has_shape(*v[5], {n, 3, 3}) || !has_shape(*v[6], {n}) ||
        !has_shape(*v[7], {n, 3}) || !has_shape(*v[8], {n, 3, 3}) ||
        v[1]->element_count() != n) {
        error = fmt::format("arm `{}` of `{}`: the description table's sizes do not fit n = {}",
                            path, class_name, n);
        return std::nullopt;
    }
    RobotDescription robot;
    robot.name = class_name;
    for (int a = 0; a < 3; ++a) {
        robot.r_base[a] = at(*v[2], a);
        for (int b = 0; b < 3; ++b) robot.R_base(a, b) = at(*v[3], 3 * a + b);
    }
    // limits of a DrivenArm, if it is one (a SerialArm alone has none: those stay empty)
    syntax::Diagnostics quiet(lib.sources());
    std::vector<std::optional<expr::Value>> limits =
        parameter_values(lib, class_name, prefix, {"phi_max", "w_max", "tau_max"}, quiet);
    // else the arrays an imported model keeps beside its arm (lbr_writer.hpp): q_min, q_max,
    // qd_max, tau_max, with 1e60 for a limit not given
    std::vector<std::optional<expr::Value>> beside;
    if (!limits[0] && !path.empty()) {
        std::size_t dot = path.rfind('.');
        std::string outer = dot == std::string::npos ? "" : path.substr(0, dot + 1);
        beside = parameter_values(lib, class_name, outer, {"q_min", "q_max", "qd_max", "tau_max"}, quiet);
    }
    auto beside_limit = [&](std::size_t k, std::int64_t i) -> std::optional<double> {
        if (k >= beside.size() || !beside[k] || !has_shape(*beside[k], {n})) return std::nullopt;
        double x = beside[k]->as_real(i);
        if (!std::isfinite(x) || std::abs(x) >= 1e60) return std::nullopt;
        return x;
    };
    for (std::int64_t i = 0; i < n; ++i) {
        Joint j;
        j.name = fmt::format("{}joint[{}]", prefix, i + 1);
        // JointType: 1 Revolute, 2 Prismatic (the enumeration's order)
        j.type = v[1]->as_integer(i) == 2 ? JointType::Prismatic : JointType::Revolute;
        for (int a = 0; a < 3; ++a) {
            j.r[a] = at(*v[4], 3 * i + a);
            j.r_cm[a] = at(*v[7], 3 * i + a);
            for (int b = 0; b < 3; ++b) {
                j.R(a, b) = at(*v[5], 9 * i + 3 * a + b);
                j.inertia(a, b) = at(*v[8], 9 * i + 3 * a + b);
            }
        }
        j.mass = at(*v[6], i);
        auto limit = [&](std::size_t k) -> std::optional<double> {
            if (!limits[k] || !has_shape(*limits[k], {n})) return std::nullopt;
            return limits[k]->as_real(i);
        };
        if (auto phi = limit(0)) {
            j.limits.q_min = -*phi;
            j.limits.q_max = *phi;
        }
        j.limits.speed = limit(1);
        j.limits.effort = limit(2);
        if (!limits[0]) {
            j.limits.q_min = beside_limit(0, i);
            j.limits.q_max = beside_limit(1, i);
            j.limits.speed = beside_limit(2, i);
            j.limits.effort = beside_limit(3, i);
        }
        robot.joints.push_back(std::move(j));
    }
    if (std::string problem = check(robot); !problem.empty()) {
        error = fmt::format("arm `{}` of `{}`: {}", path, class_name, problem);
        return std::nullopt;
    }
    return robot;
}

}  // namespace lbrm::robot
