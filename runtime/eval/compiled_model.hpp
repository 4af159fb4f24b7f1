// The reduced DAE compiled for the runtime: one frame layout and the programs that the solver
// runs on it (compile.cpp builds it from dae::Dae).
//
// The frame is one array of doubles:
//   [0, S)                 symbol s's current value at slot s (every dae::EquationSystem
//                          symbol; aliases are not kept up to date: see dae::Dae::aliases)
//   [pre, pre + S)         pre(s) at pre + s (the value before the current event)
//   relation + k           frozen value of relation k (dae::Dae::zero_crossings[k]), 0/1
//   sample + m             1 while the host handles an event at an instant of samples[m], else 0
//   time, event_mode, initial, terminal, cj, error   single slots
//   constants, then temporaries (private to the programs)
// `initial_frame` is a frame to start from: constants filled, symbols at their start values
// (0 without one), pre = symbols, relations 0, flags 0.
//
// Programs and what they assume (all read the frame, t in f[time]):
// - residual(in = y, in2 = y', out = F): sets the symbols of y and y' from in/in2, runs
//   dae::Dae::blocks (explicit assignments, Linear blocks solved in place, the inner part of
//   Residual blocks), writes F (the Residual blocks' residuals in order). Afterwards every
//   non-alias symbol of the DAE holds its value at (t, y, y').
// - jacobian(out = entries): expects the frame as the residual program left it at the same
//   point; out[k] = d_y + f[cj] * d_yp of dae::Dae::jacobian[k] (for `numeric` entries only the
//   symbolic part: the host adds the rest by finite differences).
// - zero_crossings(out = g): g[k] = lhs - rhs of relation k (its sign says the relation's value:
//   for `a < b`, g < 0 <=> true), with relations evaluated afresh, not frozen.
// - when_conditions(out): the condition of every when-branch in `when_branches` order.
// - when_branches[j].actions(out = reinit values): computes every assignment of the branch from
//   the current frame (pre() values from the pre region) and stores them into their symbols'
//   slots only after all are computed (the branch is in closed form); writes the reinit values
//   into out in the branch's reinit order, then one entry per termination of the branch
//   (dae::EquationSystem::whens[clause].branches[branch].terminations): its condition, or 1.
// - assertions(out): 1 where dae::EquationSystem::assertions[k]'s condition holds, else 0.
// - init[i]: the initialization blocks in order (a LinearSystem's `block` there indexes
//   dae::InitProblem::blocks). Explicit/Linear steps take no input; a Residual
//   step takes its tearing variables' values as `in` and writes its residuals to `out` (the host
//   runs Newton on it). Run with f[initial] = 1 and f[event_mode] = 1.
#pragma once

#include "lang/dae/dae.hpp"
#include "lang/syntax/diagnostics.hpp"
#include "runtime/eval/program.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace lbrm::eval {

/// Half-width of a banded relation's hysteresis (Layout::relation_band): above the rounding noise
/// of a stuck speed (1e-36 .. 1e-22), far below anything a model resolves.
inline constexpr double kRelationBand = 1e-14;

struct Layout {
    std::int32_t symbols = 0;  ///< S
    std::int32_t pre = 0;
    std::int32_t relation = 0, relations = 0;
    /// per relation: 1 once its crossing function is held kRelationBand off zero on the side of
    /// its frozen value (set by the simulator for relations that cross zero at rounding noise)
    std::int32_t relation_band = -1;
    std::int32_t sample = 0, samples = 0;
    std::int32_t time = 0, event_mode = 0, initial = 0, terminal = 0, cj = 0, error = 0;
    std::int32_t constants = 0, temporaries = 0;
    std::int32_t frame_size = 0;
    std::vector<double> initial_frame;
};

struct InitStep {
    dae::BlockKind kind = dae::BlockKind::Explicit;
    std::int32_t block = -1;             ///< into dae::InitProblem::blocks
    std::vector<std::int32_t> tearing;   ///< Residual: symbols of `in`, in order
    std::vector<std::int32_t> equations; ///< Residual: equation ids of `out` (InitProblem numbering)
    Program program;
};

/// sample(start, interval): events at start + k * interval, k = 0, 1, ...
struct Sample {
    double start = 0, interval = 0;
};

struct WhenBranchCode {
    std::int32_t clause = -1, branch = -1;   ///< into dae::EquationSystem::whens and its branches
    bool initial = false;                    ///< of a `when initial()` clause
    std::vector<std::int32_t> assigned;      ///< symbols the actions assign
    std::vector<std::int32_t> reinit_states; ///< symbols reinit() sets, parallel to actions' out
    Program actions;
};

struct CompiledModel {
    Layout layout;
    /// IDA components: y = y_symbols (states, then algebraic tearing variables); the symbol
    /// y' gives for component i is yp_symbols[i] (-1 for an algebraic component).
    std::vector<std::int32_t> y_symbols, yp_symbols;
    Program residual, jacobian, zero_crossings, when_conditions, assertions;
    std::vector<WhenBranchCode> when_branches;
    std::vector<InitStep> init;
    std::vector<Sample> samples;
};

/// Compiles `dae`. Reports (and returns nullopt for) what the runtime cannot do, as
/// `unsupported:` errors with the source span (e.g. delay(), sample() with a non-constant
/// interval).
std::optional<CompiledModel> compile(const dae::Dae& dae, syntax::Diagnostics& diags);

}  // namespace lbrm::eval
