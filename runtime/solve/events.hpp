// Modelica events (8.5): the event iteration at one instant. pre() := values, relations
// re-evaluated and frozen, when-branches fire on the rising edge of their condition (the first
// firing branch of a clause wins), their assignments and reinits applied, terminate() noted;
// repeated until no discrete value changes.
//
// When y holds algebraic tearing variables (a torn loop through discrete equations, as in MSL's
// friction elements: `sa` with `startForward = pre(mode) == Stuck and sa > tau0_max`), every
// iteration first solves the mixed system with pre() fixed: the rows of the Residual blocks torn
// to algebraic components of y, for their tearing variables (those components and the state
// derivatives among them; the states and the other y' stay as IDA has them, so that the
// relations see what IDA's zero crossings see), by Newton with the relations frozen, then the
// relations evaluated afresh; until they agree with the solution.
// Without it the discrete equations would see the tearing variables' values from before the
// event (a sliding acceleration read as a sticking torque: a false breakaway). Where the
// relations cycle, the combinations of the cycling ones are tried, fewest true first (for
// friction: sticking before sliding), and the first consistent one is taken.
#pragma once

#include "runtime/solve/loaded_model.hpp"

#include "lang/syntax/diagnostics.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace lbrm::solve {

struct EventOutcome {
    bool failed = false;
    bool changed = false;     ///< a discrete value, relation or reinit changed: restart IDA
    bool reinit = false;      ///< a reinit wrote into y (y jumps: IDA must restart)
    bool terminated = false;
    bool mixed_solved = false;  ///< the last iteration solved the mixed systems (no IDACalcIC if F = 0 then)
    std::string message;      ///< terminate()'s message, or the failure
    std::int32_t iterations = 0;
};

class EventHandler {
public:
    explicit EventHandler(LoadedModel& m);

    /// Records the when-conditions now (after initialization and after every event), so that
    /// the next event sees which conditions were false before it.
    void record_conditions();
    /// Whether a when-condition rises when initialization ends (initial() turns false: `when
    /// not initial()`, `when time >= t0`): then an event iteration follows at the start time
    /// (Modelica 8.6: the initialization is followed by an event at the start).
    bool fires_after_initialization();
    /// Solves the algebraic components of y (the tearing variables of nonlinear loops) at an
    /// instant inside a step, the states and relations held: IDA leaves them out of its error
    /// test, so its interpolation of them between steps is not a solution (of a model with no
    /// states, nothing bounds its steps). False, y and y' unchanged, where there are none, too
    /// many for a dense Newton at every output row, or Newton fails.
    bool settle_algebraic(double t, double* y, double* yp);
    /// The event iteration at time t on y, y' (reinit writes into y).
    EventOutcome iterate(double t, double* y, double* yp, std::int32_t max_iterations,
                         syntax::Diagnostics& diags);

private:
    bool discrete_changed() const;
    /// Solves the mixed system at t (see above); false if Newton fails (y, y' then as before).
    bool solve_mixed(double t, double* y, double* yp);
    /// Newton on the mixed systems' rows for their unknowns, with the relations frozen.
    bool newton(double t, double* y, double* yp);
    void check_terminations(std::size_t branch, EventOutcome& out);
    /// Runs the branches in firing_ (with their reinits and terminations); false, with `out`
    /// failed, if what they assign does not settle.
    bool run_branches(double t, double* y, double* yp, EventOutcome& out, syntax::Diagnostics& diags);

    LoadedModel& m_;
    std::vector<std::int32_t> discrete_;  ///< symbols that change only at events
    std::vector<double> conditions_, previous_, residual_, relations_before_;
    bool has_algebraic_ = false;  ///< y holds algebraic tearing variables
    std::vector<double> matrix_, step_, f_shifted_, g_;
    std::vector<double> band_saved_;  ///< the relations' noise bands while exact signs are taken
    std::vector<std::int8_t> sense_;  ///< by relation: 1 >, 2 >=, -1 <, -2 <=, 0 not a comparison
    struct Unknown {
        std::int32_t component;
        bool derivative;  ///< y'[component] rather than y[component]
    };
    std::vector<Unknown> unknowns_;  ///< of the mixed systems' Newton
    std::vector<std::int32_t> rows_, pivot_;  ///< their rows of F
    /// when-branch indices by clause, in branch order
    std::vector<std::vector<std::size_t>> clauses_;
    std::vector<std::size_t> firing_;  ///< branches firing at this event iteration
    std::vector<double> branch_values_, last_values_, reinit_values_;
    std::vector<double> saved_y_, saved_yp_;
};

}  // namespace lbrm::solve
