// ik_peer: Orocos KDL's position IK on the benchmark's target sets (ik_targets.hpp), the
// side-by-side peer of lbrm's IK (issue 6). Every IK starts from the mid-limit seed; a target is
// solved when each of the 6 components of KDL::diff(FK(q), target) (m, rad) is within eps and q
// holds every joint limit. The stopping rule is an iteration budget, not wall time, so runs are
// deterministic and CI can run them on any machine.
//
//   ik_peer CHAIN --set random|singular|unreachable --samples N --random-seed S
//           --solver nr_jl|nr_jl_rr|lma [--max-iterations K] [--attempt-iterations R]
//           [--eps E] [--elbow J] [--distance D] [--further] [--rotation-weight W]
//           [--dump-targets FILE]
//
// Solvers (all with ChainFkSolverPos_recursive; NR_JL with ChainIkSolverVel_pinv):
//   nr_jl     TRAC-IK's benchmark of KDL (trac_ik_examples/src/ik_tests.cpp): NR_JL built with
//             maxiter 1, called again from its own last result until it converges or the
//             budget of K Newton steps is spent (TRAC-IK: until 5 ms have passed). Calls of
//             maxiter 1 chained this way are NR_JL's own loop, one step each, so K counts steps.
//   nr_jl_rr  the same with random restarts (TRAC-IK's "KDL-RR", kdl_tl.cpp): a new seed
//             uniform within the limits when a step leaves q unchanged (|dq| <= FLT_EPSILON,
//             stuck at a limit) or, when R > 0, after R steps since the last (re)start.
//   lma       ChainIkSolverPos_LMA, weights 1 on the position and W (1; KDL's default is 0.01)
//             on the rotation components, its own eps and maxiter K; it ignores joint limits,
//             so a result outside them counts as a violation (and a failure).
// --distance and --further shape the unreachable set (ik_targets.hpp), --elbow the singular one.
// On the unreachable set the Newton solvers report their last iterate (after a restart: that of
// the last attempt), as KDL and TRAC-IK return it.
// K defaults to 1000 for the Newton solvers and 500 (KDL's default) for LMA. TRAC-IK's 5 ms
// hold about 450 steps at the 11 us per step measured on this shared 2-core machine (the program
// prints its measured time per step), 1000 to 1700 at the 3 to 5 us of a desktop; plain nr_jl
// hardly gains past 300 steps (500 iiwa targets: 36.6 % at 300, 37.8 % at 1000, 38.6 % at
// 3000), the restarting loop does (77.0, 88.6, 92.4 %).
//
// Output: the set, success rate, time (std::chrono::steady_clock, ms per target; all targets,
// and the successful ones as TRAC-IK averages), iterations, limit violations, for the
// unreachable set the distance left and the best possible one, bracketed (closest_distance above,
// |target - shoulder| - reach below, ik_targets.hpp; not timed); then one line
//   ik-benchmark: success=<percent> mean_ms=<x> median_ms=<x> p95_ms=<x> mean_iter=<x>
//   limit_violations=<n>
// Exit status 64 on a usage error, 65 on a bad chain file.
#include "ik_targets.hpp"
#include "kdl_chain.hpp"

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>

#include <algorithm>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

