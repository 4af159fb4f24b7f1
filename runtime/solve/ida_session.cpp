#include "runtime/solve/ida_session.hpp"

#include <ida/ida.h>
// IDA's memory layout, for continue_after_event (the history arrays): it is the installed
// library's own header, so it matches the library; the layout is checked against 6.x.
#include <ida/ida_impl.h>
#include <sundials/sundials_config.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace lbrm::solve {

namespace {

int residual_fn(double t, N_Vector y, N_Vector yp, N_Vector r, void* self) {
    return static_cast<IdaSession*>(self)->residual(t, y, yp, r);
}
int jacobian_fn(double t, double cj, N_Vector y, N_Vector yp, N_Vector, SUNMatrix jac, void* self,
                N_Vector, N_Vector, N_Vector) {
    return static_cast<IdaSession*>(self)->jacobian(t, cj, y, yp, jac);
}
int root_fn(double t, N_Vector y, N_Vector yp, double* g, void* self) {
    return static_cast<IdaSession*>(self)->roots(t, y, yp, g);
}
void error_fn(int code, const char*, const char* function, char* message, void* self) {
    static_cast<IdaSession*>(self)->capture(code, function, message);
}

}  // namespace

IdaSession::IdaSession(LoadedModel& m, JacobianFill& jac, const SimulationOptions& options,
                       SimulationStats& stats)
    : m_(m), jac_(jac), options_(options), stats_(stats) {
    n_ = std::max<std::int64_t>(static_cast<std::int64_t>(m.size()), 1);
    sparse_ = static_cast<std::int64_t>(m.size()) >= options.sparse_threshold;
    SUNContext_Create(nullptr, &ctx_);
    y_ = N_VNew_Serial(n_, ctx_);
    yp_ = N_VNew_Serial(n_, ctx_);
    abstol_ = N_VNew_Serial(n_, ctx_);
    id_ = N_VNew_Serial(n_, ctx_);
    iy_ = N_VNew_Serial(n_, ctx_);
    iyp_ = N_VNew_Serial(n_, ctx_);
    N_VConst(0.0, y_);
    N_VConst(0.0, yp_);
    scratch_.assign(static_cast<std::size_t>(n_), 0.0);
    saved_yp_.assign(static_cast<std::size_t>(n_), 0.0);
    row_column_.assign(static_cast<std::size_t>(n_), -1);
    row_coefficient_.assign(static_cast<std::size_t>(n_), 0.0);
    column_taken_.assign(static_cast<std::size_t>(n_), false);
    dyp_.assign(m.dae.jacobian.size(), 0.0);
    double* atol = N_VGetArrayPointer(abstol_);
    double* id = N_VGetArrayPointer(id_);
    atol[0] = options.tolerance;
    id[0] = 1;  // the dummy component of an empty model is differential
    for (std::size_t i = 0; i < m.size(); ++i) {
        const auto& sym = m.dae.system.symbols[static_cast<std::size_t>(m.model.y_symbols[i])];
        atol[i] = sym.nominal ? options.tolerance * std::max(std::abs(*sym.nominal), 1e-12)
                              : options.tolerance;
        id[i] = m.model.yp_symbols[i] >= 0 ? 1.0 : 0.0;
    }
}

IdaSession::~IdaSession() {
    if (mem_) IDAFree(&mem_);
    if (ls_) SUNLinSolFree(ls_);
    if (a_) SUNMatDestroy(a_);
    for (N_Vector v : {y_, yp_, abstol_, id_, iy_, iyp_})
        if (v) N_VDestroy(v);
    if (ctx_) SUNContext_Free(&ctx_);
}

