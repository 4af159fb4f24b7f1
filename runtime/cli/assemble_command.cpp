// `lbrm assemble --name NAME --part P...` (or `--parts FILE`): a robot from catalog parts in
// chain order, checked (robot/assembly.hpp), written as an lbr model to keep editing.
#include "runtime/cli/atomic_file.hpp"
#include "runtime/cli/cli.hpp"
#include "runtime/cli/commands.hpp"
#include "runtime/cli/exit_codes.hpp"
#include "runtime/cli/model_input.hpp"
#include "runtime/robot/assembly.hpp"

#include <fmt/format.h>

#include <fstream>
#include <ostream>
#include <regex>
#include <sstream>

namespace lbrm::cli {

namespace {

struct PartName {
    std::string text;
    syntax::Span span;  ///< in the parts file, if it came from one
};

/// The part names of a parts file: one per line; blank lines and `#` or `//` comments skipped.
std::optional<std::vector<PartName>> read_parts_file(const std::string& path,
                                                     syntax::SourceManager& sources,
                                                     syntax::Diagnostics& diags) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        diags.error("L001", {}, fmt::format("cannot read `{}`", path));
        return std::nullopt;
    }
    std::stringstream buffer;
    buffer << in.rdbuf();
    std::string text = buffer.str();
    std::uint32_t file = sources.add(path, text);
    std::vector<PartName> names;
    std::size_t pos = 0;
    while (pos < text.size()) {
        std::size_t end = text.find('\n', pos);
        if (end == std::string::npos) end = text.size();
        std::string line = text.substr(pos, end - pos);
        std::size_t cut = std::min(line.find('#'), line.find("//"));
        if (cut != std::string::npos) line.resize(cut);
        std::size_t b = line.find_first_not_of(" \t\r");
        if (b != std::string::npos) {
            std::size_t e = line.find_last_not_of(" \t\r") + 1;
            names.push_back({line.substr(b, e - b),
                             syntax::Span{file, static_cast<std::uint32_t>(pos + b),
                                          static_cast<std::uint32_t>(pos + e)}});
        }
        pos = end + 1;
    }
    return names;
}

int run_assemble(const ParsedOptions& options, CommandContext& ctx) {
    std::string name = options.value("name").value_or("");
    static const std::regex identifier("[A-Za-z_][A-Za-z0-9_]*");
    if (!std::regex_match(name, identifier))
        return usage_error(ctx, "L095",
                           name.empty() ? std::string("`--name` is needed")
                                        : fmt::format("`{}` is not a class name", name),
                           "a Modelica identifier: `MyArm`", "assemble");
    if (options.has("parts") == options.has("part"))
        return usage_error(ctx, "L031", "give the parts with `--part P`... or `--parts FILE`",
                           "in chain order: drive unit, link, ..., drive unit, flange", "assemble");
    syntax::SourceManager sources;
    syntax::Diagnostics diags(sources);
    library::Library lib(sources, diags);
    ModelInput input;
    input.lib_dirs = options.values("lib");
    input.lbrm_path = ctx.lbrm_path;
    setup_library_path(lib, diags, input);
    auto fail = [&](int code) {
        diags.render(ctx.err);
        return code;
    };
    std::vector<PartName> wanted;
    if (std::optional<std::string> file = options.value("parts")) {
        std::optional<std::vector<PartName>> read = read_parts_file(*file, sources, diags);
        if (!read) return fail(exit_model);
        wanted = std::move(*read);
    } else {
        for (const std::string& p : options.values("part")) wanted.push_back({p, {}});
    }
    std::vector<robot::KitPart> catalog = robot::read_catalog(lib, diags);
    if (diags.has_errors()) return fail(exit_model);
    std::vector<std::string> names;
    for (const robot::KitPart& p : catalog) names.push_back(p.name);
    std::vector<robot::KitPart> parts;
    for (std::size_t i = 0; i < wanted.size(); ++i) {
        const PartName& w = wanted[i];
        auto found = std::find_if(catalog.begin(), catalog.end(), [&](const robot::KitPart& p) {
            return p.name == w.text || p.qualified == w.text;
        });
        if (found == catalog.end()) {
            diags.error("L090", w.span, fmt::format("part {}: `{}` is not in the catalog", i + 1,
                                                    w.text));
            if (auto near = closest_match(w.text, names))
                diags.note({}, fmt::format("did you mean `{}`?", *near));
            else
                diags.note({}, "`lbrm parts` lists the catalog");
            continue;
        }
        parts.push_back(*found);
    }
    if (diags.has_errors()) return fail(exit_model);
    for (const robot::AssemblyProblem& p : robot::check_assembly(parts)) {
        if (p.warning) diags.warning(p.code, {}, p.message);
        else diags.error(p.code, {}, p.message);
    }
    if (diags.has_errors()) {
        diags.note({}, "a robot is, base to flange: drive unit, link, drive unit, link, ..., "
                       "drive unit, flange (`lbrm parts` lists them)");
        return fail(exit_model);
    }
    std::string out = options.value("output").value_or(name + ".lbr");
    std::string text = robot::write_assembled_model(name, parts);
    if (std::string failure = write_file_atomically(out, [&](std::ostream& os) { os << text; });
        !failure.empty()) {
        diags.error("L040", {}, failure);
        return fail(exit_io);
    }
    diags.render(ctx.err);  // the warnings
    double mass = 0;
    std::size_t joints = 0;
    for (const robot::KitPart& p : parts) {
        mass += p.mass;
        joints += p.kind == robot::PartKind::Drive;
    }
    ctx.out << fmt::format("{}: {} with {} joints from {} parts, {:.4g} kg\n", out, name, joints,
                           parts.size(), mass);
    return exit_ok;
}

}  // namespace

Command assemble_command() {
    Command c;
    c.name = "assemble";
    c.summary = "build a robot model from construction-kit parts";
    c.usage = "lbrm assemble --name NAME (--part PART... | --parts FILE) [-o OUT.lbr] [--lib DIR]...";
    c.description =
        "Puts a robot together from the parts of Lbrm.Robots.Kit (`lbrm parts` lists them), in\n"
        "chain order from the base: drive unit, link, drive unit, link, ..., drive unit,\n"
        "flange (a GimbalBracket may stand for a link). It checks that the parts fit: the\n"
        "order of kinds, one family for all links, an S-link taking back the side offset of\n"
        "the link before it; a drive unit stronger than one carrying it is a warning. Each\n"
        "problem names the parts. Then it writes OUT (default NAME.lbr): model NAME, whose arm\n"
        "`NAME.Arm` has the parts as record parameters, moving every joint point to point, so\n"
        "`lbrm run OUT` and `lbrm export OUT` work at once. A parts file has one part per\n"
        "line; `#` and `//` start comments.";
    c.options = {
        {"name", 'n', "NAME", false, "the model's name"},
        {"part", 'p', "PART", true, "the next part (its name or qualified name)"},
        {"parts", 0, "FILE", false, "a parts list file instead of --part"},
        {"output", 'o', "OUT", false, "the file to write (default NAME.lbr)"},
        {"lib", 'L', "DIR", true, "a library folder searched after the stdlib and LBRM_PATH"},
        {"help", 'h', "", false, "show this help"},
    };
    c.run = run_assemble;
    return c;
}

}  // namespace lbrm::cli
