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

/// One line per target of a benchmark's `--dump-results` file (header in the file).
void write_result_line(std::ostream& out, const ik::Target& t, const ik::IkSolution& s);
inline constexpr const char* result_file_header =
    "# per target: the q drawn (n), the target: x y z (m) and its rotation matrix row by row (9),\n"
    "# then the solution q (n), converged (1/0), within limits (1/0), the pose error (6: position,\n"
    "# rotation vector; target minus reached, frame_a), integration steps, Newton iterations,\n"
    "# attempts\n";

/// Solves every target from `seed` and prints the statistics, ending with the
/// `ik-benchmark:` line; each solution also goes to `each` (if given) as it is found.
void run_benchmark(std::ostream& out, ik::IkSolver& solver, const ik::TargetOptions& set,
                   const std::vector<ik::Target>& targets, const Eigen::VectorXd& seed,
                   std::ostream* each = nullptr);

}  // namespace lbrm::cli
