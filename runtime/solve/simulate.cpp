// The simulation loop: initialization, then IDA one step at a time with the output instants
// interpolated, time events (samples) as stop times, state events from IDA's root finding,
// asserts after every step and event, and the restart after an event.
#include "runtime/solve/simulate.hpp"

#include "runtime/solve/diagnose.hpp"
#include "runtime/solve/events.hpp"
#include "runtime/solve/relation_sense.hpp"
#include "runtime/solve/ida_session.hpp"
#include "runtime/solve/initialize.hpp"
#include "runtime/solve/jacobian.hpp"
#include "runtime/solve/loaded_model.hpp"

#include <fmt/format.h>
#include <ida/ida.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace lbrm::solve {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The next instants of the model's samples.
struct SampleClock {
    const std::vector<eval::Sample>& samples;
    std::vector<std::int64_t> next;  // index k of the next instant start + k * interval

    SampleClock(const std::vector<eval::Sample>& s, double t0) : samples(s), next(s.size(), 0) {
        for (std::size_t m = 0; m < s.size(); ++m) {
            if (s[m].interval > 0 && t0 > s[m].start)
                next[m] = static_cast<std::int64_t>(std::ceil((t0 - s[m].start) / s[m].interval - 1e-9));
            while (s[m].interval > 0 && instant(m) < t0 - time_epsilon(t0)) ++next[m];
        }
    }
    static double time_epsilon(double t) { return 1e-12 * std::max(1.0, std::abs(t)); }
    double instant(std::size_t m) const {
        return samples[m].start + static_cast<double>(next[m]) * samples[m].interval;
    }
    double next_instant() const {
        double t = std::numeric_limits<double>::infinity();
        for (std::size_t m = 0; m < samples.size(); ++m)
            if (samples[m].interval > 0 || next[m] == 0) t = std::min(t, instant(m));
        return t;
    }
    /// Sets the sample flags of the instants at t; true if any.
    bool raise(double t, LoadedModel& model) {
        bool any = false;
        for (std::size_t m = 0; m < samples.size(); ++m) {
            bool due = (samples[m].interval > 0 || next[m] == 0) && std::abs(instant(m) - t) <= time_epsilon(t);
            model.slot(model.layout.sample + static_cast<std::int32_t>(m)) = due ? 1 : 0;
            any = any || due;
        }
        return any;
    }
    void lower(double t, LoadedModel& model) {
        for (std::size_t m = 0; m < samples.size(); ++m) {
            auto& flag = model.slot(model.layout.sample + static_cast<std::int32_t>(m));
            if (flag != 0) ++next[m];
            flag = 0;
            while (samples[m].interval > 0 && instant(m) <= t + time_epsilon(t)) ++next[m];
        }
    }
};

class Run {
public:
    Run(const dae::Dae& dae, const eval::CompiledModel& model, const SimulationOptions& options,
        Observer& observer, syntax::Diagnostics& diags, LoadedModel* loaded = nullptr)
        : dae_(dae), model_(model), options_(options), observer_(observer), diags_(diags),
          m_(loaded) {}

