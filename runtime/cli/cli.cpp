#include "runtime/cli/cli.hpp"

#include "lang/syntax/diagnostics.hpp"
#include "runtime/cli/exit_codes.hpp"

#include <fmt/format.h>

#include <new>
#include <ostream>

#ifndef LBRM_VERSION
#define LBRM_VERSION "unknown"
#endif

namespace lbrm::cli {

namespace {

std::string general_help() {
    std::string out =
        "lbrm: modeling and simulation of redundant light-weight robots\n"
        "\n"
        "usage: lbrm COMMAND [options] [arguments]\n"
        "       lbrm --help | --version | help COMMAND\n"
        "\n"
        "commands:\n";
    for (const Command& c : commands()) out += fmt::format("  {:<10} {}\n", c.name, c.summary);
    out += fmt::format("  {:<10} {}\n", "help", "show the help of a command");
    out +=
        "\n"
        "Classes are looked up in the stdlib embedded in lbrm, then in the folders of LBRM_PATH\n"
        "(separated by `:`), then in the `--lib DIR` folders.\n"
        "\n"
        "exit codes: 0 ok, 64 usage error, 65 model error, 70 run-time or internal error\n";
    return out;
}

std::string command_help(const Command& c) {
    std::string out = fmt::format("usage: {}\n\n{}\n", c.usage, c.description);
    if (!c.options.empty()) out += "\noptions:\n" + format_option_help(c.options);
    return out;
}

std::vector<std::string> command_names() {
    std::vector<std::string> names;
    for (const Command& c : commands()) names.push_back(c.name);
    names.push_back("help");
    return names;
}

int unknown_command(CommandContext& ctx, const std::string& name) {
    std::string hint;
    if (auto near = closest_match(name, command_names()))
        hint = fmt::format("did you mean `{}`?", *near);
    return usage_error(ctx, "L030", fmt::format("unknown command `{}`", name), hint, "");
}

int help(const std::vector<std::string>& args, CommandContext& ctx) {
    if (args.empty()) {
        ctx.out << general_help();
        return exit_ok;
    }
    if (args.size() > 1)
        return usage_error(ctx, "L031", fmt::format("unexpected argument `{}`", args[1]),
                           "write `lbrm help COMMAND`", "");
    if (args[0] == "help") {
        ctx.out << "usage: lbrm help [COMMAND]\n\nShows the help of COMMAND, or the list of "
                   "commands.\n";
        return exit_ok;
    }
    const Command* c = find_command(args[0]);
    if (!c) return unknown_command(ctx, args[0]);
    ctx.out << command_help(*c);
    return exit_ok;
}

int dispatch(const std::vector<std::string>& args, CommandContext& ctx) {
    if (args.empty()) {
        ctx.err << "usage: lbrm COMMAND [options] [arguments]\n"
                   "run `lbrm --help` for the commands\n";
        return exit_usage;
    }
    const std::string& first = args[0];
    std::vector<std::string> rest(args.begin() + 1, args.end());
    if (first == "--help" || first == "-h") return help(rest, ctx);
    if (first == "--version") {
        ctx.out << version_text();
        return exit_ok;
    }
    if (first == "help") return help(rest, ctx);
    if (!first.empty() && first[0] == '-') {
        std::string hint;
        if (auto near = closest_match(first, {"--help", "--version"}))
            hint = fmt::format("did you mean `{}`?", *near);
        else
            hint = "options follow the command: `lbrm check FILE --class NAME`";
        return usage_error(ctx, "L031", fmt::format("unknown option `{}`", first), hint, "");
    }
    const Command* c = find_command(first);
    if (!c) return unknown_command(ctx, first);
    ParseResult parsed = parse_options(rest, c->options, c->min_positional, c->max_positional);
    if (parsed.error) {
        std::string hint = parsed.error->hint;
        if (parsed.error->message == "missing argument")
            return usage_error(ctx, "L031", fmt::format("missing argument: {}", c->usage), hint,
                               c->name);
        return usage_error(ctx, "L031", parsed.error->message, hint, c->name);
    }
    if (parsed.options->has("help")) {
        ctx.out << command_help(*c);
        return exit_ok;
    }
    return c->run(*parsed.options, ctx);
}

}  // namespace

std::string version_text() { return fmt::format("lbrm {}\n", LBRM_VERSION); }

int usage_error(CommandContext& ctx, const std::string& code, const std::string& message,
                const std::string& hint, const std::string& help_command) {
    syntax::SourceManager no_sources;
    syntax::Diagnostic d;
    d.code = code;
    d.message = message;
    if (!hint.empty()) d.notes.push_back({{}, hint});
    d.notes.push_back({{}, help_command.empty()
                               ? std::string("run `lbrm --help` for the commands")
                               : fmt::format("run `lbrm help {}` for its options", help_command)});
    syntax::Diagnostics::render_one(ctx.err, no_sources, d);
    return exit_usage;
}

int run_cli(const std::vector<std::string>& args, CommandContext& ctx) {
    // Never crash: whatever escapes a command becomes exit code 70 with a message.
    try {
        return dispatch(args, ctx);
    } catch (const std::bad_alloc&) {
        try {
            ctx.err << "error: out of memory\n";
        } catch (...) {
        }
        return exit_internal;
    } catch (const std::exception& e) {
        try {
            ctx.err << "error: internal error: " << e.what() << "\n"
                    << "note: this is a bug in lbrm; please report it with the input\n";
        } catch (...) {
        }
        return exit_internal;
    } catch (...) {
        try {
            ctx.err << "error: internal error: unknown exception\n";
        } catch (...) {
        }
        return exit_internal;
    }
}

}  // namespace lbrm::cli
