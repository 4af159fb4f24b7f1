#include "runtime/solve/initialize.hpp"

#include "runtime/solve/diagnose.hpp"

#include "lang/symbolic/evaluate.hpp"

#include <Eigen/Dense>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace lbrm::solve {

namespace {

// Damped Newton on one Residual step: unknowns are its tearing symbols (read from the frame as
// the start values), the Jacobian by forward differences.
struct StepNewton {
    LoadedModel& m;
    const eval::Executable& program;
    const eval::InitStep& step;
    Eigen::VectorXd z, r, trial_r;
    Eigen::MatrixXd jac;
    double worst = 0;         // largest |residual| at the end
    Eigen::Index worst_row = 0;

    bool residuals(const Eigen::VectorXd& at, Eigen::VectorXd& out) {
        m.error() = 0;
        program.run(m.frame.data(), at.data(), nullptr, out.data());
        return m.error() == 0 && out.allFinite();
    }

    bool solve() {
        const auto n = static_cast<Eigen::Index>(step.tearing.size());
        z.resize(n);
        r.resize(n);
        trial_r.resize(n);
        jac.resize(n, n);
        for (Eigen::Index k = 0; k < n; ++k) z(k) = m.slot(step.tearing[static_cast<std::size_t>(k)]);
        Eigen::VectorXd scale(n), trial(n);
        for (Eigen::Index k = 0; k < n; ++k) {
            const auto& sym = m.dae.system.symbols[static_cast<std::size_t>(step.tearing[static_cast<std::size_t>(k)])];
            scale(k) = std::max({std::abs(z(k)), sym.nominal ? std::abs(*sym.nominal) : 0.0, 1.0});
        }
        bool ok = residuals(z, r);
        for (int iteration = 0; ok && iteration < m.init_newton_limit; ++iteration) {
            ++m.init_newton_iterations;
            for (Eigen::Index j = 0; j < n; ++j) {
                const double h = 1e-7 * std::max(std::abs(z(j)), scale(j) * 1e-3);
                trial = z;
                trial(j) += h;
                if (!residuals(trial, trial_r)) return finish(false);
                jac.col(j) = (trial_r - r) / h;
            }
            // converged when every residual is small against the size of its row's terms
            bool converged = true;
            for (Eigen::Index i = 0; i < n; ++i) {
                double row_scale = 1e-3;
                for (Eigen::Index j = 0; j < n; ++j) row_scale += std::abs(jac(i, j)) * scale(j);
                if (std::abs(r(i)) > 1e-10 * row_scale) converged = false;
            }
            if (converged) return finish(true);
            Eigen::FullPivLU<Eigen::MatrixXd> lu(jac);
            if (lu.rank() < n) return finish(false);
            Eigen::VectorXd dz = lu.solve(-r);
            double norm = r.norm(), lambda = 1;
            bool accepted = false;
            for (int halving = 0; halving < 20; ++halving, lambda *= 0.5) {
                trial = z + lambda * dz;
                if (residuals(trial, trial_r) && trial_r.norm() < (1 - 1e-4 * lambda) * norm) {
                    accepted = true;
                    break;
                }
            }
            if (!accepted) {  // a full step that does not reduce the residual: take it if tiny
                if ((dz.array().abs() / scale.array()).maxCoeff() < 1e-12) return finish(true);
                return finish(false);
            }
            z = trial;
            r = trial_r;
            if ((lambda * dz.array().abs() / scale.array()).maxCoeff() < 1e-14) return finish(true);
        }
        return finish(false);
    }

