// IEEE 754 binary16 <-> binary32, header-only: the sampler reads half texels
// with it and the stitcher writes weighted rows back with it (DESIGN §6), so
// both paths agree bit for bit.
#pragma once

#include <cstdint>
#include <cstring>

namespace iseam {

// Exact: every half is a float. NaN payloads are kept (shifted), signs kept.
inline float half_to_float(uint16_t h) {
    const uint32_t sign = uint32_t(h & 0x8000u) << 16;
    const uint32_t exponent = (h >> 10) & 0x1fu;
    const uint32_t mantissa = h & 0x3ffu;
    uint32_t bits;
    if (exponent == 0x1f) {
        bits = sign | 0x7f800000u | (mantissa << 13);
    } else if (exponent != 0) {
        bits = sign | ((exponent + 112u) << 23) | (mantissa << 13);
    } else if (mantissa == 0) {
        bits = sign;
    } else {
        // Subnormal half: mantissa * 2^-24, exact in float.
        float f = float(mantissa) * 0x1p-24f;
        std::memcpy(&bits, &f, sizeof bits);
        bits |= sign;
    }
    float out;
    std::memcpy(&out, &bits, sizeof out);
    return out;
}

// Round to nearest, ties to even, in integer arithmetic (independent of the
// FPU rounding mode). Overflow gives +-Inf; NaN stays a (quiet) NaN.
inline uint16_t float_to_half(float f) {
    uint32_t x;
    std::memcpy(&x, &f, sizeof x);
    const uint16_t sign = uint16_t((x >> 16) & 0x8000u);
    const uint32_t ax = x & 0x7fffffffu;
    if (ax >= 0x7f800000u) {  // Inf or NaN
        if (ax == 0x7f800000u) return uint16_t(sign | 0x7c00u);
        return uint16_t(sign | 0x7e00u | ((ax >> 13) & 0x3ffu));
    }
    if (ax >= 0x477ff000u) return uint16_t(sign | 0x7c00u);  // >= 65520 rounds to Inf
    if (ax >= 0x38800000u) {  // normal half range [2^-14, 65520)
        uint32_t r = ax - 0x38000000u;  // rebias exponent 127 -> 15
        r += 0xfffu + ((r >> 13) & 1u);
        return uint16_t(sign | (r >> 13));
    }
    // Subnormal half (or zero): m = round(a * 2^24), a = M * 2^(e - 150).
    const uint32_t e = ax >> 23;
    const uint32_t shift = 126u - e;  // >= 14 here
    if (e == 0 || shift >= 26) return sign;
    const uint32_t m_full = (ax & 0x7fffffu) | 0x800000u;
    uint32_t m = m_full >> shift;
    const uint32_t rem = m_full & ((1u << shift) - 1u);
    const uint32_t halfway = 1u << (shift - 1);
    if (rem > halfway || (rem == halfway && (m & 1u))) ++m;
    return uint16_t(sign | m);  // m == 0x400 is the smallest normal: correct bits
}

}  // namespace iseam
