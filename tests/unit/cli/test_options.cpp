// Option parsing (options.hpp): the forms accepted, the usage errors and their hints.
#include "runtime/cli/options.hpp"

#include <doctest/doctest.h>

using namespace lbrm::cli;

namespace {

std::vector<OptionSpec> specs() {
    return {
        {"class", 'c', "NAME", false, "the class"},
        {"lib", 'L', "DIR", true, "a library folder"},
        {"timings", 0, "", false, "print times"},
        {"help", 'h', "", false, "help"},
    };
}

}  // namespace

TEST_CASE("long, short, inline and repeated options") {
    ParseResult r = parse_options({"f.lbr", "--class", "A", "-L", "x", "--lib=y", "-Lz",
                                   "--timings"},
                                  specs(), 1, 1);
    REQUIRE(r.options);
    CHECK_FALSE(r.error);
    CHECK(r.options->positional == std::vector<std::string>{"f.lbr"});
    CHECK(r.options->value("class") == "A");
    CHECK(r.options->values("lib") == std::vector<std::string>{"x", "y", "z"});
    CHECK(r.options->has("timings"));
    CHECK_FALSE(r.options->has("help"));
    CHECK_FALSE(r.options->value("missing"));
}

TEST_CASE("`--` ends the options; a lone `-` is positional") {
    ParseResult r = parse_options({"--", "--class", "-"}, specs(), 0, -1);
    REQUIRE(r.options);
    CHECK(r.options->positional == std::vector<std::string>{"--class", "-"});
}

TEST_CASE("an unknown option is an error with a did-you-mean hint") {
    ParseResult r = parse_options({"f.lbr", "--clas", "A"}, specs(), 1, 1);
    REQUIRE(r.error);
    CHECK(r.error->message == "unknown option `--clas`");
    CHECK(r.error->hint == "did you mean `--class`?");
    ParseResult far = parse_options({"--frobnicate"}, specs(), 0, 1);
    REQUIRE(far.error);
    CHECK(far.error->hint.empty());
    ParseResult shortopt = parse_options({"-x"}, specs(), 0, 1);
    REQUIRE(shortopt.error);
    CHECK(shortopt.error->message == "unknown option `-x`");
}

TEST_CASE("missing values, values on flags, repeated single options, argument counts") {
    ParseResult r1 = parse_options({"f.lbr", "--class"}, specs(), 1, 1);
    REQUIRE(r1.error);
    CHECK(r1.error->message == "option `--class` needs a value");
    ParseResult r2 = parse_options({"f.lbr", "--timings=yes"}, specs(), 1, 1);
    REQUIRE(r2.error);
    CHECK(r2.error->message == "option `--timings` takes no value");
    ParseResult r3 = parse_options({"f.lbr", "-c", "A", "-c", "B"}, specs(), 1, 1);
    REQUIRE(r3.error);
    CHECK(r3.error->message == "option `--class` is given twice");
    ParseResult r4 = parse_options({}, specs(), 1, 1);
    REQUIRE(r4.error);
    CHECK(r4.error->message == "missing argument");
    ParseResult r5 = parse_options({"a.lbr", "b.lbr"}, specs(), 1, 1);
    REQUIRE(r5.error);
    CHECK(r5.error->message == "unexpected argument `b.lbr`");
    // --help is answered even without the required arguments
    ParseResult r6 = parse_options({"--help"}, specs(), 1, 1);
    REQUIRE(r6.options);
}

TEST_CASE("closest_match finds typos only") {
    CHECK(closest_match("chek", {"check", "flatten"}) == "check");
    CHECK(closest_match("flaten", {"check", "flatten"}) == "flatten");
    CHECK_FALSE(closest_match("simulate", {"check", "flatten"}));
}

TEST_CASE("the option help lists every option") {
    std::string help = format_option_help(specs());
    CHECK(help.find("-c, --class NAME") != std::string::npos);
    CHECK(help.find("--lib DIR") != std::string::npos);
    CHECK(help.find("(repeatable)") != std::string::npos);
    CHECK(help.find("--timings") != std::string::npos);
}
