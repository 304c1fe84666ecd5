// Stage 8 (DESIGN §4.8): the stitch map rows of a uniform-resolution atlas.
#pragma once

#include "classes.hpp"

namespace iseam {

// One row dst <- src per atlas texel of a class that is not the class's value
// texel (copies: one term of weight 1). At uniform resolution every row reads
// a texel no row writes, so all rows form one wave; rows are sorted by dst.
// facet_atlas[f] maps facet f's texel frame to atlas texel indices (Placement);
// a border texel placed outside the width x height atlas is an internal error.
// Rows are found on `threads` threads; the map does not depend on the count.
StitchMap build_uniform_stitch_map(iseam_filter filter, uint32_t width, uint32_t height, const Mesh& mesh,
                                   const std::vector<P2>& corners, const BorderTexels& texels,
                                   const Classes& classes, const FilterGeometry& g,
                                   const std::vector<Xform>& facet_atlas, unsigned threads);

}  // namespace iseam
