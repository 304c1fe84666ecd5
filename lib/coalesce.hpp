// Stage 6 (DESIGN §4.6): one-facet charts merged across interior edges when
// their texels agree and their facets do not overlap.
#pragma once

#include "classes.hpp"

namespace iseam {

struct Charts {
    size_t count = 0;
    std::vector<uint32_t> facet_chart;  // #F, dense ids in order of smallest facet
    std::vector<Xform> facet_xform;     // #F: facet texel frame -> chart texel frame
};

// Greedy: candidate edges are tried smallest merged chart first (ties by edge
// index), so charts grow evenly and stay compact; the smaller chart is mapped
// into the larger one's frame through the edge's transition. A merge happens
// only if every pair of required texels landing on one chart position has the
// same class and no two facets' interiors overlap (exact tests). Half-edges
// with firewall[c] set are never crossed (empty: no firewall). With
// enabled = false every facet stays its own chart.
Charts coalesce_charts(const Mesh& mesh, const Connectivity& conn, const Gpp& gpp, const std::vector<P2>& corners,
                       const TexelGrid& texels, const Classes& classes, const FilterGeometry& g, uint32_t scale,
                       const std::vector<uint8_t>& firewall, bool enabled, const Progress& progress);

}  // namespace iseam