    SimulationResult run();

private:
    SimulationResult fail(std::string message) {
        result_.status = SimulationStatus::Failed;
        result_.message = std::move(message);
        return finish();
    }
    SimulationResult finish() {
        if (ida_) ida_->collect_stats();
        result_.end_time = t_;
        result_.stats.integrate_seconds = seconds_since(integrate_start_);
        if (m_) result_.stats.backend = m_->backend_summary();
        return result_;
    }
    bool row(double t) {
        if (observer_.row(t, m_->frame)) return true;
        result_.message = "the output could not be written";
        return false;
    }
    /// The frame at (t, y, y') with relations frozen; returns the programs' error flag (0 none,
    /// > 0 one more than a singular block, < 0 a failed function call).
    double evaluate_at(double t, const double* y, const double* yp) {
        m_->set_flags(false, false);
        m_->run_residual(t, y, yp, f_.data());
        const double error = m_->error();
        m_->error() = 0;
        return error;
    }
    /// Reports an error flag of evaluate_at at t (N004 or N009); returns the message.
    std::string report_evaluation_error(double error, double t) {
        if (error > 0)
            return report_singular_block(*m_, dae_.blocks, static_cast<std::int32_t>(error) - 1, t,
                                         false, diags_);
        std::string message =
            fmt::format("function call failed at t = {}: {}", t, m_->functions.last_error());
        diags_.error("N009", syntax::Span{}, message);
        return message;
    }
    /// Runs the assertions on the current frame; false after a failed error-level assert.
    bool check_asserts(double t);
    /// Handles the event at t (state event if `roots`, time event if samples are due).
    bool handle_event(double t, bool state_event, SimulationStatus& stop);
    /// A run whose steps no longer advance time (a solution blowing up, a near-singular
    /// point): IDA is called one step at a time, so its own step limit never applies. Over
    /// each window of kStallWindow steps the run must cover at least kStallFraction of its
    /// interval, else it fails (N002) instead of running on for ever.
    bool stalled(double t) {
        if (++window_steps_ < kStallWindow) return false;
        const double span = options_.stop_time - options_.start_time;
        const bool stuck = t - window_start_ < kStallFraction * span;
        if (stuck) {
            result_.message = fmt::format(
                "the integration stalls at t = {}: {} steps advanced time by only {:.3g} s (step "
                "size {:.3g} s); the solution may be blowing up or the model be singular there",
                t, kStallWindow, t - window_start_, std::abs(ida_->last_step()));
            diags_.error("N002", syntax::Span{}, result_.message);
        }
        window_steps_ = 0;
        window_start_ = t;
        return stuck;
    }
    static constexpr std::int64_t kStallWindow = 100000;
    static constexpr double kStallFraction = 1e-7;
    /// Moves the event time just past the root so that the relations that crossed have flipped.
    double past_root(double t);
    /// Whether a relation's fresh value differs from its frozen one at the end of a step that
    /// IDA reported no root in: its function was exactly zero when IDA (re)started (`time > 0`
    /// at t = 0, a friction speed `w > 0` after breakaway) and then left zero toward the other
    /// value; IDA's root finding only reports sign changes, so it never sees this crossing.
    bool relation_left_zero();
    /// Notes the relations whose function is exactly zero now, as IDA (re)starts: only these
    /// can leave zero unseen. (A relation in an if-branch not taken keeps a stale frozen value,
    /// so comparing every relation after every step would see differences that no event fixes.)
    void note_zero_relations();
    /// The earliest time in the last step at which relation_left_zero holds (bisection on IDA's
    /// interpolation; y, y' of IDA are set there); usually just after the step's start.
    double locate_left_zero(double t);
    /// A root IDA reported where every crossing function is still within kRelationNoise of zero
    /// at the end of IDA's step: a stuck bearing's speed wandering around 0 at rounding level
    /// (1e-36 .. 1e-22), which crossed zero thousands of times in MSL's FullRobot (8,000 events,
    /// Dymola 44). No event then: those relations get a band (Layout::relation_band), their
    /// function held eval::kRelationBand off zero on the side of their frozen value, so they
    /// flip only when it really crosses, by more than the band, which IDA then sees.
    bool noise_root();
    static constexpr double kRelationNoise = 1e-14;
    /// Whether every row of F is zero (to 1e-10) at (t, y, y'): no IDACalcIC needed after an event.
    bool consistent(double t, const double* y, const double* yp);
    bool emit_outputs_until(double t, bool inclusive);

