// `lbrm check FILE`: parse, resolve and flatten a class; print its counts.
#include "runtime/cli/commands.hpp"
#include "runtime/cli/model_session.hpp"

#include <fmt/format.h>

#include <ostream>

namespace lbrm::cli {

namespace {

int run_check(const ParsedOptions& options, CommandContext& ctx) {
    ModelSession session(options, ctx);
    std::optional<flat::FlatModel> model = session.flatten();
    if (!model) return session.finish(false);
    flatten::ModelCounts counts = flatten::count(*model);
    session.mark("count");
    ctx.out << fmt::format("{}: ok\n", session.class_name());
    ctx.out << fmt::format("  unknowns:          {:>10}\n", counts.unknowns);
    ctx.out << fmt::format("  equations:         {:>10}\n", counts.equations);
    ctx.out << fmt::format("  states:            {:>10}  (differentiated variables)\n",
                           counts.states);
    ctx.out << fmt::format("  parameters:        {:>10}\n", counts.parameters);
    ctx.out << fmt::format("  initial equations: {:>10}\n", counts.initial_equations);
    return session.finish(true);
}

}  // namespace

Command check_command() {
    Command c;
    c.name = "check";
    c.summary = "parse, resolve and flatten a model; print its counts";
    c.usage = "lbrm check FILE [--class NAME] [--lib DIR]... [--timings]";
    c.description =
        "Reads FILE, chooses a class, instantiates and flattens it, checks its balance, and\n"
        "prints the number of unknowns, equations, differentiated variables (states),\n"
        "parameters and initial equations. Exit code 0 if the model is valid, 65 if not.";
    c.options = model_options();
    c.min_positional = 1;
    c.max_positional = 1;
    c.run = run_check;
    return c;
}

}  // namespace lbrm::cli
