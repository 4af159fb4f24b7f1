// The `lbrm` executable: the process around run_cli (cli.hpp).
#include "runtime/cli/cli.hpp"
#include "runtime/cli/exit_codes.hpp"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <new>

int main(int argc, char** argv) {
    try {
        std::ios::sync_with_stdio(false);
        std::vector<std::string> args(argv + (argc > 0 ? 1 : 0), argv + argc);
        lbrm::cli::CommandContext ctx{std::cout, std::cerr, std::nullopt};
        if (const char* path = std::getenv("LBRM_PATH")) ctx.lbrm_path = std::string(path);
        int code = lbrm::cli::run_cli(args, ctx);
        std::cout.flush();
        if (!std::cout) {
            std::fputs("error: cannot write the output\n", stderr);
            return lbrm::cli::exit_internal;
        }
        return code;
    } catch (...) {
        std::fputs("error: internal error\n", stderr);
        return lbrm::cli::exit_internal;
    }
}
