// A NodeId -> NodeId memo for one walk over the DAG (differentiation, map_leaves), dense over
// node ids and reused by the thread: reductions run such walks once per equation and symbol, on
// small expressions of a large DAG, and a fresh hash map per walk (its buckets, its nodes) was
// most of the cost. Starting a walk clears nothing (a generation stamp per entry).
#pragma once

#include "lang/symbolic/dag.hpp"

#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

namespace lbrm::symbolic::detail {

class DenseMemo {
public:
    void start() {
        if (++generation_ == 0) {  // wrapped: forget every old entry
            std::fill(stamp_.begin(), stamp_.end(), 0u);
            generation_ = 1;
        }
    }
    /// The value stored for id in this walk, or kNoNode.
    NodeId find(NodeId id) const {
        return id < stamp_.size() && stamp_[id] == generation_ ? value_[id] : kNoNode;
    }
    void set(NodeId id, NodeId value) {
        if (id >= stamp_.size()) {
            const std::size_t n = std::max<std::size_t>(std::size_t{id} + 1, 2 * stamp_.size());
            stamp_.resize(n, 0u);
            value_.resize(n, kNoNode);
        }
        stamp_[id] = generation_;
        value_[id] = value;
    }

private:
    std::vector<std::uint32_t> stamp_;
    std::vector<NodeId> value_;
    std::uint32_t generation_ = 0;
};

/// The thread's DenseMemo for the duration of one walk, started; a walk nested in another (a
/// callback that walks again) gets a fresh one.
class MemoLease {
public:
    MemoLease() {
        if (busy()) {
            own_ = std::make_unique<DenseMemo>();
        } else {
            busy() = true;
            leased_ = true;
        }
        get().start();
    }
    ~MemoLease() {
        if (leased_) busy() = false;
    }
    MemoLease(const MemoLease&) = delete;
    MemoLease& operator=(const MemoLease&) = delete;
    DenseMemo& get() { return own_ ? *own_ : shared(); }

private:
    static DenseMemo& shared() {
        thread_local DenseMemo memo;
        return memo;
    }
    static bool& busy() {
        thread_local bool in_use = false;
        return in_use;
    }
    std::unique_ptr<DenseMemo> own_;
    bool leased_ = false;
};

}  // namespace lbrm::symbolic::detail
