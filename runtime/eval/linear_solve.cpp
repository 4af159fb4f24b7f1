// Gaussian elimination with partial pivoting (Golub & Van Loan, Matrix Computations, 3.4),
// rows swapped in place: the torn loops it solves are small (a few unknowns), so no blocking.
// It runs in every residual evaluation of a model with a linear loop (twice, with the
// refinement of an assembled matrix), so the loops are kept free of branches the data decide.
#include "runtime/eval/linear_solve.hpp"

#include <cfloat>
#include <cmath>
#include <limits>
#include <utility>

namespace lbrm::eval {

void solve_linear_system(const LinearSystem& s, double* frame, std::int32_t error_slot) {
    const std::int32_t n = s.n;
    double* a = frame + s.matrix;
    double* b = frame + s.rhs;
    // the largest magnitude; a NaN or infinite entry makes the system singular (below)
    double scale = 0;
    bool finite = true;
    for (std::int32_t k = 0; k < n * n; ++k) {
        const double v = std::fabs(a[k]);
        finite &= v <= DBL_MAX;  // false for NaN and infinity
        scale = v > scale ? v : scale;
    }
    const double tiny = static_cast<double>(n) * DBL_EPSILON * scale;
    auto singular = [&] {
        frame[error_slot] = static_cast<double>(s.block) + 1;
        for (std::int32_t i = 0; i < n; ++i) b[i] = std::numeric_limits<double>::quiet_NaN();
    };
    if (!finite) return singular();
    for (std::int32_t k = 0; k < n; ++k) {
        std::int32_t p = k;
        double best = std::fabs(a[k * n + k]);
        for (std::int32_t i = k + 1; i < n; ++i) {
            const double v = std::fabs(a[i * n + k]);
            p = v > best ? i : p;
            best = v > best ? v : best;
        }
        if (!(best > tiny) || best == 0) return singular();
        double* __restrict row_k = a + k * n;
        if (p != k) {
            double* __restrict row_p = a + p * n;
            for (std::int32_t j = k; j < n; ++j) std::swap(row_k[j], row_p[j]);
            std::swap(b[k], b[p]);
        }
        const double pivot = row_k[k];
        for (std::int32_t i = k + 1; i < n; ++i) {
            double* __restrict row_i = a + i * n;
            const double m = row_i[k] / pivot;
            for (std::int32_t j = k + 1; j < n; ++j) row_i[j] -= m * row_k[j];
            b[i] -= m * b[k];
        }
    }
    for (std::int32_t i = n - 1; i >= 0; --i) {
        const double* __restrict row_i = a + i * n;
        double x = b[i];
        for (std::int32_t j = i + 1; j < n; ++j) x -= row_i[j] * b[j];
        b[i] = x / row_i[i];
    }
}

}  // namespace lbrm::eval
