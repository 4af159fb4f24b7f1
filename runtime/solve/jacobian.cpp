#include "runtime/solve/jacobian.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <utility>

namespace lbrm::solve {

JacobianFill::JacobianFill(LoadedModel& m) : m_(m) {
    const char* check = std::getenv("LBRM_CHECK_JACOBIAN");
    check_ = check && *check && *check != '0';
    const auto& entries = m.dae.jacobian;
    const std::size_t n = m.size();
    values_.assign(entries.size(), 0.0);
    f0_.assign(n, 0.0);
    f1_.assign(n, 0.0);
    std::map<std::int32_t, std::pair<std::vector<std::int32_t>, std::vector<std::int32_t>>> numeric;
    std::map<std::pair<std::int32_t, std::int32_t>, std::size_t> positions;  // (col, row)
    for (std::size_t e = 0; e < entries.size(); ++e) {
        if (entries[e].numeric_y) numeric[entries[e].column].first.push_back(static_cast<std::int32_t>(e));
        if (entries[e].numeric_yp) numeric[entries[e].column].second.push_back(static_cast<std::int32_t>(e));
        positions.emplace(std::make_pair(entries[e].column, entries[e].row), 0);
    }
    for (auto& [col, lists] : numeric) {
        numeric_columns_.push_back(col);
        numeric_y_entries_.push_back(std::move(lists.first));
        numeric_yp_entries_.push_back(std::move(lists.second));
    }
    col_start_.assign(n + 1, 0);
    std::size_t k = 0;
    for (auto& [key, pos] : positions) {
        pos = k++;
        col_rows_.push_back(key.second);
        ++col_start_[static_cast<std::size_t>(key.first) + 1];
    }
    for (std::size_t c = 0; c < n; ++c) col_start_[c + 1] += col_start_[c];
    position_.resize(entries.size());
    for (std::size_t e = 0; e < entries.size(); ++e)
        position_[e] = positions.at(std::make_pair(entries[e].column, entries[e].row));
}

bool JacobianFill::evaluate(double t, double* y, double* yp, double cj) {
    m_.run_residual(t, y, yp, f0_.data());
    m_.slot(m_.layout.cj) = cj;
    m_.jacobian->run(m_.frame.data(), nullptr, nullptr, values_.data());
    for (std::size_t c = 0; c < numeric_columns_.size(); ++c) {
        const auto j = static_cast<std::size_t>(numeric_columns_[c]);
        // y and y' are perturbed one at a time: a joint perturbation (h, cj h) would move y' by
        // cj h, far outside the linear range when cj is large (small steps) and F is nonlinear
        // in y' (centripetal terms). The program left these parts out: add them.
        auto add_difference = [&](double* v, const std::vector<std::int32_t>& entries, double scale) {
            if (entries.empty()) return;
            const double v0 = v[j];
            const double h = 1.5e-8 * std::max(std::abs(v0), 1.0);
            v[j] = v0 + h;
            m_.run_residual(t, y, yp, f1_.data());
            v[j] = v0;
            for (std::int32_t e : entries) {
                const auto row = static_cast<std::size_t>(m_.dae.jacobian[static_cast<std::size_t>(e)].row);
                values_[static_cast<std::size_t>(e)] += scale * (f1_[row] - f0_[row]) / h;
            }
        };
        add_difference(y, numeric_y_entries_[c], 1.0);
        if (m_.model.yp_symbols[j] >= 0) add_difference(yp, numeric_yp_entries_[c], cj);
    }
    if (check_) compare_with_differences(t, y, yp, cj);
    return std::all_of(values_.begin(), values_.end(), [](double v) { return std::isfinite(v); });
}

// LBRM_CHECK_JACOBIAN=1 (a debugging aid for library and reduction work, where a wrong Jacobian
// shows only as corrector failures): every evaluation is compared with forward differences of
// the whole residual, y and y' perturbed separately; the worst entry goes to stderr, and with
// LBRM_CHECK_JACOBIAN=2 every entry that differs by more than 1e-3 relative. Differences are
// unreliable when cj is huge (the first steps) or the residual is noisy.
void JacobianFill::compare_with_differences(double t, double* y, double* yp, double cj) {
    const std::size_t n = m_.size();
    const bool every = std::getenv("LBRM_CHECK_JACOBIAN")[0] == '2';
    std::vector<double> dense(n * n), fy(n), fyp(n);
    fill_dense(dense.data(), static_cast<std::int64_t>(n));
    double worst = -1.0, worst_sym = 0.0, worst_fd = 0.0;
    std::size_t worst_row = 0, worst_col = 0;
    for (std::size_t j = 0; j < n; ++j) {
        const bool state = m_.model.yp_symbols[j] >= 0;
        const double y0 = y[j], yp0 = yp[j];
        const double h = 1e-7 * std::max(std::abs(y0), 1.0);
        const double hp = 1e-7 * std::max(std::abs(yp0), 1.0);
        y[j] = y0 + h;
        m_.run_residual(t, y, yp, fy.data());
        y[j] = y0;
        if (state) {
            yp[j] = yp0 + hp;
            m_.run_residual(t, y, yp, fyp.data());
            yp[j] = yp0;
        }
        for (std::size_t i = 0; i < n; ++i) {
            const double fd = (fy[i] - f0_[i]) / h + (state ? cj * (fyp[i] - f0_[i]) / hp : 0.0);
            const double sym = dense[j * n + i];
            const double err = std::abs(fd - sym) / std::max(1.0, std::abs(fd));
            if (every && err > 1e-3)
                std::fprintf(stderr, "  row %zu column %zu: Jacobian %.9g, differences %.9g\n", i, j,
                             sym, fd);
            if (err > worst) {
                worst = err;
                worst_row = i;
                worst_col = j;
                worst_sym = sym;
                worst_fd = fd;
            }
        }
    }
    m_.run_residual(t, y, yp, f0_.data());  // the frame as evaluate() left it
    std::fprintf(stderr,
                 "jacobian check t=%.6g cj=%.3g: worst relative difference %.3g at row %zu column "
                 "%zu (Jacobian %.9g, differences %.9g)\n",
                 t, cj, worst, worst_row, worst_col, worst_sym, worst_fd);
}

void JacobianFill::fill_dense(double* column_major, std::int64_t n) const {
    std::fill_n(column_major, n * n, 0.0);
    const auto& entries = m_.dae.jacobian;
    for (std::size_t e = 0; e < entries.size(); ++e)
        column_major[static_cast<std::int64_t>(entries[e].column) * n + entries[e].row] += values_[e];
}

}  // namespace lbrm::solve
