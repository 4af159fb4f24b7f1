// `lbrm export FILE --format F`: every description of a robot model from the one instantiated
// model: the seed's IK table (JSON, CSV), URDF, and the robot's shapes for viewers (glTF 2.0,
// VRML97), posed at --q and, with a result file, animated along the run.
#include "runtime/cli/atomic_file.hpp"
#include "runtime/cli/cli.hpp"
#include "runtime/cli/commands.hpp"
#include "runtime/cli/exit_codes.hpp"
#include "runtime/cli/robot_input.hpp"
#include "runtime/results/result_reader.hpp"
#include "runtime/robot/gltf_export.hpp"
#include "runtime/robot/ik_table.hpp"
#include "runtime/robot/urdf_export.hpp"
#include "runtime/robot/vrml_export.hpp"

#include <fmt/format.h>

#include <functional>
#include <ostream>

namespace lbrm::cli {

namespace {

/// What a format is written from: the robot, its pose and, for the viewers, a motion.
struct Scene {
    const ModelRobot& model;
    Eigen::VectorXd q;
    std::optional<robot::Motion> motion;
};

struct Format {
    const char* name;
    const char* what;
    bool binary;  ///< not for a terminal: needs -o
    std::function<std::optional<std::string>(const Scene&, std::string& error)> write;
};

const std::vector<Format>& formats() {
    static const std::vector<Format> all = {
        {"ik-json", "the IK description table as JSON", false,
         [](const Scene& s, std::string&) {
             return robot::write_ik_json(s.model.robot, s.model.arm);
         }},
        {"ik-csv", "the IK description table as CSV, a row per joint", false,
         [](const Scene& s, std::string&) { return robot::write_ik_csv(s.model.robot); }},
        {"urdf", "URDF: links with inertials and shapes, joints with axes and limits", false,
         [](const Scene& s, std::string&) { return robot::write_urdf(s.model.robot); }},
        {"gltf", "glTF 2.0 (.gltf, one file): the shapes in their frames, animated by --result",
         false,
         [](const Scene& s, std::string& e) {
             return robot::write_gltf(s.model.robot, s.q, s.motion, e);
         }},
        {"glb", "binary glTF 2.0 (.glb), the same scene", true,
         [](const Scene& s, std::string& e) {
             return robot::write_glb(s.model.robot, s.q, s.motion, e);
         }},
        {"vrml", "VRML97 (.wrl): the shapes, animated by --result with interpolators", false,
         [](const Scene& s, std::string& e) {
             return robot::write_vrml(s.model.robot, s.q, s.motion, e);
         }},
    };
    return all;
}

/// The joint angles of arm `arm` over a run, from a result file of `lbrm run`: the variables
/// `<arm>.q[i]` (SerialArm's joint angles) or else `<arm>.joint[i].phi`.
std::optional<robot::Motion> read_motion(const std::string& path, const ModelRobot& m,
                                         std::string& error) {
    std::optional<results::ResultData> data = results::read_results(path, error);
    if (!data) return std::nullopt;
    std::string prefix = m.arm.empty() ? "" : m.arm + ".";
    std::vector<std::vector<double>> columns;
    for (std::size_t i = 1; i <= m.robot.dof(); ++i) {
        std::optional<std::vector<double>> s = data->series(fmt::format("{}q[{}]", prefix, i));
        if (!s) s = data->series(fmt::format("{}joint[{}].phi", prefix, i));
        if (!s) {
            error = fmt::format("`{}` has no joint angle `{}q[{}]` (nor `{}joint[{}].phi`): is it a "
                                "result of this model? (`--output-variable` may have left it out)",
                                path, prefix, i, prefix, i);
            return std::nullopt;
        }
        columns.push_back(std::move(*s));
    }
    robot::Motion motion;
    motion.times = data->times;
    for (std::size_t r = 0; r < data->times.size(); ++r) {
        Eigen::VectorXd q(static_cast<Eigen::Index>(columns.size()));
        for (std::size_t j = 0; j < columns.size(); ++j) q[static_cast<Eigen::Index>(j)] = columns[j][r];
        motion.q.push_back(std::move(q));
    }
    return motion;
}

int run_export(const ParsedOptions& options, CommandContext& ctx) {
    std::string name = options.value("format").value_or("");
    const Format* format = nullptr;
    std::vector<std::string> names;
    for (const Format& f : formats()) {
        names.emplace_back(f.name);
        if (name == f.name) format = &f;
    }
    if (!format) {
        std::string hint = fmt::format("the formats: {}", fmt::join(names, ", "));
        if (auto near = closest_match(name, names))
            hint = fmt::format("did you mean `{}`? ({})", *near, hint);
        return usage_error(ctx, "L082",
                           name.empty() ? std::string("`--format` is needed")
                                        : fmt::format("unknown format `{}`", name),
                           hint, "export");
    }
    std::optional<std::string> out = options.value("output");
    if (format->binary && !out)
        return usage_error(ctx, "L031", fmt::format("`{}` is binary: give the file with -o", name),
                           "", "export");
    ModelSession session(options, ctx);
    syntax::Diagnostics& diags = session.diagnostics();
    std::optional<ModelRobot> mr = load_robot(session, options.value("arm"));
    if (!mr) return session.finish(false);
    Scene scene{*mr, Eigen::VectorXd::Zero(static_cast<Eigen::Index>(mr->robot.dof())), {}};
    std::string problem;
    if (std::optional<std::string> q = options.value("q")) {
        std::optional<Eigen::VectorXd> parsed = parse_joint_vector(*q, mr->robot.dof(), problem);
        if (!parsed) {
            diags.error("L083", {}, "--q: " + problem);
            return session.finish_with(exit_usage);
        }
        scene.q = *parsed;
    }
    if (std::optional<std::string> result = options.value("result")) {
        scene.motion = read_motion(*result, *mr, problem);
        if (!scene.motion) {
            diags.error("L084", {}, problem);
            return session.finish(false);
        }
    }
    std::optional<std::string> text = format->write(scene, problem);
    if (!text) {
        diags.error("L081", {}, fmt::format("cannot write {}: {}", name, problem));
        return session.finish(false);
    }
    if (out) {
        std::string failure = write_file_atomically(*out, [&](std::ostream& os) { os << *text; });
        if (!failure.empty()) {
            diags.error("L040", {}, failure);
            return session.finish_with(exit_io);
        }
    } else {
        ctx.out << *text;
    }
    return session.finish(true);
}

}  // namespace

Command export_command() {
    Command c;
    c.name = "export";
    c.summary = "write a robot model for other tools: IK table, URDF, glTF, VRML97";
    c.usage =
        "lbrm export FILE --format FORMAT [-o OUT] [--q q1,...] [--result RES.mat|RES.csv]\n"
        "       [--arm PATH] [--class NAME] [--lib DIR]...";
    std::string list;
    for (const Format& f : formats()) list += fmt::format("  {:<8} {}\n", f.name, f.what);
    c.description =
        "Reads the robot of FILE (its Lbrm.Robots.Arms.SerialArm, with the model's parameter\n"
        "values and every modification applied) and writes it in FORMAT, to OUT (written\n"
        "atomically) or to stdout:\n" +
        list +
        "The IK table holds the seed's columns: joint type, the distance vector and rotation\n"
        "matrix from each joint's output frame to the next input marker, the mass properties,\n"
        "and the joint limits a DrivenArm has (phi_max, w_max, tau_max). glTF and VRML97 show\n"
        "the robot at --q (default: all joints at 0) and, with --result (a file of `lbrm run`\n"
        "holding the arm's joint angles `arm.q[i]`), move it along the run.";
    c.options = model_options();
    auto help_at = c.options.end() - 1;
    std::vector<OptionSpec> own = {
        {"format", 'f', "FORMAT", false, "what to write (see above)"},
        {"output", 'o', "OUT", false, "the file to write (default: stdout)"},
        {"q", 0, "q1,q2,...", false, "the pose of glTF and VRML (default: zeros)"},
        {"result", 0, "FILE", false, "animate glTF and VRML along this result file"},
        arm_option(),
    };
    c.options.insert(help_at, own.begin(), own.end());
    c.min_positional = 1;
    c.max_positional = 1;
    c.run = run_export;
    return c;
}

}  // namespace lbrm::cli
