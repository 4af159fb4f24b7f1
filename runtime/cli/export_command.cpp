// `lbrm export FILE --format F`: every description of a robot model from the one instantiated
// model: the seed's IK table (JSON, CSV), and the robot for other tools.
#include "runtime/cli/atomic_file.hpp"
#include "runtime/cli/cli.hpp"
#include "runtime/cli/commands.hpp"
#include "runtime/cli/exit_codes.hpp"
#include "runtime/cli/robot_input.hpp"
#include "runtime/robot/ik_table.hpp"

#include <fmt/format.h>

#include <functional>
#include <ostream>

namespace lbrm::cli {

namespace {

struct Format {
    const char* name;
    const char* what;
    std::function<std::string(const ModelRobot&)> write;
};

const std::vector<Format>& formats() {
    static const std::vector<Format> all = {
        {"ik-json", "the IK description table as JSON",
         [](const ModelRobot& m) { return robot::write_ik_json(m.robot, m.arm); }},
        {"ik-csv", "the IK description table as CSV, a row per joint",
         [](const ModelRobot& m) { return robot::write_ik_csv(m.robot); }},
    };
    return all;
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
    ModelSession session(options, ctx);
    std::optional<ModelRobot> mr = load_robot(session, options.value("arm"));
    if (!mr) return session.finish(false);
    std::string text = format->write(*mr);
    if (std::optional<std::string> out = options.value("output")) {
        std::string failure =
            write_file_atomically(*out, [&](std::ostream& os) { os << text; });
        if (!failure.empty()) {
            session.diagnostics().error("L040", {}, failure);
            return session.finish_with(exit_io);
        }
    } else {
        ctx.out << text;
    }
    return session.finish(true);
}

}  // namespace

Command export_command() {
    Command c;
    c.name = "export";
    c.summary = "write a robot model's description for other tools (IK table, ...)";
    c.usage = "lbrm export FILE --format FORMAT [-o OUT] [--arm PATH] [--class NAME] [--lib DIR]...";
    std::string list;
    for (const Format& f : formats()) list += fmt::format("  {:<9} {}\n", f.name, f.what);
    c.description =
        "Reads the robot of FILE (its Lbrm.Robots.Arms.SerialArm, with the model's parameter\n"
        "values and every modification applied) and writes it in FORMAT, to OUT (written\n"
        "atomically) or to stdout:\n" +
        list +
        "The IK table holds the seed's columns: joint type, the distance vector and rotation\n"
        "matrix from each joint's output frame to the next input marker, the mass properties,\n"
        "and the joint limits a DrivenArm has (phi_max, w_max, tau_max).";
    c.options = model_options();
    auto help_at = c.options.end() - 1;
    std::vector<OptionSpec> own = {
        {"format", 'f', "FORMAT", false, "what to write (see above)"},
        {"output", 'o', "OUT", false, "the file to write (default: stdout)"},
        arm_option(),
    };
    c.options.insert(help_at, own.begin(), own.end());
    c.min_positional = 1;
    c.max_positional = 1;
    c.run = run_export;
    return c;
}

}  // namespace lbrm::cli
