// The result reader against files the writers make (the scenario of results_support.hpp):
// names, times, every series with aliases' signs and constants, the same data from .mat and
// .csv, a killed run's .tmp file; and every prefix and many corrupted copies of a file give a
// message or a result, never a crash.
#include "results_support.hpp"

#include "runtime/results/result_reader.hpp"

#include <sys/wait.h>
#include <unistd.h>
#include <csignal>

using namespace lbrm::results;
using namespace lbrm::results::test;

namespace {

std::string write_file(const TempDir& dir, const std::string& name) {
    std::string path = dir.file(name), error;
    auto w = make_writer(path, error);
    REQUIRE(w != nullptr);
    write_scenario(*w);
    REQUIRE(w->finish());
    return path;
}

/// A run killed (SIGKILL, in a child of fork()) after all the scenario's rows were flushed.
void write_and_get_killed(const std::string& path) {
    pid_t child = fork();
    REQUIRE(child >= 0);
    if (child == 0) {  // no doctest macros here, only an exit status
        std::string error;
        auto w = make_writer(path, error);
        if (!w || !w->begin(scenario_variables(), scenario_parameters, 2, 0, 2)) _exit(2);
        for (const ScenarioRow& row : scenario_rows())
            if (!w->write_row(row.t, row.values)) _exit(3);
        if (!w->flush()) _exit(4);
        std::raise(SIGKILL);
        _exit(5);
    }
    int status = 0;
    REQUIRE(waitpid(child, &status, 0) == child);
    REQUIRE(WIFSIGNALED(status));
}

void check_scenario(const ResultData& r, bool exact) {
    CHECK(r.names == std::vector<std::string>{"time", "x", "v", "k", "y", "w", "m"});
    const auto rows = scenario_rows();
    REQUIRE(r.times.size() == rows.size());
    auto series = [&](const char* name) {
        auto s = r.series(name);
        REQUIRE_MESSAGE(s, name);
        REQUIRE(s->size() == rows.size());
        return *s;
    };
    const auto x = series("x"), v = series("v"), k = series("k"), y = series("y"), w = series("w"),
               m = series("m"), t = series("time");
    const double tol = exact ? 0 : 1e-15;  // CSV has 16 significant digits
    for (std::size_t i = 0; i < rows.size(); ++i) {
        CHECK(r.times[i] == rows[i].t);
        CHECK(t[i] == rows[i].t);
        CHECK(std::abs(x[i] - rows[i].values[0]) <= tol);
        CHECK(std::abs(v[i] - rows[i].values[1]) <= tol);
        CHECK(std::abs(y[i] + rows[i].values[0]) <= tol);
        CHECK(std::abs(w[i] - rows[i].values[1]) <= tol);
        CHECK(k[i] == 2.5);
        CHECK(m[i] == -2.5);
    }
    // the event: two rows at t = 0.5, x jumps by 1
    CHECK(r.times[5] == r.times[6]);
    CHECK(std::abs(x[6] - x[5] - 1) < 1e-12);
    CHECK(!r.series("z"));
    CHECK(!r.find("X"));
}

}  // namespace

TEST_CASE("reader: a .mat file written by make_writer, aliases and constants resolved") {
    TempDir dir;
    std::string error;
    auto r = read_results(write_file(dir, "r.mat"), error);
    REQUIRE_MESSAGE(r, error);
    check_scenario(*r, true);
    CHECK(r->descriptions[1] == "position [m]");
    CHECK(r->descriptions[0] == "Simulation time [s]");
    // the aliases share their variable's column
    CHECK(r->varying.size() == 2);
    CHECK(r->constants.size() == 1);
    CHECK(r->sources[4].sign == -1);
}

TEST_CASE("reader: a .csv file written by make_writer") {
    TempDir dir;
    std::string error;
    auto r = read_results(write_file(dir, "r.csv"), error);
    REQUIRE_MESSAGE(r, error);
    check_scenario(*r, false);
}

TEST_CASE("reader: a killed run's .tmp files hold the rows flushed") {
    TempDir dir;
    for (const char* name : {"r.mat", "r.csv"}) {
        std::string path = dir.file(name), error;
        write_and_get_killed(path);
        CHECK(!read_results(path, error));  // never renamed
        CHECK(error.find("cannot open") != std::string::npos);
        auto r = read_results(path + ".tmp", error);
        REQUIRE_MESSAGE(r, error);
        check_scenario(*r, std::string(name) == "r.mat");
    }
}

