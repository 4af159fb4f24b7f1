// `lbrm check FILE`: parse, resolve, flatten and reduce a class; print its counts (or, with
// --json, the reduction figures as one JSON object for scripts).
#include "runtime/cli/commands.hpp"
#include "runtime/cli/model_session.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace lbrm::cli {

namespace {

/// Names of `symbols`, comma-separated, at most `limit` of them then `...`.
std::string name_list(const dae::Dae& d, const std::vector<std::int32_t>& symbols,
                      std::size_t limit = 8) {
    std::string text;
    for (std::size_t i = 0; i < symbols.size() && i < limit; ++i)
        text += (i ? ", " : "") + d.system.symbols[static_cast<std::size_t>(symbols[i])].name;
    if (symbols.size() > limit) text += ", ...";
    return text;
}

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
    std::size_t largest = 0, largest_torn = 0;
    for (const dae::Block& b : reduced->blocks) {
        if (b.symbols.size() <= largest) continue;
        largest = b.symbols.size();
        largest_torn = b.tearing.size();
    }
    ctx.out << fmt::format("{}: ok\n", session.class_name());
    ctx.out << fmt::format("  unknowns:          {:>10}\n", counts.unknowns);
    ctx.out << fmt::format("  equations:         {:>10}\n", counts.equations);
    ctx.out << fmt::format("  states:            {:>10}  (differentiated variables)\n",
                           counts.states);
    ctx.out << fmt::format("  parameters:        {:>10}\n", counts.parameters);
    ctx.out << fmt::format("  initial equations: {:>10}\n", counts.initial_equations);
    ctx.out << "after reduction:\n";
    ctx.out << fmt::format("  aliases:           {:>10}\n", reduced->aliases.size());
    ctx.out << fmt::format("  selected states:   {:>10}  {}\n", reduced->states.size(),
                           name_list(*reduced, reduced->states));
    ctx.out << fmt::format("  dummy derivatives: {:>10}  {}\n",
                           reduced->dummy_derivatives.size(),
                           name_list(*reduced, reduced->dummy_derivatives));
    ctx.out << fmt::format("  blocks:            {:>10}  (largest {} unknowns, torn to {})\n",
                           reduced->blocks.size(), largest, largest_torn);
    ctx.out << fmt::format("  solver unknowns:   {:>10}  (states and algebraic tearing "
                           "variables)\n",
                           reduced->states.size() + reduced->algebraic_components.size());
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
