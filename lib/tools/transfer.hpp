// Transfer of a painted atlas into another atlas of the same mesh (the paper's
// editing case, issue 12): each facet's texels in the new atlas are written
// from its texels in the old one, through the grid map that relates the two
// (a quarter turn, a scale 2^d and a whole-texel shift). README "Decisions
// beyond DESIGN.md" says which texels and with which weights.
#pragma once

#include "types.hpp"

namespace iseam {

// Writes every texel some facet of new_mesh requires under filter (DESIGN §2)
// into new_image from old_image: d = 0 a bit copy of the old texel, d > 0 the
// filter's refinement (DESIGN §4.5) applied d times, d < 0 the normalised
// transpose of that refinement (an average of the old texels of the facet's
// old chart under the new texel). old_mesh and new_mesh: the same facets in
// the same order with each atlas's hardware-convention UVs; the images are of
// each atlas's size, same channels and format, in disjoint memory (the API
// barrier checks layouts). srgb: uint8 colour channels of averaged and refined
// texels are decoded to linear and encoded back, as the stitch's weighted
// rows. Everything is checked and computed before new_image is written, so an
// error (INVALID_ARGUMENT or INVALID_MESH naming the facet) leaves it as it
// was. Texels no new facet requires are not touched.
void transfer(const Mesh& old_mesh, const ImageView& old_image, const Mesh& new_mesh, const ImageView& new_image,
              iseam_filter filter, bool srgb);

}  // namespace iseam
