#include "runtime/ik/ik_solver.hpp"

#include "lang/dae/reduce.hpp"
#include "lang/flatten/flatten.hpp"
#include "runtime/ik/flange_jacobian.hpp"
#include "runtime/ik/ik_targets.hpp"
#include "runtime/solve/initialize.hpp"
#include "runtime/solve/simulate.hpp"

#include <fmt/format.h>

#include <Eigen/SVD>

#include <algorithm>
#include <chrono>
#include <limits>
#include <random>

namespace lbrm::ik {

namespace {

/// Keeps the values of chosen slots at the last output instant; stops the run once it has
/// taken more steps than it may.
class LastValues : public solve::Observer {
public:
    LastValues(const std::vector<std::int32_t>& slots, std::int64_t max_steps)
        : slots_(slots), values_(slots.size(), 0.0), max_steps_(max_steps) {}

    bool row(double, std::span<const double> frame) override {
        for (std::size_t k = 0; k < slots_.size(); ++k)
            values_[k] = frame[static_cast<std::size_t>(slots_[k])];
        rows_ = true;
        return true;
    }
    bool interrupted() override { return ++polls_ > max_steps_; }

    bool has_rows() const { return rows_; }
    const std::vector<double>& values() const { return values_; }
    bool over_budget() const { return polls_ > max_steps_; }

private:
    const std::vector<std::int32_t>& slots_;
    std::vector<double> values_;
    std::int64_t max_steps_;
    std::int64_t polls_ = 0;
    bool rows_ = false;
};

constexpr int kNewtonIterations = 15;
constexpr std::int64_t kHomotopySteps = 2000;

/// Whether the flange's Jacobian at q (by differences of forward_kinematics) is singular: its
/// smallest of six singular values under 1e-3 of the largest.
bool singular_at(const robot::RobotDescription& robot, const Eigen::VectorXd& q) {
    if (q.size() < 6) return false;
    const Eigen::VectorXd sigma =
        Eigen::JacobiSVD<Eigen::MatrixXd>(flange_jacobian(robot, q)).singularValues();
    return sigma[5] < 1e-3 * sigma[0];
}

/// A singular seed is moved off the singularity by kSeedOffset, alternately up and down joint
/// by joint, for the Lagrange method (its homotopy cannot start there, dh/dq losing rank where
/// its path begins: from the iiwa's stretched mid-limit seed the first attempt failed at every
/// target) and the massless chain (slow to leave it: on the iiwa's random set 99.8 -> 99.9 %,
/// singular set 86.5 -> 89.5 %). The chain of bodies does better from the seed itself (8.2 ms
/// a query against 11.7 ms with the offset, 100 iiwa targets). A query with a history keeps
/// its seed.
constexpr double kSeedOffset = 0.1;

}  // namespace

std::unique_ptr<IkSolver> IkSolver::create(library::Library& lib, const robot::RobotDescription& robot,
                                           const IkSettings& settings, syntax::Diagnostics& diags,
                                           const std::string& class_name) {
    lib.add_embedded("<ik>", ik_model_text(robot, settings.method, class_name, settings.modifications));
    std::optional<flat::FlatModel> flat = flatten::flatten_class(lib, class_name, diags);
    if (!flat || diags.has_errors()) return nullptr;
    std::optional<dae::Dae> reduced = dae::reduce(std::move(*flat), diags);
    if (!reduced || diags.has_errors()) return nullptr;
    std::optional<eval::CompiledModel> compiled = eval::compile(*reduced, diags);
    if (!compiled || diags.has_errors()) return nullptr;
    std::unique_ptr<IkSolver> solver(new IkSolver(robot, settings, std::move(*reduced),
                                                  std::move(*compiled), lib.sources()));
    if (!solver->find_slots(diags)) return nullptr;
    std::string error;
    // "auto": native code where it is built in (compiled once, it pays off over many queries);
    // natively also the initialization's programs: Newton at the target runs them at every query
    if (settings.backend == "auto")
        solver->loaded_ = solve::LoadedModel::load(solver->dae_, solver->compiled_, "jit", error, true);
    if (!solver->loaded_)
        solver->loaded_ = solve::LoadedModel::load(
            solver->dae_, solver->compiled_, settings.backend == "auto" ? "vm" : settings.backend, error,
            true);
    if (!solver->loaded_) {
        diags.error("N002", {}, error);
        return nullptr;
    }
    return solver;
}

IkSolver::IkSolver(robot::RobotDescription robot, IkSettings settings, dae::Dae dae,
                   eval::CompiledModel compiled, const syntax::SourceManager& sources)
    : robot_(std::move(robot)), settings_(std::move(settings)), dae_(std::move(dae)),
      compiled_(std::move(compiled)), sources_(sources) {
    for (const robot::Joint& j : robot_.joints) {
        lower_.push_back(lower_limit(j));
        upper_.push_back(upper_limit(j));
    }
}

bool IkSolver::find_slots(syntax::Diagnostics& diags) {
    std::unordered_map<std::string, std::int32_t> by_name;
    for (std::size_t s = 0; s < dae_.system.symbols.size(); ++s)
        if (dae_.roles[s] != dae::Role::Alias && dae_.roles[s] != dae::Role::Unused)
            by_name.emplace(dae_.system.symbols[s].name, static_cast<std::int32_t>(s));
    bool ok = true;
    auto find = [&](const std::string& name, std::vector<std::int32_t>& into) {
        auto it = by_name.find(name);
        if (it == by_name.end()) {
            diags.error("L100", {}, fmt::format("the IK model has no variable `{}` to set "
                                                "(its class is {})", name,
                                                method_class(settings_.method)));
            ok = false;
            return;
        }
        into.push_back(it->second);
    };
    for (int i = 1; i <= 3; ++i) find(fmt::format("p_target[{}]", i), p_target_);
    for (int i = 1; i <= 3; ++i)
        for (int j = 1; j <= 3; ++j) find(fmt::format("T_target[{},{}]", i, j), T_target_);
    for (std::size_t i = 1; i <= robot_.dof(); ++i) {
        find(fmt::format("q_seed[{}]", i), q_seed_);
        find(fmt::format("q[{}]", i), q_);
    }
    if (settings_.method == IkMethod::Lagrange)
        for (int i = 1; i <= 6; ++i) find(fmt::format("lambda[{}]", i), lambda_);
    // the dynamic criteria's quantities, where the model has them (aliases resolved)
    std::unordered_map<std::string, FrameValue> values;
    for (const auto& [name, s] : by_name) values.emplace(name, FrameValue{s, 1, 0});
    for (const dae::Alias& a : dae_.aliases)
        values.emplace(dae_.system.symbols[static_cast<std::size_t>(a.symbol)].name,
                       FrameValue{a.representative, a.sign, a.value});
    auto dynamics = [&](const char* name, std::size_t count, std::vector<FrameValue>& into) {
        for (std::size_t i = 1; i <= count; ++i) {
            auto it = values.find(fmt::format("dynamics.{}[{}]", name, i));
            if (it == values.end()) return into.clear();
            into.push_back(it->second);
        }
    };
    if (settings_.method == IkMethod::Lagrange) {
        dynamics("power", robot_.dof(), power_);
        dynamics("F_0", 6, base_);
        if (base_.empty()) power_.clear();
    }
    // the sampled criteria's history, where the model has it (all of it or none)
    std::vector<std::int32_t> last, last2;
    for (std::size_t i = 1; i <= robot_.dof(); ++i) {
        auto a = by_name.find(fmt::format("q_history[1,{}]", i));
        auto b = by_name.find(fmt::format("q_history[2,{}]", i));
        if (a == by_name.end() || b == by_name.end()) break;
        last.push_back(a->second);
        last2.push_back(b->second);
    }
    if (last.size() == robot_.dof()) {
        q_last_ = std::move(last);
        q_last2_ = std::move(last2);
    }
    return ok;
}

void IkSolver::set_slot(std::int32_t slot, double value) {
    std::vector<double>& f = compiled_.layout.initial_frame;
    f[static_cast<std::size_t>(slot)] = value;
    f[static_cast<std::size_t>(compiled_.layout.pre + slot)] = value;
}

void IkSolver::keep_history(const Eigen::VectorXd& seed, const IkHistory* history) {
    history_.last = history ? history->last : seed;
    history_.before_last = history ? history->before_last : seed;
}

void IkSolver::set_query(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed,
                         const IkHistory* history) {
    keep_history(seed, history);
    set_inputs(target, seed);
}

void IkSolver::set_inputs(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed) {
    for (int i = 0; i < 3; ++i) set_slot(p_target_[static_cast<std::size_t>(i)], target.translation()[i]);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            set_slot(T_target_[static_cast<std::size_t>(3 * i + j)], target.linear()(i, j));
    for (std::size_t i = 0; i < robot_.dof(); ++i) {
        set_slot(q_seed_[i], seed[static_cast<Eigen::Index>(i)]);
        set_slot(q_[i], seed[static_cast<Eigen::Index>(i)]);  // where Newton starts
    }
    for (std::size_t i = 0; i < q_last_.size(); ++i) {
        set_slot(q_last_[i], history_.last[static_cast<Eigen::Index>(i)]);
        set_slot(q_last2_[i], history_.before_last[static_cast<Eigen::Index>(i)]);
    }
}

double IkSolver::value(const FrameValue& v) const {
    return v.symbol < 0 ? v.offset : v.sign * loaded_->slot(v.symbol) + v.offset;
}

double IkSolver::solver_tolerance() const {
    if (settings_.solver_tolerance > 0) return settings_.solver_tolerance;
    return settings_.method == IkMethod::Lagrange ? 1e-5 : 1e-4;
}

bool IkSolver::integrate(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed,
                         double stop, std::int64_t steps_left, IkSolution& out,
                         Eigen::VectorXd& q) {
    set_inputs(target, seed);
    solve::SimulationOptions options;
    options.start_time = 0;
    options.stop_time = stop;
    // output instants along the way: a run that fails keeps the last one it reached (for a
    // target out of reach, the homotopy's end is the arm stretched at its boundary)
    options.intervals = settings_.method == IkMethod::Lagrange ? 16 : 1;
    options.tolerance = solver_tolerance();
    syntax::Diagnostics quiet(sources_);
    std::vector<std::int32_t> slots = q_;
    slots.insert(slots.end(), lambda_.begin(), lambda_.end());
    LastValues last(slots, steps_left);
    solve::SimulationResult result = solve::simulate(*loaded_, options, last, quiet);
    out.steps += result.stats.steps;
    out.newton_iterations += result.stats.nonlinear_iterations;
    out.residual_evaluations += result.stats.residual_evaluations;
    const bool finished = result.status == solve::SimulationStatus::Finished && last.has_rows();
    if (!finished)
        out.failure = last.over_budget()    ? "the step budget ran out"
                      : !quiet.all().empty() ? quiet.all().front().message
                                             : result.message;
    if (!last.has_rows()) return false;
    q = Eigen::Map<const Eigen::VectorXd>(last.values().data(), static_cast<Eigen::Index>(slots.size()));
    return finished;
}

bool IkSolver::newton(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed,
                      const Eigen::VectorXd& start, const Eigen::VectorXd* lambda, IkSolution& out,
                      Eigen::VectorXd& q) {
    set_inputs(target, seed);
    for (std::size_t i = 0; i < q_.size(); ++i) set_slot(q_[i], start[static_cast<Eigen::Index>(i)]);
    for (std::size_t i = 0; i < lambda_.size(); ++i)
        set_slot(lambda_[i], lambda ? (*lambda)[static_cast<Eigen::Index>(i)] : 0.0);
    syntax::Diagnostics quiet(sources_);
    std::string message;
    const std::int64_t before = loaded_->init_newton_iterations;
    // from a good start Newton converges in a few iterations; one that does not is better
    // restarted than pursued
    loaded_->init_newton_limit = kNewtonIterations;
    const bool ok = solve::initialize(*loaded_, 1.0, solver_tolerance(), quiet, message);
    out.newton_iterations += loaded_->init_newton_iterations - before;
    if (!ok) {
        out.failure = "Newton at the target: " + message;
        return false;
    }
    q.resize(static_cast<Eigen::Index>(q_.size()));
    for (std::size_t i = 0; i < q_.size(); ++i) q[static_cast<Eigen::Index>(i)] = loaded_->slot(q_[i]);
    return true;
}

void IkSolver::read_dynamics(IkSolution& out) const {
    // (after Newton at the solution: the frame holds it, every variable consistent)
    if (!has_dynamics()) return;
    out.drive_power.resize(static_cast<Eigen::Index>(power_.size()));
    for (std::size_t i = 0; i < power_.size(); ++i)
        out.drive_power[static_cast<Eigen::Index>(i)] = value(power_[i]);
    out.base_reaction.resize(6);
    for (std::size_t i = 0; i < base_.size(); ++i)
        out.base_reaction[static_cast<Eigen::Index>(i)] = value(base_[i]);
}

bool IkSolver::judge(const Eigen::Isometry3d& target, const Eigen::VectorXd& q, IkSolution& out,
                     double& best) {
    const auto n = static_cast<Eigen::Index>(robot_.dof());
    if (q.size() < n || !q.head(n).allFinite()) return false;
    const Eigen::VectorXd joints = q.head(n);
    PoseError e = pose_error(target, robot::forward_kinematics(robot_, joints));
    bool limits = true;
    for (std::size_t j = 0; j < robot_.dof(); ++j) {
        const auto& lim = robot_.joints[j].limits;
        double v = joints[static_cast<Eigen::Index>(j)];
        if ((lim.q_min && v < *lim.q_min) || (lim.q_max && v > *lim.q_max)) limits = false;
    }
    // the best so far: a solution within the limits first, then the smaller error
    double size = e.norm() + (limits ? 0.0 : 1e6);
    if (size < best) {
        best = size;
        out.q = joints;
        out.error = e;
        out.within_limits = limits;
    }
    if (limits && within(e, settings_.tolerance)) return true;
    out.failure = !limits ? "the result violates a joint limit"
                          : fmt::format("the pose error is {:.3g} (tolerance {:.3g})",
                                        e.cwiseAbs().maxCoeff(), settings_.tolerance);
    return false;
}

IkSolution IkSolver::solve(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed,
                           const IkHistory* history) {
    const auto start = std::chrono::steady_clock::now();
    keep_history(seed, history);
    IkSolution out;
    double best = std::numeric_limits<double>::infinity();
    // the answer until an attempt does better: the seed itself
    judge(target, seed, out, best);
    out.failure.clear();
    std::mt19937_64 rng(settings_.restart_seed);
    Eigen::VectorXd from = seed, q;
    // (not while tracking: the seed is then the last sample's solution, which the criteria
    // measure the motion from; and the test's 8 forward kinematics would cost a third of a
    // sample)
    if (!history && settings_.method != IkMethod::PassiveBodies && singular_at(robot_, seed))
        for (Eigen::Index j = 0; j < from.size(); ++j) {
            const auto k = static_cast<std::size_t>(j);
            from[j] = std::clamp(seed[j] + (j % 2 ? -kSeedOffset : kSeedOffset), lower_[k], upper_[k]);
        }
    const auto n = static_cast<Eigen::Index>(robot_.dof());
    double run_on_error = std::numeric_limits<double>::infinity();  ///< passive: of the last run
    for (int k = 0; k < settings_.max_attempts && out.steps < settings_.step_budget; ++k) {
        ++out.attempts;
        bool next_random = true;
        if (settings_.method == IkMethod::Lagrange) {
            if (newton(target, from, from, nullptr, out, q) && judge(target, q, out, best)) {
                out.converged = true;
                read_dynamics(out);
                break;
            }
            Eigen::VectorXd path;
            // a homotopy that crawls (its path near a singularity) is better left for a restart
            const std::int64_t steps_left = std::min(settings_.step_budget - out.steps, kHomotopySteps);
            if (integrate(target, from, 1.0, steps_left, out, path)) {
                Eigen::VectorXd lambda = path.tail(static_cast<Eigen::Index>(lambda_.size()));
                if (newton(target, from, path.head(n), &lambda, out, q) && judge(target, q, out, best)) {
                    out.converged = true;
                    read_dynamics(out);
                    break;
                }
            } else if (path.size() > n) {
                const std::string why = out.failure;
                judge(target, path.head(n), out, best);  // as far as the homotopy got
                out.failure = why;
            }
        } else {
            bool finished = integrate(target, from, settings_.settle_time,
                                      settings_.step_budget - out.steps, out, q);
            if (q.size() == n) {
                bool good = judge(target, q, out, best);
                if (finished && good) {
                    out.converged = true;
                    break;
                }
                // close but not settled: let the chain run on from where it is, as long as
                // each run cuts the error by a fifth (in a flat valley near a singularity it
                // crawls: a restart elsewhere does better)
                const double error = out.error.cwiseAbs().maxCoeff();
                if (finished && out.within_limits && out.q == q && error < 1e3 * settings_.tolerance &&
                    error < 0.8 * run_on_error) {
                    from = q;
                    next_random = false;
                    run_on_error = error;
                } else {
                    run_on_error = std::numeric_limits<double>::infinity();
                }
            }
        }
        if (next_random)
            for (std::size_t j = 0; j < robot_.dof(); ++j)
                from[static_cast<Eigen::Index>(j)] = lower_[j] + unit_draw(rng) * (upper_[j] - lower_[j]);
    }
    if (out.converged) out.failure.clear();
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
}

}  // namespace lbrm::ik
