// Simulation: consistent initialization, IDA integration (SUNDIALS 6.4) and Modelica events of
// a compiled model (runtime/eval). The caller (lbrm run, the REPL, tests) owns the output:
// it gets every output instant as the frame (values by symbol slot).
#pragma once

#include "lang/dae/dae.hpp"
#include "lang/syntax/diagnostics.hpp"
#include "runtime/eval/backend.hpp"
#include "runtime/eval/compiled_model.hpp"

#include <cstdint>
#include <span>
#include <string>

namespace lbrm::solve {

struct SimulationOptions {
    double start_time = 0, stop_time = 1;
    std::int64_t intervals = 500;        ///< output instants: start + k * (stop - start) / intervals
    double tolerance = 1e-6;             ///< relative; absolute = tolerance * |nominal| per component
    std::int32_t sparse_threshold = 60;  ///< IDA components from which KLU replaces the dense solver
    std::int32_t max_event_iterations = 100;
    /// An event at the same time more often than this in a row is chattering: an error.
    std::int32_t max_events_at_one_time = 1000;
    /// "vm", "jit" (eval::make_backend), or "": tiered, VM first and native code for the hot
    /// programs once the run is long enough to profit (solve/loaded_model.hpp).
    std::string backend;
};

struct SimulationStats {
    std::int64_t steps = 0, residual_evaluations = 0, jacobian_evaluations = 0;
    std::int64_t state_events = 0, time_events = 0, event_iterations = 0;
    /// events after which IDA went on with its corrected history instead of restarting
    std::int64_t continued_events = 0;
    /// zero crossings IDA reported that stayed within rounding noise of zero (no event)
    std::int64_t noise_crossings = 0;
    std::int64_t nonlinear_iterations = 0, error_test_failures = 0;
    double init_seconds = 0, integrate_seconds = 0;
    std::string backend;  ///< what ran the programs: "vm", "jit", "vm, native (jit) from t = ..."
};

/// Receives the output; called from inside simulate().
class Observer {
public:
    virtual ~Observer() = default;
    /// An output instant (or the two sides of an event, in order): `frame` is the whole frame.
    /// Returning false stops the run (status Failed with the observer's own message, e.g. a
    /// result file that cannot be written).
    virtual bool row(double t, std::span<const double> frame) = 0;
    /// Polled between steps: true stops the run with status Interrupted (Ctrl-C).
    virtual bool interrupted() { return false; }
    /// Progress, for a progress bar: t reached so far.
    virtual void progress(double /*t*/) {}
};

enum class SimulationStatus {
    Finished,     ///< reached the stop time
    Terminated,   ///< terminate() ended it (successfully)
    Failed,       ///< initialization, solver or assert failure: `message`, and diagnostics
    Interrupted,  ///< Observer::interrupted()
};

struct SimulationResult {
    SimulationStatus status = SimulationStatus::Finished;
    double end_time = 0;  ///< the last time the model was at
    std::string message;  ///< for Terminated / Failed
    SimulationStats stats;
};

/// Initializes at start_time and integrates to stop_time. Errors and assert warnings are
/// reported to `diags` with the source span (N0xx codes) and time in the message:
/// initialization that does not converge, IDA failures translated to words naming the
/// component with the largest weighted error, a singular Jacobian or linear block, NaN/Inf in
/// a residual (naming the equation), a failed assert (level error), chattering.
SimulationResult simulate(const dae::Dae& dae, const eval::CompiledModel& model,
                          const SimulationOptions& options, Observer& observer,
                          syntax::Diagnostics& diags);

struct LoadedModel;

/// The same on a model already loaded on its back end (runtime/solve/loaded_model.hpp), which
/// is reused: a caller that runs one compiled model many times (lbrm ik) loads it, and
/// compiles its native code, once. options.backend is not used.
SimulationResult simulate(LoadedModel& loaded, const SimulationOptions& options, Observer& observer,
                          syntax::Diagnostics& diags);

}  // namespace lbrm::solve
