// Stage 3 (DESIGN §4.3): border texels per facet.
#include "build/texels.hpp"

#include "build/parallel.hpp"
#include "error.hpp"

namespace iseam {

int32_t BorderTexels::find(uint32_t f, i64 i, i64 j) const {
    // The last run of f starting at or before (i, j) in (j, i) order.
    const Run* b = runs.data() + run_first[f];
    const Run* e = runs.data() + run_first[f + 1];
    const Run* p = std::upper_bound(b, e, P2{i, j}, [](P2 y, const Run& x) {
        return y.y < x.j || (y.y == x.j && y.x < x.i);
    });
    if (p == b) return -1;
    --p;
    const i64 len = i64(p[1].start) - i64(p->start);
    return p->j == j && i - p->i < len ? int32_t(p->start + uint32_t(i - p->i)) : -1;
}

P2 BorderTexels::at(uint32_t f, uint32_t t) const {
    const Run* b = runs.data() + run_first[f];
    const Run* e = runs.data() + run_first[f + 1];
    const Run* p = std::upper_bound(b, e, t, [](uint32_t x, const Run& r) { return x < r.start; }) - 1;
    return {i64(p->i) + (t - p->start), p->j};
}

uint32_t BorderTexels::facet_of(size_t t) const {
    return uint32_t(std::upper_bound(first.begin(), first.end(), uint32_t(t)) - first.begin() - 1);
}

uint32_t BorderTexels::facet_near(size_t t, uint32_t near) const {
    const size_t nf = first.size() - 1;
    if (near < nf && first[near] <= t)
        for (uint32_t f = near, steps = 0; f < nf && steps < 8; ++f, ++steps)
            if (t < first[f + 1]) return f;
    return facet_of(t);
}

bool centre_in_facet(const FilterGeometry& g, const Mesh& m, const vector<P2>& corners, uint32_t f, P2 ij) {
    const P2 c = texel_centre(g, ij.x, ij.y);
    const uint32_t b = m.facet_offsets[f], e = m.facet_offsets[f + 1];
    for (uint32_t k = b + 1; k + 1 < e; ++k)
        if (point_in_triangle(c, corners[b], corners[k], corners[k + 1])) return true;
    return false;
}

bool texel_meets_facet(const FilterGeometry& g, const Mesh& m, const vector<P2>& corners, uint32_t f, P2 ij) {
    const P2 c = texel_centre(g, ij.x, ij.y);
    const uint32_t b = m.facet_offsets[f], e = m.facet_offsets[f + 1];
    for (uint32_t k = b + 1; k + 1 < e; ++k)
        if (square_meets_triangle(c, g.half_width, g.closed, corners[b], corners[k], corners[k + 1])) return true;
    return false;
}

bool facet_is_simple(const Mesh& m, const vector<P2>& corners, uint32_t f) {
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
        const i128 s = sign > 0 ? orient(o, first, corners[k + 1]) : -orient(o, first, corners[k + 1]);
        if (past_half && s >= 0) return false;
        if (s <= 0) past_half = true;
    }
    return true;
}

