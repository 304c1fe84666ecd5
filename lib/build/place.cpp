// Stage 8a (DESIGN §2, §4.7): placement and final UVs.
#include "build/place.hpp"

namespace iseam {

Placement place_charts(const Mesh& mesh, const Connectivity& conn, const TexelFrame& frame, const Charts& charts,
                       const FootprintPacking& packing, const FilterGeometry& g) {
    Placement out;
    const uint32_t W = packing.width, H = packing.height;
    const size_t nf = mesh.facet_count();
    // Chart frame -> atlas texel space: the chart's placement. The packer
    // speaks texel indices (R^r ij + d); for centred texels the index shift
    // of a turn is c_r. A facet's map is its chart's after its chart transform.
    out.chart_atlas.resize(packing.placed.size());
    for (size_t c = 0; c < packing.placed.size(); ++c) {
        const ChartPlacement& p = packing.placed[c];
        Xform place{p.r & 3, p.dx, p.dy};
        const P2 c_r = apply_index(g, Xform{p.r & 3, 0, 0}, P2{0, 0});  // index image of (0, 0)
        place.tx -= c_r.x;
        place.ty -= c_r.y;
        out.chart_atlas[c] = place;
    }
    out.facet_atlas.resize(nf);
    for (uint32_t f = 0; f < nf; ++f) out.facet_atlas[f] = compose(out.chart_atlas[charts.facet_chart[f]], charts.facet_xform[f]);

    // Final UVs: hardware convention (DESIGN §2).
    const size_t nc = mesh.corner_count();
    out.texel_coords.resize(2 * nc);
    out.uvs.resize(2 * nc);
    const double half = g.centred ? 0.0 : 0.5;
    for (uint32_t f = 0; f < nf; ++f) {
        const Xform& x = out.facet_atlas[f];
        for (uint32_t c = mesh.facet_offsets[f]; c < mesh.facet_offsets[f + 1]; ++c) {
            const P2 p = apply(x, frame.corners[c]);
            const double px = double(p.x) / double(kTexelOne), py = double(p.y) / double(kTexelOne);
            out.texel_coords[2 * c] = px;
            out.texel_coords[2 * c + 1] = py;
            out.uvs[2 * c] = (px + half) / double(W);
            out.uvs[2 * c + 1] = (py + half) / double(H);
        }
    }
    const vector<double>& tc = out.texel_coords;
    for (uint32_t c = 0; c < nc; ++c) {
        const int32_t o = conn.opposite[c];
        if (o < 0 || uint32_t(o) < c) continue;
        const uint32_t oc = uint32_t(o);
        // Same atlas position for both endpoints on both sides: no seam.
        const bool same = tc[2 * c] == tc[2 * conn.next[oc]] && tc[2 * c + 1] == tc[2 * conn.next[oc] + 1] &&
                          tc[2 * conn.next[c]] == tc[2 * oc] && tc[2 * conn.next[c] + 1] == tc[2 * oc + 1];
        if (!same) ++out.seam_edges;
    }
    return out;
}

}  // namespace iseam
