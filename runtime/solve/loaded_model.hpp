// A compiled model loaded on a back end, with the one frame every program of a run works on:
// what the solver's pieces (IDA callbacks, initialization, events, asserts) share.
#pragma once

#include "lang/dae/dae.hpp"
#include "runtime/eval/backend.hpp"
#include "runtime/eval/compiled_model.hpp"
#include "runtime/eval/function_calls.hpp"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace lbrm::solve {

struct LoadedModel {
    const dae::Dae& dae;
    const eval::CompiledModel& model;
    const eval::Layout& layout;
    eval::FunctionTable functions;
    std::unique_ptr<eval::Backend> backend;  ///< the VM: runs the cold programs (and the hot ones unless native)
    std::unique_ptr<eval::Executable> residual, jacobian, zero_crossings, when_conditions,
        assertions;
    std::vector<std::unique_ptr<eval::Executable>> actions;  ///< by when_branches
    std::vector<std::unique_ptr<eval::Executable>> init;     ///< by CompiledModel::init
    std::vector<double> frame;
    /// IDA component of each symbol (-1: none), for reinit and error messages.
    std::vector<std::int32_t> component_of_symbol;
    /// Newton iterations of the initializations run on this model (statistics for callers
    /// that initialize it many times, like lbrm ik)
    std::int64_t init_newton_iterations = 0;
    /// Newton iterations an initialization block may take (a caller that can restart
    /// elsewhere gives up sooner)
    int init_newton_limit = 50;

private:
    struct Upgrade {
        std::unique_ptr<eval::Backend> native;
        std::unique_ptr<eval::Executable> residual, jacobian, zero_crossings;
        std::thread worker;
        std::atomic<bool> done{false};
        bool started = false, swapped = false, failed = false;
        double time = 0;  ///< model time of the swap
    };
    std::unique_ptr<Upgrade> upgrade_;  ///< set when tiered
    std::unique_ptr<eval::Backend> native_;  ///< `jit`: the session the hot programs run in
    bool native_initialization_ = false;     ///< the initialization's programs run natively too

public:

    /// Loads every program on `backend`; null (with `error` set) if the back end is not built in.
    /// The default ("") is tiered when the native back end is built in: everything starts on
    /// the VM (ready at once: a short run pays no compilation), and the hot programs move to
    /// native code once the run has lasted long enough to profit (see upgrade_between_steps).
    /// `native_initialization`: with `jit`, the initialization's programs run natively too (for
    /// a caller that initializes again and again, like the IK's Newton at every query).
    static std::unique_ptr<LoadedModel> load(const dae::Dae& dae, const eval::CompiledModel& model,
                                             const std::string& backend, std::string& error,
                                             bool native_initialization = false);

    LoadedModel(const dae::Dae& d, const eval::CompiledModel& m);
    ~LoadedModel();
    LoadedModel(const LoadedModel&) = delete;
    LoadedModel& operator=(const LoadedModel&) = delete;

    /// Tiering, called between integration steps: after `kTierDelay` of integration, if the
    /// rest of the run promises to last several times as long as compiling the residual,
    /// Jacobian and zero-crossing programs natively (estimated from their size), it starts that
    /// on a second thread; once they are ready it swaps them in (the back ends compute the same
    /// values). `t` is the model time, [t_start, t_stop] the run's interval.
    void upgrade_between_steps(std::chrono::steady_clock::time_point integration_start, double t,
                               double t_start, double t_stop);
    /// What ran: "vm", "jit ...", or "vm, native (jit) from t = ..." (for the run summary).
    std::string backend_summary() const;
    /// LLVM 14 at -O2 on this class of machine: 25 us per instruction when idle, up to 200 us
    /// when other work shares the two cores; the estimate leans to the slow side, since a
    /// compilation that does not pay slows the run down.
    static constexpr double kCompileSecondsPerInstruction = 100e-6;
    static constexpr std::chrono::milliseconds kTierDelay{30};

    std::size_t size() const { return model.y_symbols.size(); }
    double& slot(std::int32_t s) { return frame[static_cast<std::size_t>(s)]; }
    double& time() { return slot(layout.time); }
    double& error() { return slot(layout.error); }
    void set_flags(bool event_mode, bool initial) {
        slot(layout.event_mode) = event_mode ? 1 : 0;
        slot(layout.initial) = initial ? 1 : 0;
    }
    /// pre(s) := s for every symbol (the start of an event iteration step).
    void copy_symbols_to_pre();
    /// y and y' from the frame's symbols (0 for the derivative of an algebraic component).
    void read_y(double* y, double* yp) const;
    /// Runs the residual program at (t, y, y'), writing F into `out`.
    void run_residual(double t, const double* y, const double* yp, double* out) {
        time() = t;
        residual->run(frame.data(), y, yp, out);
    }
    /// The name of symbol `s` (as the DAE prints it).
    const std::string& name(std::int32_t s) const {
        return dae.system.symbols[static_cast<std::size_t>(s)].name;
    }
};

}  // namespace lbrm::solve
