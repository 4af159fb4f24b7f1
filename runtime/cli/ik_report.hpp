// What `lbrm ik` prints: one solution, the benchmark over a target set, and the passive
// chain's modes at a solution.
#pragma once

#include "lang/syntax/diagnostics.hpp"
#include "runtime/ik/ik_solver.hpp"
#include "runtime/ik/ik_targets.hpp"

#include <iosfwd>
#include <string>
#include <vector>

namespace lbrm::cli {

void print_solution(std::ostream& out, const ik::IkSolver& solver, const std::string& arm,
                    const ik::IkSolution& s);

/// Linearizes the IK model at the solution (the passive chain started there) and prints its
/// modes; false (with diagnostics) if it cannot.
bool print_chain_modes(std::ostream& out, ik::IkSolver& solver, const Eigen::Isometry3d& target,
                       const ik::IkSolution& s, syntax::Diagnostics& diags);

/// Solves every target from `seed` and prints the statistics, ending with the
/// `ik-benchmark:` line.
void run_benchmark(std::ostream& out, ik::IkSolver& solver, const ik::TargetOptions& set,
                   const std::vector<ik::Target>& targets, const Eigen::VectorXd& seed);

}  // namespace lbrm::cli
