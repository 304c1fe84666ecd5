// A stable LSD radix sort by a 32-bit key, for the build's large sorts by
// atlas texel (millions of rows on an adaptive build, where std::sort's
// comparisons were a third of the stitch map stage).
#pragma once

#include "bits.hpp"
#include "memory.hpp"

#include <algorithm>
#include <cstdint>

namespace iseam {

// Sorts v by key(x) (an unsigned value <= max_key), keeping the order of equal
// keys; T must be default-constructible and copyable.
template <class T, class Key>
void radix_sort(vector<T>& v, Key key, uint32_t max_key) {
    constexpr unsigned kDigit = 11;  // 2^11 counters stay in L1
    constexpr uint32_t kMask = (1u << kDigit) - 1;
    if (v.size() < 256) {
        std::stable_sort(v.begin(), v.end(), [&](const T& a, const T& b) { return key(a) < key(b); });
        return;
    }
    const unsigned bits = max_key ? 32 - unsigned(count_leading_zeros(max_key)) : 0;
    vector<T> tmp(v.size());
    vector<size_t> count(size_t(kMask) + 1);
    for (unsigned shift = 0; shift < bits; shift += kDigit) {
        std::fill(count.begin(), count.end(), 0);
        for (const T& x : v) ++count[(key(x) >> shift) & kMask];
        size_t sum = 0;
        for (size_t& c : count) {
            const size_t n = c;
            c = sum;
            sum += n;
        }
        for (const T& x : v) tmp[count[(key(x) >> shift) & kMask]++] = x;
        v.swap(tmp);
    }
}

}  // namespace iseam
