// `lbrm import FILE.urdf`: read a URDF robot (the chain from a base link to a tip link) and
// write it as an lbr model around Lbrm.Robots.Arms.SerialArm (runtime/robot/urdf_import,
// lbr_writer).
#include "lang/syntax/diagnostics.hpp"
#include "runtime/cli/atomic_file.hpp"
#include "runtime/cli/cli.hpp"
#include "runtime/cli/commands.hpp"
#include "runtime/cli/exit_codes.hpp"
#include "runtime/robot/lbr_writer.hpp"
#include "runtime/robot/urdf_import.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>

namespace lbrm::cli {

namespace {

void report(CommandContext& ctx, syntax::Severity severity, const std::string& code,
            const std::string& message, const std::string& note = "") {
    syntax::SourceManager no_sources;
    syntax::Diagnostic d;
    d.severity = severity;
    d.code = code;
    d.message = message;
    if (!note.empty()) d.notes.push_back({{}, note});
    syntax::Diagnostics::render_one(ctx.err, no_sources, d);
}

int run_import(const ParsedOptions& options, CommandContext& ctx) {
    const std::string& path = options.positional.front();
    robot::ImportOptions opts;
    opts.base = options.value("base").value_or("");
    opts.tip = options.value("tip").value_or("");
    std::optional<std::string> out_path = options.value("output");

    robot::ImportResult imported = robot::read_urdf(path, opts);
    if (!imported.robot) {
        const bool choose_tip = imported.code == robot::urdf_chain_code && opts.tip.empty() &&
                                imported.error.find("branches") != std::string::npos;
        report(ctx, syntax::Severity::Error, imported.code, imported.error,
               choose_tip ? "name the tip with `--tip LINK`" : "");
        return exit_model;
    }
    for (const std::string& w : imported.warnings)
        report(ctx, syntax::Severity::Warning, robot::urdf_massless_code, w);

    robot::LbrModelOptions lbr;
    if (std::optional<std::string> name = options.value("name")) {
        if (robot::model_identifier(*name) != *name)
            return usage_error(ctx, "L031",
                               fmt::format("`--name {}` is not a model name (letters, digits and "
                                           "`_`, not starting with a digit)",
                                           *name),
                               "", "import");
        lbr.model_name = *name;
    } else if (out_path && *out_path != "-") {
        lbr.model_name = std::filesystem::path(*out_path).stem().string();
    } else {
        lbr.model_name = imported.robot->name;
    }
    lbr.source = std::filesystem::path(path).filename().string();
    std::string error;
    std::optional<std::string> text = robot::write_lbr_model(*imported.robot, lbr, error);
    if (!text) {
        report(ctx, syntax::Severity::Error, robot::lbr_unsupported_code,
               fmt::format("{}: {}", path, error));
        return exit_model;
    }
    if (!out_path || *out_path == "-") {
        ctx.out << *text;
        return exit_ok;
    }
    std::string failure =
        write_file_atomically(*out_path, [&](std::ostream& out) { out << *text; });
    if (!failure.empty()) {
        report(ctx, syntax::Severity::Error, "L040", failure);
        return exit_io;
    }
    return exit_ok;
}

}  // namespace

Command import_command() {
    Command c;
    c.name = "import";
    c.summary = "read a URDF robot and write it as an lbr model (Lbrm.Robots.Arms.SerialArm)";
    c.usage = "lbrm import FILE.urdf [-o OUT.lbr] [--name MODEL] [--base LINK] [--tip LINK]";
    c.description =
        "Reads the serial chain of FILE.urdf from the base link (default: the root link) to\n"
        "the tip link (default: the only leaf below the base; when the tree branches, as at a\n"
        "gripper's fingers, name the tip) and writes an lbr model: the description table of\n"
        "Lbrm.Robots.Arms.SerialArm as parameter arrays, one joint a line, and the arm mounted\n"
        "on the World (gravity along -z), starting at rest at q_start and swinging freely.\n"
        "Revolute and continuous joints become the arm's joints (each turning about the z axis\n"
        "of its input marker, a frame turned onto the URDF axis); fixed joints merge the links\n"
        "they carry into the body before them (masses, centers of mass, inertias). Joint limits\n"
        "are kept as the arrays q_min, q_max, qd_max, tau_max and as comments. Floating and\n"
        "planar joints, and prismatic joints (SerialArm has revolute joints only), are errors.\n"
        "The model goes to stdout, or to OUT.lbr (written atomically); its name is MODEL, else\n"
        "OUT's file name, else the URDF robot's name.\n"
        "Exit code 0 when written, 64 bad options, 65 a URDF that cannot be imported, 74 OUT\n"
        "not writable.";
    c.options = {
        {"output", 'o', "OUT.lbr", false, "write the model to OUT.lbr (default: stdout; `-`: stdout)"},
        {"name", 0, "MODEL", false, "the model's name (default: OUT's file name or the robot's)"},
        {"base", 0, "LINK", false, "the link the arm is mounted by (default: the root link)"},
        {"tip", 0, "LINK", false, "the link of the flange (default: the only leaf)"},
        {"help", 'h', "", false, "show this help"},
    };
    c.min_positional = 1;
    c.max_positional = 1;
    c.run = run_import;
    return c;
}

}  // namespace lbrm::cli
