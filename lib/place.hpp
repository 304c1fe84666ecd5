// Stage 8a (DESIGN §2, §4.7): the packed charts placed in the atlas — each
// facet's map to atlas texel space, the atlas memory index of every border
// texel, and the final per-corner coordinates and UVs.
#pragma once

#include "coalesce.hpp"
#include "pack.hpp"

namespace iseam {

struct Placement {
    std::vector<Xform> facet_atlas;     // #F: facet texel frame -> atlas texel space
    std::vector<uint32_t> memory;       // per border texel: row * W + column, row 0 the top row
    std::vector<double> texel_coords;   // 2 per corner, exact atlas texel space
    std::vector<double> uvs;            // 2 per corner, hardware convention (DESIGN §2)
    size_t seam_edges = 0;              // interior edges whose sides sit apart in the atlas
};

// Throws ISEAM_STATUS_INTERNAL_ERROR if a border texel lands outside the atlas.
Placement place_charts(const Mesh& mesh, const Connectivity& conn, const TexelFrame& frame,
                       const BorderTexels& texels, const Charts& charts, const FootprintPacking& packing,
                       const FilterGeometry& g, unsigned threads);

}  // namespace iseam
