// Stage 8 (DESIGN §4.8): the stitch map rows of a uniform-resolution atlas.
#pragma once

#include "build/seams.hpp"

namespace iseam {

// One row dst <- src per atlas texel of a seam class other than its value
// texel's (copies: one term of weight 1). At uniform resolution every row
// reads a texel no row writes, so all rows form one wave; rows are sorted by
// dst. chart_atlas[c] maps chart c's texel frame to atlas texel indices
// (Placement); a chart texel placed outside the width x height atlas is an
// internal error.
// The one-level map of these waves, validated: an invalid one is an
// internal error (a build bug, never acceptable output).
StitchMap checked_stitch_map(iseam_filter filter, uint32_t width, uint32_t height, vector<StitchWave> waves);

StitchMap build_uniform_stitch_map(iseam_filter filter, uint32_t width, uint32_t height, const SeamClasses& seams,
                                   const vector<Xform>& chart_atlas, const FilterGeometry& g);

}  // namespace iseam
