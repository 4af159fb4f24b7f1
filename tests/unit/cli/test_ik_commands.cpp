// `lbrm ik` and `lbrm linearize` at the command line: a target solved and its q put back
// through `lbrm fk`; the benchmark's summary line; the passive chain's modes (-1/tau for the
// six task-space modes); a model's eigenvalue; and every refusal with its code.
#include "runtime/cli/cli.hpp"
#include "runtime/cli/exit_codes.hpp"
#include "runtime/ik/pose_error.hpp"
#include "tests/unit/cli/cli_run.hpp"
#include "tests/unit/temp_dir.hpp"

#include <doctest/doctest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

using namespace lbrm;
using namespace lbrm::cli;

namespace {

using lbrm::cli::test::contains;
using lbrm::cli::test::Run;
using lbrm::cli::test::run;

const std::string iiwa = LBRM_SOURCE_DIR "/examples/robots/iiwa14.lbr";
const std::string rokviss = LBRM_SOURCE_DIR "/examples/rokviss/Rokviss.lbr";

/// The numbers after `label` on its line of `text` (empty if there is no such line).
std::vector<double> numbers_after(const std::string& text, const std::string& label) {
    std::vector<double> out;
    std::size_t pos = text.find(label);
    if (pos == std::string::npos) return out;
    std::istringstream line(text.substr(pos + label.size(), text.find('\n', pos) - pos - label.size()));
    double v;
    while (line >> v) out.push_back(v);
    return out;
}

std::string joined(const std::vector<double>& v) {
    std::string s;
    for (double x : v) {
        std::ostringstream one;
        one.precision(17);
        one << x;
        s += (s.empty() ? "" : ",") + one.str();
    }
    return s;
}

/// The real eigenvalues `print_linearization` lists after `from` (complex ones make the parse
/// fail: the value is followed by `+` or `-` then).
std::vector<double> eigenvalues_after(const std::string& text, const std::string& from) {
    std::vector<double> out;
    std::istringstream in(text.substr(text.find(from) == std::string::npos ? text.size() : text.find(from)));
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream words(line);
        int index = 0;
        double value = 0;
        std::string next;
        if (line.rfind("   ", 0) != 0 || line.rfind("       ", 0) == 0 || !(words >> index >> value >> next)) continue;
        if (next != "tau" && next != "neutral" && next != "unstable") {
            out.push_back(std::nan(""));  // a complex pair
            continue;
        }
        out.push_back(value);
    }
    return out;
}

}  // namespace

TEST_CASE("lbrm ik --target converges, and lbrm fk of its q gives the target back") {
    const std::vector<double> target = {0.3, 0.2, 0.8, 0.5, 0.4, 0.3};
    for (const char* method : {"lagrange", "passive"}) {
        CAPTURE(method);
        Run r = run({"ik", iiwa, "--target", joined(target), "--method", method});
        CAPTURE(r.out);
        CAPTURE(r.err);
        REQUIRE(r.code == exit_ok);
        CHECK(contains(r.out, std::string("IK by the ") + method + " method"));
        CHECK(contains(r.out, "result: converged"));
        const std::vector<double> q = numbers_after(r.out, "\nq: ");
        REQUIRE(q.size() == 7);
        const std::vector<double> error = numbers_after(r.out, "pose error: ");
        REQUIRE(error.size() == 6);
        for (double e : error) CHECK(std::abs(e) <= 1e-5);
        Run fk = run({"fk", iiwa, "--q", joined(q)});
        REQUIRE(fk.code == exit_ok);
        const std::vector<double> p = numbers_after(fk.out, "flange position: ");
        const std::vector<double> rpy = numbers_after(fk.out, "flange roll pitch yaw: ");
        REQUIRE(p.size() == 3);
        REQUIRE(rpy.size() == 3);
        for (int i = 0; i < 3; ++i) {
            CHECK(std::abs(p[static_cast<std::size_t>(i)] - target[static_cast<std::size_t>(i)]) <= 1e-5);
            CHECK(std::abs(rpy[static_cast<std::size_t>(i)] - target[static_cast<std::size_t>(i) + 3]) <= 1e-5);
        }
        // the rotation rows too, against R = Rz(yaw) Ry(pitch) Rx(roll)
        const Eigen::Matrix3d R = ik::roll_pitch_yaw(target[3], target[4], target[5]);
        for (int i = 0; i < 3; ++i) {
            const std::vector<double> row =
                numbers_after(fk.out, "flange rotation row " + std::to_string(i + 1) + ": ");
            REQUIRE(row.size() == 3);
            for (int j = 0; j < 3; ++j) CHECK(std::abs(row[static_cast<std::size_t>(j)] - R(i, j)) <= 1e-5);
        }
    }
}

