// Reads a run's .mat and .csv back (runtime/results/result_reader.hpp) and checks them against
// each other and the model's equations (result_model.lbr): the same names and times, every
// series equal to CSV's 16 digits, the parameter constant, y = -h and w = v exactly in the .mat
// (aliases resolved with their sign), the events' repeated times, h >= 0 and the bounces
// counted. `read_result_file RUN.mat RUN.csv` prints what it found; exit 0 when all holds.
#include "runtime/results/result_reader.hpp"

#include <cmath>
#include <cstdio>
#include <string>

using namespace lbrm::results;

namespace {

int failures = 0;

void expect(bool ok, const std::string& what) {
    if (!ok) {
        std::printf("FAILED: %s\n", what.c_str());
        ++failures;
    }
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: read_result_file RUN.mat RUN.csv\n");
        return 64;
    }
    std::string error;
    auto mat = read_results(argv[1], error);
    if (!mat) {
        std::printf("FAILED: %s\n", error.c_str());
        return 1;
    }
    auto csv = read_results(argv[2], error);
    if (!csv) {
        std::printf("FAILED: %s\n", error.c_str());
        return 1;
    }
    std::printf("%s: %zu variables, %zu instants\n", argv[1], mat->names.size(), mat->times.size());
    std::printf("%s: %zu variables, %zu instants\n", argv[2], csv->names.size(), csv->times.size());
    expect(mat->names == csv->names, "the same names in both files");
    expect(mat->times.size() == csv->times.size() && mat->times.size() > 100,
           "the same number of instants, more than 100");
    for (const std::string& name : mat->names) {
        auto a = mat->series(name), b = csv->series(name);
        if (!a || !b || a->size() != b->size()) {
            expect(false, "`" + name + "` in both files, as long");
            continue;
        }
        double worst = 0;
        for (std::size_t k = 0; k < a->size(); ++k)
            worst = std::max(worst, std::abs((*a)[k] - (*b)[k]) / (1 + std::abs((*a)[k])));
        expect(worst < 1e-15, "`" + name + "` equal in .mat and .csv to 16 digits");
    }
    for (const char* name : {"h", "v", "y", "w", "e", "g", "bounces"})
        expect(mat->find(name).has_value(), std::string("the result has `") + name + "`");
    if (failures) return 1;
    auto h = *mat->series("h"), v = *mat->series("v"), y = *mat->series("y"), w = *mat->series("w"),
         e = *mat->series("e"), bounces = *mat->series("bounces");
    bool alias_exact = true, constant = true, above_ground = true;
    std::size_t repeated = 0;
    for (std::size_t k = 0; k < h.size(); ++k) {
        alias_exact = alias_exact && y[k] == -h[k] && w[k] == v[k];
        constant = constant && e[k] == 0.8;
        above_ground = above_ground && h[k] > -1e-5;
        if (k > 0 && mat->times[k] == mat->times[k - 1]) ++repeated;
    }
    expect(alias_exact, "y = -h and w = v at every instant");
    expect(constant, "the parameter e = 0.8 at every instant");
    expect(above_ground, "h >= 0 (to the tolerance)");
    expect(repeated >= 2, "events: instants with the time of the one before");
    expect(bounces.back() >= 2, "at least two bounces counted");
    std::printf("%zu repeated times, %g bounces, %s\n", repeated, bounces.back(),
                failures ? "FAILED" : "ok");
    return failures ? 1 : 0;
}
