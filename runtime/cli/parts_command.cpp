// `lbrm parts [--kind K]`: the construction kit's catalog with the properties that matter when
// choosing parts: mass, length, family and shape of links, limits and torque of drive units.
#include "runtime/cli/cli.hpp"
#include "runtime/cli/commands.hpp"
#include "runtime/cli/exit_codes.hpp"
#include "runtime/cli/model_input.hpp"
#include "runtime/robot/kit_catalog.hpp"

#include <fmt/format.h>

#include <ostream>

namespace lbrm::cli {

namespace {

int run_parts(const ParsedOptions& options, CommandContext& ctx) {
    std::optional<robot::PartKind> kind;
    if (std::optional<std::string> k = options.value("kind")) {
        kind = robot::kind_by_name(*k);
        if (!kind) {
            std::vector<std::string> kinds = {"drive", "link", "bracket", "flange", "wrist"};
            std::string hint = fmt::format("the kinds: {}", fmt::join(kinds, ", "));
            if (auto near = closest_match(*k, kinds)) hint = fmt::format("did you mean `{}`?", *near);
            return usage_error(ctx, "L090", fmt::format("unknown kind of part `{}`", *k), hint,
                               "parts");
        }
    }
    syntax::SourceManager sources;
    syntax::Diagnostics diags(sources);
    library::Library lib(sources, diags);
    ModelInput input;
    input.lib_dirs = options.values("lib");
    input.lbrm_path = ctx.lbrm_path;
    setup_library_path(lib, diags, input);
    std::string package = options.value("package").value_or(robot::kit_package);
    std::vector<robot::KitPart> parts = robot::read_catalog(lib, diags, package);
    if (parts.empty() && !diags.has_errors())
        diags.error("L090", {}, fmt::format("`{}` holds no kit parts", package));
    if (diags.has_errors()) {
        diags.render(ctx.err);
        return exit_model;
    }
    ctx.out << fmt::format("{:<14} {:<8} {:>8} {:>8}  {}\n", "part", "kind", "mass/kg",
                           "length/m", "properties");
    for (const robot::KitPart& p : parts) {
        if (kind && p.kind != *kind) continue;
        std::string props;
        switch (p.kind) {
        case robot::PartKind::Drive:
        case robot::PartKind::Wrist:
            props = fmt::format("+-{:.3g} rad, {:.3g} rad/s, {:.3g} N.m, ratio {:.4g}", p.phi_max,
                                p.w_max, p.tau_max, p.ratio);
            break;
        case robot::PartKind::Link:
        case robot::PartKind::Bracket:
            props = fmt::format("{} family, {}-shape", p.family, p.shape);
            if (p.r.x() != 0) props += fmt::format(", side offset {:.3g} m", p.r.x());
            break;
        case robot::PartKind::Flange: break;
        }
        ctx.out << fmt::format("{:<14} {:<8} {:>8.3g} {:>8.3g}  {}\n", p.name,
                               robot::kind_name(p.kind), p.mass, p.r.norm(), props);
        if (!p.description.empty()) ctx.out << fmt::format("{:<24}{}\n", "", p.description);
    }
    return exit_ok;
}

}  // namespace

Command parts_command() {
    Command c;
    c.name = "parts";
    c.summary = "list the construction kit's parts (links, drive units, wrist, flange)";
    c.usage = "lbrm parts [--kind drive|link|bracket|flange|wrist] [--package NAME] [--lib DIR]...";
    c.description =
        "Lists the parts of Lbrm.Robots.Kit (or of another package of records extending\n"
        "Lbrm.Robots.Kit.Component) with their mass and length (|r|, input to output marker),\n"
        "links with their family and shape, drive units with their angle, speed and torque\n"
        "limits and gear ratio, each with its description. `lbrm assemble` builds robots from\n"
        "them.";
    c.options = {
        {"kind", 'k', "KIND", false, "only parts of this kind"},
        {"package", 0, "NAME", false, "the package of parts (default Lbrm.Robots.Kit)"},
        {"lib", 'L', "DIR", true, "a library folder searched after the stdlib and LBRM_PATH"},
        {"help", 'h', "", false, "show this help"},
    };
    c.run = run_parts;
    return c;
}

}  // namespace lbrm::cli
