// Stage 3 (DESIGN §4.3): border texels per facet.
#include "texels.hpp"

#include "error.hpp"
#include "parallel.hpp"

namespace iseam {

int32_t BorderTexels::find(uint32_t f, i64 i, i64 j) const {
    const P2* b = index.data() + first[f];
    const P2* e = index.data() + first[f + 1];
    const P2* p = std::lower_bound(b, e, P2{i, j}, [](P2 x, P2 y) { return x.y < y.y || (x.y == y.y && x.x < y.x); });
    return p != e && p->x == i && p->y == j ? int32_t(p - index.data()) : -1;
}

bool texel_meets_facet(const FilterGeometry& g, const Mesh& m, const std::vector<P2>& corners, uint32_t f, P2 ij) {
    const P2 c = texel_centre(g, ij.x, ij.y);
    const uint32_t b = m.facet_offsets[f], e = m.facet_offsets[f + 1];
    for (uint32_t k = b + 1; k + 1 < e; ++k)
        if (square_meets_triangle(c, g.half_width, g.closed, corners[b], corners[k], corners[k + 1])) return true;
    return false;
}

bool facet_is_simple(const Mesh& m, const std::vector<P2>& corners, uint32_t f) {
    const uint32_t b = m.facet_offsets[f], e = m.facet_offsets[f + 1];
    if (e - b < 3) return false;
    const P2 o = corners[b], first = corners[b + 1];
    const int sign = orient(o, corners[b + 1], corners[b + 2]) > 0 ? 1 : -1;
    // The angle from (first - o) to (c_k - o) grows by less than a half turn
    // per fan triangle; it has passed a half turn once orient(o, first, c_k)
    // leaves the positive side, and a full turn if it comes back.
    bool past_half = false;
    for (uint32_t k = b + 1; k + 1 < e; ++k) {
        const i128 t = orient(o, corners[k], corners[k + 1]);
        if (t == 0 || (t > 0 ? 1 : -1) != sign) return false;
        const i128 s = orient(o, first, corners[k + 1]) * sign;
        if (past_half && s >= 0) return false;
        if (s <= 0) past_half = true;
    }
    return true;
}

namespace {

bool centre_in_facet(const FilterGeometry& g, const Mesh& m, const std::vector<P2>& corners, uint32_t f, P2 ij) {
    const P2 c = texel_centre(g, ij.x, ij.y);
    const uint32_t b = m.facet_offsets[f], e = m.facet_offsets[f + 1];
    for (uint32_t k = b + 1; k + 1 < e; ++k)
        if (point_in_triangle(c, corners[b], corners[k], corners[k + 1])) return true;
    return false;
}

// A facet's texels must stay few enough to enumerate (the same bound as the
// candidate box of a per-texel scan).
void check_facet_extent(const FilterGeometry& g, const Mesh& m, const std::vector<P2>& corners, uint32_t f) {
    const uint32_t b = m.facet_offsets[f], e = m.facet_offsets[f + 1];
    P2 lo = corners[b], hi = corners[b];
    for (uint32_t c = b; c < e; ++c) {
        lo.x = std::min(lo.x, corners[c].x), lo.y = std::min(lo.y, corners[c].y);
        hi.x = std::max(hi.x, corners[c].x), hi.y = std::max(hi.y, corners[c].y);
    }
    const i64 i0 = floor_div(lo.x - g.half_width, kTexelOne) - 1, i1 = floor_div(hi.x + g.half_width, kTexelOne) + 1;
    const i64 j0 = floor_div(lo.y - g.half_width, kTexelOne) - 1, j1 = floor_div(hi.y + g.half_width, kTexelOne) + 1;
    ISEAM_CHECK((i1 - i0 + 1) * (j1 - j0 + 1) < (i64(1) << 26), ISEAM_STATUS_LIMIT_EXCEEDED,
                "facet %u spans %lld x %lld texels: too large (lower the scale)", f, (long long)(i1 - i0 + 1),
                (long long)(j1 - j0 + 1));
}

}  // namespace

void facet_required_spans(const FilterGeometry& g, const Mesh& m, const std::vector<P2>& corners, uint32_t f,
                          const Xform& x, std::vector<Span>& out) {
    out.clear();
    const uint32_t b = m.facet_offsets[f], e = m.facet_offsets[f + 1];
    const P2 o = apply(x, corners[b]);
    for (uint32_t k = b + 1; k + 1 < e; ++k) triangle_spans(g, o, apply(x, corners[k]), apply(x, corners[k + 1]), out);
    merge_spans(out);
}

BorderTexels border_texels(const Mesh& m, const std::vector<P2>& corners, const FilterGeometry& g, unsigned threads,
                           const Progress& progress) {
    const size_t nf = m.facet_count();
    BorderTexels t;
    t.first.assign(nf + 1, 0);
    t.simple.assign(nf, 0);
    // Per chunk of facets: their texels in id order; concatenated in chunk order.
    struct Part {
        std::vector<uint32_t> facet;
        std::vector<P2> index;
        std::vector<uint8_t> inner;
    };
    const size_t chunks = chunk_count(nf, 4096, threads);
    std::vector<Part> parts(chunks);
    parallel_chunks(
        nf, chunks, threads,
        [&](size_t chunk, size_t begin, size_t end) {
            Part& part = parts[chunk];
            std::vector<Span> spans;
            for (uint32_t f = uint32_t(begin); f < end; ++f) {
                check_facet_extent(g, m, corners, f);
                const uint32_t b = m.facet_offsets[f], e = m.facet_offsets[f + 1];
                const bool simple = facet_is_simple(m, corners, f);
                t.simple[f] = simple;
                spans.clear();
                if (simple) {
                    for (uint32_t c = b; c < e; ++c) segment_spans(g, corners[c], corners[c + 1 < e ? c + 1 : b], spans);
                    merge_spans(spans);
                } else {
                    facet_required_spans(g, m, corners, f, Xform{}, spans);
                }
                ISEAM_CHECK(!spans.empty(), ISEAM_STATUS_INTERNAL_ERROR, "facet %u has no required texel", f);
                for (const Span& s : spans)
                    for (i64 i = s.a; i <= s.b; ++i) {
                        part.facet.push_back(f);
                        part.index.push_back({i, s.j});
                        part.inner.push_back(centre_in_facet(g, m, corners, f, {i, s.j}) ? 1 : 0);
                    }
                t.first[f + 1] = uint32_t(part.facet.size());  // chunk-local for now
            }
        },
        [&](size_t done, size_t all) { progress("texels", 0.9 * double(done) / double(all)); });
    size_t total = 0;
    for (const Part& p : parts) total += p.facet.size();
    ISEAM_CHECK(total < (size_t(1) << 31), ISEAM_STATUS_LIMIT_EXCEEDED,
                "more than 2^31 border texels (lower the scale)");
    t.facet.reserve(total), t.index.reserve(total), t.inner.reserve(total);
    for (size_t c = 0; c < chunks; ++c) {
        const uint32_t base = uint32_t(t.facet.size());
        const size_t begin = nf * c / chunks, end = nf * (c + 1) / chunks;
        for (size_t f = begin; f < end; ++f) t.first[f + 1] += base;
        t.facet.insert(t.facet.end(), parts[c].facet.begin(), parts[c].facet.end());
        t.index.insert(t.index.end(), parts[c].index.begin(), parts[c].index.end());
        t.inner.insert(t.inner.end(), parts[c].inner.begin(), parts[c].inner.end());
        parts[c] = Part();
    }
    progress("texels", 1.0);
    return t;
}

}  // namespace iseam
