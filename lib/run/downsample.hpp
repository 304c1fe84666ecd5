// MIP levels (DESIGN §4.9, §6): sizes of a chain and the 2x2 box filter that
// makes level l + 1 from level l. cl/mip.cl does the same arithmetic in the
// same order; tests/test_mip_chain.c compares them bit for bit.
#pragma once

#include "types.hpp"

#include <cstdint>

namespace iseam {

// Side of MIP level `level` of a side: max(1, side >> level).
constexpr uint32_t mip_side(uint32_t side, uint32_t level) {
    return level >= 32 || (side >> level) == 0 ? 1u : side >> level;
}

// Levels of a full chain: floor(log2(max(w, h))) + 1; 0 when a side is 0.
uint32_t mip_level_count(uint32_t width, uint32_t height);

// dst = the next level of src (the box filter of iseam_image_downsample()):
// dst texel (i, j) averages src texels (2i, 2j), (2i+1, 2j), (2i, 2j+1),
// (2i+1, 2j+1) in memory coordinates -- a, b, c, d in that order; a source
// side of 1 repeats its one column (row), an odd side drops its last.
//   * uint8, uint16: (a + b + c + d + 2) >> 2 in integers;
//   * half, float: ((a + b) + (c + d)) * 0.25f in float (half read exactly,
//     written rounded to nearest even); a NaN result is the canonical quiet
//     NaN (half 0x7e00, float 0x7fc00000), as in weighted stitch rows;
//   * srgb, uint8 colour channels (not alpha, channel 3 of RGBA): each value
//     through the sRGB decode table of run/tables.hpp, ((a + b) + (c + d)) *
//     0.25f, then srgb_encode(); alpha as without srgb.
// src and dst have checked layouts (the ABI barrier), dst is
// mip_side(src.width, 1) x mip_side(src.height, 1) with src's channels and
// format, and the two do not share memory.
void downsample_reference(const ImageView& src, const ImageView& dst, bool srgb);

}  // namespace iseam