TEST_CASE("lbrm ik: a target out of reach exits 1 with the closest configuration") {
    Run r = run({"ik", iiwa, "--target", "2,0,2,0,0,0", "--method", "passive", "--max-attempts", "2"});
    CHECK(r.code == 1);
    CHECK(contains(r.out, "result: not converged, the closest configuration found is printed"));
    CHECK(numbers_after(r.out, "\nq: ").size() == 7);
}

TEST_CASE("lbrm ik --sample 5 prints the ik-benchmark line") {
    lbrm::test::TempDir dir("ik_cli");
    const std::string dump = dir.file("results.txt");
    Run r = run({"ik", iiwa, "--sample", "5", "--dump-results", dump});
    CAPTURE(r.out);
    CAPTURE(r.err);
    REQUIRE(r.code == exit_ok);
    CHECK(contains(r.out, "random set of 5 targets (random seed 1), lagrange method"));
    const std::size_t at = r.out.find("ik-benchmark: success=");
    REQUIRE(at != std::string::npos);
    const std::string line = r.out.substr(at, r.out.find('\n', at) - at);
    CAPTURE(line);
    CHECK(std::strtod(line.c_str() + std::string("ik-benchmark: success=").size(), nullptr) == 100.0);
    for (const char* key : {" mean_ms=", " median_ms=", " p95_ms=", " mean_iter=", " limit_violations=0"})
        CHECK(contains(line, key));
    // the dump: a line per target, the q drawn (7), the target (3 + 9), the solution (7),
    // converged, within limits, the error (6), steps, Newton iterations, attempts
    std::ifstream in(dump);
    std::string text_line;
    int rows = 0;
    while (std::getline(in, text_line)) {
        if (text_line.empty() || text_line[0] == '#') continue;
        std::istringstream words(text_line);
        std::vector<double> v;
        double x;
        while (words >> x) v.push_back(x);
        REQUIRE(v.size() == 7 + 12 + 7 + 2 + 6 + 3);
        CHECK(v[26] == 1);  // converged
        CHECK(v[27] == 1);  // within limits
        ++rows;
    }
    CHECK(rows == 5);
    // the unreachable set prints the distance left, and the same seed the same figures
    r = run({"ik", iiwa, "--sample", "2", "--set", "unreachable", "--distance", "2", "--method",
             "passive", "--max-attempts", "2"});
    REQUIRE(r.code == exit_ok);
    CHECK(contains(r.out, "ik-benchmark: success=0.00"));
    const std::vector<double> left = numbers_after(r.out, "distance left to the target (mean): ");
    REQUIRE(!left.empty());
    CHECK(left[0] > 1.0);
    CHECK(left[0] < 1.3);
}

