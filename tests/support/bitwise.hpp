#pragma once
// Bit-for-bit comparison of result arrays (the SIMD kernels against their reference paths).
#include <algorithm>
#include <cstddef>
#include <vector>

namespace crushlab::test {

/// How many entries of a and b differ (== on each), plus one when their lengths differ.
template <class T>
std::size_t differing(const std::vector<T>& a, const std::vector<T>& b) {
    std::size_t n = a.size() == b.size() ? 0 : 1;
    for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) n += !(a[k] == b[k]);
    return n;
}

}  // namespace crushlab::test
