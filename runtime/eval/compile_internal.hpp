// The compiler's working state, shared by its files: compile_slots.cpp (slot tags, register
// allocation, relocation into the final layout), compile_expr.cpp (DAG nodes to instructions),
// compile_blocks.cpp (blocks, when-branches, init steps), compile.cpp (the entry point).
//
// While a program is emitted, operands are "tagged" slots: symbols, pre and relation slots are
// final already; samples, flags, constants, virtual temporaries and linear-system scratch carry a
// tag in the high bits and are mapped to frame slots at the end, when their counts are known.
// Virtual temporaries (one per value) are given frame slots by a linear scan over last uses
// (programs only jump forward, so an interval in code order bounds every execution).
//
// Memo: a node is computed once per program. Code inside an if-branch (or the first pass of a
// Linear block) runs conditionally or with provisional values, so what it memoizes is undone when
// the scope ends (an undo log of memo entries).
#pragma once

#include "runtime/eval/compiled_model.hpp"

#include <cstdint>
#include <map>
#include <unordered_map>
#include <utility>
#include <vector>

namespace lbrm::eval::detail {

using symbolic::NodeId;

// Slot tags (bits 28-30 of an operand while compiling).
inline constexpr std::int32_t kTagShift = 28;
inline constexpr std::int32_t kTagMask = 0x7 << kTagShift;
enum Tag : std::int32_t {
    kFinal = 0,      // symbol, pre or relation slot: already a frame index
    kSampleTag = 1,  // + sample index
    kFlagTag = 2,    // + Flag
    kConstTag = 3,   // + constant pool index
    kTempTag = 4,    // + virtual temporary of the current program
    kScratchTag = 5, // + linear-system scratch index (not shared between values)
};
enum class Flag : std::int32_t { Time, EventMode, Initial, Terminal, Cj, Error };

inline std::int32_t tagged(Tag t, std::int32_t index) { return (t << kTagShift) | index; }
inline Tag tag_of(std::int32_t slot) { return static_cast<Tag>((slot & kTagMask) >> kTagShift); }
inline std::int32_t index_of(std::int32_t slot) { return slot & ~kTagMask; }

/// Calls f(slot&, is_def) for every frame-slot operand of `in` (CallSite/LinearSystem slots of
/// Call and LinearSolve through `p`).
template <class F>
void for_each_slot(Instr& in, Program& p, F&& f);

/// The compiler of one CompiledModel.
class Compiler {
public:
    Compiler(const dae::Dae& dae, syntax::Diagnostics& diags);
    std::optional<CompiledModel> run();

    // --- programs (compile_blocks.cpp) -------------------------------------------------------
    void compile_residual();
    void compile_jacobian();
    void compile_zero_crossings();
    void compile_whens();
    void compile_assertions();
    void compile_init();

    // --- emission (compile_expr.cpp) ---------------------------------------------------------
    /// Starts a new program (fresh memo, fresh temporaries).
    void begin(Program& p, std::string name);
    /// Finishes the current program: register allocation of its temporaries.
    void end();
    /// The slot holding `n`'s value, emitting code as needed. `no_event`: inside noEvent().
    std::int32_t value(NodeId n, bool no_event = false);
    /// `n`'s value written to `target` (a final or scratch slot), retargeting the instruction
    /// that computed it when that is safe.
    void value_into(NodeId n, std::int32_t target);
    std::int32_t emit(Op op, std::int32_t dst, std::int32_t a = 0, std::int32_t b = 0,
                      std::int32_t c = 0, std::uint8_t aux = 0);
    std::int32_t new_temp();
    std::int32_t constant(double v);
    std::int32_t flag(Flag f) const { return tagged(kFlagTag, static_cast<std::int32_t>(f)); }
    std::int32_t scratch(std::int32_t count);
    std::size_t scope_begin() const { return undo_.size(); }
    void scope_end(std::size_t mark);
    /// The span errors of the node being compiled refer to (the equation's).
    void set_span(syntax::Span s) { span_ = s; }

    // --- blocks (compile_blocks.cpp) ---------------------------------------------------------
    void assignments(const std::vector<dae::Assignment>& inner);
    /// Computes, once, what a linear loop's n + 1 evaluations share: the assignments and the
    /// subexpressions that do not depend on its tearing variables (not inside if-branches).
    void hoist_loop_invariants(const dae::Block& b);
    /// Explicit/Linear/Residual block; Residual residuals go to out[next_out], next_out += n.
    void block(const dae::Block& b, std::int32_t block_index, std::int32_t& next_out);