TEST_CASE("lbrm ik --method passive --linearize: six task-space modes at -1/tau") {
    Run r = run({"ik", iiwa, "--target", "0.3,0.2,0.8,0.5,0.4,0.3", "--method", "passive",
                 "--linearize"});
    CAPTURE(r.out);
    CAPTURE(r.err);
    REQUIRE(r.code == exit_ok);
    REQUIRE(contains(r.out, "passive chain at the solution"));
    CHECK(contains(r.out, "7 states"));
    std::vector<double> ev = eigenvalues_after(r.out, "passive chain at the solution");
    REQUIRE(ev.size() == 7);
    // slowest first: the null-space mode (no joint springs: about 0), then six near
    // -1/tau = -100: -sigma / (d + tau sigma), sigma an eigenvalue of J'KJ, just above -100
    CHECK(std::abs(ev[0]) < 1);
    for (std::size_t k = 1; k < 7; ++k) {
        CAPTURE(k);
        CHECK(ev[k] > -100.5);
        CHECK(ev[k] < -85);
    }
    // a slower target damper moves them: tau = 0.02 gives about -50
    r = run({"ik", iiwa, "--target", "0.3,0.2,0.8,0.5,0.4,0.3", "--method", "passive",
             "--linearize", "--modify", "tau = 0.02"});
    REQUIRE(r.code == exit_ok);
    ev = eigenvalues_after(r.out, "passive chain at the solution");
    REQUIRE(ev.size() == 7);
    for (std::size_t k = 1; k < 7; ++k) {
        CHECK(ev[k] > -50.5);
        CHECK(ev[k] < -40);
    }
}

TEST_CASE("lbrm ik --method passive-bodies --linearize: the task-space modes cluster at -1/tau") {
    Run r = run({"ik", iiwa, "--target", "0.3,0.2,0.8,0.5,0.4,0.3", "--method", "passive-bodies",
                 "--linearize"});
    CAPTURE(r.out);
    CAPTURE(r.err);
    REQUIRE(r.code == exit_ok);
    CHECK(contains(r.out, "14 states"));  // q and the joint speeds of the arm's bodies
    std::vector<double> ev = eigenvalues_after(r.out, "passive chain at the solution");
    REQUIRE(ev.size() == 14);
    // the self-motion (no joint springs: about 0), then the six task-space modes and the
    // self-motion's speed at -1/tau = -20 (tau = 0.05); every other mode is faster
    CHECK(std::abs(ev[0]) < 0.1);
    for (std::size_t k = 1; k < 7; ++k) {
        CAPTURE(k);
        CHECK(ev[k] > -21);
        CHECK(ev[k] < -19);
    }
    for (std::size_t k = 7; k < 14; ++k) CHECK(ev[k] < -19);
}

TEST_CASE("lbrm linearize prints a model's eigenvalue, --matrix its A") {
    const std::string model = LBRM_SOURCE_DIR "/tests/sim/exponential_decay.lbr";
    Run r = run({"linearize", model, "--matrix"});
    CAPTURE(r.out);
    CAPTURE(r.err);
    REQUIRE(r.code == exit_ok);
    CHECK(contains(r.out, "linearized at t = 0: 1 states"));
    std::vector<double> ev = eigenvalues_after(r.out, "eigenvalues");
    REQUIRE(ev.size() == 1);
    CHECK(ev[0] == doctest::Approx(-0.7).epsilon(1e-5));
    CHECK(contains(r.out, "tau = 1.429 s"));
    const std::vector<double> a = numbers_after(r.out, "  x:");
    REQUIRE(a.size() == 1);
    CHECK(a[0] == doctest::Approx(-0.7).epsilon(1e-5));
    // with k changed, and later in the run (a linear model: the same there)
    r = run({"linearize", model, "--at", "1.5", "--start-value", "k=3"});
    REQUIRE(r.code == exit_ok);
    CHECK(contains(r.out, "linearized at t = 1.5"));
    ev = eigenvalues_after(r.out, "eigenvalues");
    REQUIRE(ev.size() == 1);
    CHECK(ev[0] == doctest::Approx(-3).epsilon(1e-5));
}

