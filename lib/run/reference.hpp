// The C++ reference stitcher (DESIGN §6): the arithmetic every other path
// (OpenCL) must reproduce bit for bit.
#pragma once

#include "run/regions.hpp"
#include "types.hpp"

namespace iseam {

// Applies one level to image in place, waves in order. Copies move texel
// bits unchanged; weighted rows convert each channel to float, sum
// weights[k] * value in term order (no contraction), round to nearest, clamp
// (integer formats). srgb: uint8 values are decoded to linear before and
// encoded after weighted rows. image has the level's size and a checked
// layout (view_of, checked_level at the ABI barrier).
// rows: only these rows of each wave (partial re-stitch), NULL for all.
void stitch_level_reference(const StitchLevel& level, const ImageView& image, bool srgb,
                            const RowSelection* rows = nullptr);

}  // namespace iseam
