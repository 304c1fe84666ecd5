// The pixel arithmetic of weighted stitch rows (DESIGN §6), shared by
// everything that must give their bits: the reference stitcher and the
// transfer. Decode to float (uint8/uint16 normalised through the conversion
// table, sRGB colour channels through its decode table, alpha linear), and
// encode by rounding to nearest and clamping, NaN as the canonical quiet NaN.
#pragma once

#include "half.hpp"
#include "run/tables.hpp"
#include "types.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>

namespace iseam {

struct PixelCodec {
    iseam_format format;
    uint32_t channels;
    bool srgb;  // effective: uint8 only (callers pass srgb && format == UINT8)
    const float* lut;

    bool is_srgb_channel(uint32_t c) const { return srgb && !(channels == 4 && c == 3); }

    float decode(const uint8_t* pixel, uint32_t c) const {
        switch (format) {
            case ISEAM_FORMAT_UINT8: return lut[(is_srgb_channel(c) ? kLutSrgbDecode : kLutUnorm8) + pixel[c]];
            case ISEAM_FORMAT_UINT16: {
                uint16_t v;
                std::memcpy(&v, pixel + 2 * c, 2);
                return lut[kLutUnorm16 + v];
            }
            case ISEAM_FORMAT_HALF: {
                uint16_t v;
                std::memcpy(&v, pixel + 2 * c, 2);
                return half_to_float(v);
            }
            default: {
                float v;
                std::memcpy(&v, pixel + 4 * c, 4);
                return v;
            }
        }
    }

    static float clamp_scaled(float acc, float max) {
        float s = acc * max;
        if (!(s > 0.0f)) s = 0.0f;  // also NaN
        if (s > max) s = max;
        return std::nearbyint(s);
    }

    void encode(float acc, uint8_t* pixel, uint32_t c) const {
        switch (format) {
            case ISEAM_FORMAT_UINT8:
                pixel[c] = is_srgb_channel(c) ? srgb_encode(lut, acc)
                                              : uint8_t(clamp_scaled(acc, 255.0f));
                break;
            case ISEAM_FORMAT_UINT16: {
                const uint16_t v = uint16_t(clamp_scaled(acc, 65535.0f));
                std::memcpy(pixel + 2 * c, &v, 2);
                break;
            }
            case ISEAM_FORMAT_HALF: {
                const uint16_t v = acc != acc ? uint16_t(0x7e00) : float_to_half(acc);
                std::memcpy(pixel + 2 * c, &v, 2);
                break;
            }
            default: {
                uint32_t v;  // a NaN as the canonical quiet NaN (the kernels' bits)
                std::memcpy(&v, &acc, 4);
                if (acc != acc) v = 0x7fc00000u;
                std::memcpy(pixel + 4 * c, &v, 4);
                break;
            }
        }
    }
};

}  // namespace iseam