TEST_CASE("lbrm ik --trajectory: every sample converges from the last one, and -o has them all") {
    lbrm::test::TempDir dir("ik_traj");
    const std::string command = (dir.path / "command.csv").string();
    {
        // the LBR 3's flange where q_begin puts it, then moved 5 cm along y in 0.2 s
        std::ofstream f(command);
        f << "# t, x, y, z, roll, pitch, yaw\n";
        f << "time,x,y,z,roll,pitch,yaw\n";
        f << "0,0.21033998820976718,0,1.0090787294275987,0,0.3,0\n";
        f << "0.2,0.21033998820976718,0.05,1.0090787294275987,0,0.3,0.1\n";
    }
    const std::string out = (dir.path / "q.csv").string();
    const std::string lbr3 = LBRM_SOURCE_DIR "/examples/lbr3/Lbr3Symmetric.lbr";
    Run r = run({"ik", lbr3, "--trajectory", command, "--sample-period", "0.01", "--seed",
                 "0,0.3,0,-1.2,0,0.6,0", "-o", out});
    CAPTURE(r.out);
    CAPTURE(r.err);
    REQUIRE(r.code == exit_ok);
    CHECK(contains(r.out, "21 samples every 0.01 s"));
    CHECK(contains(r.out, "ik-online: samples=21 converged=21 "));
    std::ifstream in(out);
    std::string line;
    std::vector<std::vector<double>> rows;
    std::getline(in, line);
    CHECK(line == "time,q1,q2,q3,q4,q5,q6,q7,converged");
    while (std::getline(in, line)) {
        std::vector<double> row;
        std::istringstream cells(line);
        std::string cell;
        while (std::getline(cells, cell, ',')) row.push_back(std::stod(cell));
        rows.push_back(row);
    }
    REQUIRE(rows.size() == 21);
    // each sample's q puts the flange on the command (lbrm fk), and the arm moves little
    // between samples (the criterion is the distance from the last solution)
    for (std::size_t k : {std::size_t{0}, std::size_t{10}, std::size_t{20}}) {
        std::vector<double> q(rows[k].begin() + 1, rows[k].begin() + 8);
        Run fk = run({"fk", lbr3, "--q", joined(q)});
        std::vector<double> p = numbers_after(fk.out, "flange position:");
        REQUIRE(p.size() == 3);
        CHECK(std::abs(p[1] - 0.05 * static_cast<double>(k) / 20) < 1e-9);
        CHECK(rows[k].back() == 1);
    }
    for (std::size_t k = 1; k < rows.size(); ++k)
        for (int j = 1; j <= 7; ++j) CHECK(std::abs(rows[k][j] - rows[k - 1][j]) < 0.05);
}

/// The number after `key=` on the `ik-online:` line of `text` (NaN if there is none).
double online_field(const std::string& text, const std::string& key) {
    std::size_t line = text.find("ik-online:");
    if (line == std::string::npos) return std::nan("");
    std::size_t pos = text.find(" " + key + "=", line);
    if (pos == std::string::npos || pos > text.find('\n', line)) return std::nan("");
    return std::stod(text.substr(pos + key.size() + 2));
}

/// Runs of `lbrm ik --trajectory` on the LBR 3 over a 0.2 s command sampled every 10 ms (21
/// samples, a sidestep with a turn), each checked to converge to 1e-9; their -o files by name.
struct OnlineRuns {
    lbrm::test::TempDir dir;
    std::string command;
    explicit OnlineRuns(const char* name) : dir(name) {
        command = dir.write("command.csv",
                            "time,x,y,z,roll,pitch,yaw\n"
                            "0,0.21033998820976718,0,1.0090787294275987,0,0.3,0\n"
                            "0.2,0.21033998820976718,0.05,1.0090787294275987,0,0.3,0.1\n");
    }
    /// stdout of a run with the options `more`, its joint angles written to `out`
    std::string run_with(const std::vector<std::string>& more, const std::string& out) {
        const std::string lbr3 = LBRM_SOURCE_DIR "/examples/lbr3/Lbr3Symmetric.lbr";
        std::vector<std::string> args = {"ik", lbr3, "--trajectory", command, "--sample-period", "0.01",
                                         "--seed", "0,0.3,0,-1.2,0,0.6,0", "-o", (dir.path / out).string()};
        args.insert(args.end(), more.begin(), more.end());
        Run r = run(args);
        CAPTURE(r.out);
        CAPTURE(r.err);
        REQUIRE(r.code == exit_ok);
        CHECK(online_field(r.out, "converged") == 21);
        CHECK(online_field(r.out, "max_error") < 1e-9);
        return r.out;
    }
    std::string file(const std::string& name) const {
        std::ifstream in(dir.path / name);
        std::stringstream all;
        all << in.rdbuf();
        return all.str();
    }
};

