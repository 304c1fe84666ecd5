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
// >> kSrgbBucketShift are kSrgbBucketFirst + b, from 2^-15 up to 1.0. At this
// width no bucket holds more than one threshold (tests/test_tables.cpp checks
// it), so a bucket's entry finishes the count by itself: a 32-bit word, kept
// in the float array as its bits, (n << kSrgbBucketCutShift) | cut, with n
// the number of encode thresholds at or below the bucket's smallest float and
// cut the low kSrgbBucketShift bits of threshold n + 1 where that threshold
// lies in the bucket, else 1 << kSrgbBucketShift (no float of it reaches one).
// Within a bucket the high bits are equal, so comparing the low bits compares
// the (positive) floats.
constexpr uint32_t kSrgbBucketShift = 16;
constexpr uint32_t kSrgbBucketCutShift = kSrgbBucketShift + 1;
constexpr uint32_t kSrgbBucketFirst = 112u << 7;                      // 2^-15: exponent 112, 7 mantissa bits
constexpr uint32_t kSrgbBucketCount = (127u << 7) - kSrgbBucketFirst;  // up to 1.0f

// Layout of the one table array (floats), in this order.
constexpr size_t kLutUnorm8 = 0;          // 256: v / 255.0f (IEEE division, on the host)
constexpr size_t kLutSrgbDecode = 256;    // 256: sRGB code v -> linear, standard transfer function
constexpr size_t kLutSrgbEncode = 512;    // 256: entry n (1..255) = linear value of code n - ½;
                                          //      entry 0 unused (-infinity)
constexpr size_t kLutUnorm16 = 768;       // 65536: v / 65535.0f
constexpr size_t kLutSrgbBuckets = 768 + 65536;  // kSrgbBucketCount words: see above
constexpr size_t kLutSize = kLutSrgbBuckets + kSrgbBucketCount;

// The table (kLutSize floats), computed once (thread-safe static
// initialisation) into static storage, not the heap: nothing of it is live
// between calls (the allocator hook); defined in run/reference.cpp.
const float* conversion_table();

// Linear float -> sRGB code: the number of thresholds n in 1..255 with
// x >= lut[kLutSrgbEncode + n] (the thresholds ascend). NaN and x < threshold
// 1 give 0; x >= threshold 255 gives 255. This is round to nearest in the
// encoded domain, exact at the table's decision points. Between the two, x's
// bucket entry gives the count at the bucket's start and the cut at which the
// one threshold the bucket may hold adds one: one load and integer steps, so
// the RGBA8 kernel encodes three channels as vector lanes (cl/common.cl does
// the same steps).
inline uint8_t srgb_encode(const float* lut, float x) {
    const float* thresholds = lut + kLutSrgbEncode;
    if (!(x >= thresholds[1])) return 0;
    if (x >= thresholds[255]) return 255;
    uint32_t bits, entry;
    std::memcpy(&bits, &x, sizeof bits);
    std::memcpy(&entry, lut + kLutSrgbBuckets + (bits >> kSrgbBucketShift) - kSrgbBucketFirst, sizeof entry);
    const uint32_t low = bits & ((1u << kSrgbBucketShift) - 1), cut = entry & ((1u << kSrgbBucketCutShift) - 1);
    return uint8_t((entry >> kSrgbBucketCutShift) + (low >= cut ? 1 : 0));
}

}  // namespace iseam
