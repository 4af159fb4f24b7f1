// The command line (cli.hpp): help, version, usage errors and exit codes, class choice, and the
// check/flatten commands on small files.
#include "runtime/cli/cli.hpp"
#include "tests/unit/cli/cli_run.hpp"
#include "runtime/cli/exit_codes.hpp"
#include "runtime/cli/model_input.hpp"

#include "tests/unit/temp_dir.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace fs = std::filesystem;
using namespace lbrm;
using namespace lbrm::cli;

namespace {

using lbrm::cli::test::contains;
using lbrm::cli::test::Run;
using lbrm::cli::test::run;

struct TempDir : lbrm::test::TempDir {
    TempDir() : lbrm::test::TempDir("cli_test") {}
};

// Chooses the class of `text` stored as `name`, the way `lbrm check` does.
std::optional<std::string> choose(const std::string& name, const std::string& text,
                                  std::optional<std::string> class_name = {},
                                  std::string* messages = nullptr) {
    TempDir dir;
    std::string file = dir.write(name, text);
    syntax::SourceManager sources;
    syntax::Diagnostics diags(sources);
    library::Library lib(sources, diags);
    ModelInput input;
    input.file = file;
    input.class_name = std::move(class_name);
    input.embedded_stdlib = false;
    std::optional<std::string> chosen = load_model(lib, diags, input);
    if (messages) {
        std::ostringstream out;
        diags.render(out);
        *messages = out.str();
    }
    return chosen;
}

}  // namespace

TEST_CASE("--help, --version, help COMMAND") {
    Run h = run({"--help"});
    CHECK(h.code == exit_ok);
    CHECK(contains(h.out, "check"));
    CHECK(contains(h.out, "flatten"));
    CHECK(contains(h.out, "LBRM_PATH"));
    Run v = run({"--version"});
    CHECK(v.code == exit_ok);
    CHECK(contains(v.out, "lbrm "));
    Run hc = run({"help", "check"});
    CHECK(hc.code == exit_ok);
    CHECK(contains(hc.out, "usage: lbrm check FILE"));
    CHECK(contains(hc.out, "--class NAME"));
    Run ch = run({"check", "--help"});
    CHECK(ch.code == exit_ok);
    CHECK(ch.out == hc.out);
    CHECK(run({"help"}).code == exit_ok);
    CHECK(run({"help", "help"}).code == exit_ok);
}

TEST_CASE("usage errors exit 64 with a hint") {
    Run none = run({});
    CHECK(none.code == exit_usage);
    CHECK(contains(none.err, "usage:"));
    Run cmd = run({"chekc", "x.lbr"});
    CHECK(cmd.code == exit_usage);
    CHECK(contains(cmd.err, "error: unknown command `chekc` [L030]"));
    CHECK(contains(cmd.err, "did you mean `check`?"));
    Run opt = run({"check", "x.lbr", "--clas", "A"});
    CHECK(opt.code == exit_usage);
    CHECK(contains(opt.err, "unknown option `--clas` [L031]"));
    CHECK(contains(opt.err, "did you mean `--class`?"));
    CHECK(contains(opt.err, "lbrm help check"));
    Run missing = run({"flatten"});
    CHECK(missing.code == exit_usage);
    CHECK(contains(missing.err, "missing argument"));
    Run global = run({"--verison"});
    CHECK(global.code == exit_usage);
    CHECK(contains(global.err, "did you mean `--version`?"));
    CHECK(run({"help", "nope"}).code == exit_usage);
}

TEST_CASE("a file that cannot be read exits 65 with an L diagnostic") {
    Run r = run({"check", "/nonexistent/dir/model.lbr"});
    CHECK(r.code == exit_model);
    CHECK(contains(r.err, "cannot read `/nonexistent/dir/model.lbr`: no such file [L001]"));
    Run lib = run({"check", "/nonexistent/model.lbr", "--lib", "/nonexistent/lib"});
    CHECK(lib.code == exit_model);
    CHECK(contains(lib.err, "[L013]"));
}

TEST_CASE("a missing LBRM_PATH folder is a warning, not an error") {
    TempDir dir;
    std::string file = dir.write("m.lbr", "model m end m;");
    syntax::SourceManager sources;
    syntax::Diagnostics diags(sources);
    library::Library lib(sources, diags);
    ModelInput input;
    input.file = file;
    input.lbrm_path = (dir.path / "nope").string() + "::" + dir.path.string();
    setup_library_path(lib, diags, input);
    CHECK_FALSE(diags.has_errors());
    REQUIRE(diags.all().size() == 1);
    CHECK(diags.all()[0].code == "L014");
}

TEST_CASE("class choice: --class, the only non-package class, the class named like the file") {
    CHECK(choose("a.lbr", "model M end M;") == "M");
    CHECK(choose("a.lbr", "package P end P;\nmodel M end M;\n") == "M");
    // several non-package classes: the only model among them
    CHECK(choose("a.lbr", "function f end f;\nmodel M end M;\n") == "M");
    CHECK(choose("b.lbr", "model a end a;\nmodel b end b;\n") == "b");
    CHECK(choose("b.lbr", "model a end a;\nmodel b end b;\n", std::string("a")) == "a");
    CHECK(choose("w.lbr", "package P model Q end Q; end P;\n", std::string("P.Q")) == "P.Q");
    std::string messages;
    CHECK_FALSE(choose("c.lbr", "model a end a;\nmodel b end b;\n", {}, &messages));
    CHECK(contains(messages, "[L021]"));
    CHECK(contains(messages, "`a`, `b`"));
    CHECK_FALSE(choose("c.lbr", "model alpha end alpha;\n", std::string("alpah"), &messages));
    CHECK(contains(messages, "[L020]"));
    CHECK(contains(messages, "did you mean `alpha`?"));
}

TEST_CASE("check and flatten of a small model") {
    TempDir dir;
    std::string file = dir.write("m.lbr",
                                 "model M\n  parameter Real k = 2;\n  Real x(start = 1);\n"
                                 "equation\n  der(x) = -k * x;\nend M;\n");
    Run c = run({"check", file, "--timings"});
    CHECK(c.code == exit_ok);
    CHECK(contains(c.out, "M: ok"));
    CHECK(contains(c.out, "unknowns:"));
    CHECK(contains(c.out, "states:"));
    CHECK(contains(c.err, "time read+parse"));
    CHECK(contains(c.err, "time flatten"));
    Run f = run({"flatten", file});
    CHECK(f.code == exit_ok);
    CHECK(contains(f.out, "x"));
    std::string bad_file =
        dir.write("bad.lbr", "model B\n  Real x;\nequation\n  x = y;\nend B;\n");
    Run bad = run({"check", bad_file});
    CHECK(bad.code == exit_model);
    CHECK(contains(bad.err, "error:"));
}

TEST_CASE("the embedded stdlib is a library folder") {
    TempDir dir;
    std::string file =
        dir.write("u.lbr", "model U\n  Lbrm.Units.Angle phi;\nequation\n  phi = 1;\nend U;\n");
    Run c = run({"check", file});
    CHECK(c.code == exit_ok);
    CHECK(c.err.empty());
}
