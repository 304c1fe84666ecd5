// Exact signed 128-bit integers in portable C++ (issue 17: no __int128, which
// MSVC lacks): what the exact predicates need (lib/build/geometry.hpp) and no more:
// the exact product of two 64-bit integers, sums, negation, comparison and a
// correctly rounded conversion to double. Two's complement in two 64-bit
// words; tests/test_int128.cpp checks every operation against __int128 where
// the compiler has it.
#pragma once

#include <cmath>
#include <cstdint>

namespace iseam {

class Int128 {
public:
    constexpr Int128() = default;
    constexpr Int128(int64_t v) : lo_(uint64_t(v)), hi_(v < 0 ? ~uint64_t(0) : 0) {}

    // Is |v| < 2^31, so that products of two such fit an int64 with room for a sum?
    static bool small(int64_t v) { return uint64_t(v) + (uint64_t(1) << 31) < (uint64_t(1) << 32); }

    // a * b, exact.
    static Int128 mul(int64_t a, int64_t b) {
        if (small(a) && small(b)) return Int128(a * b);
        const bool negative = (a < 0) != (b < 0);
        const uint64_t x = a < 0 ? 0 - uint64_t(a) : uint64_t(a), y = b < 0 ? 0 - uint64_t(b) : uint64_t(b);
        // Schoolbook on 32-bit halves: x*y = xh*yh 2^64 + (xh*yl + xl*yh) 2^32 + xl*yl.
        const uint64_t xl = x & 0xffffffffu, xh = x >> 32, yl = y & 0xffffffffu, yh = y >> 32;
        const uint64_t ll = xl * yl, lh = xl * yh, hl = xh * yl, hh = xh * yh;
        const uint64_t mid = (ll >> 32) + (lh & 0xffffffffu) + (hl & 0xffffffffu);
        Int128 r;
        r.lo_ = (mid << 32) | (ll & 0xffffffffu);
        r.hi_ = hh + (lh >> 32) + (hl >> 32) + (mid >> 32);
        return negative ? -r : r;
    }

    friend Int128 operator+(Int128 a, Int128 b) {
        Int128 r;
        r.lo_ = a.lo_ + b.lo_;
        r.hi_ = a.hi_ + b.hi_ + (r.lo_ < a.lo_ ? 1 : 0);
        return r;
    }
    friend Int128 operator-(Int128 a, Int128 b) { return a + -b; }
    Int128 operator-() const {
        Int128 r;
        r.lo_ = 0 - lo_;
        r.hi_ = ~hi_ + (lo_ == 0 ? 1 : 0);
        return r;
    }
    Int128& operator+=(Int128 b) { return *this = *this + b; }

    friend bool operator==(Int128 a, Int128 b) { return a.lo_ == b.lo_ && a.hi_ == b.hi_; }
    friend bool operator!=(Int128 a, Int128 b) { return !(a == b); }
    friend bool operator<(Int128 a, Int128 b) {
        const int64_t ah = int64_t(a.hi_), bh = int64_t(b.hi_);
        return ah != bh ? ah < bh : a.lo_ < b.lo_;
    }
    friend bool operator>(Int128 a, Int128 b) { return b < a; }
    friend bool operator<=(Int128 a, Int128 b) { return !(b < a); }
    friend bool operator>=(Int128 a, Int128 b) { return !(a < b); }

    // The nearest double (ties to even), like the conversion of __int128.
    explicit operator double() const {
        if (int64_t(hi_) >= 0) return magnitude_to_double(lo_, hi_);
        const Int128 m = -*this;  // as unsigned, right for -2^127 too
        return -magnitude_to_double(m.lo_, m.hi_);
    }

    uint64_t low() const { return lo_; }
    uint64_t high() const { return hi_; }

private:
    // hi * 2^64 + lo, unsigned, to the nearest double: the top 64 significant
    // bits with the rest folded into a sticky lowest bit round to 53 bits as
    // the whole number would.
    static double magnitude_to_double(uint64_t lo, uint64_t hi) {
        if (hi == 0) return double(lo);
        int bits = 0;  // significant bits of hi, 1..64
        while (bits < 64 && (hi >> bits) != 0) ++bits;
        const uint64_t top = bits == 64 ? hi : (hi << (64 - bits)) | (lo >> bits);
        const uint64_t rest = bits == 64 ? lo : lo << (64 - bits);
        return std::ldexp(double(top | (rest != 0 ? 1 : 0)), bits);
    }

    uint64_t lo_ = 0, hi_ = 0;
};

}  // namespace iseam
