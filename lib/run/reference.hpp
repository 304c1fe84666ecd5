// The C++ reference stitcher (DESIGN §6): the arithmetic every other path
// (OpenCL) must reproduce bit for bit.
#pragma once

#include "run/regions.hpp"
#include "types.hpp"

namespace iseam {

// Applies level `level` of map to image in place, waves in order. Copies move
// texel bits unchanged; weighted rows convert each channel to float, sum
// weights[k] * value in term order (no contraction), round to nearest, clamp
// (integer formats). srgb: uint8 values are decoded to linear before and
// encoded after weighted rows. image must have the level's size (checked).
void stitch_reference(const StitchMap& map, uint32_t level, const ImageView& image, bool srgb);
// The same for one level, whose size the caller has checked; rows: only
// these rows of each wave (partial re-stitch), NULL for all.
void stitch_level_reference(const StitchLevel& level, const ImageView& image, bool srgb,
                            const vector<WaveRows>* rows = nullptr);

}  // namespace iseam