    const dae::Dae& dae_;
    const eval::CompiledModel& model_;
    const SimulationOptions& options_;
    Observer& observer_;
    syntax::Diagnostics& diags_;
    SimulationResult result_;
    LoadedModel* m_ = nullptr;         ///< the model the run works on: owned_, or borrowed
    std::unique_ptr<LoadedModel> owned_;
    std::unique_ptr<JacobianFill> jac_;
    std::unique_ptr<IdaSession> ida_;
    std::unique_ptr<EventHandler> events_;
    std::vector<double> f_, out_yp_, asserts_, g_, yp_before_;
    std::vector<int> roots_found_;
    std::vector<std::int8_t> relation_sense_;  ///< per relation: +1 `>`, 2 `>=`, -1 `<`, -2 `<=`, 0 other
    bool missed_crossing_ = false;             ///< the event being handled is relation_left_zero's
    std::vector<std::size_t> zero_relations_;  ///< relations at exactly zero since the last (re)start
    std::vector<double> yp_step_start_;        ///< y' before the step, while zero_relations_ is not empty
    std::vector<int> assert_level_;  // 1 error, 2 warning
    std::vector<bool> warned_;
    std::int64_t next_output_ = 0;
    std::int64_t window_steps_ = 0;
    double window_start_ = 0;
    double t_ = 0;
    double burst_start_ = -std::numeric_limits<double>::infinity();
    std::int32_t burst_events_ = 0;
    Clock::time_point integrate_start_ = Clock::now();
    SampleClock* clock_ = nullptr;
};

double output_time(const SimulationOptions& o, std::int64_t k) {
    if (k >= o.intervals) return o.stop_time;
    return o.start_time + static_cast<double>(k) * (o.stop_time - o.start_time) / static_cast<double>(o.intervals);
}

bool Run::emit_outputs_until(double t, bool inclusive) {
    while (next_output_ <= options_.intervals) {
        double to = output_time(options_, next_output_);
        if (inclusive ? to > t + SampleClock::time_epsilon(t) : to >= t - SampleClock::time_epsilon(t)) break;
        ++next_output_;
        if (to <= t_ - SampleClock::time_epsilon(t_)) continue;  // already written (an event row)
        if (!ida_->interpolate(std::min(to, t))) continue;
        events_->settle_algebraic(std::min(to, t), ida_->interpolated_y(), ida_->interpolated_yp());
        ida_->derivatives_explicit(std::min(to, t), ida_->interpolated_y(), ida_->interpolated_yp());
        // the integrator's steps need not meet a point where a block is singular or a function
        // fails, an output instant can: it must not be written as NaN
        const double error = evaluate_at(to, ida_->interpolated_y(), ida_->interpolated_yp());
        if (error != 0) {
            t_ = to;
            result_.message = report_evaluation_error(error, to);
            return false;
        }
        if (!check_asserts(to)) {  // an assert fails at the output instant it is seen at first
            t_ = to;
            return false;
        }
        if (!row(to)) return false;
    }
    return true;
}

bool Run::check_asserts(double t) {
    if (model_.assertions.outputs == 0) return true;
    m_->assertions->run(m_->frame.data(), nullptr, nullptr, asserts_.data());
    const auto& list = dae_.system.assertions;
    for (std::size_t k = 0; k < list.size() && k < asserts_.size(); ++k) {
        if (asserts_[k] != 0) continue;
        std::string text = evaluate_text(*m_, list[k].message);
        if (text.empty()) text = "assert(" + print_node(dae_, list[k].condition) + ")";
        if (assert_level_[k] == 2) {
            if (warned_[k]) continue;
            warned_[k] = true;
            diags_.warning("N006", list[k].span, fmt::format("assert at t = {}: {}", t, text));
            continue;
        }
        result_.message = fmt::format("assert failed at t = {}: {}", t, text);
        diags_.error("N005", list[k].span, result_.message);
        return false;
    }
    return true;
}

bool Run::relation_left_zero() {
    if (zero_relations_.empty()) return false;
    m_->zero_crossings->run(m_->frame.data(), nullptr, nullptr, g_.data());
    const auto rel = static_cast<std::size_t>(m_->layout.relation);
    for (std::size_t k : zero_relations_) {
        const double g = g_[k];
        if (!(std::abs(g) > kRelationNoise) || !std::isfinite(g)) continue;  // still at zero
        const bool fresh = relation_holds(relation_sense_[k], g);
        if (fresh != (m_->frame[rel + k] != 0)) return true;
    }
    return false;
}

