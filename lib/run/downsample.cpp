// The 2x2 box filter of MIP chains (run/downsample.hpp). Every texel reads
// through memcpy: rows have an arbitrary pitch, so pixels have no alignment.
#include "run/downsample.hpp"

#include "half.hpp"
#include "run/tables.hpp"

#include <cstring>

namespace iseam {

uint32_t mip_level_count(uint32_t width, uint32_t height) {
    if (width == 0 || height == 0) return 0;
    uint32_t side = width > height ? width : height, levels = 1;
    while (side >>= 1) ++levels;
    return levels;
}

namespace {

template <class T>
T load(const uint8_t* p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
template <class T>
void store(uint8_t* p, T v) {
    std::memcpy(p, &v, sizeof v);
}

float average(float a, float b, float c, float d) { return ((a + b) + (c + d)) * 0.25f; }

// One channel of one destination texel from the four source texels' bytes.
template <iseam_format F>
void box(const uint8_t* a, const uint8_t* b, const uint8_t* c, const uint8_t* d, uint8_t* out, bool srgb_c,
         const float* lut) {
    if constexpr (F == ISEAM_FORMAT_UINT8) {
        if (srgb_c) {
            const float* dec = lut + kLutSrgbDecode;
            *out = srgb_encode(lut, average(dec[*a], dec[*b], dec[*c], dec[*d]));
        } else {
            *out = uint8_t((uint32_t(*a) + *b + *c + *d + 2) >> 2);
        }
    } else if constexpr (F == ISEAM_FORMAT_UINT16) {
        const uint32_t s = uint32_t(load<uint16_t>(a)) + load<uint16_t>(b) + load<uint16_t>(c) + load<uint16_t>(d);
        store(out, uint16_t((s + 2) >> 2));
    } else if constexpr (F == ISEAM_FORMAT_HALF) {
        const float v = average(half_to_float(load<uint16_t>(a)), half_to_float(load<uint16_t>(b)),
                                half_to_float(load<uint16_t>(c)), half_to_float(load<uint16_t>(d)));
        store(out, v != v ? uint16_t(0x7e00) : float_to_half(v));
    } else {
        const float v = average(load<float>(a), load<float>(b), load<float>(c), load<float>(d));
        if (v != v) store(out, uint32_t(0x7fc00000u));
        else store(out, v);
    }
}

template <iseam_format F>
void downsample_rows(const ImageView& src, const ImageView& dst, bool srgb) {
    constexpr size_t bytes = format_bytes(F);
    const uint32_t channels = src.channels;
    const size_t pixel = src.pixel_size();
    const float* lut = conversion_table();
    // Neighbours of column 2i / row 2j: the next one, or the same one for a side of 1.
    const size_t dx = src.width == 1 ? 0 : pixel;
    const size_t dy = src.height == 1 ? 0 : src.row_pitch;
    for (uint32_t y = 0; y < dst.height; ++y) {
        const uint8_t* top = src.data + size_t(src.height == 1 ? 0 : 2 * y) * src.row_pitch;
        uint8_t* row = dst.data + size_t(y) * dst.row_pitch;
        for (uint32_t x = 0; x < dst.width; ++x) {
            const uint8_t* a = top + size_t(src.width == 1 ? 0 : 2 * x) * pixel;
            uint8_t* out = row + size_t(x) * pixel;
            for (uint32_t c = 0; c < channels; ++c) {
                const size_t at = c * bytes;
                const bool srgb_c = srgb && !(channels == 4 && c == 3);
                box<F>(a + at, a + dx + at, a + dy + at, a + dy + dx + at, out + at, srgb_c, lut);
            }
        }
    }
}

}  // namespace

void downsample_reference(const ImageView& src, const ImageView& dst, bool srgb) {
    switch (src.format) {
        case ISEAM_FORMAT_UINT8: return downsample_rows<ISEAM_FORMAT_UINT8>(src, dst, srgb);
        case ISEAM_FORMAT_UINT16: return downsample_rows<ISEAM_FORMAT_UINT16>(src, dst, false);
        case ISEAM_FORMAT_HALF: return downsample_rows<ISEAM_FORMAT_HALF>(src, dst, false);
        default: return downsample_rows<ISEAM_FORMAT_FLOAT32>(src, dst, false);
    }
}

}  // namespace iseam
