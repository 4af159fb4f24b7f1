// The programs of a CompiledModel from the Dae's blocks, Jacobian, zero crossings, when-clauses,
// assertions and initialization problem (what each program computes: compiled_model.hpp).
#include "runtime/eval/compile_internal.hpp"

#include <fmt/format.h>

#include <functional>
#include <unordered_map>
#include <unordered_set>

namespace lbrm::eval::detail {

using symbolic::Kind;

namespace {

syntax::Span equation_span(const dae::Dae& dae, std::int32_t equation, bool init) {
    if (equation < 0) return {};
    const auto e = static_cast<std::size_t>(equation);
    if (e < dae.equations.size()) return dae.equations[e].span;
    if (init && e - dae.equations.size() < dae.init.equations.size())
        return dae.init.equations[e - dae.equations.size()].span;
    return {};
}

}  // namespace

void Compiler::assignments(const std::vector<dae::Assignment>& inner) {
    for (const dae::Assignment& a : inner) {
        set_span(equation_span(dae_, a.equation, in_init_));
        value_into(a.value, a.symbol);
    }
}

void Compiler::hoist_loop_invariants(const dae::Block& b) {
    // variant: the tearing variables and what the loop computes from them
    std::unordered_set<std::int32_t> variant(b.tearing.begin(), b.tearing.end());
    std::unordered_map<NodeId, bool> depends_memo;
    std::function<bool(NodeId)> depends = [&](NodeId n) -> bool {
        const symbolic::Node& node = dag_.node(n);
        switch (node.kind) {
        case Kind::Const: case Kind::Time: return false;
        case Kind::Symbol: return variant.count(node.symbol) != 0;
        default: break;
        }
        if (auto it = depends_memo.find(n); it != depends_memo.end()) return it->second;
        bool d = false;
        for (NodeId c : dag_.children(n)) d = d || depends(c);
        depends_memo.emplace(n, d);
        return d;
    };
    std::function<void(NodeId)> hoist = [&](NodeId n) {
        const symbolic::Node& node = dag_.node(n);
        if (node.kind == Kind::Const || node.kind == Kind::Symbol || node.kind == Kind::Time) return;
        if (!depends(n)) {
            value(n);
            return;
        }
        if (node.kind == Kind::Event) return;  // noEvent(...) and others: computed in their context
        const auto children = dag_.children(n);
        if (node.kind == Kind::If) {  // a branch runs only when taken
            if (!children.empty()) hoist(children[0]);
            return;
        }
        for (NodeId c : children) hoist(c);
    };
    for (const dae::Assignment& a : b.inner) {
        set_span(equation_span(dae_, a.equation, in_init_));
        if (depends(a.value)) {
            variant.insert(a.symbol);
            hoist(a.value);
        } else {
            value_into(a.value, a.symbol);
        }
    }
    for (std::size_t i = 0; i < b.residuals.size(); ++i) {
        set_span(equation_span(dae_, b.residual_equations[i], in_init_));
        hoist(b.residuals[i]);
    }
}

void Compiler::block(const dae::Block& b, std::int32_t block_index, std::int32_t& next_out) {
    switch (b.kind) {
    case dae::BlockKind::Explicit: assignments(b.inner); break;
    case dae::BlockKind::Linear: {
        // A z = -r(0): residuals at z = 0 give the right-hand side; the matrix is free of z,
        // written out symbolically or, when empty, assembled from r(e_j) - r(0).
        const auto n = static_cast<std::int32_t>(b.tearing.size());
        LinearSystem ls;
        ls.n = n;
        ls.matrix = scratch(n * n);
        ls.rhs = scratch(n);
        ls.block = block_index;
        // State derivatives among the unknowns: IDA's y' is kept for the row y' - z (ODE form).
        std::vector<std::pair<std::int32_t, std::int32_t>> given;  // (tearing index, saved slot)
        for (std::int32_t j = 0; j < n; ++j) {
            const std::int32_t z = b.tearing[static_cast<std::size_t>(j)];
            if (dae_.roles[static_cast<std::size_t>(z)] != dae::Role::StateDerivative) continue;
            const std::int32_t saved = scratch(1);
            emit(Op::Copy, saved, z);
            given.emplace_back(j, saved);
        }
        auto residuals_into = [&](std::int32_t first, bool negate) {
            for (std::int32_t i = 0; i < n; ++i) {
                set_span(equation_span(dae_, b.residual_equations[static_cast<std::size_t>(i)],
                                       in_init_));
                const std::int32_t r = value(b.residuals[static_cast<std::size_t>(i)]);
                if (negate) emit(Op::Neg, first + i, r);
                else emit(Op::Copy, first + i, r);
            }
        };
        // the saved y' above are read before anything here writes the tearing slots
        if (b.matrix.empty()) hoist_loop_invariants(b);
        {
            const std::size_t mark = scope_begin();  // values at z = 0 are provisional
            for (std::int32_t z : b.tearing) emit(Op::Copy, z, constant(0));
            assignments(b.inner);
            residuals_into(ls.rhs, true);
            if (!b.matrix.empty())
                for (std::int32_t k = 0; k < n * n; ++k)
                    value_into(b.matrix[static_cast<std::size_t>(k)], ls.matrix + k);
            scope_end(mark);
        }
        if (b.matrix.empty()) {
            // column j: r(e_j) - r(0) = r(e_j) + rhs, into a column scratch, then the matrix
            const std::int32_t column = scratch(n);
            for (std::int32_t j = 0; j < n; ++j) {
                const std::size_t mark = scope_begin();
                for (std::int32_t k = 0; k < n; ++k)
                    emit(Op::Copy, b.tearing[static_cast<std::size_t>(k)], constant(k == j ? 1.0 : 0.0));
                assignments(b.inner);
                residuals_into(column, false);
                for (std::int32_t i = 0; i < n; ++i)
                    emit(Op::Add, ls.matrix + i * n + j, column + i, ls.rhs + i);
                scope_end(mark);
            }
        }
        // An assembled matrix carries the cancellation of r(e_j) - r(0) (large forces, small
        // inertias): one step of iterative refinement, A dz = -r(z) with a copy of A, brings the
        // solution to the accuracy of the residuals (a 7-joint arm's accelerations were off by
        // 1e-9 relative, enough to spoil finite-difference Jacobians).
        LinearSystem refine;
        if (b.matrix.empty()) {
            refine = ls;
            refine.matrix = scratch(n * n);
            refine.rhs = scratch(n);
            for (std::int32_t k = 0; k < n * n; ++k) emit(Op::Copy, refine.matrix + k, ls.matrix + k);
        }
        const auto index = static_cast<std::int32_t>(program_->linear_systems.size());
        program_->linear_systems.push_back(ls);
        emit(Op::LinearSolve, 0, index);
        for (std::int32_t j = 0; j < n; ++j)
            emit(Op::Copy, b.tearing[static_cast<std::size_t>(j)], ls.rhs + j);
        if (b.matrix.empty()) {
            {
                const std::size_t mark = scope_begin();
                assignments(b.inner);
                residuals_into(refine.rhs, true);
                scope_end(mark);
            }
            const auto second = static_cast<std::int32_t>(program_->linear_systems.size());
            program_->linear_systems.push_back(refine);
            emit(Op::LinearSolve, 0, second);
            for (std::int32_t j = 0; j < n; ++j) {
                const std::int32_t z = b.tearing[static_cast<std::size_t>(j)];
                emit(Op::Add, z, z, refine.rhs + j);
            }
        }
        assignments(b.inner);
        if (!in_init_)
            for (const auto& [j, saved] : given) {
                const std::int32_t row = new_temp();
                emit(Op::Sub, row, saved, b.tearing[static_cast<std::size_t>(j)]);
                emit(Op::StoreOut, next_out++, row);
            }
        break;
    }
    case dae::BlockKind::Residual:
        assignments(b.inner);
        for (std::size_t i = 0; i < b.residuals.size(); ++i) {
            set_span(equation_span(dae_, b.residual_equations[i], in_init_));
            emit(Op::StoreOut, next_out++, value(b.residuals[i]));
        }
        break;
    }
}

void Compiler::compile_residual() {
    for (std::size_t i = 0; i < dae_.states.size(); ++i) {
        model_.y_symbols.push_back(dae_.states[i]);
        model_.yp_symbols.push_back(i < dae_.derivatives.size() ? dae_.derivatives[i] : -1);
    }
    for (std::int32_t a : dae_.algebraic_components) {
        model_.y_symbols.push_back(a);
        model_.yp_symbols.push_back(-1);
    }
    Program& p = model_.residual;
    begin(p, "residual");
    const auto n = static_cast<std::int32_t>(model_.y_symbols.size());
    for (std::int32_t i = 0; i < n; ++i) {
        emit(Op::LoadIn, model_.y_symbols[static_cast<std::size_t>(i)], i);
        if (model_.yp_symbols[static_cast<std::size_t>(i)] >= 0)
            emit(Op::LoadIn2, model_.yp_symbols[static_cast<std::size_t>(i)], i);
    }
    std::int32_t rows = 0;
    for (std::size_t k = 0; k < dae_.blocks.size(); ++k)
        block(dae_.blocks[k], static_cast<std::int32_t>(k), rows);
    p.inputs = p.inputs2 = n;
    p.outputs = rows;
    end();
}

void Compiler::compile_jacobian() {
    Program& p = model_.jacobian;
    begin(p, "jacobian");
    for (std::size_t k = 0; k < dae_.jacobian.size(); ++k) {
        // the parts of numeric entries that finite differences give are left out (the runtime
        // adds them)
        dae::Dae::JacobianEntry e = dae_.jacobian[k];
        if (e.numeric_y) e.d_y = symbolic::kNoNode;
        if (e.numeric_yp) e.d_yp = symbolic::kNoNode;
        const auto out = static_cast<std::int32_t>(k);
        if (e.d_y != symbolic::kNoNode && e.d_yp != symbolic::kNoNode) {
            const std::int32_t dy = value(e.d_y), dyp = value(e.d_yp);
            emit(Op::MulAdd, new_temp(), flag(Flag::Cj), dyp, dy);
            emit(Op::StoreOut, out, program_->code.back().dst);
        } else if (e.d_y != symbolic::kNoNode) {
            emit(Op::StoreOut, out, value(e.d_y));
        } else if (e.d_yp != symbolic::kNoNode) {
            const std::int32_t dyp = value(e.d_yp);
            emit(Op::Mul, new_temp(), flag(Flag::Cj), dyp);
            emit(Op::StoreOut, out, program_->code.back().dst);
        } else {
            emit(Op::StoreOut, out, constant(0));
        }
    }
    p.outputs = static_cast<std::int32_t>(dae_.jacobian.size());
    end();
}

// g = lhs - rhs of a relation. For an event-triggering function with frozen integer part K of
// q (x, or x / y), g > 0 while q stays where K is right and changes sign where it leaves:
// floor-like (q - K)(K + 1 - q), ceil (q - K + 1)(K - q), trunc-like on |q| and |K|.
void Compiler::compile_zero_crossings() {
    Program& p = model_.zero_crossings;
    begin(p, "zero_crossings");
    // Layout::relation_band: right after the relations (compile_slots.cpp)
    relation_band_ = relation_ + static_cast<std::int32_t>(dae_.zero_crossings.size());
    for (std::size_t k = 0; k < dae_.zero_crossings.size(); ++k) {
        const NodeId z = dae_.zero_crossings[k];
        const symbolic::Node& node = dag_.node(z);
        auto ch = dag_.children(z);
        const auto out = static_cast<std::int32_t>(k);
        if (node.kind == Kind::Compare) {
            const std::int32_t a = value(ch[0]), b = value(ch[1]);
            const std::int32_t g = new_temp();
            emit(Op::Sub, g, a, b);
            const auto cmp = static_cast<symbolic::Cmp>(node.op);
            const bool greater = cmp == symbolic::Cmp::Gt || cmp == symbolic::Cmp::Ge;
            if (!greater && cmp != symbolic::Cmp::Lt && cmp != symbolic::Cmp::Le) {
                emit(Op::StoreOut, out, g);
                continue;
            }
            // g + band * side * kRelationBand, side = +1 where g must stay positive (the
            // relation holds and is `>`, or fails and is `<`): 2 frozen - 1, negated for `<`.
            // band is 0 unless the simulator set it (Layout::relation_band).
            const std::int32_t frozen = relation_ + static_cast<std::int32_t>(k);
            const std::int32_t side = new_temp(), banded = new_temp();
            emit(Op::MulAdd, side, frozen, constant(greater ? 2.0 : -2.0), constant(greater ? -1.0 : 1.0));
            emit(Op::Mul, banded, side, relation_band_ + static_cast<std::int32_t>(k));
            emit(Op::MulAdd, new_temp(), banded, constant(kRelationBand), g);
            emit(Op::StoreOut, out, program_->code.back().dst);
            continue;
        }
        const auto f = static_cast<symbolic::Fn>(node.op);
        std::int32_t q = value(ch[0]);
        if (ch.size() == 2) {
            emit(Op::Div, new_temp(), q, value(ch[1]));
            q = program_->code.back().dst;
        }
        std::int32_t key = relation_ + static_cast<std::int32_t>(k);
        const bool trunc_like = f == symbolic::Fn::Div || f == symbolic::Fn::Rem;
        if (trunc_like) {
            const auto abs = static_cast<std::uint8_t>(symbolic::Fn::Abs);
            emit(Op::Fn1, new_temp(), q, 0, 0, abs);
            q = program_->code.back().dst;
            emit(Op::Fn1, new_temp(), key, 0, 0, abs);
            key = program_->code.back().dst;
        }
        std::int32_t low = key;  // the interval [low, low + 1) (ceil: (low, low + 1])
        if (f == symbolic::Fn::Ceil) {
            emit(Op::Sub, new_temp(), key, constant(1));
            low = program_->code.back().dst;
        }
        const std::int32_t above = new_temp(), high = new_temp(), below = new_temp();
        emit(Op::Sub, above, q, low);
        emit(Op::Add, high, low, constant(1));
        emit(Op::Sub, below, high, q);
        emit(Op::Mul, new_temp(), above, below);
        emit(Op::StoreOut, out, program_->code.back().dst);
    }
    p.outputs = static_cast<std::int32_t>(dae_.zero_crossings.size());
    end();
}

void Compiler::compile_whens() {
    Program& conditions = model_.when_conditions;
    std::int32_t count = 0;
    // The actions first (each its own program), then the conditions in the same order.
    for (std::size_t c = 0; c < dae_.system.whens.size(); ++c) {
        const dae::WhenClause& w = dae_.system.whens[c];
        for (std::size_t j = 0; j < w.branches.size(); ++j) {
            const dae::WhenClause::Branch& br = w.branches[j];
            WhenBranchCode code;
            code.clause = static_cast<std::int32_t>(c);
            code.branch = static_cast<std::int32_t>(j);
            code.initial = w.initial;
            begin(code.actions, fmt::format("when[{}].branch[{}]", c, j));
            std::vector<std::int32_t> values;
            std::size_t span_k = 0;
            auto span_at = [&](std::size_t k) { return k < br.spans.size() ? br.spans[k] : w.span; };
            for (const auto& [symbol, v] : br.assignments) {
                set_span(span_at(span_k++));
                std::int32_t slot = value(v);
                if (tag_of(slot) == kFinal && slot < symbols_) {  // x := y, y assigned too
                    emit(Op::Copy, new_temp(), slot);
                    slot = program_->code.back().dst;
                }
                values.push_back(slot);
                code.assigned.push_back(symbol);
            }
            std::int32_t out = 0;
            for (const auto& [state, v] : br.reinits) {
                set_span(span_at(span_k++));
                emit(Op::StoreOut, out++, value(v));
                code.reinit_states.push_back(state);
            }
            for (const dae::Termination& t : br.terminations) {
                set_span(t.span);
                emit(Op::StoreOut, out++,
                     t.condition == symbolic::kNoNode ? constant(1) : value(t.condition));
            }
            for (std::size_t k = 0; k < values.size(); ++k)
                emit(Op::Copy, code.assigned[k], values[k]);
            code.actions.outputs = out;
            end();
            model_.when_branches.push_back(std::move(code));
        }
    }
    begin(conditions, "when_conditions");
    for (const dae::WhenClause& w : dae_.system.whens)
        for (const dae::WhenClause::Branch& br : w.branches) {
            set_span(w.span);
            emit(Op::StoreOut, count++, value(br.condition));
        }
    conditions.outputs = count;
    end();
}

void Compiler::compile_assertions() {
    Program& p = model_.assertions;
    begin(p, "assertions");
    const auto& list = dae_.system.assertions;
    for (std::size_t k = 0; k < list.size(); ++k) {
        set_span(list[k].span);
        emit(Op::StoreOut, static_cast<std::int32_t>(k), value(list[k].condition));
    }
    p.outputs = static_cast<std::int32_t>(list.size());
    end();
}

void Compiler::compile_init() {
    in_init_ = true;
    const auto& blocks = dae_.init.blocks;
    model_.init.reserve(blocks.size());
    for (std::size_t i = 0; i < blocks.size(); ++i) {
        const dae::Block& b = blocks[i];
        InitStep step;
        step.kind = b.kind;
        step.block = static_cast<std::int32_t>(i);
        begin(step.program, fmt::format("init[{}]", i));
        if (b.kind == dae::BlockKind::Residual) {
            step.tearing = b.tearing;
            step.equations = b.residual_equations;
            for (std::size_t k = 0; k < b.tearing.size(); ++k)
                emit(Op::LoadIn, b.tearing[k], static_cast<std::int32_t>(k));
            step.program.inputs = static_cast<std::int32_t>(b.tearing.size());
        }
        std::int32_t rows = 0;
        block(b, static_cast<std::int32_t>(i), rows);
        step.program.outputs = rows;
        end();
        model_.init.push_back(std::move(step));
    }
    in_init_ = false;
}

}  // namespace lbrm::eval::detail
