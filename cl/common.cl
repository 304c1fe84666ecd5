/* Shared helpers of the stitch kernels (DESIGN section 6), OpenCL C 1.2.
 * Every conversion here mirrors lib/run/reference.cpp and lib/half.hpp
 * operation for operation, so both paths give the same bits. This file is
 * prepended to the others when the program is built. */
#pragma OPENCL FP_CONTRACT OFF

/* Helpers must be inlined: the kernels pass the format as a constant, and
 * only inlining folds the per-format branches away (PoCL keeps plain
 * `inline` functions out of line, with the format a run-time argument). */
#define ISEAM_INLINE inline __attribute__((always_inline))

/* The formats (ISEAM_UINT8 ... ISEAM_FLOAT32, as iseam_format), the
 * conversion table's offsets (LUT_UNORM8, LUT_SRGB_DECODE, LUT_SRGB_ENCODE,
 * LUT_UNORM16, LUT_SRGB_BUCKETS) and the sRGB buckets' constants
 * (SRGB_BUCKET_SHIFT, _CUT_SHIFT, _FIRST, _COUNT), as lib/run/tables.hpp, come from the
 * host as -D build options (opencl.cpp build_options), so they are defined
 * once. */
#if !defined(ISEAM_UINT8) || !defined(ISEAM_UINT16) || !defined(ISEAM_HALF) || !defined(ISEAM_FLOAT32) || \
    !defined(LUT_UNORM8) || !defined(LUT_SRGB_DECODE) || !defined(LUT_SRGB_ENCODE) || !defined(LUT_UNORM16) || \
    !defined(LUT_SRGB_BUCKETS) || !defined(SRGB_BUCKET_SHIFT) || !defined(SRGB_BUCKET_CUT_SHIFT) ||            \
    !defined(SRGB_BUCKET_FIRST) || !defined(SRGB_BUCKET_COUNT)
#error "build the stitch kernels with the host's -D constants (lib/run/opencl.cpp build_options)"
#endif

/* Little-endian loads and stores through bytes: pixels have no alignment
 * guarantee when the row pitch is arbitrary. */
ISEAM_INLINE uint load_u16(__global const uchar* p) { return (uint)p[0] | ((uint)p[1] << 8); }
ISEAM_INLINE uint load_u32(__global const uchar* p) {
    return (uint)p[0] | ((uint)p[1] << 8) | ((uint)p[2] << 16) | ((uint)p[3] << 24);
}
ISEAM_INLINE void store_u16(__global uchar* p, uint v) {
    p[0] = (uchar)v;
    p[1] = (uchar)(v >> 8);
}
ISEAM_INLINE void store_u32(__global uchar* p, uint v) {
    p[0] = (uchar)v;
    p[1] = (uchar)(v >> 8);
    p[2] = (uchar)(v >> 16);
    p[3] = (uchar)(v >> 24);
}

/* half.hpp: half_to_float, exact. */
ISEAM_INLINE float iseam_half_to_float(uint h) {
    uint sign = (h & 0x8000u) << 16;
    uint e = (h >> 10) & 0x1fu, m = h & 0x3ffu, bits;
    if (e == 0x1fu) {
        bits = sign | 0x7f800000u | (m << 13);
    } else if (e != 0u) {
        bits = sign | ((e + 112u) << 23) | (m << 13);
    } else if (m == 0u) {
        bits = sign;
    } else {
        e = 113u;
        while (!(m & 0x400u)) {
            m <<= 1;
            --e;
        }
        bits = sign | (e << 23) | ((m & 0x3ffu) << 13);
    }
    return as_float(bits);
}

/* half.hpp: float_to_half, round to nearest even. */
ISEAM_INLINE uint iseam_float_to_half(float f) {
    uint x = as_uint(f);
    uint sign = (x >> 16) & 0x8000u;
    uint a = x & 0x7fffffffu;
    if (a >= 0x7f800000u) return a > 0x7f800000u ? (sign | 0x7e00u | ((a >> 13) & 0x3ffu)) : (sign | 0x7c00u);
    if (a >= 0x477ff000u) return sign | 0x7c00u;
    if (a >= 0x38800000u) {
        uint m = a - 0x38000000u;
        return sign | ((m + 0x0fffu + ((m >> 13) & 1u)) >> 13);
    }
    uint e = a >> 23;
    if (e < 102u) return sign;
    uint mant = (a & 0x7fffffu) | 0x800000u, shift = 126u - e;
    uint r = mant >> shift;
    uint rem = mant & ((1u << shift) - 1u), halfway = 1u << (shift - 1u);
    if (rem > halfway || (rem == halfway && (r & 1u))) ++r;
    return sign | r;
}

/* tables.hpp srgb_encode, the same steps over the same table: x's bucket
 * entry, a word (n << SRGB_BUCKET_CUT_SHIFT) | cut, holds the count of
 * thresholds at or below the bucket's start, plus one where x's low bits
 * reach the cut. */