TEST_CASE("lbrm ik --trajectory: the sampled speed and acceleration criteria calm the self-motion") {
    OnlineRuns runs("ik_criteria");
    auto online = [&](const std::vector<std::string>& more, const std::string& out) {
        return runs.run_with(more, out);
    };
    auto file = [&](const std::string& name) { return runs.file(name); };
    const std::string none = online({}, "none.csv");
    // zero weights: the same joint angles to the last bit as without the options
    online({"--speed-weight", "0", "--acceleration-weight", "0"}, "zero.csv");
    CHECK(file("none.csv").size() > 1000);
    CHECK(file("zero.csv") == file("none.csv"));
    // the printed RMS speed is that of the solutions written (rows: time, q1..q7, converged)
    {
        std::istringstream rows(file("none.csv"));
        std::string line;
        std::getline(rows, line);
        std::vector<std::vector<double>> q;
        while (std::getline(rows, line)) {
            std::vector<double> row;
            std::istringstream cells(line);
            std::string cell;
            while (std::getline(cells, cell, ',')) row.push_back(std::stod(cell));
            q.emplace_back(row.begin() + 1, row.begin() + 8);
        }
        REQUIRE(q.size() == 21);
        double sum = 0;
        for (std::size_t k = 1; k < q.size(); ++k)
            for (std::size_t j = 0; j < 7; ++j) sum += std::pow((q[k][j] - q[k - 1][j]) / 0.01, 2);
        CHECK(online_field(none, "rms_qd") == doctest::Approx(std::sqrt(sum / 20)).epsilon(1e-3));
    }
    // the pose command fixes six of the seven joint speeds: the criteria act on the self-motion
    // (W = T^2 = 1e-4 would match the always-present pull to the last solution; W = T^4 for the
    // acceleration)
    const std::string speed = online({"--speed-weight", "1e-2"}, "speed.csv");
    const std::string acceleration = online({"--acceleration-weight", "1e-6"}, "acceleration.csv");
    CAPTURE(none);
    CAPTURE(speed);
    CAPTURE(acceleration);
    CHECK(online_field(speed, "rms_self_qd") < 0.75 * online_field(none, "rms_self_qd"));
    CHECK(online_field(acceleration, "rms_self_qdd") < 0.2 * online_field(none, "rms_self_qdd"));
    // the whole motion follows the command: within a few percent of the run without criteria
    CHECK(online_field(acceleration, "rms_qd") == doctest::Approx(online_field(none, "rms_qd")).epsilon(0.02));
    CHECK(file("acceleration.csv") != file("none.csv"));
}

TEST_CASE("lbrm ik --trajectory: the drive-power and base-reaction criteria lower what they weigh") {
    OnlineRuns runs("ik_dynamic_criteria");
    auto online = [&](const std::vector<std::string>& more, const std::string& out) {
        return runs.run_with(more, out);
    };
    auto file = [&](const std::string& name) { return runs.file(name); };
    const std::string plain = online({}, "plain.csv");
    CHECK(!contains(plain, "rms_power"));  // no dynamics in the model unless asked
    // zero weights: the dynamics only reported, the same motion
    const std::string zero = online({"--power-weight", "0", "--base-weight", "0"}, "zero.csv");
    CHECK(file("zero.csv") == file("plain.csv"));
    CHECK(contains(zero, "drive power RMS"));
    // the arm holds itself up: the base carries its weight, about 13.1 kg
    CHECK(online_field(zero, "rms_base_force") == doctest::Approx(13.1 * 9.81).epsilon(0.1));
    // the criteria trade the self-motion for what they weigh (measured: power 3.33 -> 2.67 W,
    // base torque 14.9 -> 5.9 N m; in orbit, no gravity, the base force 16.1 -> 3.9 N)
    const std::string power = online({"--power-weight", "1e-6"}, "power.csv");
    CHECK(online_field(power, "rms_power") < 0.9 * online_field(zero, "rms_power"));
    const std::string base = online({"--base-weight", "1e-6"}, "base.csv");
    CHECK(online_field(base, "rms_base_torque") < 0.5 * online_field(zero, "rms_base_torque"));
    const std::string orbit0 = online({"--base-weight", "0", "--gravity", "0,0,0"}, "orbit0.csv");
    const std::string orbit = online({"--base-weight", "1e-3", "--gravity", "0,0,0"}, "orbit.csv");
    CHECK(online_field(orbit0, "rms_base_force") < 0.2 * online_field(zero, "rms_base_force"));
    CHECK(online_field(orbit, "rms_base_force") < 0.5 * online_field(orbit0, "rms_base_force"));
    // the pose follows the command all the same
    CHECK(online_field(orbit, "max_error") < 1e-9);
}

