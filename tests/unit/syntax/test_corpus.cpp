// Parses every .mo file of the Modelica compliance suite and of the MSL reference sources:
// none may give a syntax error, except the compliance cases whose point is a syntax error.
#include "parse_helpers.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace {

// Compliance test models with shouldPass=false whose error is in the syntax. Of the suite's 341
// shouldPass=false models none is: their sections are all semantic (chapters 3-15; none cites
// chapter 2 or appendix A), and the candidates read one by one (ConnectInvalidForm,
// WhenEquationInvalid, ReturnInvalid, BreakIf, MultiOutputEqualityMore, Illegal2, the Reserved*
// classes) are well-formed text rejected by sema. So the list is empty; a syntax error anywhere in
// the suite is a parser bug.
const std::set<std::string> intended_syntax_errors = {};

std::string read(const fs::path &p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

} // namespace

TEST_CASE("every compliance suite and MSL file parses") {
    const fs::path shared = LBRM_SHARED_DIR;
    const std::vector<fs::path> roots = {shared / "conformance/modelica-compliance",
                                         shared / "reference/msl/src"};
    std::size_t files = 0, bytes = 0;
    std::chrono::duration<double> total{0};
    std::set<std::string> failed_intended;
    for (const fs::path &root : roots) {
        if (!fs::exists(root)) {
            MESSAGE("skipped: " << root << " not found");
            continue;
        }
        std::vector<fs::path> paths;
        for (const auto &entry : fs::recursive_directory_iterator(root))
            if (entry.is_regular_file() && entry.path().extension() == ".mo")
                paths.push_back(entry.path());
        std::sort(paths.begin(), paths.end());
        for (const fs::path &path : paths) {
            std::string text = read(path);
            bytes += text.size();
            lbrm::syntax::SourceManager sources;
            auto file = sources.add(path.string(), std::move(text));
            lbrm::syntax::Diagnostics diags(sources, 20);
            auto t0 = std::chrono::steady_clock::now();
            auto def = lbrm::syntax::parse_file(sources, file, diags);
            total += std::chrono::steady_clock::now() - t0;
            ++files;
            const std::string rel = fs::relative(path, root).string();
            if (intended_syntax_errors.count(rel)) {
                if (diags.has_errors()) failed_intended.insert(rel);
                continue;
            }
            if (diags.has_errors()) {
                std::ostringstream os;
                diags.render(os);
                FAIL_CHECK(rel << ":\n" << os.str());
            }
        }
    }
    std::cout << "corpus: " << files << " files, " << bytes << " bytes parsed in " << total.count()
              << " s\n";
    CHECK(failed_intended.size() == intended_syntax_errors.size());
    for (const std::string &f : intended_syntax_errors)
        if (!failed_intended.count(f)) FAIL_CHECK("expected a syntax error in " << f);
}