#define SRGB_LOW_MASK ((1u << SRGB_BUCKET_SHIFT) - 1u)
#define SRGB_CUT_MASK ((1u << SRGB_BUCKET_CUT_SHIFT) - 1u)
ISEAM_INLINE uint iseam_srgb_encode(__global const float* lut, float x) {
    __global const float* thresholds = lut + LUT_SRGB_ENCODE;
    if (!(x >= thresholds[1])) return 0u;
    if (x >= thresholds[255]) return 255u;
    uint bits = as_uint(x);
    uint e = ((__global const uint*)(lut + LUT_SRGB_BUCKETS))[(bits >> SRGB_BUCKET_SHIFT) - SRGB_BUCKET_FIRST];
    return (e >> SRGB_BUCKET_CUT_SHIFT) + ((bits & SRGB_LOW_MASK) >= (e & SRGB_CUT_MASK) ? 1u : 0u);
}

/* iseam_srgb_encode on three lanes, without branches; lo and hi are
 * thresholds 1 and 255, read once by the caller (a kernel's stores to the
 * image might alias the table, so the compiler would read them per row).
 * Lanes outside [lo, hi) read a clamped bucket and are replaced. */
ISEAM_INLINE uint3 iseam_srgb_encode3(__global const float* lut, float3 x, float lo, float hi) {
    uint3 bits = as_uint3(x);
    uint3 b = min((bits >> SRGB_BUCKET_SHIFT) - (uint3)(SRGB_BUCKET_FIRST), (uint3)(SRGB_BUCKET_COUNT - 1u));
    __global const uint* buckets = (__global const uint*)(lut + LUT_SRGB_BUCKETS);
    uint3 e = (uint3)(buckets[b.x], buckets[b.y], buckets[b.z]);
    uint3 n = (e >> SRGB_BUCKET_CUT_SHIFT) - as_uint3((bits & SRGB_LOW_MASK) >= (e & SRGB_CUT_MASK)); /* true: n + 1 */
    n = select(n, (uint3)(0u), as_uint3(!(x >= (float3)(lo))));
    return select(n, (uint3)(255u), as_uint3(x >= (float3)(hi)));
}

/* rint() of s in [0, 65535] as two additions: adding 2^23 leaves no
 * fraction bits, so the sum is s rounded to nearest even, as rint() (and the
 * reference's nearbyint()) rounds it; PoCL's rint() is a library call. */
ISEAM_INLINE float iseam_clamp_scaled(float acc, float maxv) {
    float s = acc * maxv;
    if (!(s > 0.0f)) s = 0.0f;
    if (s > maxv) s = maxv;
    return (s + 8388608.0f) - 8388608.0f; /* not folded: OpenCL C without -cl-fast-relaxed-math keeps IEEE sums */
}

/* iseam_clamp_scaled on four lanes: the same IEEE operations on each (fmax
 * and fmin give 0 for NaN, as the scalar tests do). */
ISEAM_INLINE float4 iseam_clamp_scaled4(float4 acc, float maxv) {
    float4 s = fmin(fmax(acc * maxv, (float4)(0.0f)), (float4)(maxv));
    return (s + (float4)(8388608.0f)) - (float4)(8388608.0f);
}

/* Channel c of a pixel as float. srgb_c: this channel goes through the sRGB
 * decode table (uint8 colour channels with the option on). */
ISEAM_INLINE float iseam_decode(__global const uchar* p, uint c, int format, int srgb_c, __global const float* lut) {
    if (format == ISEAM_UINT8) return lut[(srgb_c ? LUT_SRGB_DECODE : LUT_UNORM8) + p[c]];
    if (format == ISEAM_UINT16) return lut[LUT_UNORM16 + load_u16(p + 2u * c)];
    if (format == ISEAM_HALF) return iseam_half_to_float(load_u16(p + 2u * c));
    return as_float(load_u32(p + 4u * c));
}

/* A NaN result is written as the canonical quiet NaN (reference.cpp). */
ISEAM_INLINE void iseam_encode(__global uchar* p, uint c, float acc, int format, int srgb_c,
                               __global const float* lut) {
    if (format == ISEAM_UINT8) {
        p[c] = srgb_c ? (uchar)iseam_srgb_encode(lut, acc) : (uchar)iseam_clamp_scaled(acc, 255.0f);
    } else if (format == ISEAM_UINT16) {
        store_u16(p + 2u * c, (uint)iseam_clamp_scaled(acc, 65535.0f));
    } else if (format == ISEAM_HALF) {
        store_u16(p + 2u * c, acc != acc ? 0x7e00u : iseam_float_to_half(acc));
    } else {
        store_u32(p + 4u * c, acc != acc ? 0x7fc00000u : as_uint(acc));
    }
}

/* Byte offset of texel `index` (memory order, row * W + column), or -1 when
 * the index or the resulting pixel falls outside the image: the kernels never
 * trust the map (DESIGN section 5). */
ISEAM_INLINE long iseam_texel_offset(uint index, uint width, ulong texels, ulong pitch, uint pixel, ulong limit) {
    if ((ulong)index >= texels) return -1;
    /* tightly packed rows (the common case) need no division */
    ulong off = pitch == (ulong)width * pixel ? (ulong)index * pixel
                                              : (ulong)(index / width) * pitch + (ulong)(index % width) * pixel;
    if (off + pixel > limit) return -1;
    return (long)off;
}
