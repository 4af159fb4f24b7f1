#include "runtime/cli/commands.hpp"

namespace lbrm::cli {

const std::vector<Command>& commands() {
    static const std::vector<Command> all = {check_command(), flatten_command(), run_command(),
                                              repl_command(), fk_command(), export_command(),
                                              import_command(), parts_command(),
                                              assemble_command(), ik_command(),
                                              linearize_command()};
    return all;
}

const Command* find_command(const std::string& name) {
    for (const Command& c : commands())
        if (c.name == name) return &c;
    return nullptr;
}

std::vector<OptionSpec> model_options() {
    return {
        {"class", 'c', "NAME", false,
         "the class (default: FILE's only model, or the one named like FILE)"},
        {"lib", 'L', "DIR", true, "a library folder searched after the stdlib and LBRM_PATH"},
        {"timings", 0, "", false, "print the wall time of each phase to stderr"},
        {"help", 'h', "", false, "show this help"},
    };
}

}  // namespace lbrm::cli
