#include "runtime/robot/vrml_export.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace lbrm::robot {

namespace {

std::string num(double x) { return fmt::format("{:.17g}", x); }

std::string vec(const Eigen::Vector3d& v) {
    return fmt::format("{} {} {}", num(v.x()), num(v.y()), num(v.z()));
}

/// Axis and angle; a rotation by 0 gets the axis 0 0 1.
std::string axis_angle(const Eigen::Matrix3d& R) {
    Eigen::AngleAxisd aa(R);
    if (aa.angle() == 0) return "0 0 1 0";
    return fmt::format("{} {}", vec(aa.axis()), num(aa.angle()));
}

/// A VRML string: `"` and `\` escaped, control characters dropped.
std::string quoted(const std::string& s) {
    std::string out = "\"";
    for (unsigned char c : s) {
        if (c < 0x20) continue;
        if (c == '"' || c == '\\') out += '\\';
        out += static_cast<char>(c);
    }
    return out + '"';
}

struct Writer {
    std::string out;
    int depth = 0;

    void line(const std::string& text) {
        out.append(static_cast<std::size_t>(2 * depth), ' ');
        out += text;
        out += '\n';
    }
    void open(const std::string& text) {
        line(text);
        ++depth;
    }
    void close(const std::string& text) {
        --depth;
        line(text);
    }
};

void write_shape(Writer& w, const Shape& s) {
    Eigen::Matrix3d R = s.transform.linear();
    if (s.kind == ShapeKind::Cylinder)  // VRML's Cylinder is along y: turn y onto z first
        R = R * Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX()).matrix();
    w.open(fmt::format("DEF {} Transform {{", s.name));
    w.line("translation " + vec(s.transform.translation()));
    w.line("rotation " + axis_angle(R));
    w.open("children Shape {");
    w.line(fmt::format("appearance Appearance {{ material Material {{ diffuseColor {} }} }}",
                       vec(s.color)));
    switch (s.kind) {
    case ShapeKind::Cylinder:
        w.line(fmt::format("geometry Cylinder {{ radius {} height {} }}", num(s.size.x()),
                           num(s.size.z())));
        break;
    case ShapeKind::Box: w.line(fmt::format("geometry Box {{ size {} }}", vec(s.size))); break;
    case ShapeKind::Sphere:
        w.line(fmt::format("geometry Sphere {{ radius {} }}", num(s.size.x())));
        break;
    }
    w.close("}");
    w.close("}");
}

void open_transform(Writer& w, const std::string& def, const Eigen::Isometry3d& T) {
    w.open(fmt::format("DEF {} Transform {{", def));
    w.line("translation " + vec(T.translation()));
    w.line("rotation " + axis_angle(T.linear()));
    w.open("children [");
}

void close_transform(Writer& w) {
    w.close("]");
    w.close("}");
}

}  // namespace

std::optional<std::string> write_vrml(const RobotDescription& robot, const Eigen::VectorXd& q,
                                      const std::optional<Motion>& motion, std::string& error) {
    if (std::string p = check_scene(robot, q, motion); !p.empty()) {
        error = p;
        return std::nullopt;
    }
    const std::size_t n = robot.dof();
    const std::vector<Shape> shapes = robot_shapes(robot);
    Writer w;
    w.line("#VRML V2.0 utf8");
    w.line("# written by lbrm: the robot's chain of frames, see runtime/robot/vrml_export.hpp");
    w.open("WorldInfo {");
    w.line("title " + quoted(robot.name.empty() ? "robot" : robot.name));
    std::string info = "info [";
    for (std::size_t i = 0; i < n; ++i)
        info += fmt::format("{}{}", i ? " " : "",
                            quoted(fmt::format("joint{}: {}", i + 1, robot.joints[i].name)));
    w.line(info + "]");
    w.close("}");
    w.line("NavigationInfo { type [\"EXAMINE\", \"ANY\"] }");
    // in front of the arm (the robot's -y, VRML's +z after the turn below), framing its reach
    const double L = reach(robot);
    w.line(fmt::format("Viewpoint {{ position 0 {} {} description \"front\" }}", num(L / 2),
                       num(2.5 * L)));

    w.open("Transform {");
    w.line("rotation 1 0 0 " + num(-std::numbers::pi / 2));
    w.open("children [");
    open_transform(w, "frame_a", Eigen::Isometry3d::Identity());
    auto shapes_of = [&](int frame) {
        for (const Shape& s : shapes)
            if (s.frame == frame) write_shape(w, s);
    };
    shapes_of(-1);
    open_transform(w, "base", base_transform(robot));
    for (std::size_t i = 0; i < n; ++i) {
        const Joint& j = robot.joints[i];
        open_transform(w, fmt::format("joint{}", i + 1),
                       joint_motion(j, q[static_cast<Eigen::Index>(i)]));
        shapes_of(static_cast<int>(i));
        open_transform(w, fmt::format("joint{}_link", i + 1), link_transform(j));
    }
    shapes_of(static_cast<int>(n));  // the flange's
    for (std::size_t i = 0; i < n; ++i) {
        close_transform(w);  // joint i's link
        close_transform(w);  // joint i
    }
    close_transform(w);  // base
    close_transform(w);  // frame_a
    w.close("]");
    w.close("}");

    if (motion) {
        const double t0 = motion->times.front(), duration = motion->times.back() - t0;
        w.line(fmt::format("DEF clock TimeSensor {{ cycleInterval {} loop TRUE }}", num(duration)));
        std::string keys;
        for (std::size_t k = 0; k < motion->times.size(); ++k)
            keys += (k ? ", " : "") + num((motion->times[k] - t0) / duration);
        for (std::size_t i = 0; i < n; ++i) {
            const bool revolute = robot.joints[i].type == JointType::Revolute;
            w.open(fmt::format("DEF joint{}_path {} {{", i + 1,
                               revolute ? "OrientationInterpolator" : "PositionInterpolator"));
            w.line("key [" + keys + "]");
            std::string values;
            for (std::size_t k = 0; k < motion->q.size(); ++k) {
                double qi = motion->q[k][static_cast<Eigen::Index>(i)];
                values += (k ? ", " : "") + (revolute ? "0 0 1 " + num(qi) : "0 0 " + num(qi));
            }
            w.line("keyValue [" + values + "]");
            w.close("}");
        }
        for (std::size_t i = 0; i < n; ++i) {
            const bool revolute = robot.joints[i].type == JointType::Revolute;
            w.line(fmt::format("ROUTE clock.fraction_changed TO joint{}_path.set_fraction", i + 1));
            w.line(fmt::format("ROUTE joint{0}_path.value_changed TO joint{0}.{1}", i + 1,
                               revolute ? "set_rotation" : "set_translation"));
        }
    }
    return std::move(w.out);
}

bool save_vrml(const std::string& path, const RobotDescription& robot, const Eigen::VectorXd& q,
               const std::optional<Motion>& motion, std::string& error) {
    std::optional<std::string> text = write_vrml(robot, q, motion, error);
    if (!text) {
        error = fmt::format("`{}`: {}", path, error);
        return false;
    }
    return write_scene_file(path, *text, error);
}

}  // namespace lbrm::robot
