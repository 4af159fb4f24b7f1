// Solving IK with the stdlib's IK models: the model of the robot (ik_model.hpp) is flattened,
// reduced and compiled once; each query sets its top-level inputs (target pose, seed) and the
// start values of q in the compiled model's initial frame and lets the simulator run it:
//   lagrange  Lbrm.IK.LagrangeFromSeed. First its equations at time 1 (the target itself),
//             solved by the initialization's damped Newton from the seed; if that fails, the
//             homotopy: IDA from time 0 (the seed's own pose, where q = seed solves them) to
//             1 with a wide tolerance, then Newton again at time 1 from where it ended.
//   passive   Lbrm.IK.PassiveChain over its settling time; only the steady state is used. A
//             chain that ends close but not within the tolerance runs on from there.
// A query whose result misses the tolerance (or a limit, or whose run fails) is retried from
// joint vectors drawn uniformly within the limits, until it succeeds or the budget of
// attempts or integration steps is spent. The draws come from a generator seeded per query,
// so the same query gives the same answer, bit for bit.
#pragma once

#include "lang/dae/dae.hpp"
#include "lang/library/library.hpp"
#include "lang/syntax/diagnostics.hpp"
#include "runtime/eval/compiled_model.hpp"
#include "runtime/ik/ik_model.hpp"
#include "runtime/ik/pose_error.hpp"
#include "runtime/robot/robot_description.hpp"
#include "runtime/solve/loaded_model.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace lbrm::ik {

struct IkSettings {
    IkMethod method = IkMethod::Lagrange;
    double tolerance = 1e-5;          ///< on each pose-error component (m, rad)
    int max_attempts = 50;            ///< the seed, then restarts
    std::int64_t step_budget = 20000; ///< integration steps over all attempts of one query
    /// the simulator's relative tolerance; 0: the method's own (lagrange 1e-5: the homotopy's
    /// end is polished by Newton; passive 1e-4, wide: only the steady state counts)
    double solver_tolerance = 0;
    double settle_time = 1;           ///< passive: how long the chain runs (s)
    /// the programs' back end: "vm", "jit", "" (tiered), or "auto": jit where it is built in
    std::string backend = "vm";
    std::uint64_t restart_seed = 1;   ///< seeds the restarts' generator of every query
    std::vector<std::string> modifications;  ///< of the IK class, e.g. `tau = 0.02`
};

struct IkSolution {
    Eigen::VectorXd q;          ///< the best configuration found (the closest when none converged)
    PoseError error = PoseError::Zero();  ///< pose_error(target, flange at q)
    bool converged = false;     ///< error within the tolerance and every limit held
    bool within_limits = false;
    int attempts = 0;
    std::int64_t steps = 0, newton_iterations = 0, residual_evaluations = 0;
    double seconds = 0;
    std::string failure;        ///< why the last failed attempt failed (empty if none failed)
    /// The dynamic criteria's quantities at the solution, where the model has them (Lagrange
    /// with Lbrm.IK.DynamicCriteria present; empty otherwise, and when not converged): the
    /// drives' powers (W) and the force and torque on the base (N, N m, frame_a).
    Eigen::VectorXd drive_power, base_reaction;
};

/// The solutions of the last two samples of an IK solved once a sample: the input q_history of
/// Lbrm.IK.LagrangeFromSeed, q_last and q_last2 of its sampled joint-speed and
/// joint-acceleration criteria (Lbrm.IK.SampledCriteria).
struct IkHistory {
    Eigen::VectorXd last, before_last;  ///< each with one angle a joint
};

class IkSolver {
public:
    /// Adds the IK model of `robot` to `lib` (which holds the stdlib) under `class_name` and
    /// compiles it; nullptr after errors, reported into `diags`.
    static std::unique_ptr<IkSolver> create(library::Library& lib, const robot::RobotDescription& robot,
                                            const IkSettings& settings, syntax::Diagnostics& diags,
                                            const std::string& class_name = "__lbrm_ik");

    /// Solves one query. `history` sets q_history where the model has it; without one both of
    /// its rows are the seed (the arm at rest there). Restarts keep the query's history.
    IkSolution solve(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed,
                     const IkHistory* history = nullptr);

    const robot::RobotDescription& robot() const { return robot_; }
    const IkSettings& settings() const { return settings_; }
    const dae::Dae& dae() const { return dae_; }
    /// The compiled model with the inputs of the last query set (for lbrm ik --linearize).
    const eval::CompiledModel& compiled() const { return compiled_; }
    /// Sets the inputs (and start values) for a query from `seed` (and `history`, as solve).
    void set_query(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed,
                   const IkHistory* history = nullptr);
    /// Whether the model has the input q_history a history sets.
    bool has_history() const { return !q_last_.empty(); }

    /// Whether the model has the dynamic criteria's inverse dynamics (IkSolution::drive_power).
    bool has_dynamics() const { return !power_.empty(); }

private:
    /// A variable's value in the frame: sign * frame[symbol] + offset (an alias resolved).
    struct FrameValue {
        std::int32_t symbol = -1;  ///< -1: the constant `offset`
        double sign = 1, offset = 0;
    };
    double value(const FrameValue& v) const;
    /// Fills out's drive_power and base_reaction from the frame (right after Newton converged).
    void read_dynamics(IkSolution& out) const;
    double solver_tolerance() const;
    IkSolver(robot::RobotDescription robot, IkSettings settings, dae::Dae dae,
             eval::CompiledModel compiled, const syntax::SourceManager& sources);
    bool find_slots(syntax::Diagnostics& diags);
    void set_slot(std::int32_t slot, double value);
    /// Keeps the query's history (the seed's when none is given) for set_inputs.
    void keep_history(const Eigen::VectorXd& seed, const IkHistory* history);
    /// Sets the inputs for an attempt from `seed` (a restart's draw) and the kept history.
    void set_inputs(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed);
    /// A simulation from `seed` over [0, stop]; false if it failed (with out.failure set).
    bool integrate(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed, double stop,
                   std::int64_t steps_left, IkSolution& out, Eigen::VectorXd& q);
    /// Newton on the model's equations at time 1 from q = `start` (lambda from `lambda`);
    /// false if it did not converge.
    bool newton(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed,
                const Eigen::VectorXd& start, const Eigen::VectorXd* lambda, IkSolution& out,
                Eigen::VectorXd& q);
    /// Keeps q as out's answer if it is the best so far; true if it converged.
    bool judge(const Eigen::Isometry3d& target, const Eigen::VectorXd& q, IkSolution& out,
               double& best);

    robot::RobotDescription robot_;
    IkSettings settings_;
    dae::Dae dae_;
    eval::CompiledModel compiled_;
    const syntax::SourceManager& sources_;
    std::unique_ptr<solve::LoadedModel> loaded_;  ///< on its back end once, for every query
    std::vector<std::int32_t> p_target_, T_target_, q_seed_, q_;  ///< symbol slots
    std::vector<std::int32_t> lambda_;  ///< Lagrange multipliers (lagrange only)
    std::vector<std::int32_t> q_last_, q_last2_;  ///< q_history's rows (empty if none)
    IkHistory history_;  ///< of the query being solved
    std::vector<FrameValue> power_, base_;  ///< dynamics.power, dynamics.F_0 (empty if none)
    std::vector<double> lower_, upper_;  ///< where restarts are drawn
};

}  // namespace lbrm::ik
