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

/// Values of type T by node id for one walk.
template <class T>
class DenseTable {
public:
    void start() {
        if (++generation_ == 0) {  // wrapped: forget every old entry
            std::fill(stamp_.begin(), stamp_.end(), 0u);
            generation_ = 1;
        }
    }
    /// The value stored for id in this walk, or nullptr.
    const T* lookup(NodeId id) const {
        return id < stamp_.size() && stamp_[id] == generation_ ? &value_[id] : nullptr;
    }
    void set(NodeId id, const T& value) {
        if (id >= stamp_.size()) {
            const std::size_t n = std::max<std::size_t>(std::size_t{id} + 1, 2 * stamp_.size());
            stamp_.resize(n, 0u);
            value_.resize(n);
        }
        stamp_[id] = generation_;
        value_[id] = value;
    }

private:
    std::vector<std::uint32_t> stamp_;
    std::vector<T> value_;
    std::uint32_t generation_ = 0;
};

/// Node -> node (a rewritten or differentiated node).
class DenseMemo : public DenseTable<NodeId> {
public:
    /// The node stored for id in this walk, or kNoNode.
    NodeId find(NodeId id) const {
        const NodeId* v = lookup(id);
        return v ? *v : kNoNode;
    }
};

/// The thread's table of type Table for the duration of one walk, started; a walk nested in
/// another of the same kind (a callback that walks again) gets a fresh one.
template <class Table>
class Lease {
public:
    Lease() {
        if (busy()) {
            own_ = std::make_unique<Table>();
        } else {
            busy() = true;
            leased_ = true;
        }
        get().start();
    }
    ~Lease() {
        if (leased_) busy() = false;
    }
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    Table& get() { return own_ ? *own_ : shared(); }

private:
    static Table& shared() {
        thread_local Table table;
        return table;
    }
    static bool& busy() {
        thread_local bool in_use = false;
        return in_use;
    }
    std::unique_ptr<Table> own_;
    bool leased_ = false;
};

using MemoLease = Lease<DenseMemo>;

}  // namespace lbrm::symbolic::detail
