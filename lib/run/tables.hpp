// Conversion tables shared by the reference stitcher and the OpenCL kernels
// (DESIGN §6). Both paths read the same table entries and do the same float
// operations, so their results agree bit for bit without relying on a
// device's division or pow() accuracy.
#pragma once

#include "memory.hpp"

#include <cstddef>
#include <cstdint>

namespace iseam {

// Layout of the one table array (floats), in this order.
constexpr size_t kLutUnorm8 = 0;          // 256: v / 255.0f (IEEE division, on the host)
constexpr size_t kLutSrgbDecode = 256;    // 256: sRGB code v -> linear, standard transfer function
constexpr size_t kLutSrgbEncode = 512;    // 256: entry n (1..255) = linear value of code n - ½;
                                          //      entry 0 unused (-infinity)
constexpr size_t kLutUnorm16 = 768;       // 65536: v / 65535.0f
constexpr size_t kLutSize = 768 + 65536;

// The table (kLutSize floats), computed once (thread-safe static
// initialisation) into static storage, not the heap: nothing of it is live
// between calls (the allocator hook); defined in run/reference.cpp.
const float* conversion_table();

// Linear float -> sRGB code: the number of thresholds n in 1..255 with
// x >= lut[kLutSrgbEncode + n], found by the binary search the kernel uses.
// NaN and x < threshold 1 give 0; x >= threshold 255 gives 255. This is round
// to nearest in the encoded domain, exact at the table's decision points.
inline uint8_t srgb_encode(const float* encode_thresholds, float x) {
    uint32_t lo = 0, hi = 255;
    while (lo < hi) {
        const uint32_t mid = (lo + hi + 1) >> 1;
        if (x >= encode_thresholds[mid]) lo = mid;
        else hi = mid - 1;
    }
    return uint8_t(lo);
}

}  // namespace iseam
