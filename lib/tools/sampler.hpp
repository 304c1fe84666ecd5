// The one definition of the samplers (DESIGN §2), used by the seam metric and
// the C API's iseam_sample(). Texel (i, j) — j counting rows from the bottom —
// sits at (i, j) for BILINEAR / BICUBIC and at (i+½, j+½) for NEAREST /
// BIQUADRATIC. NEAREST = GL_NEAREST (texel floor(x), floor(y) of the cell grid);
// BILINEAR = GL_LINEAR with clamp to edge; BIQUADRATIC / BICUBIC = uniform
// B-splines of degree 2 / 3, clamp to edge for texels outside the image.
#pragma once

#include "filters.hpp"
#include "types.hpp"

namespace iseam {

// Channel c of texel (i, j) as float (uint8 / uint16 normalised to [0, 1]),
// with i, j clamped to the image.
float texel_value(const ImageView& image, int i, int j, uint32_t c);

// Writes image.channels floats to out.
void sample(const ImageView& image, iseam_filter filter, double x, double y, float* out);

}  // namespace iseam
