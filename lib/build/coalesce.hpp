// Stage 6 (DESIGN §4.6): one-facet charts merged across interior edges when
// their texels agree and their facets do not overlap.
#pragma once

#include "build/classes.hpp"
#include "build/segment.hpp"

namespace iseam {

struct Charts {
    size_t count = 0;
    vector<uint32_t> facet_chart;  // #F, dense ids in order of smallest facet
    vector<Xform> facet_xform;     // #F: facet texel frame -> chart texel frame
};

// Greedy: candidate edges are tried smallest merged chart first (ties by edge
// index), so charts grow evenly and stay compact; the smaller chart is mapped
// into the larger one's frame through the edge's transition. A merge happens
// only if every pair of required texels landing on one chart position has the
// same class and no two facets' interiors overlap (exact tests). Only border
// texels are compared: a required texel that is not one lies inside its
// (simple) facet, so any texel landing on it means overlapping interiors,
// which the overlap test finds; for the few facets that are not simple
// (facet_is_simple), their texels are tested against the inner texels of the
// facets they meet. The result is the same as comparing every required
// texel. Half-edges with firewall[c] set are never crossed (empty: no
// firewall). Regions (which firewalls separate) coalesce in parallel on
// `threads` threads, with the same result for any count. With enabled =
// false every facet stays its own chart.
//
// With seamless MIP levels (DESIGN §4.9) the charts must hold at every level:
// `finer` lists the finer levels' texels and classes (frame: refine_frame of
// `frame`, n levels finer), and a merge happens only if the class test passes
// at each of them too (the overlap test does not depend on the level).
struct FinerTexels {
    const TexelFrame* frame;
    const BorderTexels* texels;
    const Classes* classes;
    unsigned n;
};
Charts coalesce_charts(const Mesh& mesh, const Connectivity& conn, const TexelFrame& frame,
                       const BorderTexels& texels, const Classes& classes, const FilterGeometry& g,
                       const Segmentation& regions, bool enabled, unsigned threads, const Progress& progress,
                       const vector<FinerTexels>& finer = vector<FinerTexels>());

}  // namespace iseam
