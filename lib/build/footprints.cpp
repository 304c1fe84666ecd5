// Stage 7 (DESIGN §4.7): chart footprints, the packer's input. Only border
// texels are stored, so the required texels are recovered per facet as row
// spans: from the border runs for convex facets (below), by rasterising the
// exact polygon for the others.
#include "build/pack.hpp"
#include "build/parallel.hpp"
#include "build/texels.hpp"

#include <algorithm>

namespace iseam {

namespace {

// The required texels of a convex facet, per row, run from its first to its
// last border texel in that row (the same per column): texels meeting a
// convex set form an interval per row, and the interval's end texels meet the
// facet's boundary. (If the end texel's influence square missed the boundary
// it would lie inside the facet, and so would part of its neighbour's, which
// overlaps or touches it: influence squares are at least one texel wide.)
// Appends the facet's spans in the frame x maps it to: rows stay rows under a
// half turn; under a quarter turn the facet's columns become rows.
void convex_required_spans(const FilterGeometry& g, const BorderTexels& tx, uint32_t f, const Xform& x,
                           vector<i64>& lo, vector<i64>& hi, vector<Span>& out) {
    const size_t first = out.size();
    auto run_end = [&](uint32_t r) { return tx.runs[r].i + i64(tx.runs[r + 1].start - tx.runs[r].start) - 1; };
    if (x.r % 2 == 0) {
        for (uint32_t r = tx.run_first[f]; r < tx.run_first[f + 1]; ++r) {
            const i64 j = tx.runs[r].j, a = tx.runs[r].i;
            while (r + 1 < tx.run_first[f + 1] && tx.runs[r + 1].j == j) ++r;
            const P2 p = apply_index(g, x, {a, j}), q = apply_index(g, x, {run_end(r), j});
            out.push_back({p.y, std::min(p.x, q.x), std::max(p.x, q.x)});
        }
    } else {
        i64 i0 = INT64_MAX, i1 = INT64_MIN;
        for (uint32_t r = tx.run_first[f]; r < tx.run_first[f + 1]; ++r)
            i0 = std::min<i64>(i0, tx.runs[r].i), i1 = std::max(i1, run_end(r));
        lo.assign(size_t(i1 - i0 + 1), INT64_MAX);
        hi.assign(size_t(i1 - i0 + 1), INT64_MIN);
        tx.for_each(f, [&](uint32_t, P2 ij) {
            const size_t c = size_t(ij.x - i0);
            lo[c] = std::min(lo[c], ij.y), hi[c] = std::max(hi[c], ij.y);
        });
        for (i64 i = i0; i <= i1; ++i) {
            const P2 p = apply_index(g, x, {i, lo[size_t(i - i0)]}), q = apply_index(g, x, {i, hi[size_t(i - i0)]});
            out.push_back({p.y, std::min(p.x, q.x), std::max(p.x, q.x)});
        }
    }
    // One span a row; the turn may have reversed the row order.
    if (out.size() > first + 1 && out.back().j < out[first].j) std::reverse(out.begin() + ptrdiff_t(first), out.end());
}

}  // namespace

ChartFootprints chart_footprints(const FilterGeometry& g, const Mesh& m, const vector<P2>& corners,
                                 const BorderTexels& tx, const vector<uint32_t>& facet_chart,
                                 const vector<Xform>& facet_xform, size_t chart_count, unsigned threads,
                                 const Progress& progress) {
    const size_t nf = m.facet_count();
    ChartFootprints out;
    out.chart.assign(chart_count, {});
    out.facet_required.assign(nf, 0);
    // Facets grouped by chart, in facet order within a chart.
    vector<uint32_t> start(chart_count + 1, 0), order(nf);
    for (uint32_t f = 0; f < nf; ++f) ++start[facet_chart[f] + 1];
    for (size_t c = 0; c < chart_count; ++c) start[c + 1] += start[c];
    {
        vector<uint32_t> fill(start.begin(), start.end() - 1);
        for (uint32_t f = 0; f < nf; ++f) order[fill[facet_chart[f]]++] = f;
    }
    // The ends of each span of a border row or column are exact only for
    // influence squares at least a texel wide (all filters' are).
    const bool from_runs = g.closed ? 2 * g.half_width >= kTexelOne : 2 * g.half_width > kTexelOne;
    // Per chart: the union of its facets' spans, bucketed by row, each row
    // sorted by first column and merged.
    parallel_chunks(
        chart_count, chunk_count(chart_count, 16, threads), threads,
        [&](size_t, size_t begin, size_t end) {
            vector<Span> all, sorted, facet;
            vector<i64> lo, hi;
            vector<uint32_t> row_start;
            for (size_t c = begin; c < end; ++c) {
                all.clear();
                for (uint32_t k = start[c]; k < start[c + 1]; ++k) {
                    const uint32_t f = order[k], b = m.facet_offsets[f], e = m.facet_offsets[f + 1];
                    const size_t before = all.size();
                    if (from_runs && tx.simple[f] && e - b <= 4 && is_convex_quad_or_triangle(&corners[b], int(e - b))) {
                        convex_required_spans(g, tx, f, facet_xform[f], lo, hi, all);
                    } else {
                        facet_required_spans(g, m, corners, f, facet_xform[f], facet);
                        all.insert(all.end(), facet.begin(), facet.end());
                    }
                    uint64_t n = 0;
                    for (size_t s = before; s < all.size(); ++s) n += uint64_t(all[s].b - all[s].a + 1);
                    out.facet_required[f] = n;
                }
                if (all.empty()) continue;
                i64 j0 = INT64_MAX, j1 = INT64_MIN;
                for (const Span& s : all) j0 = std::min(j0, s.j), j1 = std::max(j1, s.j);
                const size_t rows = size_t(j1 - j0 + 1);
                row_start.assign(rows + 1, 0);
                for (const Span& s : all) ++row_start[size_t(s.j - j0) + 1];
                for (size_t r = 0; r < rows; ++r) row_start[r + 1] += row_start[r];
                sorted.resize(all.size());
                {
                    vector<uint32_t> fill(row_start.begin(), row_start.end() - 1);
                    for (const Span& s : all) sorted[fill[size_t(s.j - j0)]++] = s;
                }
                SpanFootprint& fp = out.chart[c];
                for (size_t r = 0; r < rows; ++r) {
                    Span* rb = sorted.data() + row_start[r];
                    Span* re = sorted.data() + row_start[r + 1];
                    std::sort(rb, re, [](const Span& x, const Span& y) { return x.a < y.a; });
                    const size_t row_first = fp.size();
                    for (const Span* s = rb; s < re; ++s) {
                        if (fp.size() > row_first && s->a <= fp.back().b + 1) fp.back().b = std::max(fp.back().b, s->b);
                        else fp.push_back(*s);
                    }
                }
            }
        },
        [&](size_t, size_t) { progress("pack", 0.0); });  // lets a long setup be cancelled
    return out;
}

}  // namespace iseam