namespace {

using lbrm::ikbench::Limits;
using lbrm::ikbench::Set;
using lbrm::ikbench::Target;

enum class Solver { nr_jl, nr_jl_rr, lma };

struct Options {
    std::string chain_path, set_name = "random", solver_name = "nr_jl", dump_path;
    int samples = 1000;
    std::uint64_t seed = 1;
    long max_iterations = -1;  // -1: the solver's default
    long attempt_iterations = 0;
    double eps = 1e-5, distance = 1.5, rotation_weight = 1;
    bool further = false;
    unsigned elbow = 4;
};

[[noreturn]] void usage(const std::string& what) {
    std::fprintf(stderr,
                 "ik_peer: error: %s\nusage: ik_peer CHAIN --set random|singular|unreachable "
                 "--samples N --random-seed S --solver nr_jl|nr_jl_rr|lma [--max-iterations K] "
                 "[--attempt-iterations R] [--eps E] [--elbow J] [--distance D] [--further] "
                 "[--rotation-weight W] [--dump-targets FILE]\n",
                 what.c_str());
    std::exit(64);
}

Options parse(int argc, char** argv) {
    Options o;
    std::string flag;
    auto value = [&](int& i) -> std::string {
        if (i + 1 >= argc) usage(flag + " needs a value");
        return argv[++i];
    };
    auto integer = [&](int& i, long min) {
        std::string text = value(i);
        char* end = nullptr;
        long v = std::strtol(text.c_str(), &end, 10);
        if (text.empty() || *end || v < min)
            usage(flag + ": expected an integer >= " + std::to_string(min) + ", got `" + text +
                  "`");
        return v;
    };
    auto real = [&](int& i, bool zero_ok) {
        std::string text = value(i);
        char* end = nullptr;
        double v = std::strtod(text.c_str(), &end);
        if (text.empty() || *end || !(v > 0 || (zero_ok && v == 0)))
            usage(flag + ": expected a " + (zero_ok ? "non-negative" : "positive") +
                  " number, got `" + text + "`");
        return v;
    };
    for (int i = 1; i < argc; ++i) {
        flag = argv[i];
        if (flag == "--set") o.set_name = value(i);
        else if (flag == "--solver") o.solver_name = value(i);
        else if (flag == "--samples") o.samples = static_cast<int>(integer(i, 1));
        else if (flag == "--random-seed") o.seed = static_cast<std::uint64_t>(integer(i, 0));
        else if (flag == "--max-iterations") o.max_iterations = integer(i, 1);
        else if (flag == "--attempt-iterations") o.attempt_iterations = integer(i, 0);
        else if (flag == "--elbow") o.elbow = static_cast<unsigned>(integer(i, 1));
        else if (flag == "--dump-targets") o.dump_path = value(i);
        else if (flag == "--eps") o.eps = real(i, false);
        else if (flag == "--distance") o.distance = real(i, false);
        else if (flag == "--further") o.further = true;
        else if (flag == "--rotation-weight") o.rotation_weight = real(i, true);
        else if (!flag.empty() && flag[0] == '-') usage("unknown option `" + flag + "`");
        else if (o.chain_path.empty()) o.chain_path = flag;
        else usage("a second chain file `" + flag + "`");
    }
    if (o.chain_path.empty()) usage("no chain file");
    return o;
}

Solver parse_solver(const std::string& name) {
    if (name == "nr_jl") return Solver::nr_jl;
    if (name == "nr_jl_rr") return Solver::nr_jl_rr;
    if (name == "lma") return Solver::lma;
    usage("unknown solver `" + name + "` (nr_jl, nr_jl_rr, lma)");
}

KDL::JntArray to_jnt(const std::vector<double>& v) {
    KDL::JntArray q(static_cast<unsigned>(v.size()));
    for (std::size_t j = 0; j < v.size(); ++j) q(j) = v[j];
    return q;
}

/// The largest of the 6 pose-error components at q (m, rad).
double pose_error(KDL::ChainFkSolverPos_recursive& fk, const KDL::JntArray& q,
                  const KDL::Frame& target) {
    KDL::Frame f;
    fk.JntToCart(q, f);
    KDL::Twist e = KDL::diff(f, target);
    double worst = 0;
    for (int i = 0; i < 6; ++i) worst = std::max(worst, std::abs(e[i]));
    return worst;
}

struct Outcome {
    KDL::JntArray q;
    long iterations = 0;
    long restarts = 0;
};

/// NR_JL from seed, one Newton step per call (the file comment's nr_jl and nr_jl_rr).
class NewtonLoop {
public:
    NewtonLoop(const KDL::Chain& chain, const Limits& limits, double eps)
        : limits_(limits), fk_(chain), vel_(chain),
          solver_(chain, to_jnt(limits.lower), to_jnt(limits.upper), fk_, vel_, 1, eps) {}

