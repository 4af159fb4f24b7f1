// `lbrm flatten FILE`: print the flat model as stable Modelica-like text, or with --reduced
// the reduced DAE.
#include "runtime/cli/atomic_file.hpp"
#include "runtime/cli/cli.hpp"
#include "runtime/cli/commands.hpp"
#include "runtime/cli/exit_codes.hpp"
#include "runtime/cli/incidence_export.hpp"
#include "runtime/cli/model_session.hpp"

#include <optional>
#include <ostream>
#include <string>

namespace lbrm::cli {

namespace {

int run_flatten(const ParsedOptions& options, CommandContext& ctx) {
    if (options.has("incidence") && !options.has("reduced"))
        return usage_error(ctx, "L031", "`--incidence` needs `--reduced`", "", "flatten");
    ModelSession session(options, ctx);
    std::optional<flat::FlatModel> model = session.flatten();
    if (!model) return session.finish(false);
    if (options.has("reduced")) {
        std::optional<dae::Dae> reduced = session.reduce(std::move(*model));
        if (!reduced) return session.finish(false);
        dae::print_reduced(*reduced, ctx.out);
        if (std::optional<std::string> path = options.value("incidence")) {
            std::string failure = write_file_atomically(
                *path, [&](std::ostream& out) { write_incidence(*reduced, out); });
            if (!failure.empty()) {
                session.finish(true);
                syntax::SourceManager no_sources;
                syntax::Diagnostic d;
                d.code = "L040";
                d.message = failure;
                syntax::Diagnostics::render_one(ctx.err, no_sources, d);
                return exit_io;
            }
        }
    } else {
        flatten::print_flat(*model, ctx.out);
    }
    session.mark("print");
    return session.finish(true);
}

}  // namespace

Command flatten_command() {
    Command c;
    c.name = "flatten";
    c.summary = "print the flat model (variables and equations with dotted names)";
    c.usage =
        "lbrm flatten FILE [--class NAME] [--lib DIR]... [--reduced [--incidence FILE]] "
        "[--timings]";
    c.description =
        "Reads FILE, chooses a class and prints its flat model to stdout: every scalar\n"
        "variable with its attributes, then the equations, in a stable readable text (the\n"
        "golden format of tests/lang). With --reduced it prints the reduced DAE instead: the\n"
        "sizes after each pass, the states chosen, dummy derivatives, aliases, every block\n"
        "with its size before and after tearing, and the initialization problem.\n"
        "Exit code 0 if the model is valid, 65 if not.";
    c.options = model_options();
    c.options.insert(c.options.end() - 1,
                     {"reduced", 0, "", false, "print the reduced DAE instead of the flat model"});
    c.options.insert(c.options.end() - 1,
                     {"incidence", 0, "FILE", false,
                      "with --reduced: write the equation/unknown incidence to FILE"});
    c.min_positional = 1;
    c.max_positional = 1;
    c.run = run_flatten;
    return c;
}

}  // namespace lbrm::cli
