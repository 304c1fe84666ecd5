// Stage 5 (DESIGN §4.5): adaptive resolution. Facet f is sampled at level
// r_f, k 2^r_f texels per grid unit; its frame at level l is the base frame
// doubled l times (texel positions nest: no shift, unlike MIP levels).
//
// Levels are built coarse to fine. At level l every facet with r_f >= l has
// texels (its real texels when r_f = l, virtual ones when r_f > l) and
// classes unite them across edges between two such facets, as at uniform
// resolution. A class of level l with a member whose influence area meets an
// edge to a facet of a lower level is *determined*: its value is the
// one-step refinement of its facet's level l - 1 field (the filter's masks,
// DESIGN §4.5). The mask texels meet that edge too, so each is united with
// the real texel of the coarser neighbour there, or is itself determined;
// and every member of a class gives the same formula in terms of level l - 1
// classes (their mask texels are united across the same edges). Real texels
// of a determined class get weighted rows, others copies as before; a row of
// level l reads only levels below, so the waves follow the levels and no
// dependency cycle can form.
#pragma once

#include "build/classes.hpp"
#include "build/coalesce.hpp"
#include "build/place.hpp"
#include "build/atlas.hpp"
#include "build/seams.hpp"

namespace iseam {

// The frame l levels finer: corners and transitions times 2^l.
TexelFrame scale_frame(const TexelFrame& base, unsigned l);

struct AdaptiveTexels {
    // Real texels: facet f's texels of level r_f, in the frame where facet f
    // has its own level. transition[c] is meaningful between facets of one
    // level only (the coalescer sees the others as firewalls).
    TexelFrame frame;
    BorderTexels texels;
    Classes classes;               // of: global class ids (level l's ids + offset[l])
    vector<uint32_t> offset;       // per level, + total: global id of level l's class 0
    vector<uint8_t> determined;    // per global class
    // Per determined class (in id order): its level l - 1 terms.
    vector<uint32_t> determined_index;  // per global class: its formula, or UINT32_MAX
    vector<uint32_t> formula_start;
    vector<std::pair<uint32_t, float>> formula;  // (global class, weight)
    size_t constrained_inner_classes = 0, constrained_inner_texels = 0;
};

AdaptiveTexels adaptive_texels(const Mesh& mesh, const Connectivity& conn, const TexelFrame& base,
                               const vector<uint8_t>& levels, const FilterGeometry& g, unsigned threads,
                               const Progress& progress);

struct AdaptiveRows {
    size_t weighted_rows = 0, weighted_terms = 0;
};
// The stitch map of an adaptive atlas: copies of the seam classes (which
// leave out the determined ones) and weighted rows of every real texel of a
// determined class, in waves by dependency. Runs on `threads` threads; the
// result does not depend on it.
StitchMap adaptive_stitch_map(iseam_filter filter, uint32_t width, uint32_t height, const Mesh& mesh,
                              const AdaptiveTexels& at, const SeamClasses& seams, const Placement& place,
                              const FilterGeometry& g, unsigned threads, AdaptiveRows& stats);

// Each built facet's level from the options (DESIGN §4.5): o.facet_levels
// per input facet (input_offsets: the input's facet corner offsets when a
// quad split made one quad per input corner, else empty), or from
// o.texel_density at scale k; all zero otherwise. Checks count and range.
vector<uint8_t> facet_levels(const Mesh& mesh, const Gpp& gpp, const vector<uint32_t>& input_offsets,
                             size_t input_facets, const BuildOptions& o, uint32_t k);
// ISEAM_TEXEL_DENSITY_AUTO: levels relative to the GPP-area-weighted median
// facet, which keeps level 0 (the automatic scale, computed over the
// levelled area, then aims the atlas at its usual side).
vector<uint8_t> automatic_density_levels(const Mesh& mesh, const Gpp& gpp, const BuildOptions& o);

}  // namespace iseam
