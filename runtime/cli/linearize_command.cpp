// `lbrm linearize FILE [--at T]`: the state matrix of a model about its initial point (or the
// point a run reaches at T), with its eigenvalues and eigenvectors (runtime/solve/linearize).
#include "runtime/cli/cli.hpp"
#include "runtime/cli/commands.hpp"
#include "runtime/cli/exit_codes.hpp"
#include "runtime/cli/linearization_print.hpp"
#include "runtime/cli/model_session.hpp"
#include "runtime/cli/run_settings.hpp"
#include "runtime/cli/run_translation.hpp"
#include "runtime/eval/compiled_model.hpp"
#include "runtime/solve/linearize.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <ostream>

namespace lbrm::cli {

namespace {

int run_linearize(const ParsedOptions& options, CommandContext& ctx) {
    ModelSession session(options, ctx);
    syntax::Diagnostics& diags = session.diagnostics();
    int exit_code = exit_ok;
    std::optional<RunTranslation> translation = translate_for_run(session, options, exit_code);
    if (!translation) return exit_code;
    const RunSettings& settings = translation->settings;
    std::string problem;
    double at = settings.simulation.start_time;
    if (auto text = options.value("at")) {
        const char* end = text->data() + text->size();
        auto [ptr, ec] = std::from_chars(text->data(), end, at);
        if (ec != std::errc() || ptr != end || !std::isfinite(at) ||
            at < settings.simulation.start_time) {
            diags.error("L105", {}, fmt::format("--at: `{}` is not a time at or after the start "
                                                "time {}", *text, settings.simulation.start_time));
            return session.finish_with(exit_usage);
        }
    }
    std::optional<solve::Linearization> lin =
        solve::linearize(translation->dae, translation->compiled, settings.simulation, at,
                         diags, problem);
    session.mark("linearize");
    if (!lin) {
        if (!diags.has_errors()) diags.error("L104", {}, "cannot linearize: " + problem);
        return session.finish(false);
    }
    print_linearization(ctx.out, *lin);
    if (options.has("matrix")) {
        ctx.out << "A (rows and columns in the order of the states):\n";
        for (Eigen::Index i = 0; i < lin->A.rows(); ++i) {
            ctx.out << fmt::format("  {}:", lin->states[static_cast<std::size_t>(i)]);
            for (Eigen::Index j = 0; j < lin->A.cols(); ++j)
                ctx.out << fmt::format(" {:.10g}", lin->A(i, j));
            ctx.out << "\n";
        }
    }
    return session.finish(true);
}

}  // namespace

Command linearize_command() {
    Command c;
    c.name = "linearize";
    c.summary = "eigenvalues and eigenvectors of a model linearized about a point of its run";
    c.usage = "lbrm linearize FILE [--at T] [--matrix] [run options]";
    c.description =
        "Translates the class like `lbrm run`, initializes it (or runs it to --at T) and\n"
        "linearizes it there: dx/dt = A x over its states, the algebraic variables\n"
        "eliminated, from the residuals by forward differences. Prints the eigenvalues,\n"
        "slowest first, with their time constants and the states that make up each mode\n"
        "(the eigenvector, largest component 1); --matrix also prints A. The run options\n"
        "(--start-value, -override, --tolerance, --start-time) set the model up as for\n"
        "`lbrm run`; the output options are not used.";
    c.options = model_options();
    auto help_at = c.options.end() - 1;
    std::vector<OptionSpec> own = simulation_options();
    own.push_back({"at", 0, "T", false, "linearize where a run reaches T (default: the start)"});
    own.push_back({"matrix", 0, "", false, "also print the state matrix A"});
    c.options.insert(help_at, own.begin(), own.end());
    c.min_positional = 1;
    c.max_positional = 1;
    c.run = run_linearize;
    return c;
}

}  // namespace lbrm::cli
