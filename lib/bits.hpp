// Bit scans and a cache hint: the compiler's instruction where it has one, a
// portable loop (or nothing) elsewhere, so that lib/ stays ISO C++ (issue 17).
// Bit scan arguments must be non-zero.
#pragma once

#include <cstdint>
#if defined(_MSC_VER) && !defined(__clang__)
#include <intrin.h>
#endif

namespace iseam {

inline int count_trailing_zeros(uint64_t v) {
#if defined(__GNUC__)
    return __builtin_ctzll(v);
#elif defined(_MSC_VER)
    unsigned long i;
    _BitScanForward64(&i, v);
    return int(i);
#else
    int n = 0;
    while (!(v & 1)) v >>= 1, ++n;
    return n;
#endif
}

inline int count_leading_zeros(uint64_t v) {
#if defined(__GNUC__)
    return __builtin_clzll(v);
#elif defined(_MSC_VER)
    unsigned long i;
    _BitScanReverse64(&i, v);
    return 63 - int(i);
#else
    int n = 0;
    while (!(v >> 63)) v <<= 1, ++n;
    return n;
#endif
}

inline int count_leading_zeros(uint32_t v) { return count_leading_zeros(uint64_t(v)) - 32; }

// A cache hint where the compiler has one (GCC, Clang), nothing elsewhere.
inline void prefetch(const void* p) {
#if defined(__GNUC__)
    __builtin_prefetch(p);
#else
    (void)p;
#endif
}

}  // namespace iseam