    Outcome solve(const KDL::JntArray& seed, const KDL::Frame& target, long budget,
                  bool restarts, long attempt_budget, std::mt19937_64& rng) {
        Outcome out;
        KDL::JntArray q = seed, next(seed.rows());
        long in_attempt = 0;
        while (true) {
            // With maxiter 1, success means the check passed before any step: next == q.
            if (solver_.CartToJnt(q, target, next) >= 0) {
                out.q = next;
                return out;
            }
            ++out.iterations;
            ++in_attempt;
            if (out.iterations >= budget) break;
            if (restarts) {
                bool stuck = (next.data - q.data).cwiseAbs().maxCoeff() <= FLT_EPSILON;
                if (stuck || (attempt_budget > 0 && in_attempt >= attempt_budget)) {
                    next = lbrm::ikbench::draw_within(limits_, rng);
                    in_attempt = 0;
                    ++out.restarts;
                }
            }
            q = next;
        }
        out.q = next;  // after the last step, unchecked by the solver (checked by the caller)
        return out;
    }

private:
    const Limits& limits_;
    KDL::ChainFkSolverPos_recursive fk_;
    KDL::ChainIkSolverVel_pinv vel_;
    KDL::ChainIkSolverPos_NR_JL solver_;
};

double percentile(std::vector<double> v, double p) {  // nearest rank
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    std::size_t rank = static_cast<std::size_t>(std::ceil(p / 100 * static_cast<double>(v.size())));
    return v[std::min(v.size(), std::max<std::size_t>(rank, 1)) - 1];
}

double mean(const std::vector<double>& v) {
    if (v.empty()) return NAN;
    double s = 0;
    for (double x : v) s += x;
    return s / static_cast<double>(v.size());
}

void dump_targets(const std::string& path, const std::vector<Target>& targets) {
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) usage("--dump-targets: cannot write `" + path + "`");
    std::fprintf(f, "# per target: q (drawn joint vector), then the target pose: x y z (m) and "
                    "the rotation matrix row by row\n");
    for (const Target& t : targets) {
        for (unsigned j = 0; j < t.q.rows(); ++j) std::fprintf(f, "%.17g ", t.q(j));
        std::fprintf(f, "%.17g %.17g %.17g", t.pose.p.x(), t.pose.p.y(), t.pose.p.z());
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) std::fprintf(f, " %.17g", t.pose.M(r, c));
        std::fprintf(f, "\n");
    }
    std::fclose(f);
}

}  // namespace

