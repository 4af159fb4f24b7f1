// Parse time grows linearly: a generated model of 100,000 declarations and 100,000 equations
// (about 10 MB). Prints the time; asserts only a loose bound (timing is not a unit test's job,
// but a quadratic pass would take minutes).
#include "parse_helpers.hpp"

#include <doctest/doctest.h>

#include <chrono>
#include <ctime>
#include <iostream>

namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool sanitized = true;  // g++ -fsanitize=address
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool sanitized = true;  // clang
#else
constexpr bool sanitized = false;
#endif
#else
constexpr bool sanitized = false;
#endif

/// n declarations and n equations, about 100 bytes per pair (10 MB for n = 100,000).
std::string generated_model(int n) {
    std::string s = "model Big \"generated\"\n";
    s.reserve(static_cast<std::size_t>(n) * 100);
    for (int i = 0; i < n; ++i)
        s += "  parameter Real p" + std::to_string(i) + "(unit = \"m\") = 2.5e-3 \"parameter\";\n";
    s += "equation\n";
    for (int i = 0; i < n; ++i) {
        std::string k = std::to_string(i);
        s += "  der(x" + k + ") = -p" + k + " * x" + k + " + sin(time);\n";
    }
    s += "end Big;\n";
    return s;
}

/// CPU seconds of the parse (user + system: the page faults of building the AST count).
double seconds(const std::string &text, std::size_t &elements, std::size_t &equations) {
    lbrm::syntax::SourceManager sources;
    auto file = sources.add("big.mo", text);
    lbrm::syntax::Diagnostics diags(sources);
    std::clock_t t0 = std::clock();
    auto def = lbrm::syntax::parse_file(sources, file, diags);
    double dt = static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC;
    CHECK(diags.error_count() == 0);
    REQUIRE(def.classes.size() == 1);
    elements = def.classes[0]->elements.size();
    equations = def.classes[0]->equations.at(0).equations.size();
    return dt;
}

} // namespace

TEST_CASE("parse time of 10,000 and 100,000 declarations and equations") {
    std::size_t elements = 0, equations = 0;
    std::string small = generated_model(10000);
    double t_small = seconds(small, elements, equations);
    CHECK(elements == 10000);
    if (sanitized) {  // the sanitized CI build only checks the small case: memory and time
        MESSAGE("sanitized build: the 100k case is skipped");
        return;
    }
    std::string big = generated_model(100000);
    double t_big = seconds(big, elements, equations);
    CHECK(elements == 100000);
    CHECK(equations == 100000);
    std::cout << "parse (CPU time): 10k (" << small.size() << " bytes) " << t_small << " s, 100k ("
              << big.size() << " bytes) " << t_big << " s, ratio " << t_big / t_small << "\n";
    CHECK(t_big < 30.0);
}
