// The one median of octbench's outputs: the middle value, or the mean of the
// middle two for an even count; 0 for none. FPS statistics (results.h),
// `error`'s frame times over --repeats and its depth errors use it.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace oct {

inline double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    const std::size_t n = v.size(), m = n / 2;
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(m), v.end());
    if (n % 2) return v[m];
    return 0.5 * (*std::max_element(v.begin(), v.begin() + std::ptrdiff_t(m)) + v[m]);
}

}  // namespace oct