    // --- final layout (compile_slots.cpp) ----------------------------------------------------
    void allocate_registers(Program& p);
    void relocate(Program& p);
    void build_layout();
    /// Element counts of the outputs of `function` (compile_calls.cpp).
    const std::vector<std::int32_t>& output_sizes(std::int32_t function);
    std::vector<std::vector<std::int32_t>> output_sizes_;  ///< by function, empty = not yet
    std::vector<std::vector<std::int32_t>> used_output_sizes_;  ///< from the DAG's Call nodes
    bool scanned_calls_ = false;

    const dae::Dae& dae_;
    const symbolic::Dag& dag_;
    syntax::Diagnostics& diags_;
    CompiledModel model_;
    bool failed_ = false;
    bool in_init_ = false;  ///< compiling init steps (equation ids may be InitProblem's own)
    syntax::Span span_;

    std::int32_t symbols_ = 0, pre_ = 0, relation_ = 0;
    std::int32_t relation_band_ = -1;  ///< first slot of Layout::relation_band (after the relations)
    std::vector<std::int32_t> relation_of_node_;  ///< by node: relation index or -1
    std::vector<double> constants_;
    std::unordered_map<std::uint64_t, std::int32_t> constant_index_;  ///< by bit pattern
    std::map<std::pair<double, double>, std::int32_t> sample_index_;
    std::int32_t scratch_count_ = 0;
    std::int32_t max_temporaries_ = 0;  ///< physical temporaries over all programs

    // Current program.
    Program* program_ = nullptr;
    std::int32_t temps_ = 0;
    std::vector<std::int32_t> temp_defs_;  ///< by virtual temporary: number of defining instrs
    // Memo, dense by node and context (no_event), stamped per program so that starting a program
    // costs nothing; undo_ logs entries to drop at the end of a scope.
    std::vector<std::int32_t> memo_slot_[2];
    std::vector<std::uint32_t> memo_stamp_[2];
    std::uint32_t stamp_ = 0;
    struct Undo {
        NodeId node;
        bool no_event;
        std::int32_t call_key;  ///< >= 0: a call-site memo entry instead
    };
    std::vector<Undo> undo_;
    /// Call sites of the current program by (function, arguments, context).
    std::map<std::pair<std::vector<NodeId>, int>, std::int32_t> call_sites_;
    std::vector<std::map<std::pair<std::vector<NodeId>, int>, std::int32_t>::iterator> call_keys_;

private:
    std::int32_t compute(NodeId n, bool no_event);
    std::int32_t sum(NodeId n, bool no_event);
    std::int32_t product(NodeId n, bool no_event);
    std::int32_t power(std::int32_t base, NodeId exponent, bool no_event);
    std::int32_t function(NodeId n, bool no_event);
    std::int32_t event(NodeId n, bool no_event);
    std::int32_t if_expression(NodeId n, bool no_event);
    std::int32_t call(NodeId n, bool no_event);
    std::int32_t event_function(NodeId n, std::int32_t relation, bool no_event);
    std::int32_t pre_of(NodeId symbol_node);
    void unsupported(const std::string& code, const std::string& message);
    bool is_leaf(NodeId n, bool no_event) const;
};

// ---------------------------------------------------------------------------------------------

template <class F>
void for_each_slot(Instr& in, Program& p, F&& f) {
    switch (in.op) {
    case Op::Copy: case Op::Neg: case Op::PowInt: case Op::Fn1: case Op::Not:
        f(in.a, false);
        f(in.dst, true);
        break;
    case Op::LoadIn: case Op::LoadIn2: f(in.dst, true); break;
    case Op::StoreOut: f(in.a, false); break;
    case Op::Add: case Op::Sub: case Op::Mul: case Op::Div: case Op::Pow: case Op::Fn2:
    case Op::Cmp: case Op::And: case Op::Or:
        f(in.a, false);
        f(in.b, false);
        f(in.dst, true);
        break;
    case Op::MulAdd: case Op::Select:
        f(in.a, false);
        f(in.b, false);
        f(in.c, false);
        f(in.dst, true);
        break;
    case Op::Relation:
        f(in.a, false);
        f(in.b, false);
        f(in.c, false);  // the relation slot (final)
        f(in.dst, true);
        break;
    case Op::Jump: break;
    case Op::JumpIfZero: f(in.a, false); break;
    case Op::Call: {
        CallSite& s = p.calls[static_cast<std::size_t>(in.a)];
        for (std::int32_t& a : s.arguments) f(a, false);
        for (std::int32_t& r : s.results) f(r, true);
        break;
    }
    case Op::LinearSolve: {
        LinearSystem& s = p.linear_systems[static_cast<std::size_t>(in.a)];
        f(s.matrix, false);
        f(s.rhs, false);
        break;
    }
    }
}

}  // namespace lbrm::eval::detail
