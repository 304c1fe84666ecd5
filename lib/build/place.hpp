// Stage 8a (DESIGN §2, §4.7): the packed charts placed in the atlas — each
// facet's map to atlas texel space and the final per-corner coordinates and
// UVs.
#pragma once

#include "build/coalesce.hpp"
#include "build/pack.hpp"

namespace iseam {

struct Placement {
    vector<Xform> chart_atlas;     // per chart: chart texel frame -> atlas texel space
    vector<Xform> facet_atlas;     // #F: facet texel frame -> atlas texel space
    vector<double> texel_coords;   // 2 per corner, exact atlas texel space
    vector<double> uvs;            // 2 per corner, hardware convention (DESIGN §2)
    size_t seam_edges = 0;              // interior edges whose sides sit apart in the atlas
};

Placement place_charts(const Mesh& mesh, const Connectivity& conn, const TexelFrame& frame, const Charts& charts,
                       const FootprintPacking& packing, const FilterGeometry& g);

}  // namespace iseam
