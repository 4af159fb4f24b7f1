// Running `lbrm` in-process for a test: the exit code and what it printed.
#pragma once

#include "runtime/cli/cli.hpp"

#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace lbrm::cli::test {

struct Run {
    int code = -1;
    std::string out, err;
};

inline Run run(const std::vector<std::string>& args,
               std::optional<std::string> lbrm_path = std::nullopt) {
    std::ostringstream out, err;
    CommandContext ctx{out, err, std::move(lbrm_path)};
    Run r;
    r.code = run_cli(args, ctx);
    r.out = out.str();
    r.err = err.str();
    return r;
}

inline bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

}  // namespace lbrm::cli::test
