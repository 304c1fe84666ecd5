// Stage 8 (DESIGN §4.8): the stitch map rows of a uniform-resolution atlas.
#pragma once

#include "classes.hpp"

#include <functional>

namespace iseam {

// One row dst <- src per atlas texel of a class that is not the class's value
// texel (copies: one term of weight 1). At uniform resolution every row reads
// a texel no row writes, so all rows form one wave; rows are sorted by dst.
// texel_memory[t] is the memory index (row * W + column) of border texel t in
// the atlas; value_texel(c) gives class c's value texel (class_value_texel),
// asked only for classes that reach two or more atlas texels, possibly from
// several threads at once.
StitchMap build_uniform_stitch_map(iseam_filter filter, uint32_t width, uint32_t height, const Classes& classes,
                                   const std::vector<uint32_t>& texel_memory,
                                   const std::function<uint32_t(uint32_t)>& value_texel, unsigned threads);

}  // namespace iseam
