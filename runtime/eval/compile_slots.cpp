// Slots: virtual temporaries to frame slots (a linear scan over last uses, per program), then
// every tagged operand to its place in the final frame layout (compiled_model.hpp):
// symbols, pre, relations, samples, the six flags, constants, temporaries (the reused ones, then
// the linear systems' scratch).
#include "runtime/eval/compile_internal.hpp"

#include <algorithm>

namespace lbrm::eval::detail {

void Compiler::allocate_registers(Program& p) {
    const auto count = static_cast<std::size_t>(temps_);
    std::vector<std::int32_t> last(count, -1), phys(count, -1);
    std::vector<char> released(count, 0);
    for (std::size_t i = 0; i < p.code.size(); ++i)
        for_each_slot(p.code[i], p, [&](std::int32_t& s, bool) {
            if (tag_of(s) == kTempTag) last[static_cast<std::size_t>(index_of(s))] = static_cast<std::int32_t>(i);
        });
    std::vector<std::int32_t> free_list;
    std::int32_t used = 0;
    std::vector<std::size_t> defs;
    for (std::size_t i = 0; i < p.code.size(); ++i) {
        const auto here = static_cast<std::int32_t>(i);
        Instr& in = p.code[i];
        defs.clear();
        // uses ending here free their slot before the definitions take one (dst may equal an
        // operand: every instruction reads its operands before it writes)
        for_each_slot(in, p, [&](std::int32_t& s, bool def) {
            if (tag_of(s) != kTempTag) return;
            const auto v = static_cast<std::size_t>(index_of(s));
            if (def) {
                defs.push_back(v);
                return;
            }
            if (last[v] == here && !released[v] && phys[v] >= 0) {
                released[v] = 1;
                free_list.push_back(phys[v]);
            }
        });
        for (std::size_t v : defs) {
            if (phys[v] >= 0) continue;
            if (free_list.empty()) {
                phys[v] = used++;
            } else {
                phys[v] = free_list.back();
                free_list.pop_back();
            }
        }
        for (std::size_t v : defs)
            if (last[v] == here && !released[v]) {
                released[v] = 1;
                free_list.push_back(phys[v]);
            }
        for_each_slot(in, p, [&](std::int32_t& s, bool) {
            if (tag_of(s) == kTempTag) s = tagged(kTempTag, phys[static_cast<std::size_t>(index_of(s))]);
        });
    }
    max_temporaries_ = std::max(max_temporaries_, used);
}

void Compiler::build_layout() {
    Layout& l = model_.layout;
    l.symbols = symbols_;
    l.pre = pre_;
    l.relation = relation_;
    l.relations = static_cast<std::int32_t>(dae_.zero_crossings.size());
    // the relations' noise bands after the relations: shared slots (the simulator writes them),
    // not in the private region a native program may keep to itself
    l.relation_band = l.relations > 0 ? l.relation + l.relations : -1;
    l.sample = l.relation + 2 * l.relations;
    l.samples = static_cast<std::int32_t>(model_.samples.size());
    const std::int32_t flags = l.sample + l.samples;
    l.time = flags + static_cast<std::int32_t>(Flag::Time);
    l.event_mode = flags + static_cast<std::int32_t>(Flag::EventMode);
    l.initial = flags + static_cast<std::int32_t>(Flag::Initial);
    l.terminal = flags + static_cast<std::int32_t>(Flag::Terminal);
    l.cj = flags + static_cast<std::int32_t>(Flag::Cj);
    l.error = flags + static_cast<std::int32_t>(Flag::Error);
    l.constants = flags + 6;
    l.temporaries = l.constants + static_cast<std::int32_t>(constants_.size());
    const std::int32_t scratch_base = l.temporaries + max_temporaries_;
    l.frame_size = scratch_base + scratch_count_;

    auto place = [&](std::int32_t& s, bool) {
        const std::int32_t i = index_of(s);
        switch (tag_of(s)) {
        case kFinal: break;
        case kSampleTag: s = l.sample + i; break;
        case kFlagTag: s = flags + i; break;
        case kConstTag: s = l.constants + i; break;
        case kTempTag: s = l.temporaries + i; break;
        case kScratchTag: s = scratch_base + i; break;
        }
    };
    auto relocate_program = [&](Program& p) {
        p.event_mode = l.event_mode;
        for (Instr& in : p.code) for_each_slot(in, p, place);
    };
    relocate_program(model_.residual);
    relocate_program(model_.jacobian);
    relocate_program(model_.zero_crossings);
    relocate_program(model_.when_conditions);
    relocate_program(model_.assertions);
    for (WhenBranchCode& w : model_.when_branches) relocate_program(w.actions);
    for (InitStep& s : model_.init) relocate_program(s.program);

    std::vector<double>& f = l.initial_frame;
    f.assign(static_cast<std::size_t>(l.frame_size), 0.0);
    for (std::int32_t s = 0; s < symbols_; ++s) {
        const auto& start = dae_.system.symbols[static_cast<std::size_t>(s)].start;
        f[static_cast<std::size_t>(s)] = start ? *start : 0.0;
        f[static_cast<std::size_t>(pre_ + s)] = f[static_cast<std::size_t>(s)];
    }
    std::copy(constants_.begin(), constants_.end(), f.begin() + l.constants);
}

}  // namespace lbrm::eval::detail
