#include "runtime/cli/linearization_print.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <ostream>

namespace lbrm::cli {

namespace {

std::string complex_text(std::complex<double> z) {
    if (std::abs(z.imag()) <= 1e-12 * std::max(1.0, std::abs(z.real())))
        return fmt::format("{:.6g}", z.real());
    return fmt::format("{:.6g} {} {:.6g}i", z.real(), z.imag() < 0 ? '-' : '+', std::abs(z.imag()));
}

}  // namespace

void print_linearization(std::ostream& out, const solve::Linearization& lin) {
    const auto n = lin.eigenvalues.size();
    out << fmt::format("linearized at t = {}: {} states, dx/dt = A x\n", lin.time, n);
    out << "eigenvalues (1/s), slowest first, with the time constant -1/Re and the states of each"
           " mode (eigenvector components of magnitude 0.05 or more, largest = 1):\n";
    // eigenvalues this small against the largest are zero to the differences' rounding
    double largest = 0;
    for (Eigen::Index k = 0; k < n; ++k) largest = std::max(largest, std::abs(lin.eigenvalues[k]));
    const double zero = 1e-6 * largest;
    for (Eigen::Index k = 0; k < n; ++k) {
        std::complex<double> z = lin.eigenvalues[k];
        std::string tau = std::abs(z) <= zero ? "neutral (zero to rounding)"
                          : z.real() < 0      ? fmt::format("tau = {:.4g} s", -1 / z.real())
                          : z.real() == 0     ? "undamped"
                                              : "unstable";
        out << fmt::format("  {:3}  {:>24}  {}\n", k + 1, complex_text(z), tau);
        std::vector<std::pair<double, Eigen::Index>> parts;
        for (Eigen::Index i = 0; i < n; ++i)
            if (std::abs(lin.eigenvectors(i, k)) >= 0.05)
                parts.emplace_back(std::abs(lin.eigenvectors(i, k)), i);
        std::stable_sort(parts.begin(), parts.end(), [](auto& a, auto& b) { return a.first > b.first; });
        std::string line;
        for (auto& [mag, i] : parts)
            line += fmt::format("{}{} {}", line.empty() ? "" : ", ",
                                lin.states[static_cast<std::size_t>(i)],
                                complex_text(lin.eigenvectors(i, k)));
        out << fmt::format("       {}\n", line);
    }
}

}  // namespace lbrm::cli
