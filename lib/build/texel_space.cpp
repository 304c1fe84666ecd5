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

namespace {

P2 half_shift(const FilterGeometry& g, unsigned n) {
    const i64 h = g.centred ? 0 : ((i64(1) << n) - 1) * (kTexelOne / 2);
    return {h, h};
}

}  // namespace

Xform refine_xform(const FilterGeometry& g, const Xform& x, unsigned n) {
    const P2 h = half_shift(g, n), rh = rotate(h, x.r);
    const i64 scale = i64(1) << n;  // multiplied, not shifted: shifts of negative values are undefined
    return {x.r, x.tx * scale + (h.x - rh.x) / kTexelOne, x.ty * scale + (h.y - rh.y) / kTexelOne};
}

TexelFrame refine_frame(const FilterGeometry& g, const TexelFrame& coarse, unsigned n) {
    TexelFrame t;
    const P2 h = half_shift(g, n);
    const i64 scale = i64(1) << n, limit = (kTexelLimit * kTexelOne - h.x) / scale;
    t.corners.resize(coarse.corners.size());
    for (size_t c = 0; c < t.corners.size(); ++c) {
        const P2 x = coarse.corners[c];
        ISEAM_CHECK(abs64(x.x) < limit && abs64(x.y) < limit, ISEAM_STATUS_LIMIT_EXCEEDED,
                    "corner %zu lies beyond 2^30 texels from the origin %u MIP levels finer than the packed one; "
                    "use fewer mip_levels or a smaller scale",
                    c, n);
        t.corners[c] = {x.x * scale + h.x, x.y * scale + h.y};
    }
    t.transition.resize(coarse.transition.size());
    for (size_t c = 0; c < t.transition.size(); ++c) t.transition[c] = refine_xform(g, coarse.transition[c], n);
    return t;
}

}  // namespace iseam
