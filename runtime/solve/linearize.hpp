// Linearization of a compiled model about a consistent point: the state matrix A of
// dx/dt = A x (x: the states, the algebraic components eliminated), its eigenvalues and
// eigenvectors. From the DAE's residual F(t, y, y') = 0 by forward differences: with
// M = [dF/dx' | dF/dz] (z: algebraic components), A = -(M^-1 dF/dx) restricted to x'.
// For `lbrm linearize` and for checking the passive chain's single dominant mode.
#pragma once

#include "lang/dae/dae.hpp"
#include "lang/syntax/diagnostics.hpp"
#include "runtime/eval/compiled_model.hpp"
#include "runtime/solve/simulate.hpp"

#include <Eigen/Dense>

#include <complex>
#include <optional>
#include <string>
#include <vector>

namespace lbrm::solve {

struct Linearization {
    double time = 0;
    std::vector<std::string> states;  ///< names, in the order of A's rows
    Eigen::MatrixXd A;
    /// sorted by real part, slowest (largest) first; eigenvectors as columns, parallel,
    /// each scaled so its largest component is 1
    Eigen::VectorXcd eigenvalues;
    Eigen::MatrixXcd eigenvectors;
};

/// Simulates from options.start_time to `at` (initializes only when at <= start_time) and
/// linearizes there. nullopt with `message` set (and diagnostics) if the run fails, the model
/// has no states, or dF/d(x', z) is singular (a higher-index remainder).
std::optional<Linearization> linearize(const dae::Dae& dae, const eval::CompiledModel& model,
                                       const SimulationOptions& options, double at,
                                       syntax::Diagnostics& diags, std::string& message);

}  // namespace lbrm::solve
