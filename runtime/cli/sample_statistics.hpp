// Summaries of per-query figures for the reports of `lbrm ik` (benchmark and trajectory).
#pragma once

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace lbrm::cli {

/// The nearest-rank percentile, p in (0, 1]; 0 for no values.
inline double percentile(std::vector<double> v, double p) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size())));
    return v[std::clamp<std::size_t>(rank, 1, v.size()) - 1];
}

inline double mean(const std::vector<double>& v) {
    return v.empty() ? 0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

}  // namespace lbrm::cli