    bool finish(bool ok) {
        residuals(z, r);  // leave the frame at the final point
        worst = 0;
        for (Eigen::Index i = 0; i < r.size(); ++i)
            if (!(std::abs(r(i)) <= worst)) worst = std::abs(r(i)), worst_row = i;
        return ok;
    }
};

void report_no_convergence(const LoadedModel& m, const StepNewton& newton, double t,
                           syntax::Diagnostics& diags, std::string& message) {
    const eval::InitStep& step = newton.step;
    std::string vars;
    for (std::int32_t s : step.tearing) vars += (vars.empty() ? "`" : ", `") + m.name(s) + "`";
    message = fmt::format("initialization did not converge at t = {}: the nonlinear system of {} "
                          "equation(s) for {} (largest residual {:.3g})",
                          t, step.equations.size(), vars, newton.worst);
    syntax::Span span;
    if (!step.equations.empty())
        span = init_equation(m.dae, step.equations[static_cast<std::size_t>(newton.worst_row)]).span;
    diags.error("N001", span, message);
    for (std::size_t k = 0; k < step.equations.size(); ++k) {
        const dae::ScalarEquation& eq = init_equation(m.dae, step.equations[k]);
        diags.note(eq.span, fmt::format("0 = {} (residual {:.3g}), equation",
                                        print_node(m.dae, eq.residual), std::abs(newton.r(static_cast<Eigen::Index>(k)))));
    }
}

// The redundant initial equations left out of the initialization must hold (N010).
bool check_redundant(const LoadedModel& m, double tolerance, syntax::Diagnostics& diags,
                     std::string& message) {
    const auto& syms = m.dae.system.symbols;
    symbolic::EvalPoint at;
    at.symbols = std::span<const double>(m.frame.data(), syms.size());
    at.pre_symbols = std::span<const double>(m.frame.data() + m.layout.pre, syms.size());
    at.time = m.frame[static_cast<std::size_t>(m.layout.time)];
    for (std::int32_t id : m.dae.init.redundant_equations) {
        const dae::ScalarEquation& eq = init_equation(m.dae, id);
        double r = symbolic::evaluate(m.dae.system.dag, eq.residual, at, true);
        if (std::isnan(r)) continue;  // e.g. a user function call, which this evaluation lacks
        if (std::abs(r) > std::sqrt(tolerance)) {  // Newton's results, not the integrator's
            message = fmt::format("redundant initial equation does not hold: 0 = {} has residual {:.6g}",
                                  print_node(m.dae, eq.residual), r);
            diags.error("N010", eq.span, message);
            return false;
        }
    }
    return true;
}

}  // namespace

void fire_initial_branches(LoadedModel& m, std::vector<double>& reinit_scratch) {
    for (std::size_t j = 0; j < m.model.when_branches.size(); ++j) {
        const eval::WhenBranchCode& b = m.model.when_branches[j];
        if (!b.initial) continue;
        reinit_scratch.assign(b.reinit_states.size() + 1, 0.0);
        m.actions[j]->run(m.frame.data(), nullptr, nullptr, reinit_scratch.data());
        for (std::size_t k = 0; k < b.reinit_states.size(); ++k) m.slot(b.reinit_states[k]) = reinit_scratch[k];
    }
}

bool initialize(LoadedModel& m, double start_time, double tolerance, syntax::Diagnostics& diags,
                std::string& message) {
    m.frame = m.layout.initial_frame;
    m.frame.resize(static_cast<std::size_t>(m.layout.frame_size), 0.0);
    m.time() = start_time;
    m.set_flags(true, true);
    std::vector<double> scratch;
    for (std::size_t i = 0; i < m.model.init.size(); ++i) {
        const eval::InitStep& step = m.model.init[i];
        m.error() = 0;
        if (step.kind == dae::BlockKind::Residual) {
            StepNewton newton{m, *m.init[i], step, {}, {}, {}, {}};
            if (!newton.solve()) {
                if (m.error() > 0) {
                    message = report_singular_block(m, m.dae.init.blocks, static_cast<std::int32_t>(m.error()) - 1,
                                                    start_time, true, diags);
                    return false;
                }
                if (m.error() < 0) {
                    message = "function call failed during initialization: " + m.functions.last_error();
                    diags.error("N009", syntax::Span{}, message);
                    return false;
                }
                report_no_convergence(m, newton, start_time, diags, message);
                return false;
            }
        } else {
            scratch.assign(static_cast<std::size_t>(std::max(step.program.outputs, 1)), 0.0);
            m.init[i]->run(m.frame.data(), nullptr, nullptr, scratch.data());
        }
        if (m.error() > 0) {
            message = report_singular_block(m, m.dae.init.blocks, static_cast<std::int32_t>(m.error()) - 1,
                                            start_time, true, diags);
            return false;
        }
        if (m.error() < 0) {
            message = "function call failed during initialization: " + m.functions.last_error();
            diags.error("N009", syntax::Span{}, message);
            return false;
        }
    }
    fire_initial_branches(m, scratch);
    if (!check_redundant(m, tolerance, diags, message)) return false;
    return true;
}

}  // namespace lbrm::solve