TEST_CASE("lbrm ik and lbrm linearize: refusals and their codes") {
    lbrm::test::TempDir dir("ik_cli");
    auto refused = [](const std::vector<std::string>& args, const std::string& code, int exit) {
        Run r = run(args);
        CAPTURE(args.size() > 2 ? args[2] : "");
        CAPTURE(r.err);
        CHECK(r.code == exit);
        CHECK(contains(r.err, "[" + code + "]"));
        return r.err;
    };
    const std::string t = "0.3,0.2,0.8,0.5,0.4,0.3";
    // L101: options that are malformed or contradict each other
    CHECK(contains(refused({"ik", iiwa, "--target", t, "--method", "newton"}, "L101", exit_usage),
                   "`newton` is not a method"));
    refused({"ik", iiwa}, "L101", exit_usage);
    refused({"ik", iiwa, "--target", t, "--sample", "3"}, "L101", exit_usage);
    refused({"ik", iiwa, "--target", "0.3,0.2,0.8"}, "L101", exit_usage);
    refused({"ik", iiwa, "--target", t, "--seed", "0,0"}, "L101", exit_usage);
    refused({"ik", iiwa, "--target", t, "--tolerance", "-1"}, "L101", exit_usage);
    refused({"ik", iiwa, "--target", t, "--max-attempts", "0"}, "L101", exit_usage);
    refused({"ik", iiwa, "--target", t, "--backend", "gpu"}, "L101", exit_usage);
    refused({"ik", iiwa, "--sample", "0"}, "L101", exit_usage);
    refused({"ik", iiwa, "--sample", "3", "--set", "far"}, "L101", exit_usage);
    refused({"ik", iiwa, "--sample", "3", "--distance", "-2"}, "L101", exit_usage);
    refused({"ik", iiwa, "--trajectory", (dir.path / "none.csv").string()}, "L101", exit_usage);
    refused({"ik", iiwa, "--target", t, "--sample-period", "0.01"}, "L101", exit_usage);
    refused({"ik", iiwa, "--target", t, "--posture-weight", "1"}, "L101", exit_usage);
    CHECK(contains(refused({"ik", iiwa, "--target", t, "--speed-weight", "1"}, "L101", exit_usage),
                   "--speed-weight goes with --trajectory"));
    CHECK(contains(refused({"ik", iiwa, "--sample", "2", "--acceleration-weight", "1"}, "L101", exit_usage),
                   "--acceleration-weight goes with --trajectory"));
    CHECK(contains(refused({"ik", iiwa, "--target", t, "--base-weight", "1"}, "L101", exit_usage),
                   "--base-weight goes with --trajectory"));
    {
        const std::string bad = (dir.path / "bad.csv").string();
        std::ofstream(bad) << "t,x,y,z,roll,pitch,yaw\n0,1,2,3,0,0,0\n0.1,1,2\n";
        CHECK(contains(refused({"ik", iiwa, "--trajectory", bad}, "L101", exit_usage),
                       "bad.csv:3: 3 numbers, a row has 7"));
        std::ofstream(bad) << "0,1,2,3,0,0,0\n0,1,2,3,0,0,0\n";
        CHECK(contains(refused({"ik", iiwa, "--trajectory", bad}, "L101", exit_usage),
                       "bad.csv:2: time 0 does not increase"));
        std::ofstream(bad) << "0,1,2,3,0,0,0\n0.1,1,2,3,0,0,0\n";
        CHECK(contains(refused({"ik", iiwa, "--trajectory", bad, "--speed-weight", "-1"}, "L101", exit_usage),
                       "--speed-weight: `-1` is not a number >= 0"));
        CHECK(contains(refused({"ik", iiwa, "--trajectory", bad, "--acceleration-weight", "x"}, "L101",
                               exit_usage),
                       "--acceleration-weight: `x` is not a number >= 0"));
        refused({"ik", iiwa, "--trajectory", bad, "--acceleration-weight", "inf"}, "L101", exit_usage);
        refused({"ik", iiwa, "--trajectory", bad, "--method", "passive", "--speed-weight", "1"}, "L101",
                exit_usage);
        CHECK(contains(refused({"ik", iiwa, "--trajectory", bad, "--gravity", "0,0,0"}, "L101", exit_usage),
                       "--gravity goes with --power-weight or --base-weight"));
        CHECK(contains(refused({"ik", iiwa, "--trajectory", bad, "--base-weight", "1", "--gravity", "0,0"},
                               "L101", exit_usage),
                       "--gravity gx,gy,gz"));
        refused({"ik", iiwa, "--trajectory", bad, "--power-weight", "-2"}, "L101", exit_usage);
    }
    CHECK(contains(refused({"ik", iiwa, "--target", t, "--linearize"}, "L101", exit_model),
                   "--method passive"));
    // L102: arms the methods do not handle
    CHECK(contains(refused({"ik", rokviss, "--target", t}, "L102", exit_model),
                   "at least 6 joints (the arm has 2)"));
    const std::string slide = dir.write("slide.lbr", R"(model Slide
  extends Lbrm.Robots.Arms.SerialArm(n = 2,
    jointType = {Lbrm.Robots.Arms.JointType.Revolute, Lbrm.Robots.Arms.JointType.Prismatic},
    r = {{0, 0, 0.5}, {0, 0, 0.3}}, R = {identity(3), identity(3)}, m = {1, 1},
    r_CM = {{0, 0, 0.25}, {0, 0, 0.1}}, I = {identity(3) * 0.01, identity(3) * 0.01},
    useAxisFlange = false);
end Slide;
)");
    CHECK(contains(refused({"ik", slide, "--target", t, "--method", "passive"}, "L102", exit_model),
                   "prismatic"));
    // L103: target sets that cannot be drawn
    CHECK(contains(refused({"ik", iiwa, "--sample", "3", "--set", "singular", "--elbow", "9"}, "L103",
                           exit_model),
                   "joint 9"));
    const std::string free_arm = dir.write("free.lbr", R"(model Free
  extends Lbrm.Robots.Arms.SerialArm(n = 2, r = {{0, 0, 0.5}, {0, 0, 0.3}},
    R = {[1, 0, 0; 0, 0, -1; 0, 1, 0], identity(3)}, m = {1, 1},
    r_CM = {{0, 0, 0.25}, {0, 0, 0.1}}, I = {identity(3) * 0.01, identity(3) * 0.01},
    useAxisFlange = false);
end Free;
)");
    CHECK(contains(refused({"ik", free_arm, "--sample", "2", "--method", "passive"}, "L103", exit_model),
                   "has no limits"));
    // L104: nothing to linearize
    const std::string algebraic = dir.write("algebraic.lbr",
                                            "model Algebraic\n  Real y;\nequation\n  y = 2 * time;\n"
                                            "end Algebraic;\n");
    CHECK(contains(refused({"linearize", algebraic}, "L104", exit_model), "no states"));
    // L105: --at not a time at or after the start
    const std::string model = LBRM_SOURCE_DIR "/tests/sim/exponential_decay.lbr";
    refused({"linearize", model, "--at", "-1"}, "L105", exit_usage);
    refused({"linearize", model, "--at", "soon"}, "L105", exit_usage);
    refused({"linearize", model, "--at", "nan"}, "L105", exit_usage);
}