TEST_CASE("reader: special values and bare names in CSV") {
    TempDir dir;
    std::string path =
        dir.write("s.csv", "time,\"a \"\"b\"\", c\",d\r\n0,inf,-1e-300\r\n1,nan,-inf\r\n");
    std::string error;
    auto r = read_results(path, error);
    REQUIRE_MESSAGE(r, error);
    CHECK(r->names == std::vector<std::string>{"time", "a \"b\", c", "d"});
    auto a = *r->series("a \"b\", c"), d = *r->series("d");
    CHECK(std::isinf(a[0]));
    CHECK(std::isnan(a[1]));
    CHECK(d[0] == -1e-300);
    CHECK(d[1] == -INFINITY);
}

TEST_CASE("reader: what is not a result file is named so") {
    TempDir dir;
    std::string error;
    CHECK(!read_results(dir.file("none.mat"), error));
    CHECK(error.find("none.mat") != std::string::npos);
    CHECK(error.find("No such file") != std::string::npos);
    CHECK(!read_results(dir.write("r.txt", "time\n0\n"), error));
    CHECK(error.find(".mat or .csv") != std::string::npos);
    CHECK(!read_results(dir.write("text.mat", "time,x\n0,1\n"), error));
    CHECK(error.find("not a") != std::string::npos);
    CHECK(!read_results(dir.write("other.csv", "a,b\n0,1\n"), error));
    CHECK(error.find("not `time`") != std::string::npos);
    CHECK(!read_results(dir.write("empty.csv", ""), error));
    CHECK(error.find("empty") != std::string::npos);
    CHECK(!read_results(dir.write("ragged.csv", "time,x\n0,1\n1\n"), error));
    CHECK(error.find("line 3") != std::string::npos);
    CHECK(!read_results(dir.write("word.csv", "time,x\n0,one\n"), error));
    CHECK(error.find("`one`") != std::string::npos);
    std::filesystem::create_directories(dir.file("folder.csv"));
    CHECK(!read_results(dir.file("folder.csv"), error));
    CHECK(error.find("cannot read") != std::string::npos);
}

TEST_CASE("reader: every prefix of a file is refused or read, never a crash") {
    TempDir dir;
    for (const char* name : {"r.mat", "r.csv"}) {
        const std::string bytes = read_bytes(write_file(dir, name));
        const bool mat = std::string(name) == "r.mat";
        for (std::size_t n = 0; n < bytes.size(); ++n) {
            std::string error;
            const std::string prefix = bytes.substr(0, n);
            auto r = mat ? parse_mat_results(prefix, name, error)
                         : parse_csv_results(prefix, name, error);
            // a CSV cut after a whole line is a file with fewer rows; anything else is cut short
            const bool whole_lines = !mat && n > 0 && bytes[n - 1] == '\n';
            CHECK_MESSAGE(bool(r) == whole_lines, "prefix of ", n, " bytes: ", error);
            if (!r) {
                CHECK(error.find(name) != std::string::npos);
                CHECK((error.find("truncated") != std::string::npos || n == 0 ||
                       error.find("not a") != std::string::npos));
            }
        }
    }
}

TEST_CASE("reader: corrupted copies give a result or a message") {
    TempDir dir;
    std::mt19937 rng(7);
    for (const char* name : {"r.mat", "r.csv"}) {
        const std::string bytes = read_bytes(write_file(dir, name));
        const bool mat = std::string(name) == "r.mat";
        int refused = 0;
        for (int trial = 0; trial < 3000; ++trial) {
            std::string copy = bytes;
            int flips = 1 + static_cast<int>(rng() % 4);
            for (int f = 0; f < flips; ++f) {
                std::size_t at = rng() % copy.size();
                // header bytes get hostile values: sizes near the limits, signs
                const char hostile[] = {'\0', '\x7f', '\xff', '\x80', ',', '"', '\n', '-'};
                copy[at] = rng() % 2 ? hostile[rng() % sizeof hostile] : static_cast<char>(rng());
            }
            std::string error;
            auto r =
                mat ? parse_mat_results(copy, name, error) : parse_csv_results(copy, name, error);
            if (!r) {
                ++refused;
                CHECK(!error.empty());
            } else {
                // a result read is consistent with itself
                CHECK(r->names.size() == r->sources.size());
                for (const auto& n : r->names) {
                    auto s = r->series(n);
                    CHECK((s && s->size() == r->times.size()));
                }
            }
        }
        CHECK(refused > 0);
    }
}