bool Run::noise_root() {
    if (relation_sense_.empty()) return false;
    IDAGetRootInfo(ida_->mem(), roots_found_.data());
    double tn = 0;
    if (IDAGetCurrentTime(ida_->mem(), &tn) != IDA_SUCCESS || !ida_->interpolate(tn)) return false;
    evaluate_at(tn, ida_->interpolated_y(), ida_->interpolated_yp());
    m_->zero_crossings->run(m_->frame.data(), nullptr, nullptr, g_.data());
    std::vector<std::size_t> found;
    for (std::size_t k = 0; k < roots_found_.size(); ++k) {
        if (roots_found_[k] == 0) continue;
        // a banded relation's root is a real crossing, by more than the band
        const bool banded = m_->layout.relation_band >= 0 &&
                            m_->frame[static_cast<std::size_t>(m_->layout.relation_band) + k] != 0;
        if (relation_sense_[k] == 0 || banded || !(std::abs(g_[k]) <= kRelationNoise)) return false;
        found.push_back(k);
    }
    if (found.empty() || m_->layout.relation_band < 0) return false;
    for (std::size_t k : found) m_->frame[static_cast<std::size_t>(m_->layout.relation_band) + k] = 1;
    return true;
}

void Run::note_zero_relations() {
    zero_relations_.clear();
    if (relation_sense_.empty()) return;
    m_->zero_crossings->run(m_->frame.data(), nullptr, nullptr, g_.data());
    const auto rel = static_cast<std::size_t>(m_->layout.relation);
    for (std::size_t k = 0; k < relation_sense_.size(); ++k) {
        if (relation_sense_[k] == 0) continue;
        if (g_[k] == 0) {
            zero_relations_.push_back(k);
            continue;
        }
        // a banded relation (noise_root) whose function is already on the other side of its
        // band as IDA restarts (the re-initialization after an event moved a stuck speed off
        // zero): IDA sees no sign change, so it is watched like one leaving zero
        const bool banded = m_->layout.relation_band >= 0 &&
                            m_->frame[static_cast<std::size_t>(m_->layout.relation_band) + k] != 0;
        const bool fresh = relation_holds(relation_sense_[k], g_[k]);
        if (banded && fresh != (m_->frame[rel + k] != 0)) zero_relations_.push_back(k);
    }
}

double Run::locate_left_zero(double t) {
    const double lo0 = t - std::abs(ida_->last_step());
    double lo = lo0, hi = t;
    for (int k = 0; k < 200 && hi - lo > 4 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(hi)); ++k) {
        const double mid = lo + (hi - lo) / 2;
        if (!ida_->interpolate(mid)) break;
        evaluate_at(mid, ida_->interpolated_y(), ida_->interpolated_yp());
        (relation_left_zero() ? hi : lo) = mid;
    }
    if (hi != t && ida_->interpolate(hi)) {
        // y from the interpolation; y' not: the first steps after a restart are of order 1,
        // whose interpolated y' is the end's y' all through the step (IDACalcIC after the event
        // would accept it, as it weighs y' errors by the step). y' between the step's ends.
        const double w = (hi - lo0) / (t - lo0);
        double* yp = ida_->yp();
        for (std::int64_t i = 0; i < ida_->size(); ++i)
            yp[i] = yp_step_start_[i] + w * (yp[i] - yp_step_start_[i]);
        std::copy_n(ida_->interpolated_y(), ida_->size(), ida_->y());
    }
    evaluate_at(hi, ida_->y(), ida_->yp());
    return hi;
}

double Run::past_root(double t) {
    if (roots_found_.empty() || missed_crossing_) return t;
    IDAGetRootInfo(ida_->mem(), roots_found_.data());
    double te = t, h = 4 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t));
    // never past the end of IDA's step: beyond it the interpolation extrapolates (a root whose
    // function stays at rounding noise, a stuck bearing's speed, pushed te to t + 4^30 eps = 256)
    double tn = t;
    IDAGetCurrentTime(ida_->mem(), &tn);
    for (int attempt = 0; attempt < 30; ++attempt, h *= 4) {
        m_->zero_crossings->run(m_->frame.data(), nullptr, nullptr, g_.data());
        bool flipped = true;
        for (std::size_t k = 0; k < roots_found_.size(); ++k)
            if (roots_found_[k] != 0 && !(g_[k] * roots_found_[k] > 0)) flipped = false;
        if (flipped) return te;
        double trial = t + h;
        if (trial > tn || !ida_->interpolate(trial)) break;
        te = trial;
        std::copy_n(ida_->interpolated_y(), ida_->size(), ida_->y());
        std::copy_n(ida_->interpolated_yp(), ida_->size(), ida_->yp());
        evaluate_at(te, ida_->y(), ida_->yp());
    }
    return te;
}

