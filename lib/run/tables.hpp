// Conversion tables shared by the reference stitcher and the OpenCL kernels
// (DESIGN §6). Both paths read the same table entries and do the same float
// operations, so their results agree bit for bit without relying on a
// device's division or pow() accuracy.
#pragma once

#include "memory.hpp"

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace iseam {

// sRGB encode buckets (srgb_encode): bucket b holds the floats whose bits
// >> kSrgbBucketShift are kSrgbBucketFirst + b, from 2^-15 up to 1.0; its
// entry is the number of encode thresholds at or below its smallest float.
// At this width no bucket holds more than one threshold (tests/test_tables.cpp
// checks it), so one comparison finishes the count.
constexpr uint32_t kSrgbBucketShift = 16;
constexpr uint32_t kSrgbBucketFirst = 112u << 7;                      // 2^-15: exponent 112, 7 mantissa bits
constexpr uint32_t kSrgbBucketCount = (127u << 7) - kSrgbBucketFirst;  // up to 1.0f

// Layout of the one table array (floats), in this order.
constexpr size_t kLutUnorm8 = 0;          // 256: v / 255.0f (IEEE division, on the host)
constexpr size_t kLutSrgbDecode = 256;    // 256: sRGB code v -> linear, standard transfer function
constexpr size_t kLutSrgbEncode = 512;    // 256: entry n (1..255) = linear value of code n - ½;
                                          //      entry 0 unused (-infinity)
constexpr size_t kLutUnorm16 = 768;       // 65536: v / 65535.0f
constexpr size_t kLutSrgbBuckets = 768 + 65536;  // kSrgbBucketCount: see srgb_encode
constexpr size_t kLutSize = kLutSrgbBuckets + kSrgbBucketCount;

// The table (kLutSize floats), computed once (thread-safe static
// initialisation) into static storage, not the heap: nothing of it is live
// between calls (the allocator hook); defined in run/reference.cpp.
const float* conversion_table();

// Linear float -> sRGB code: the number of thresholds n in 1..255 with
// x >= lut[kLutSrgbEncode + n] (the thresholds ascend). NaN and x < threshold
// 1 give 0; x >= threshold 255 gives 255. This is round to nearest in the
// encoded domain, exact at the table's decision points. Between the two, x's
// bucket gives the count at the bucket's start and one comparison with the
// next threshold adds the one the bucket may hold: no search, so the RGBA8
// kernel encodes three channels as vector lanes (cl/common.cl does the same
// steps).
inline uint8_t srgb_encode(const float* lut, float x) {
    const float* thresholds = lut + kLutSrgbEncode;
    if (!(x >= thresholds[1])) return 0;
    if (x >= thresholds[255]) return 255;
    uint32_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    const uint32_t n = uint32_t(lut[kLutSrgbBuckets + (bits >> kSrgbBucketShift) - kSrgbBucketFirst]);
    return uint8_t(n + (x >= thresholds[n + 1] ? 1 : 0));
}

}  // namespace iseam