bool IdaSession::configure(std::string& message) {
    auto fail = [&](const char* what) {
        message = std::string("could not set up IDA (") + what + ")" +
                  (ida_message_.empty() ? "" : ": " + ida_message_);
        return false;
    };
    if (IDASetErrHandlerFn(mem_, error_fn, this) != IDA_SUCCESS) return fail("error handler");
    if (IDASetUserData(mem_, this) != IDA_SUCCESS) return fail("user data");
    if (IDASVtolerances(mem_, options_.tolerance, abstol_) != IDA_SUCCESS) return fail("tolerances");
    if (IDASetId(mem_, id_) != IDA_SUCCESS) return fail("component kinds");
    if (sparse_) {
        a_ = SUNSparseMatrix(n_, n_, std::max<std::int64_t>(jac_.nonzeros(), 1), CSC_MAT, ctx_);
        ls_ = SUNLinSol_KLU(y_, a_, ctx_);
    } else {
        a_ = SUNDenseMatrix(n_, n_, ctx_);
        ls_ = SUNLinSol_Dense(y_, a_, ctx_);
    }
    if (!a_ || !ls_) return fail("linear solver");
    if (IDASetLinearSolver(mem_, ls_, a_) != IDA_SUCCESS) return fail("linear solver");
    if (IDASetJacFn(mem_, jacobian_fn) != IDA_SUCCESS) return fail("Jacobian");
    if (m_.layout.relations > 0) {
        if (IDARootInit(mem_, m_.layout.relations, root_fn) != IDA_SUCCESS) return fail("roots");
        IDASetNoInactiveRootWarn(mem_);
    }
    IDASetMaxNumSteps(mem_, 100000);
    // Algebraic components (tearing variables of nonlinear loops) are left out of the local
    // error test: they follow from the states, and those that depend on state derivatives
    // (the cut forces of a multibody loop are linear in the accelerations) have errors one
    // order lower than y, which held IDA at order 1 (a 3-link arm at 1e-8: 200,000 steps per
    // second instead of 2,300).
    IDASetSuppressAlg(mem_, SUNTRUE);
    return true;
}

bool IdaSession::start(double t0, std::string& message) {
    mem_ = IDACreate(ctx_);
    if (!mem_) {
        message = "could not create the IDA integrator";
        return false;
    }
    if (IDAInit(mem_, residual_fn, t0, y_, yp_) != IDA_SUCCESS) {
        message = "IDAInit failed: " + ida_message_;
        return false;
    }
    return configure(message);
}

bool IdaSession::restart(double t, std::string& message) {
    collect_stats();
    if (IDAReInit(mem_, t, y_, yp_) != IDA_SUCCESS) {
        message = "IDAReInit failed: " + ida_message_;
        return false;
    }
    return true;
}

int IdaSession::calc_ic(double tout1) {
    int flag = IDACalcIC(mem_, IDA_YA_YDP_INIT, tout1);
    if (flag == IDA_SUCCESS) IDAGetConsistentIC(mem_, y_, yp_);
    return flag;
}

bool IdaSession::learn_derivative_rows(double t) {
    // dF/dy' = J(cj = 1) - J(cj = 0), by Jacobian entry
    const auto& entries = m_.dae.jacobian;
    double* y0 = y();
    double* yp0 = yp();
    jac_.evaluate(t, y0, yp0, 0.0);
    std::copy(jac_.values().begin(), jac_.values().end(), dyp_.begin());
    jac_.evaluate(t, y0, yp0, 1.0);
    m_.error() = 0;
    std::fill(row_column_.begin(), row_column_.end(), -1);
    std::vector<bool>& taken = column_taken_;
    std::fill(taken.begin(), taken.end(), false);
    for (std::size_t e = 0; e < entries.size(); ++e) {
        const double d = jac_.values()[e] - dyp_[e];
        if (d == 0) continue;
        const auto row = static_cast<std::size_t>(entries[e].row);
        const auto col = static_cast<std::size_t>(entries[e].column);
        if (row_column_[row] >= 0 || taken[col] || !std::isfinite(d)) return false;  // not one y' per row
        row_column_[row] = static_cast<std::int32_t>(col);
        row_coefficient_[row] = d;
        taken[col] = true;
    }
    return std::all_of(row_column_.begin(), row_column_.end(), [](std::int32_t c) { return c >= 0; });
}

bool IdaSession::try_derivative_rows(double t) { return correct_derivatives(t, y(), yp()); }

