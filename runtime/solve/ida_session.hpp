// One IDA integrator (SUNDIALS 6.4) over a loaded model: context, vectors, tolerances, the dense
// or KLU linear solver with our Jacobian, root functions for the zero crossings, and the
// callbacks. What the callbacks saw going wrong is kept in `health` for diagnose.cpp, and IDA's
// own error messages are captured instead of printed.
#pragma once

#include "runtime/solve/jacobian.hpp"
#include "runtime/solve/loaded_model.hpp"
#include "runtime/solve/simulate.hpp"

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <cstdint>
#include <string>
#include <vector>

namespace lbrm::solve {

/// The first failure a callback met since the last clear().
struct SolverHealth {
    bool failed = false;
    double time = 0;
    std::int32_t bad_row = -1;        ///< a residual row that was not finite
    std::int32_t singular_block = -1; ///< Dae block whose linear system was singular
    bool function_failed = false;
    std::string function_message;
    std::int32_t residual_failures = 0;
    void clear() { *this = SolverHealth{}; }
};

class IdaSession {
public:
    IdaSession(LoadedModel& m, JacobianFill& jac, const SimulationOptions& options,
               SimulationStats& stats);
    ~IdaSession();
    IdaSession(const IdaSession&) = delete;
    IdaSession& operator=(const IdaSession&) = delete;

    /// IDACreate/IDAInit at (t0, y, y') taken from `y()`/`yp()`; false with `message` on failure.
    bool start(double t0, std::string& message);
    /// IDAReInit at t with the current `y()`/`yp()` (after an event), keeping the counters.
    bool restart(double t, std::string& message);
    /// IDACalcIC (algebraic components and y' for fixed states) towards `tout1`; the consistent
    /// values are written back into y()/yp().
    int calc_ic(double tout1);
    /// y' consistent with y() at t after an event, without IDACalcIC: when each residual row
    /// holds one y' with a constant coefficient c (the explicit state form of the reduced DAE,
    /// rows in any order: found from the Jacobian at cj = 1 and 0, once), one step
    /// y'[col] -= F[row] / c is exact. True if F(t, y, y') is then zero to rounding (checked at
    /// every call); otherwise yp() is unchanged and the caller re-initializes with calc_ic.
    bool explicit_derivatives(double t);
    /// The same correction of a y' given with y at t (an output instant inside the last step, an
    /// event's left limit): IDA's y' there is only as accurate as the step's error test, and the
    /// derivatives written to the result (der(x), accelerations, variables aliased to them)
    /// should satisfy the model's equations at the written y. False (yp unchanged) where the
    /// model has no explicit state form.
    bool derivatives_explicit(double t, const double* y, double* yp);
    /// The first step after an event: the last step's length h, unless y' jumped so far that
    /// h times the jump (in IDA's error weights) exceeds 1, the order of what one step may move
    /// y: a stiff loop's step response then needs a short first step, so IDA estimates it from
    /// y' (0 = IDA's own estimate).
    double initial_step_after_jump(double h, const double* yp_before);
    /// Goes on after an event at t = the end of the last step (a sample instant, a stop time)
    /// without a restart: y is continuous there and only y' jumps, from `yp_before` to yp(), so
    /// the history polynomial is corrected by (s - t) (y'(t+) - y'(t-)) and IDA keeps its order
    /// and step (its error test still judges every step after it). The root functions are
    /// re-taken at t with the new discrete values (`g`). False (nothing changed) where that does
    /// not apply: then restart().
    bool continue_after_event(double t, const double* yp_before, const double* g);

    /// y and y' at t inside the last step (IDAGetDky), into interpolated_y()/interpolated_yp().
    bool interpolate(double t);
    double* interpolated_y() { return N_VGetArrayPointer(iy_); }
    double* interpolated_yp() { return N_VGetArrayPointer(iyp_); }

    double* y() { return N_VGetArrayPointer(y_); }
    double* yp() { return N_VGetArrayPointer(yp_); }
    N_Vector y_vector() { return y_; }
    N_Vector yp_vector() { return yp_; }
    void* mem() { return mem_; }
    /// IDA components (>= 1: a model without any integrates a dummy z' = 0).
    std::int64_t size() const { return n_; }
    bool sparse() const { return sparse_; }
    /// Adds IDA's counters since the last start/restart to the stats.
    void collect_stats();
    double last_step() const;

    const std::string& ida_message() const { return ida_message_; }
    SolverHealth health;

    // callback side
    int residual(double t, N_Vector y, N_Vector yp, N_Vector r);
    int jacobian(double t, double cj, N_Vector y, N_Vector yp, SUNMatrix jac);
    int roots(double t, N_Vector y, N_Vector yp, double* g);
    void capture(int code, const char* function, const char* message);

private:
    void record_failure(double t);
    bool configure(std::string& message);

    LoadedModel& m_;
    JacobianFill& jac_;
    const SimulationOptions& options_;
    SimulationStats& stats_;
    std::int64_t n_ = 0;
    bool sparse_ = false;
    SUNContext ctx_ = nullptr;
    N_Vector y_ = nullptr, yp_ = nullptr, abstol_ = nullptr, id_ = nullptr, iy_ = nullptr, iyp_ = nullptr;
    SUNMatrix a_ = nullptr;
    SUNLinearSolver ls_ = nullptr;
    void* mem_ = nullptr;
    std::string ida_message_;
    std::vector<double> scratch_;  // residual output of the root function
    bool learn_derivative_rows(double t);
    bool try_derivative_rows(double t);
    bool correct_derivatives(double t, const double* y, double* yp);
    std::vector<double> saved_yp_;  // explicit_derivatives' y' to fall back to
    // explicit_derivatives: the y' component and its coefficient of each residual row
    std::vector<std::int32_t> row_column_;
    std::vector<double> row_coefficient_, dyp_;
    std::vector<bool> column_taken_;
    bool rows_learned_ = false, explicit_form_known_bad_ = false;
    int explicit_form_failures_ = 0;
};

}  // namespace lbrm::solve
