// A vector with its first N elements inline: the DAG's constructors gather a handful of terms
// or factors per call, and a heap allocation per call was a large part of building the DAG.
// Only for plain elements (ids, coefficients, pairs of them), which is all the constructors need.
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>
#include <type_traits>
#include <vector>

namespace lbrm::symbolic::detail {

template <class T, std::size_t N>
class SmallVector {
    static_assert(std::is_trivially_destructible_v<T>);  // ids, coefficients and pairs of them

public:
    SmallVector() = default;
    SmallVector(const SmallVector&) = delete;
    SmallVector& operator=(const SmallVector&) = delete;

    std::size_t size() const { return size_; }
    bool empty() const { return size_ == 0; }
    T* data() { return heap_.empty() ? inline_ : heap_.data(); }
    const T* data() const { return heap_.empty() ? inline_ : heap_.data(); }
    T* begin() { return data(); }
    T* end() { return data() + size_; }
    const T* begin() const { return data(); }
    const T* end() const { return data() + size_; }
    T& operator[](std::size_t i) { return data()[i]; }
    const T& operator[](std::size_t i) const { return data()[i]; }
    T& back() { return data()[size_ - 1]; }
    operator std::span<const T>() const { return {data(), size_}; }

    void push_back(const T& v) {
        if (heap_.empty() && size_ < N) {
            inline_[size_++] = v;
            return;
        }
        if (heap_.empty()) {  // spill: from here on the elements live on the heap
            heap_.reserve(2 * N);
            heap_.assign(inline_, inline_ + size_);
        }
        heap_.push_back(v);
        ++size_;
    }
    void pop_back() {
        --size_;
        if (!heap_.empty()) heap_.pop_back();
    }
    void clear() {
        size_ = 0;
        heap_.clear();
    }
    /// Drops elements from the end down to n.
    void shrink_to(std::size_t n) {
        while (size_ > n) pop_back();
    }
    /// Inserts [first, last) (not pointing into this vector) before position `at`.
    void insert(std::size_t at, const T* first, const T* last) {
        const std::size_t old = size_;
        for (const T* p = first; p != last; ++p) push_back(*p);
        std::rotate(begin() + at, begin() + old, end());
    }

private:
    T inline_[N];
    std::vector<T> heap_;
    std::size_t size_ = 0;
};

}  // namespace lbrm::symbolic::detail
