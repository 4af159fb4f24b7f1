// `lbrm check FILE`: parse, resolve, flatten and reduce a class; print its counts (or, with
// --json, the reduction figures as one JSON object for scripts).
#include "runtime/cli/commands.hpp"
#include "runtime/cli/model_session.hpp"
#include "runtime/cli/run_summary.hpp"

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
    std::optional<dae::Dae> reduced = session.reduce(std::move(*model));
    if (!reduced) return session.finish(false);
    if (options.has("json")) {
        dae::print_json(*reduced, ctx.out);
        return session.finish(true);
    }
    print_check_summary(ctx.out, session.class_name(), counts, *reduced);
    return session.finish(true);
}

}  // namespace

Command check_command() {
    Command c;
    c.name = "check";
    c.summary = "check a model through symbolic reduction; print its sizes";
    c.usage = "lbrm check FILE [--class NAME] [--lib DIR]... [--json] [--timings]";
    c.description =
        "Reads FILE, chooses a class, instantiates and flattens it, checks its balance,\n"
        "reduces it (alias elimination, matching, index reduction, BLT, tearing) and prints\n"
        "the number of unknowns, equations, differentiated variables, parameters and\n"
        "initial equations, then the aliases, selected states, dummy derivatives and blocks.\n"
        "With --json it prints these figures as one JSON object instead.\n"
        "Exit code 0 if the model is valid, 65 if not.";
    c.options = model_options();
    c.options.insert(c.options.end() - 1,
                     {"json", 0, "", false, "print the reduction figures as one JSON object"});
    c.min_positional = 1;
    c.max_positional = 1;
    c.run = run_check;
    return c;
}

}  // namespace lbrm::cli