bool Run::consistent(double t, const double* y, const double* yp) {
    m_->run_residual(t, y, yp, f_.data());
    for (std::int64_t i = 0; i < ida_->size(); ++i)
        if (!(std::abs(f_[static_cast<std::size_t>(i)]) <= 1e-10)) return false;
    return true;
}

bool Run::handle_event(double t, bool state_event, SimulationStatus& stop) {
    double* y = ida_->y();
    double* yp = ida_->yp();
    // the left limit, with y' consistent with y (IDA's y' stays: its history needs it)
    out_yp_.assign(yp, yp + ida_->size());
    ida_->derivatives_explicit(t, y, out_yp_.data());
    evaluate_at(t, y, out_yp_.data());
    if (!row(t)) return false;
    evaluate_at(t, y, yp);
    double te = state_event ? past_root(t) : t;
    if (state_event) ++result_.stats.state_events;
    SampleClock& clock = *clock_;
    if (clock.raise(te, *m_)) ++result_.stats.time_events;
    // chattering: many events within a tiny window
    if (te - burst_start_ <= 1e-10 * std::max(1.0, std::abs(te))) {
        if (++burst_events_ > options_.max_events_at_one_time) {
            std::string which;
            syntax::Span span;
            for (std::size_t k = 0; k < roots_found_.size(); ++k)
                if (roots_found_[k] != 0) {
                    which = print_node(dae_, dae_.zero_crossings[k]);
                    break;
                }
            result_.message = fmt::format("chattering: more than {} events at t = {}{}",
                                          options_.max_events_at_one_time, te,
                                          which.empty() ? "" : ", the relation `" + which + "` keeps switching");
            diags_.error("N007", span, result_.message);
            return false;
        }
    } else {
        burst_start_ = te;
        burst_events_ = 1;
    }
    EventOutcome outcome = events_->iterate(te, y, yp, options_.max_event_iterations, diags_);
    result_.stats.event_iterations += outcome.iterations;
    clock.lower(te, *m_);
    t_ = te;
    if (outcome.failed) {
        result_.message = outcome.message;
        return false;
    }
    if (outcome.changed) {
        // Cheapest first: a time event at the end of IDA's step that changed only discrete
        // values of an explicit-form model goes on with IDA's corrected history (no restart, no
        // order 1 ramp); then a restart with the explicitly computed y'; IDACalcIC otherwise.
        const double h = std::abs(ida_->last_step());
        std::copy_n(yp, ida_->size(), yp_before_.begin());
        const bool explicit_yp = !outcome.reinit && ida_->explicit_derivatives(te);
        bool continued = false;
        if (explicit_yp && !state_event) {
            evaluate_at(te, y, yp);
            m_->zero_crossings->run(m_->frame.data(), nullptr, nullptr, g_.data());
            continued = ida_->continue_after_event(te, yp_before_.data(), g_.data());
        }
        std::string message;
        if (!continued && !ida_->restart(te, message)) {
            result_.message = message;
            diags_.error("N002", syntax::Span{}, message);
            return false;
        }
        if (continued) {
            ++result_.stats.continued_events;
        } else if (explicit_yp || (outcome.mixed_solved && consistent(te, y, yp))) {
            // y' explicit, or F = 0 already holds with the mixed systems solved: IDACalcIC would
            // only move y' within its tolerance, enough to flip a relation on a quantity near zero
            // (the speed of a bearing just broken away) against the value the iteration froze
            IDASetInitStep(ida_->mem(), ida_->initial_step_after_jump(h, yp_before_.data()));
        } else if (m_->size() > 0) {
            double tout1 = te + (h > 0 ? h : 1e-6 * std::max(1.0, options_.stop_time - options_.start_time));
            ida_->health.clear();
            int flag = ida_->calc_ic(tout1);
            if (flag < 0) {
                result_.message = "re-initialization after the event: " + report_ida_failure(*m_, *ida_, flag, te, diags_);
                return false;
            }
            if (ida_->restart(te, message))
                IDASetInitStep(ida_->mem(), ida_->initial_step_after_jump(h, yp_before_.data()));
        }
        evaluate_at(te, y, yp);
    } else if (state_event) {
        // nothing changed: IDA restarts all the same (y, y' may have moved past the root, and
        // going on would find it again at its old place; a function that stays at
        // zero (a stuck bearing's speed) would fail IDA's root check ("root found at and very
        // near t"), which a restart deactivates
        const double h = std::abs(ida_->last_step());
        std::string message;
        if (!ida_->restart(te, message)) {
            result_.message = message;
            diags_.error("N002", syntax::Span{}, message);
            return false;
        }
        if (h > 0) IDASetInitStep(ida_->mem(), h);
    }
    events_->record_conditions();
    note_zero_relations();
    if (!check_asserts(te)) return false;
    if (outcome.changed && !row(te)) return false;  // the right limit
    if (outcome.terminated) {
        diags_.warning("N011", syntax::Span{}, fmt::format("simulation terminated at t = {}{}", te,
                                                            outcome.message.empty() ? "" : ": " + outcome.message));
        result_.message = outcome.message;
        stop = SimulationStatus::Terminated;
    }
    return true;
}

