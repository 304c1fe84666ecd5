// Texel space (DESIGN §2).
#include "build/texel_space.hpp"

#include "error.hpp"
#include "filters.hpp"

namespace iseam {

FilterGeometry filter_geometry(iseam_filter filter) {
    // The build only sees valid filters (api.cpp checks them).
    const FilterTraits t = filter_traits(filter);
    FilterGeometry g;
    g.filter = filter;
    g.centred = t.centred;
    g.half_width = t.half_width_halves * (kTexelOne / 2);
    g.closed = t.closed;
    return g;
}

P2 apply_index(const FilterGeometry& g, const Xform& x, P2 ij) {
    P2 q = rotate(ij, x.r);
    q.x += x.tx;
    q.y += x.ty;
    if (g.centred) {
        // R^r (½, ½) - (½, ½) for r = 0..3.
        static const int cx[4] = {0, -1, -1, 0}, cy[4] = {0, 0, -1, -1};
        q.x += cx[x.r & 3];
        q.y += cy[x.r & 3];
    }
    return q;
}

TexelFrame texel_frame(const Mesh& m, const Gpp& gpp, uint32_t scale) {
    TexelFrame t;
    t.corners.resize(m.corner_count());
    t.transition.resize(m.corner_count());
    const i64 factor = 2 * i64(scale);  // 2^-20 grid units -> 2^-21 texels
    // Texel indices stay 32-bit (BorderTexels::Run): corners within 2^30 texels.
    const i64 limit = std::min(kCoordinateLimit, kTexelLimit * kTexelOne) / factor;
    for (size_t c = 0; c < t.corners.size(); ++c) {
        const P2 x = gpp.fixed_uv[c];
        ISEAM_CHECK(abs64(x.x) < limit && abs64(x.y) < limit, ISEAM_STATUS_LIMIT_EXCEEDED,
                    "corner %zu (vertex %u): UV (%g, %g) times scale %u is beyond 2^30 texels from the origin", c,
                    m.corners[c], m.uvs[2 * c], m.uvs[2 * c + 1], scale);
        t.corners[c] = {x.x * factor, x.y * factor};
        const Transition& tr = gpp.transition[c];
        t.transition[c] = {tr.r, tr.tx * i64(scale), tr.ty * i64(scale)};
    }
    return t;
}

}  // namespace iseam