namespace {

// A facet's texels must stay few enough to enumerate (the same bound as the
// candidate box of a per-texel scan).
void check_facet_extent(const FilterGeometry& g, const Mesh& m, const vector<P2>& corners, uint32_t f) {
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

void facet_required_spans(const FilterGeometry& g, const Mesh& m, const vector<P2>& corners, uint32_t f,
                          const Xform& x, vector<Span>& out) {
    out.clear();
    const uint32_t b = m.facet_offsets[f], e = m.facet_offsets[f + 1];
    if (e - b <= 4) {
        // A convex facet is one convex set: one interval per row.
        P2 v[4];
        for (uint32_t c = b; c < e; ++c) v[c - b] = apply(x, corners[c]);
        if (is_convex_quad_or_triangle(v, int(e - b))) {
            convex_polygon_spans(g, v, int(e - b), out);
            return;
        }
    }
    const P2 o = apply(x, corners[b]);
    for (uint32_t k = b + 1; k + 1 < e; ++k) triangle_spans(g, o, apply(x, corners[k]), apply(x, corners[k + 1]), out);
    merge_spans(out);
}

namespace {

// Facet f's border texels as spans, each tagged with the edges it meets:
// one list of spans per edge (DESIGN §4.3), or for a facet that is not simple
// its required spans with no edge bit; sorted by (row, first column). Their
// union is the facet's border texels.
struct EdgeSpan {
    Span s;
    uint8_t edges;
};

void facet_border_spans(const FilterGeometry& g, const Mesh& m, const vector<P2>& corners, uint32_t f,
                        bool simple, vector<Span>& scratch, vector<EdgeSpan>& out) {
    out.clear();
    const uint32_t b = m.facet_offsets[f], e = m.facet_offsets[f + 1];
    if (!simple) {
        facet_required_spans(g, m, corners, f, Xform{}, scratch);
        for (const Span& s : scratch) out.push_back({s, 0});
        return;
    }
    for (uint32_t c = b; c < e; ++c) {
        scratch.clear();
        segment_spans(g, corners[c], corners[c + 1 < e ? c + 1 : b], scratch);
        for (const Span& s : scratch) out.push_back({s, edge_bit(c - b)});
    }
    std::sort(out.begin(), out.end(), [](const EdgeSpan& x, const EdgeSpan& y) {
        return x.s.j < y.s.j || (x.s.j == y.s.j && x.s.a < y.s.a);
    });
}

// Calls run(j, a, b) for each maximal run a..b of the union of every row's
// spans, in (j, a) order.
template <class RunFn>
void union_runs(const vector<EdgeSpan>& spans, RunFn&& run) {
    for (size_t k = 0; k < spans.size();) {
        const i64 j = spans[k].s.j;
        i64 a = spans[k].s.a, b = spans[k].s.b;
        for (++k; k < spans.size() && spans[k].s.j == j; ++k) {
            const Span& s = spans[k].s;
            if (s.a > b + 1) run(j, a, b), a = s.a;
            b = std::max(b, s.b);
        }
        run(j, a, b);
    }
}

}  // namespace

BorderTexels border_texels(const Mesh& m, const vector<P2>& corners, const FilterGeometry& g, unsigned threads,
                           const Progress& progress, const vector<uint8_t>& active) {
    const size_t nf = m.facet_count();
    BorderTexels t;
    t.first.assign(nf + 1, 0);
    t.run_first.assign(nf + 1, 0);
    t.simple.assign(nf, 0);
    // Per chunk of facets, its runs (starts counted from the chunk's first
    // texel) and edge bits; then concatenated in chunk order.
    struct Part {
        size_t begin = 0;
        vector<BorderTexels::Run> runs;
        vector<uint8_t> edges;
    };
    const size_t chunks = chunk_count(nf, 4096, threads);
    vector<Part> parts(chunks);
    parallel_chunks(
        nf, chunks, threads,
        [&](size_t chunk, size_t begin, size_t end) {
            Part part;  // filled here, then moved to parts[chunk] (see parallel.hpp)
            part.begin = begin;
            vector<Span> scratch;
            vector<EdgeSpan> spans;
            for (uint32_t f = uint32_t(begin); f < end; ++f) {
                if (!active.empty() && !active[f]) continue;
                check_facet_extent(g, m, corners, f);
                t.simple[f] = facet_is_simple(m, corners, f);
                facet_border_spans(g, m, corners, f, t.simple[f], scratch, spans);
                const size_t runs_before = part.runs.size(), texels_before = part.edges.size();
                size_t row = 0;  // first span of the run's row
                union_runs(spans, [&](i64 j, i64 a, i64 b) {
                    ISEAM_CHECK(part.edges.size() + size_t(b - a + 1) < (size_t(1) << 31), ISEAM_STATUS_LIMIT_EXCEEDED,
                                "more than 2^31 border texels (lower the scale)");
                    part.runs.push_back({int32_t(a), int32_t(j), uint32_t(part.edges.size())});
                    while (spans[row].s.j != j) ++row;
                    // Each texel with the edges of every span holding it.
                    for (i64 i = a; i <= b; ++i) {
                        uint8_t bits = 0;
                        for (size_t q = row; q < spans.size() && spans[q].s.j == j && spans[q].s.a <= i; ++q)
                            if (i <= spans[q].s.b) bits |= spans[q].edges;
                        part.edges.push_back(bits);
                    }
                });
                ISEAM_CHECK(part.edges.size() > texels_before, ISEAM_STATUS_INTERNAL_ERROR,
                            "facet %u has no required texel", f);
                t.first[f + 1] = uint32_t(part.edges.size() - texels_before);
                t.run_first[f + 1] = uint32_t(part.runs.size() - runs_before);
            }
            parts[chunk] = std::move(part);
        },
        [&](size_t done, size_t all) { progress("texels", 0.8 * double(done) / double(all)); });
    uint64_t total = 0;
    for (size_t f = 0; f < nf; ++f) {
        total += t.first[f + 1];
        ISEAM_CHECK(total < (uint64_t(1) << 31), ISEAM_STATUS_LIMIT_EXCEEDED,
                    "more than 2^31 border texels (lower the scale)");
        t.first[f + 1] = uint32_t(total);
        t.run_first[f + 1] += t.run_first[f];  // at most one run per texel
    }
    t.runs.resize(size_t(t.run_first[nf]) + 1);
    t.runs.back() = {0, 0, uint32_t(total)};
    t.edges.resize(total);
    parallel_chunks(chunks, chunks, threads, [&](size_t chunk, size_t, size_t) {
        Part& part = parts[chunk];
        const uint32_t base = t.first[part.begin];
        BorderTexels::Run* out = t.runs.data() + t.run_first[part.begin];
        for (const BorderTexels::Run& r : part.runs) *out++ = {r.i, r.j, r.start + base};
        std::copy(part.edges.begin(), part.edges.end(), t.edges.begin() + base);
        part = Part();
    });
    progress("texels", 1.0);
    return t;
}

}  // namespace iseam
