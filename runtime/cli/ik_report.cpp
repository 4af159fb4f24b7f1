#include "runtime/cli/ik_report.hpp"

#include "runtime/cli/linearization_print.hpp"
#include "runtime/cli/sample_statistics.hpp"
#include "runtime/solve/linearize.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>
#include <ostream>

namespace lbrm::cli {

namespace {

std::string values(const Eigen::VectorXd& v) {
    std::string s;
    for (Eigen::Index i = 0; i < v.size(); ++i) s += fmt::format("{}{:.17g}", i ? " " : "", v[i]);
    return s;
}

}  // namespace

void print_solution(std::ostream& out, const ik::IkSolver& solver, const std::string& arm,
                    const ik::IkSolution& s) {
    const auto& robot = solver.robot();
    out << fmt::format("{}{}: {} joints, IK by the {} method ({})\n", robot.name,
                       arm.empty() ? "" : " arm " + arm, robot.dof(),
                       ik::method_name(solver.settings().method),
                       ik::method_class(solver.settings().method));
    out << fmt::format("q: {}\n", values(s.q));
    out << fmt::format("pose error: {}\n", values(s.error));
    out << "  (target minus reached: position in m, rotation vector in rad, both in frame_a)\n";
    out << fmt::format("iterations: {} integration steps, {} Newton iterations, {} residual "
                       "evaluations, {} attempt{}\n",
                       s.steps, s.newton_iterations, s.residual_evaluations, s.attempts,
                       s.attempts == 1 ? "" : "s");
    out << fmt::format("time: {:.3f} ms\n", s.seconds * 1e3);
    if (s.converged)
        out << fmt::format("result: converged (every error component within {:g}, limits held)\n",
                           solver.settings().tolerance);
    else
        out << fmt::format("result: not converged, the closest configuration found is printed "
                           "(largest error component {:.3g}{}; last failure: {})\n",
                           s.error.cwiseAbs().maxCoeff(),
                           s.within_limits ? "" : ", outside a joint limit", s.failure);
}

bool print_chain_modes(std::ostream& out, ik::IkSolver& solver, const Eigen::Isometry3d& target,
                       const ik::IkSolution& s, syntax::Diagnostics& diags) {
    if (solver.settings().method == ik::IkMethod::Lagrange) {
        diags.error("L101", {}, "--linearize: the Lagrange model has no states (it is algebraic); "
                                "linearize a passive chain (--method passive or passive-bodies)");
        return false;
    }
    solver.set_query(target, s.q);
    solve::SimulationOptions options;
    options.tolerance = 1e-6;
    options.backend = solver.settings().backend;
    std::string message;
    std::optional<solve::Linearization> lin =
        solve::linearize(solver.dae(), solver.compiled(), options, 0, diags, message);
    if (!lin) {
        diags.error("L104", {}, "the chain cannot be linearized at the solution: " + message);
        return false;
    }
    out << "passive chain at the solution (started there):\n";
    print_linearization(out, *lin);
    return true;
}

void write_result_line(std::ostream& out, const ik::Target& t, const ik::IkSolution& s) {
    std::string line = values(t.q);
    line += fmt::format(" {} ", values(t.pose.translation()));
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) line += fmt::format("{:.17g} ", t.pose.linear()(r, c));
    line += fmt::format("{} {} {} {} {} {} {}\n", values(s.q), s.converged ? 1 : 0,
                        s.within_limits ? 1 : 0, values(s.error), s.steps, s.newton_iterations,
                        s.attempts);
    out << line;
}

void run_benchmark(std::ostream& out, ik::IkSolver& solver, const ik::TargetOptions& set,
                   const std::vector<ik::Target>& targets, const Eigen::VectorXd& seed,
                   std::ostream* each) {
    const auto& robot = solver.robot();
    std::vector<double> ms, steps;
    std::int64_t successes = 0, violations = 0, newton = 0, attempts = 0;
    double left = 0, bound = 0;
    for (const ik::Target& t : targets) {
        ik::IkSolution s = solver.solve(t.pose, seed);
        if (each) write_result_line(*each, t, s);
        ms.push_back(s.seconds * 1e3);
        steps.push_back(static_cast<double>(s.steps));
        newton += s.newton_iterations;
        attempts += s.attempts;
        if (s.converged) ++successes;
        if (!s.within_limits) ++violations;
        left += s.error.head<3>().norm();
        bound += std::max(0.0, ik::unreachable_bound(robot, t.pose.translation()));
    }
    const auto n = static_cast<double>(std::max<std::size_t>(targets.size(), 1));
    const double success = 100.0 * static_cast<double>(successes) / n;
    out << fmt::format("ik benchmark: {}, {} set of {} targets (random seed {}), {} method, from "
                       "the mid-limit seed\n",
                       robot.name, ik::target_set_name(set.set), targets.size(), set.seed,
                       ik::method_name(solver.settings().method));
    out << fmt::format("success: {:.2f} % ({} of {}; every pose-error component within {:g}, "
                       "limits held)\n",
                       success, successes, targets.size(), solver.settings().tolerance);
    out << fmt::format("time per query: mean {:.4g} ms, median {:.4g} ms, p95 {:.4g} ms\n",
                       mean(ms), percentile(ms, 0.5), percentile(ms, 0.95));
    out << fmt::format("per query: {:.4g} integration steps, {:.4g} Newton iterations, {:.4g} "
                       "attempts (means)\n",
                       mean(steps), static_cast<double>(newton) / n, static_cast<double>(attempts) / n);
    out << fmt::format("limit violations: {}\n", violations);
    if (set.set == ik::TargetSet::Unreachable)
        out << fmt::format("distance left to the target (mean): {:.4f} m; lower bound "
                           "(distance from the shoulder's circle less the reach): {:.4f} m "
                           "(ratio {:.3f})\n",
                           left / n, bound / n, bound > 0 ? left / bound : 0.0);
    out << fmt::format("ik-benchmark: success={:.2f} mean_ms={:.4g} median_ms={:.4g} p95_ms={:.4g} "
                       "mean_iter={:.4g} limit_violations={}\n",
                       success, mean(ms), percentile(ms, 0.5), percentile(ms, 0.95), mean(steps),
                       violations);
}

}  // namespace lbrm::cli
