// Gaussian elimination with partial pivoting (Golub & Van Loan, Matrix Computations, 3.4),
// rows swapped in place: the torn loops it solves are small (a few unknowns), so no blocking.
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
    // the largest magnitude (a NaN entry makes it NaN: singular below); written out, since
    // std::fmax is a library call on every element
    double scale = 0;
    for (std::int32_t k = 0; k < n * n; ++k) {
        const double v = std::fabs(a[k]);
        if (!(v <= scale)) scale = v;
    }
    const double tiny = static_cast<double>(n) * DBL_EPSILON * scale;
    auto singular = [&] {
        frame[error_slot] = static_cast<double>(s.block) + 1;
        for (std::int32_t i = 0; i < n; ++i) b[i] = std::numeric_limits<double>::quiet_NaN();
    };
    if (!std::isfinite(scale)) return singular();
    for (std::int32_t k = 0; k < n; ++k) {
        std::int32_t p = k;
        double best = std::fabs(a[k * n + k]);
        for (std::int32_t i = k + 1; i < n; ++i) {
            const double v = std::fabs(a[i * n + k]);
            if (v > best) {
                best = v;
                p = i;
            }
        }
        if (!(best > tiny) || best == 0) return singular();
        if (p != k) {
            for (std::int32_t j = k; j < n; ++j) std::swap(a[k * n + j], a[p * n + j]);
            std::swap(b[k], b[p]);
        }
        const double pivot = a[k * n + k];
        for (std::int32_t i = k + 1; i < n; ++i) {
            const double m = a[i * n + k] / pivot;
            if (m == 0) continue;
            for (std::int32_t j = k + 1; j < n; ++j) a[i * n + j] -= m * a[k * n + j];
            b[i] -= m * b[k];
        }
    }
    for (std::int32_t i = n - 1; i >= 0; --i) {
        double x = b[i];
        for (std::int32_t j = i + 1; j < n; ++j) x -= a[i * n + j] * b[j];
        b[i] = x / a[i * n + i];
    }
}

}  // namespace lbrm::eval
