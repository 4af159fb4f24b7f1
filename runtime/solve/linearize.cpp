#include "runtime/solve/linearize.hpp"

#include "runtime/solve/initialize.hpp"
#include "runtime/solve/loaded_model.hpp"

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include <algorithm>
#include <numeric>

namespace lbrm::solve {

namespace {

/// Keeps the frame of the last output instant.
class LastFrame : public Observer {
public:
    bool row(double t, std::span<const double> frame) override {
        time = t;
        values.assign(frame.begin(), frame.end());
        return true;
    }
    double time = 0;
    std::vector<double> values;
};

}  // namespace

std::optional<Linearization> linearize(const dae::Dae& dae, const eval::CompiledModel& model,
                                       const SimulationOptions& options, double at,
                                       syntax::Diagnostics& diags, std::string& message) {
    std::unique_ptr<LoadedModel> m = LoadedModel::load(dae, model, options.backend, message);
    if (!m) return std::nullopt;
    Linearization lin;
    lin.time = options.start_time;
    if (at > options.start_time) {
        SimulationOptions to = options;
        to.stop_time = at;
        to.intervals = 1;
        LastFrame last;
        SimulationResult r = simulate(*m, to, last, diags);  // on the one loaded model
        if (r.status != SimulationStatus::Finished || last.values.empty()) {
            message = fmt::format("the run to t = {} did not finish: {}", at, r.message);
            return std::nullopt;
        }
        m->frame = std::move(last.values);
        m->frame.resize(static_cast<std::size_t>(model.layout.frame_size), 0.0);
        lin.time = last.time;
    } else if (!initialize(*m, options.start_time, options.tolerance, diags, message)) {
        return std::nullopt;
    }
    m->set_flags(false, false);
    const auto n = static_cast<Eigen::Index>(m->size());
    std::vector<Eigen::Index> states, algebraic;
    for (Eigen::Index i = 0; i < n; ++i)
        (model.yp_symbols[static_cast<std::size_t>(i)] >= 0 ? states : algebraic).push_back(i);
    if (states.empty()) {
        message = "the model has no states: nothing to linearize";
        return std::nullopt;
    }
    Eigen::VectorXd y(n), yp(n), F0(n), F(n);
    m->read_y(y.data(), yp.data());
    m->run_residual(lin.time, y.data(), yp.data(), F0.data());
    Eigen::MatrixXd Fy(n, n), Fyp(n, n);
    auto step = [](double v) { return 1e-7 * std::max(1.0, std::abs(v)); };
    for (Eigen::Index j = 0; j < n; ++j) {
        double h = step(y[j]), keep = y[j];
        y[j] = keep + h;
        m->run_residual(lin.time, y.data(), yp.data(), F.data());
        Fy.col(j) = (F - F0) / h;
        y[j] = keep;
        if (model.yp_symbols[static_cast<std::size_t>(j)] < 0) {
            Fyp.col(j).setZero();
            continue;
        }
        h = step(yp[j]);
        keep = yp[j];
        yp[j] = keep + h;
        m->run_residual(lin.time, y.data(), yp.data(), F.data());
        Fyp.col(j) = (F - F0) / h;
        yp[j] = keep;
    }
    m->run_residual(lin.time, y.data(), yp.data(), F.data());  // leave the frame at the point
    const auto ns = static_cast<Eigen::Index>(states.size());
    Eigen::MatrixXd M(n, n), Fx(n, ns);
    for (Eigen::Index k = 0; k < ns; ++k) {
        M.col(k) = Fyp.col(states[static_cast<std::size_t>(k)]);
        Fx.col(k) = Fy.col(states[static_cast<std::size_t>(k)]);
    }
    for (std::size_t k = 0; k < algebraic.size(); ++k)
        M.col(ns + static_cast<Eigen::Index>(k)) = Fy.col(algebraic[k]);
    Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
    if (lu.rank() < n) {
        message = "dF/d(der(x), z) is singular at this point: the states do not determine the "
                  "derivatives";
        return std::nullopt;
    }
    Eigen::MatrixXd X = lu.solve(-Fx);
    lin.A = X.topRows(ns);
    for (Eigen::Index k : states)
        lin.states.push_back(m->name(model.y_symbols[static_cast<std::size_t>(k)]));
    Eigen::EigenSolver<Eigen::MatrixXd> es(lin.A);
    if (es.info() != Eigen::Success) {
        message = "the eigenvalue iteration did not converge";
        return std::nullopt;
    }
    std::vector<Eigen::Index> order(static_cast<std::size_t>(ns));
    std::iota(order.begin(), order.end(), 0);
    const Eigen::VectorXcd values = es.eigenvalues();
    std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
        return values[a].real() > values[b].real();
    });
    lin.eigenvalues.resize(ns);
    lin.eigenvectors.resize(ns, ns);
    const Eigen::MatrixXcd vectors = es.eigenvectors();
    for (Eigen::Index k = 0; k < ns; ++k) {
        const Eigen::Index from = order[static_cast<std::size_t>(k)];
        lin.eigenvalues[k] = values[from];
        Eigen::VectorXcd v = vectors.col(from);
        Eigen::Index big = 0;
        v.cwiseAbs().maxCoeff(&big);
        if (std::abs(v[big]) > 0) v /= v[big];
        lin.eigenvectors.col(k) = v;
    }
    return lin;
}

}  // namespace lbrm::solve
