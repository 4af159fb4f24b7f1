// `lbrm flatten FILE`: print the flat model as stable Modelica-like text.
#include "runtime/cli/commands.hpp"
#include "runtime/cli/model_session.hpp"

#include <ostream>

namespace lbrm::cli {

namespace {

int run_flatten(const ParsedOptions& options, CommandContext& ctx) {
    ModelSession session(options, ctx);
    std::optional<flat::FlatModel> model = session.flatten();
    if (!model) return session.finish(false);
    flatten::print_flat(*model, ctx.out);
    session.mark("print");
    return session.finish(true);
}

}  // namespace

Command flatten_command() {
    Command c;
    c.name = "flatten";
    c.summary = "print the flat model (variables and equations with dotted names)";
    c.usage = "lbrm flatten FILE [--class NAME] [--lib DIR]... [--timings]";
    c.description =
        "Reads FILE, chooses a class and prints its flat model to stdout: every scalar\n"
        "variable with its attributes, then the equations, in a stable readable text (the\n"
        "golden format of tests/lang). Exit code 0 if the model is valid, 65 if not.";
    c.options = model_options();
    c.min_positional = 1;
    c.max_positional = 1;
    c.run = run_flatten;
    return c;
}

}  // namespace lbrm::cli