bool IdaSession::derivatives_explicit(double t, const double* y, double* yp) {
    if (m_.size() == 0 || explicit_form_known_bad_) return false;
    if (!rows_learned_) {
        rows_learned_ = learn_derivative_rows(t);
        if (!rows_learned_) {
            explicit_form_known_bad_ = true;  // its structure has no explicit form
            return false;
        }
    }
    std::copy_n(yp, n_, saved_yp_.begin());
    return correct_derivatives(t, y, yp);
}

bool IdaSession::correct_derivatives(double t, const double* y, double* yp) {
    double* f = scratch_.data();
    m_.run_residual(t, y, yp, f);
    bool ok = m_.error() == 0;
    for (std::int64_t i = 0; ok && i < n_; ++i) {
        const auto r = static_cast<std::size_t>(i);
        if (!std::isfinite(f[r])) ok = false;
        yp[row_column_[r]] -= f[r] / row_coefficient_[r];
    }
    if (ok) {
        m_.run_residual(t, y, yp, f);
        ok = m_.error() == 0;
        // F balances terms of the size of y' (times the row's coefficient): zero to rounding
        for (std::int64_t i = 0; ok && i < n_; ++i) {
            const auto r = static_cast<std::size_t>(i);
            const auto c = static_cast<std::size_t>(row_column_[r]);
            const double size = std::abs(row_coefficient_[r]) * (1 + std::abs(yp[c]) + std::abs(saved_yp_[c]));
            if (!(std::abs(f[r]) <= 1e-10 * size)) ok = false;
        }
    }
    m_.error() = 0;
    if (!ok) std::copy(saved_yp_.begin(), saved_yp_.end(), yp);
    return ok;
}

bool IdaSession::explicit_derivatives(double t) {
    if (m_.size() == 0 || explicit_form_known_bad_) return false;
    std::copy_n(yp(), n_, saved_yp_.begin());
    // the rows found at an earlier event are tried first (checked by the residual anyway)
    if (rows_learned_ && try_derivative_rows(t)) return true;
    rows_learned_ = learn_derivative_rows(t);
    if (!rows_learned_) {
        explicit_form_known_bad_ = ++explicit_form_failures_ >= 3;
        return false;
    }
    return try_derivative_rows(t);
}

double IdaSession::initial_step_after_jump(double h, const double* yp_before) {
    if (!(h > 0) || !mem_ || n_ == 0) return 0;
    N_Vector weights = N_VClone(y_);
    if (!weights) return 0;
    double norm = 0;
    if (IDAGetErrWeights(mem_, weights) == IDA_SUCCESS) {
        const double* w = N_VGetArrayPointer(weights);
        const double* yp_now = yp();
        for (std::int64_t i = 0; i < n_; ++i) {
            const double d = w[i] * (yp_now[i] - yp_before[i]);
            norm += d * d;
        }
        norm = std::sqrt(norm / static_cast<double>(n_));
    }
    N_VDestroy(weights);
    return h * norm > 1 ? 0 : h;
}

bool IdaSession::continue_after_event(double t, const double* yp_before, const double* g) {
#if SUNDIALS_VERSION_MAJOR != 6
    (void)t, (void)yp_before, (void)g;
    return false;
#else
    if (!mem_ || m_.size() == 0) return false;
    auto* ida = static_cast<IDAMem>(mem_);
    // only at the end of the last step: the history's newest point is the event's
    const double roundoff = 100 * std::numeric_limits<double>::epsilon() * (std::abs(t) + std::abs(ida->ida_hh));
    if (ida->ida_nst == 0 || ida->ida_kused < 1 || std::abs(ida->ida_tn - t) > roundoff) return false;
    const double* id = N_VGetArrayPointer(id_);
    for (std::int64_t i = 0; i < n_; ++i)
        if (id[i] == 0) return false;  // an algebraic component may jump: it needs a restart
    if (ida->ida_nrtfn > 0) {
        if (std::abs(ida->ida_tlo - t) > roundoff) return false;
        for (int k = 0; k < ida->ida_nrtfn; ++k)
            if (g[k] == 0 || !ida->ida_gactive[k]) return false;
    }
    // y(s) + (s - tn) dy': its divided differences of order >= 2 vanish, the first grows by dy'
    double* phi1 = N_VGetArrayPointer(ida->ida_phi[1]);
    const double* yp_after = N_VGetArrayPointer(yp_);
    const double psi0 = ida->ida_psi[0];
    for (std::int64_t i = 0; i < n_; ++i) phi1[i] += psi0 * (yp_after[i] - yp_before[i]);
    for (int k = 0; k < ida->ida_nrtfn; ++k) ida->ida_glo[k] = g[k];
    return true;
#endif
}

