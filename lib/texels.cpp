// Stage 3 (DESIGN §4.3): required texels per facet.
#include "texels.hpp"

#include "error.hpp"

namespace iseam {

FilterGeometry filter_geometry(iseam_filter filter) {
    FilterGeometry g;
    g.filter = filter;
    switch (filter) {
        case ISEAM_FILTER_NEAREST: g.centred = true, g.half_width = kTexelOne / 2, g.closed = true; break;
        case ISEAM_FILTER_BILINEAR: g.centred = false, g.half_width = kTexelOne; break;
        case ISEAM_FILTER_BIQUADRATIC: g.centred = true, g.half_width = 3 * kTexelOne / 2; break;
        default: g.centred = false, g.half_width = 2 * kTexelOne; break;
    }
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


std::vector<P2> texel_space_corners(const Mesh& m, const Gpp& gpp, uint32_t scale) {
    std::vector<P2> out(m.corner_count());
    const i64 factor = 2 * i64(scale);  // 2^-20 grid units -> 2^-21 texels
    const i64 limit = kCoordinateLimit / factor;
    for (size_t c = 0; c < out.size(); ++c) {
        P2 x = gpp.fixed_uv[c];
        ISEAM_CHECK(abs64(x.x) < limit && abs64(x.y) < limit, ISEAM_STATUS_LIMIT_EXCEEDED,
                    "corner %zu (vertex %u): UV (%g, %g) times scale %u exceeds the exact coordinate range", c,
                    m.corners[c], m.uvs[2 * c], m.uvs[2 * c + 1], scale);
        out[c] = {x.x * factor, x.y * factor};
    }
    return out;
}

bool texel_meets_facet(const FilterGeometry& g, const Mesh& m, const std::vector<P2>& corners, uint32_t f, P2 ij) {
    const P2 c = texel_centre(g, ij.x, ij.y);
    const uint32_t b = m.facet_offsets[f], e = m.facet_offsets[f + 1];
    for (uint32_t k = b + 1; k + 1 < e; ++k)
        if (square_meets_triangle(c, g.half_width, g.closed, corners[b], corners[k], corners[k + 1])) return true;
    return false;
}

namespace {

bool centre_in_facet(const FilterGeometry& g, const Mesh& m, const std::vector<P2>& corners, uint32_t f, P2 ij) {
    const P2 c = texel_centre(g, ij.x, ij.y);
    const uint32_t b = m.facet_offsets[f], e = m.facet_offsets[f + 1];
    for (uint32_t k = b + 1; k + 1 < e; ++k)
        if (point_in_triangle(c, corners[b], corners[k], corners[k + 1])) return true;
    return false;
}

i64 floor_div(i64 a, i64 b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

}  // namespace

TexelGrid required_texels(const Mesh& m, const std::vector<P2>& corners, const FilterGeometry& g,
                          const Progress& progress) {
    const size_t nf = m.facet_count();
    TexelGrid t;
    t.box.resize(4 * nf);
    t.slot_offset.assign(nf + 1, 0);
    t.first.assign(nf + 1, 0);
    std::vector<P2> found;
    for (uint32_t f = 0; f < nf; ++f) {
        if ((f & 0xffff) == 0) progress("texels", double(f) / double(nf));
        const uint32_t b = m.facet_offsets[f], e = m.facet_offsets[f + 1];
        P2 lo = corners[b], hi = corners[b];
        for (uint32_t c = b; c < e; ++c) {
            lo.x = std::min(lo.x, corners[c].x), lo.y = std::min(lo.y, corners[c].y);
            hi.x = std::max(hi.x, corners[c].x), hi.y = std::max(hi.y, corners[c].y);
        }
        // Candidates: centres within half-width (plus a texel of slack) of the box.
        const i64 i0 = floor_div(lo.x - g.half_width, kTexelOne) - 1, i1 = floor_div(hi.x + g.half_width, kTexelOne) + 1;
        const i64 j0 = floor_div(lo.y - g.half_width, kTexelOne) - 1, j1 = floor_div(hi.y + g.half_width, kTexelOne) + 1;
        ISEAM_CHECK((i1 - i0 + 1) * (j1 - j0 + 1) < (i64(1) << 26), ISEAM_STATUS_LIMIT_EXCEEDED,
                    "facet %u spans %lld x %lld texels: too large (lower the scale)", f, (long long)(i1 - i0 + 1),
                    (long long)(j1 - j0 + 1));
        found.clear();
        for (i64 j = j0; j <= j1; ++j)
            for (i64 i = i0; i <= i1; ++i)
                if (texel_meets_facet(g, m, corners, f, {i, j})) found.push_back({i, j});
        ISEAM_CHECK(!found.empty(), ISEAM_STATUS_INTERNAL_ERROR, "facet %u has no required texel", f);
        P2 blo = found[0], bhi = found[0];
        for (P2 p : found) {
            blo.x = std::min(blo.x, p.x), blo.y = std::min(blo.y, p.y);
            bhi.x = std::max(bhi.x, p.x), bhi.y = std::max(bhi.y, p.y);
        }
        i64* bx = &t.box[4 * size_t(f)];
        bx[0] = blo.x, bx[1] = blo.y, bx[2] = bhi.x - blo.x + 1, bx[3] = bhi.y - blo.y + 1;
        t.slot_offset[f + 1] = t.slot_offset[f] + uint64_t(bx[2] * bx[3]);
        t.slots.resize(t.slot_offset[f + 1], -1);
        ISEAM_CHECK(t.facet.size() + found.size() < (size_t(1) << 31), ISEAM_STATUS_LIMIT_EXCEEDED,
                    "more than 2^31 required texels (lower the scale)");
        for (P2 p : found) {  // found is in (j, i) order
            const int32_t id = int32_t(t.facet.size());
            t.slots[t.slot_offset[f] + uint64_t((p.y - blo.y) * bx[2] + (p.x - blo.x))] = id;
            t.facet.push_back(f);
            t.index.push_back(p);
            t.inner.push_back(centre_in_facet(g, m, corners, f, p) ? 1 : 0);
        }
        t.first[f + 1] = uint32_t(t.facet.size());
    }
    return t;
}

}  // namespace iseam
