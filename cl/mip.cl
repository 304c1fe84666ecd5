/* MIP levels (DESIGN section 4.9): the 2x2 box filter of lib/run/downsample.cpp,
 * operation for operation, so both paths give the same bits. One work-item
 * per destination texel, over a 2D range of dst_width x dst_height. The host
 * checks both images' geometry against their buffers (and that they do not
 * overlap); src and dst may be two ranges of one buffer.
 *
 * Texel (i, j) of dst averages a = src(2i, 2j), b = src(2i+1, 2j),
 * c = src(2i, 2j+1), d = src(2i+1, 2j+1), memory coordinates; a source side
 * of 1 repeats its one column or row (so b = a, or c = a and d = b). */

ISEAM_INLINE float iseam_average4(float a, float b, float c, float d) { return ((a + b) + (c + d)) * 0.25f; }

ISEAM_INLINE void iseam_box_texel(__global const uchar* a, __global const uchar* b, __global const uchar* c,
                                  __global const uchar* d, __global uchar* out, uint channels, int srgb,
                                  __global const float* lut, const int format) {
    for (uint ch = 0; ch < channels; ++ch) {
        if (format == ISEAM_UINT8) {
            if (srgb && !(channels == 4u && ch == 3u)) {
                __global const float* dec = lut + LUT_SRGB_DECODE;
                out[ch] = (uchar)iseam_srgb_encode(lut, iseam_average4(dec[a[ch]], dec[b[ch]], dec[c[ch]], dec[d[ch]]));
            } else {
                out[ch] = (uchar)(((uint)a[ch] + (uint)b[ch] + (uint)c[ch] + (uint)d[ch] + 2u) >> 2);
            }
        } else if (format == ISEAM_UINT16) {
            uint at = 2u * ch;
            uint s = load_u16(a + at) + load_u16(b + at) + load_u16(c + at) + load_u16(d + at);
            store_u16(out + at, (s + 2u) >> 2);
        } else if (format == ISEAM_HALF) {
            uint at = 2u * ch;
            float v = iseam_average4(iseam_half_to_float(load_u16(a + at)), iseam_half_to_float(load_u16(b + at)),
                                     iseam_half_to_float(load_u16(c + at)), iseam_half_to_float(load_u16(d + at)));
            store_u16(out + at, v != v ? 0x7e00u : iseam_float_to_half(v));
        } else {
            uint at = 4u * ch;
            float v = iseam_average4(as_float(load_u32(a + at)), as_float(load_u32(b + at)),
                                     as_float(load_u32(c + at)), as_float(load_u32(d + at)));
            store_u32(out + at, v != v ? 0x7fc00000u : as_uint(v));
        }
    }
}

/* src_base / dst_base: byte offsets of row 0 in the buffers; pitches in
 * bytes; pixel = channels * bytes of the format. */
#define ISEAM_DOWNSAMPLE_KERNEL(NAME, FORMAT)                                                                     \
    __kernel void NAME(__global const uchar* src, ulong src_base, ulong src_pitch, uint src_width,               \
                       uint src_height, __global uchar* dst, ulong dst_base, ulong dst_pitch, uint dst_width,     \
                       uint dst_height, uint pixel, uint channels, int srgb, __global const float* lut) {         \
        uint x = (uint)get_global_id(0), y = (uint)get_global_id(1);                                              \
        if (x >= dst_width || y >= dst_height) return;                                                            \
        ulong dx = src_width == 1u ? 0ul : (ulong)pixel;                                                          \
        ulong dy = src_height == 1u ? 0ul : src_pitch;                                                            \
        ulong sx = src_width == 1u ? 0ul : 2ul * x, sy = src_height == 1u ? 0ul : 2ul * y;                        \
        __global const uchar* a = src + src_base + sy * src_pitch + sx * pixel;                                   \
        __global uchar* out = dst + dst_base + (ulong)y * dst_pitch + (ulong)x * pixel;                           \
        iseam_box_texel(a, a + dx, a + dy, a + dy + dx, out, channels, srgb, lut, FORMAT);                        \
    }

ISEAM_DOWNSAMPLE_KERNEL(downsample_u8, ISEAM_UINT8)
ISEAM_DOWNSAMPLE_KERNEL(downsample_u16, ISEAM_UINT16)
ISEAM_DOWNSAMPLE_KERNEL(downsample_f16, ISEAM_HALF)
ISEAM_DOWNSAMPLE_KERNEL(downsample_f32, ISEAM_FLOAT32)
