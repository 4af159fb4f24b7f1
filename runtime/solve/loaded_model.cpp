#include "runtime/solve/loaded_model.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace lbrm::solve {

LoadedModel::LoadedModel(const dae::Dae& d, const eval::CompiledModel& m)
    : dae(d), model(m), layout(m.layout), functions(d.system.model), frame(m.layout.initial_frame) {
    frame.resize(static_cast<std::size_t>(std::max<std::int32_t>(layout.frame_size, 0)), 0.0);
    component_of_symbol.assign(static_cast<std::size_t>(layout.symbols), -1);
    for (std::size_t i = 0; i < m.y_symbols.size(); ++i)
        component_of_symbol[static_cast<std::size_t>(m.y_symbols[i])] = static_cast<std::int32_t>(i);
}

std::unique_ptr<LoadedModel> LoadedModel::load(const dae::Dae& dae, const eval::CompiledModel& model,
                                               const std::string& backend_name, std::string& error,
                                               bool native_initialization) {
    auto m = std::make_unique<LoadedModel>(dae, model);
    // The cold programs (initialization, when actions, asserts) run a few times per event at
    // most: on the VM, which loads at once (the initialization natively when the caller asks,
    // as the IK does, whose Newton runs it at every query). The hot ones (residual, Jacobian, zero
    // crossings) run natively when asked (`jit`), or, tiered (""), once the run promises to
    // last long enough to pay for compiling them.
    std::unique_ptr<eval::Backend> native;
    if (backend_name == "jit") {
        native = eval::make_backend("jit", error, &model.layout);
        if (!native) return nullptr;
    } else if (!backend_name.empty() && backend_name != "vm") {
        error = "unknown back end `" + backend_name + "` (expected `vm` or `jit`)";
        return nullptr;
    }
#ifdef LBRM_HAVE_JIT
    // the native session is created on the worker thread: a short run never pays for it
    if (backend_name.empty()) m->upgrade_ = std::make_unique<Upgrade>();
#endif
    m->backend = eval::make_backend("vm", error);
    if (!m->backend) return nullptr;
    const std::int32_t err = model.layout.error;
    bool ok = true;
    auto load = [&](eval::Backend& on, const eval::Program& p) {
        std::unique_ptr<eval::Executable> e = on.load(p, m->functions, err);
        if (!e && ok) {
            ok = false;
            error = "the " + std::string(on.name()) + " back end could not load program `" + p.name + "`";
        }
        return e;
    };
    eval::Backend& hot = native ? *native : *m->backend;
    m->residual = load(hot, model.residual);
    m->jacobian = load(hot, model.jacobian);
    m->zero_crossings = load(hot, model.zero_crossings);
    m->when_conditions = load(*m->backend, model.when_conditions);
    m->assertions = load(*m->backend, model.assertions);
    for (const eval::WhenBranchCode& b : model.when_branches)
        m->actions.push_back(load(*m->backend, b.actions));
    eval::Backend& init_on = native && native_initialization ? *native : *m->backend;
    for (const eval::InitStep& s : model.init) m->init.push_back(load(init_on, s.program));
    if (!ok) return nullptr;
    m->native_initialization_ = native && native_initialization;
    m->native_ = std::move(native);
    return m;
}

LoadedModel::~LoadedModel() {
    if (upgrade_ && upgrade_->worker.joinable()) upgrade_->worker.join();
    // native executables before the sessions that own their code (upgrade_, native_ are
    // declared after them, so they would go first)
    residual.reset();
    jacobian.reset();
    zero_crossings.reset();
}

void LoadedModel::upgrade_between_steps(std::chrono::steady_clock::time_point integration_start,
                                        double t, double t_start, double t_stop) {
    if (!upgrade_ || upgrade_->swapped || upgrade_->failed) return;
    Upgrade& u = *upgrade_;
    if (!u.started) {
        using Seconds = std::chrono::duration<double>;
        const double elapsed = Seconds(std::chrono::steady_clock::now() - integration_start).count();
        if (elapsed < Seconds(kTierDelay).count() || !(t > t_start)) return;
        // Worth it only if the rest of the run, at the pace so far, lasts several times the
        // compilation (which also takes a core from a machine that may have only two, and is
        // waited for at the end if the run finishes first).
        const double remaining = elapsed / (t - t_start) * (t_stop - t);
        const double instructions = static_cast<double>(
            model.residual.code.size() + model.jacobian.code.size() + model.zero_crossings.code.size());
        if (remaining < 4 * kCompileSecondsPerInstruction * instructions) return;
        u.started = true;
        // The worker touches only the native back end and its own executables; the programs
        // and the function table are read-only while the run goes on.
        u.worker = std::thread([this, &u] {
            const std::int32_t err = layout.error;
            std::string no_native;
            u.native = eval::make_backend("jit", no_native, &model.layout);
            if (!u.native) {
                u.done.store(true, std::memory_order_release);
                return;
            }
            u.residual = u.native->load(model.residual, functions, err);
            u.jacobian = u.native->load(model.jacobian, functions, err);
            u.zero_crossings = u.native->load(model.zero_crossings, functions, err);
            u.done.store(true, std::memory_order_release);
        });
        return;
    }
    if (!u.done.load(std::memory_order_acquire)) return;
    u.worker.join();
    if (!u.residual || !u.jacobian || !u.zero_crossings) {
        u.failed = true;  // stays on the VM, which computes the same
        return;
    }
    residual = std::move(u.residual);
    jacobian = std::move(u.jacobian);
    zero_crossings = std::move(u.zero_crossings);
    u.swapped = true;
    u.time = t;
}

std::string LoadedModel::backend_summary() const {
    if (native_ && native_initialization_) return "jit (events and asserts on the vm)";
    if (native_) return "jit (initialization, events and asserts on the vm)";
    if (!upgrade_) return std::string(backend->name());
    if (upgrade_->swapped) return fmt::format("vm, native (jit) from t = {:.6g}", upgrade_->time);
    if (upgrade_->failed) return "vm (the native back end could not load the programs)";
    return "vm (the run was too short for native code to pay)";
}

void LoadedModel::copy_symbols_to_pre() {
    std::copy_n(frame.begin(), layout.symbols, frame.begin() + layout.pre);
}

void LoadedModel::read_y(double* y, double* yp) const {
    for (std::size_t i = 0; i < model.y_symbols.size(); ++i) {
        y[i] = frame[static_cast<std::size_t>(model.y_symbols[i])];
        std::int32_t d = model.yp_symbols[i];
        yp[i] = d >= 0 ? frame[static_cast<std::size_t>(d)] : 0.0;
    }
}

}  // namespace lbrm::solve