int main(int argc, char** argv) {
    Options o = parse(argc, argv);
    Solver solver = parse_solver(o.solver_name);
    Set set = Set::random;
    try {
        set = lbrm::ikbench::parse_set(o.set_name);
    } catch (const std::exception& e) {
        usage(e.what());
    }
    lbrm::robot::Chain file_chain;
    Limits limits;
    KDL::Chain chain;
    lbrm::ikbench::TargetSet targets;
    try {
        file_chain = lbrm::robot::read_chain(o.chain_path);
        limits = lbrm::ikbench::limits_of(file_chain, o.chain_path);
        chain = lbrm::robot::kdl_chain(file_chain);
        targets = lbrm::ikbench::make_targets(chain, limits, set, o.samples, o.seed, o.elbow,
                                                 o.distance, o.further);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ik_peer: error: %s\n", e.what());
        return 65;
    }
    if (!o.dump_path.empty()) dump_targets(o.dump_path, targets.targets);
    const long budget =
        o.max_iterations > 0 ? o.max_iterations : solver == Solver::lma ? 500 : 1000;

    const unsigned n = chain.getNrOfJoints();
    KDL::ChainFkSolverPos_recursive fk(chain);
    KDL::JntArray seed = to_jnt(limits.mid());
    std::unique_ptr<NewtonLoop> newton;
    std::unique_ptr<KDL::ChainIkSolverPos_LMA> lma;
    if (solver == Solver::lma) {
        Eigen::Matrix<double, 6, 1> weights;
        weights << 1, 1, 1, o.rotation_weight, o.rotation_weight, o.rotation_weight;
        lma = std::make_unique<KDL::ChainIkSolverPos_LMA>(chain, weights, o.eps,
                                                          static_cast<int>(budget));
    } else {
        newton = std::make_unique<NewtonLoop>(chain, limits, o.eps);
    }

    std::vector<double> ms, ms_solved, iterations, left, left_bound, left_best;
    int solved = 0, violations = 0;
    long restarts = 0;
    double total_ms = 0;
    long total_iterations = 0;
    for (std::size_t i = 0; i < targets.targets.size(); ++i) {
        const Target& t = targets.targets[i];
        // Restart seeds depend on the target's index only, not on earlier targets.
        std::mt19937_64 restart_rng(o.seed * 0x9E3779B97F4A7C15ULL + i + 1);
        Outcome out;
        auto start = std::chrono::steady_clock::now();
        if (lma) {
            out.q = KDL::JntArray(n);
            lma->CartToJnt(seed, t.pose, out.q);
            out.iterations = lma->lastNrOfIter;
        } else {
            out = newton->solve(seed, t.pose, budget, solver == Solver::nr_jl_rr,
                                o.attempt_iterations, restart_rng);
        }
        double elapsed =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        bool within = limits.holds(out.q);
        bool ok = within && pose_error(fk, out.q, t.pose) <= o.eps;
        violations += !within;
        solved += ok;
        restarts += out.restarts;
        ms.push_back(elapsed);
        if (ok) ms_solved.push_back(elapsed);
        iterations.push_back(static_cast<double>(out.iterations));
        total_ms += elapsed;
        total_iterations += out.iterations;
        if (set == Set::unreachable) {
            KDL::Frame f;
            fk.JntToCart(out.q, f);
            left.push_back((f.p - t.pose.p).Norm());
            left_bound.push_back(std::max(0.0, (t.pose.p - t.shoulder).Norm() - targets.reach));
            left_best.push_back(lbrm::ikbench::closest_distance(chain, limits, t, 4, o.seed + i));
        }
    }

    const double count = static_cast<double>(targets.targets.size());
    const double success = 100.0 * solved / count;
    std::printf("ik_peer: %s (%u joints, %s -> %s), set %s, %d targets, seed %llu, solver %s\n",
                file_chain.name.c_str(), n, file_chain.base.c_str(), file_chain.tip.c_str(),
                o.set_name.c_str(), o.samples, static_cast<unsigned long long>(o.seed),
                o.solver_name.c_str());
    if (solver == Solver::lma)
        std::printf("  budget: LMA maxiter %ld, eps %g, weights 1 on position, %g on rotation\n",
                    budget, o.eps, o.rotation_weight);
    else
        std::printf("  budget: %ld Newton steps per target%s, eps %g; measured %.2f us per step "
                    "(so the budget is about %.2f ms here)\n",
                    budget,
                    solver == Solver::nr_jl_rr
                        ? (o.attempt_iterations > 0
                               ? (", restart when stuck or after " +
                                  std::to_string(o.attempt_iterations) + " steps").c_str()
                               : ", restart when stuck")
                        : "",
                    o.eps, total_iterations ? 1000 * total_ms / total_iterations : NAN,
                    total_iterations ? budget * total_ms / total_iterations : NAN);
    if (set == Set::unreachable)
        std::printf("  targets moved %s %g m from the shoulder\n", o.further ? "a further" : "to",
                    o.distance);
    std::printf("  success: %d/%d (%.2f %%)\n", solved, o.samples, success);
    std::printf("  time per target (ms): mean %.4f, median %.4f, p95 %.4f; solved ones only: "
                "mean %.4f\n",
                mean(ms), percentile(ms, 50), percentile(ms, 95), mean(ms_solved));
    std::printf("  iterations per target: mean %.1f, median %.0f, p95 %.0f", mean(iterations),
                percentile(iterations, 50), percentile(iterations, 95));
    if (solver == Solver::nr_jl_rr) std::printf(", restarts %ld", restarts);
    std::printf("\n  limit violations: %d (results outside a joint limit)\n", violations);
    if (set == Set::unreachable) {
        std::printf("  distance left to the target: mean %.4f m, median %.4f m\n", mean(left),
                    percentile(left, 50));
        std::printf("  best possible: at most %.4f m (mean of the closest found within the "
                    "limits), at least %.4f m (|target - shoulder| - reach %.4f m)\n",
                    mean(left_best), mean(left_bound), targets.reach);
    }
    std::printf("ik-benchmark: success=%.2f mean_ms=%.4f median_ms=%.4f p95_ms=%.4f mean_iter=%.1f "
                "limit_violations=%d\n",
                success, mean(ms), percentile(ms, 50), percentile(ms, 95), mean(iterations),
                violations);
    return 0;
}
