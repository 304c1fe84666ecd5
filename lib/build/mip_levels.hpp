// Stage 9 (DESIGN §4.9): the finer seamless MIP levels over the charts of the
// coarsest one. Each finer level is the coarse frame refined (refine_frame,
// lib/build/texel_space.hpp) with its own border texels and classes; the
// coalescer keeps its charts valid at every level (coalesce_charts' finer
// levels), and once the charts are packed each level gets its stitch rows.
#pragma once

#include "build/seams.hpp"

namespace iseam {

// Level n levels finer than the coarse frame: what coalescing, seams and the
// report read.
struct FinerLevel {
    unsigned n = 0;
    TexelFrame frame;
    BorderTexels texels;
    Classes classes;
};
vector<FinerLevel> finer_levels(const Mesh& mesh, const Connectivity& conn, const TexelFrame& coarse,
                                const FilterGeometry& g, unsigned count, unsigned threads, const Progress& progress);
vector<FinerTexels> finer_texels(const vector<FinerLevel>& levels);

// What a level contributes to the stitch map and the report.
struct LevelSeams {
    SeamClasses seams;
    size_t border_texels = 0, classes = 0, required_texels = 0, used_texels = 0, largest_chart_texels = 0;
    size_t constrained_inner_classes = 0, constrained_inner_texels = 0;
};
// The coarse level's figures (footprints known).
LevelSeams level_figures(const BorderTexels& texels, const Classes& classes, const ChartFootprints& footprints);
// A finer level's seam classes over the coarse charts, refined.
LevelSeams finer_level_seams(const Mesh& mesh, const FinerLevel& level, const Charts& coarse_charts,
                             const FilterGeometry& g, unsigned threads, const Progress& progress);

// The stitch level n levels finer than the packed one, of width x height texels.
StitchLevel finer_stitch_level(iseam_filter filter, uint32_t width, uint32_t height, const SeamClasses& seams,
                               const vector<Xform>& coarse_chart_atlas, const FilterGeometry& g, unsigned n);

}  // namespace iseam