bool IdaSession::interpolate(double t) {
    return IDAGetDky(mem_, t, 0, iy_) == IDA_SUCCESS && IDAGetDky(mem_, t, 1, iyp_) == IDA_SUCCESS;
}

void IdaSession::collect_stats() {
    if (!mem_) return;
    long steps = 0, nni = 0, etf = 0;
    IDAGetNumSteps(mem_, &steps);
    IDAGetNumNonlinSolvIters(mem_, &nni);
    IDAGetNumErrTestFails(mem_, &etf);
    stats_.steps += steps;
    stats_.nonlinear_iterations += nni;
    stats_.error_test_failures += etf;
}

double IdaSession::last_step() const {
    double h = 0;
    if (mem_) IDAGetLastStep(mem_, &h);
    return h;
}

void IdaSession::record_failure(double t) {
    ++health.residual_failures;
    if (!health.failed) health.time = t;
    health.failed = true;
}

int IdaSession::residual(double t, N_Vector y, N_Vector yp, N_Vector r) {
    ++stats_.residual_evaluations;
    double* out = N_VGetArrayPointer(r);
    const double* in = N_VGetArrayPointer(y);
    const double* in2 = N_VGetArrayPointer(yp);
    m_.run_residual(t, in, in2, out);
    if (m_.size() == 0) out[0] = in2[0];
    if (m_.error() != 0) {
        record_failure(t);
        if (m_.error() > 0 && health.singular_block < 0)
            health.singular_block = static_cast<std::int32_t>(m_.error()) - 1;
        if (m_.error() < 0 && !health.function_failed) {
            health.function_failed = true;
            health.function_message = m_.functions.last_error();
        }
        m_.error() = 0;
        return 1;
    }
    for (std::int64_t i = 0; i < n_; ++i)
        if (!std::isfinite(out[i])) {
            record_failure(t);
            if (health.bad_row < 0) health.bad_row = static_cast<std::int32_t>(i);
            return 1;
        }
    return 0;
}

int IdaSession::jacobian(double t, double cj, N_Vector y, N_Vector yp, SUNMatrix jac) {
    ++stats_.jacobian_evaluations;
    ++stats_.residual_evaluations;  // the residual run the Jacobian program starts from
    bool finite = jac_.evaluate(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp), cj);
    m_.error() = 0;
    if (sparse_) {
        jac_.fill_csc(SUNSparseMatrix_IndexPointers(jac), SUNSparseMatrix_IndexValues(jac),
                      SUNSparseMatrix_Data(jac));
        if (m_.size() == 0) {
            SUNSparseMatrix_IndexPointers(jac)[1] = 1;
            SUNSparseMatrix_IndexValues(jac)[0] = 0;
            SUNSparseMatrix_Data(jac)[0] = cj;
        }
    } else {
        jac_.fill_dense(SUNDenseMatrix_Data(jac), n_);
        if (m_.size() == 0) SUNDenseMatrix_Data(jac)[0] = cj;
    }
    return finite ? 0 : 1;
}

int IdaSession::roots(double t, N_Vector y, N_Vector yp, double* g) {
    ++stats_.residual_evaluations;
    m_.run_residual(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp), scratch_.data());
    m_.error() = 0;
    m_.zero_crossings->run(m_.frame.data(), nullptr, nullptr, g);
    return 0;
}

void IdaSession::capture(int code, const char* function, const char* message) {
    if (code == IDA_WARNING) return;
    ida_message_ = std::string(function ? function : "IDA") + ": " + (message ? message : "");
}

}  // namespace lbrm::solve