SimulationResult Run::run() {
    const Clock::time_point t0 = Clock::now();
    std::string error;
    if (!m_) {
        owned_ = LoadedModel::load(dae_, model_, options_.backend, error);
        if (!owned_) {
            diags_.error("N002", syntax::Span{}, error);
            return fail(error);
        }
        m_ = owned_.get();
    }
    jac_ = std::make_unique<JacobianFill>(*m_);
    events_ = std::make_unique<EventHandler>(*m_);
    f_.assign(std::max<std::size_t>(m_->size(), 1), 0.0);
    yp_before_.assign(std::max<std::size_t>(m_->size(), 1), 0.0);
    asserts_.assign(static_cast<std::size_t>(std::max(model_.assertions.outputs, 1)), 0.0);
    g_.assign(static_cast<std::size_t>(std::max(m_->layout.relations, 1)), 0.0);
    roots_found_.assign(static_cast<std::size_t>(m_->layout.relations), 0);
    relation_sense_ = relation_senses(dae_);
    if (relation_sense_.size() != static_cast<std::size_t>(m_->layout.relations)) relation_sense_.clear();
    for (const dae::Assertion& a : dae_.system.assertions) assert_level_.push_back(assertion_level(*m_, a.level));
    warned_.assign(assert_level_.size(), false);
    t_ = options_.start_time;

    std::string message;
    if (!initialize(*m_, options_.start_time, options_.tolerance, diags_, message)) return fail(message);
    ida_ = std::make_unique<IdaSession>(*m_, *jac_, options_, result_.stats);
    m_->read_y(ida_->y(), ida_->yp());
    // relations frozen and every symbol at (t0, y, y'), still in initialization mode
    m_->run_residual(t_, ida_->y(), ida_->yp(), f_.data());
    if (m_->error() != 0) {
        if (m_->error() > 0)
            return fail(report_singular_block(*m_, dae_.blocks, static_cast<std::int32_t>(m_->error()) - 1, t_, false, diags_));
        message = "function call failed at the start: " + m_->functions.last_error();
        diags_.error("N009", syntax::Span{}, message);
        return fail(message);
    }
    events_->record_conditions();
    note_zero_relations();
    m_->copy_symbols_to_pre();
    m_->set_flags(false, false);
    if (!ida_->start(t_, message)) {
        diags_.error("N002", syntax::Span{}, message);
        return fail(message);
    }
    result_.stats.init_seconds = seconds_since(t0);
    integrate_start_ = Clock::now();
    window_start_ = t_;

    SampleClock clock(model_.samples, t_);
    clock_ = &clock;
    SimulationStatus stop = SimulationStatus::Finished;
    next_output_ = 1;
    if (events_->fires_after_initialization()) {
        // an event at the start (`when not initial()`): rows before and after it, asserts on
        // the values after it
        if (!handle_event(t_, false, stop)) return fail(result_.message);
        if (stop != SimulationStatus::Finished) {
            result_.status = stop;
            return finish();
        }
    } else {
        if (!check_asserts(t_)) return fail(result_.message);
        if (!row(t_)) return fail(result_.message);
    }
    double tstop = std::numeric_limits<double>::quiet_NaN();
    for (;;) {
        if (observer_.interrupted()) {
            result_.status = SimulationStatus::Interrupted;
            result_.message = fmt::format("interrupted at t = {}", t_);
            return finish();
        }
        double next_sample = clock.next_instant();
        if (next_sample <= t_ + SampleClock::time_epsilon(t_)) {  // a time event now (e.g. at the start)
            if (!handle_event(t_, false, stop)) return fail(result_.message);
            if (stop != SimulationStatus::Finished) break;
            continue;
        }
        double want = std::min(next_sample, options_.stop_time);
        if (want != tstop) {
            IDASetStopTime(ida_->mem(), want);
            tstop = want;
        }
        ida_->health.clear();
        double tret = t_;
        if (!zero_relations_.empty()) yp_step_start_.assign(ida_->yp(), ida_->yp() + ida_->size());
        int flag = IDASolve(ida_->mem(), options_.stop_time, &tret, ida_->y_vector(), ida_->yp_vector(), IDA_ONE_STEP);
        if (flag < 0) {
            t_ = tret;
            return fail(report_ida_failure(*m_, *ida_, flag, tret, diags_));
        }
        const bool at_sample = flag == IDA_TSTOP_RETURN && std::abs(tret - next_sample) <= SampleClock::time_epsilon(tret);
        bool event = flag == IDA_ROOT_RETURN || at_sample;
        if (flag == IDA_ROOT_RETURN && !at_sample && noise_root()) {
            ++result_.stats.noise_crossings;
            event = false;
            evaluate_at(tret, ida_->y(), ida_->yp());
        } else if (!event) {  // a crossing IDA cannot see (relation_left_zero): a state event
            evaluate_at(tret, ida_->y(), ida_->yp());
            missed_crossing_ = relation_left_zero();
            if (missed_crossing_) {
                tret = locate_left_zero(tret);
                event = true;
            } else if (!zero_relations_.empty()) {  // those that left zero did not flip
                std::erase_if(zero_relations_, [&](std::size_t k) { return std::abs(g_[k]) > kRelationNoise; });
            }
        }
        if (!emit_outputs_until(tret, !event)) return fail(result_.message);
        t_ = tret;
        if (stalled(tret)) return fail(result_.message);
        observer_.progress(tret);
        m_->upgrade_between_steps(integrate_start_, tret, options_.start_time, options_.stop_time);
        evaluate_at(tret, ida_->y(), ida_->yp());
        if (!check_asserts(tret)) return fail(result_.message);
        if (event) {
            tstop = std::numeric_limits<double>::quiet_NaN();
            const bool handled = handle_event(tret, flag == IDA_ROOT_RETURN || missed_crossing_, stop);
            missed_crossing_ = false;
            if (!handled) return fail(result_.message);
            if (stop != SimulationStatus::Finished) break;
            if (!emit_outputs_until(t_, true)) return fail(result_.message);
        }
        if (t_ >= options_.stop_time - SampleClock::time_epsilon(options_.stop_time)) break;
    }
    result_.status = stop;
    return finish();
}

}  // namespace

SimulationResult simulate(const dae::Dae& dae, const eval::CompiledModel& model,
                          const SimulationOptions& options, Observer& observer,
                          syntax::Diagnostics& diags) {
    Run run(dae, model, options, observer, diags);
    return run.run();
}

SimulationResult simulate(LoadedModel& loaded, const SimulationOptions& options, Observer& observer,
                          syntax::Diagnostics& diags) {
    Run run(loaded.dae, loaded.model, options, observer, diags, &loaded);
    return run.run();
}

}  // namespace lbrm::solve
