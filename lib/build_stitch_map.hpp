// Stage 8 (DESIGN §4.8): the stitch map rows of a uniform-resolution atlas.
#pragma once

#include "classes.hpp"

namespace iseam {

// One row dst <- src per atlas texel of a class that is not the class's value
// texel (copies: one term of weight 1). At uniform resolution every row reads
// a texel no row writes, so all rows form one wave; rows are sorted by dst.
// texel_memory[t] is the memory index (row * W + column) of texel t in the atlas.
StitchMap build_uniform_stitch_map(iseam_filter filter, uint32_t width, uint32_t height, const Classes& classes,
                                   const std::vector<uint32_t>& texel_memory);

}  // namespace iseam
