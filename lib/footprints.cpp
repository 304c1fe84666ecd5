// Stage 7 (DESIGN §4.7): chart footprints, the packer's input, from the
// facets' exact polygons (only border texels are stored, so the required
// texels are rasterised here as row spans).
#include "pack.hpp"
#include "parallel.hpp"
#include "texels.hpp"

#include <algorithm>

namespace iseam {

namespace {

// A span in 32 bits per field: chart frames stay within 2^30 texels.
struct SmallSpan {
    int32_t j, a, b;
};

}  // namespace

ChartFootprints chart_footprints(const FilterGeometry& g, const Mesh& m, const std::vector<P2>& corners,
                                 const std::vector<uint32_t>& facet_chart, const std::vector<Xform>& facet_xform,
                                 size_t chart_count, unsigned threads, const Progress& progress) {
    const size_t nf = m.facet_count();
    ChartFootprints out;
    out.chart.assign(chart_count, {});
    out.facet_required.assign(nf, 0);
    // Facets grouped by chart, in facet order within a chart.
    std::vector<uint32_t> start(chart_count + 1, 0), order(nf);
    for (uint32_t f = 0; f < nf; ++f) ++start[facet_chart[f] + 1];
    for (size_t c = 0; c < chart_count; ++c) start[c + 1] += start[c];
    {
        std::vector<uint32_t> fill(start.begin(), start.end() - 1);
        for (uint32_t f = 0; f < nf; ++f) order[fill[facet_chart[f]]++] = f;
    }
    // Each facet's merged spans in its chart's frame, per chunk of that order;
    // span_end[k]: end of the spans of order[k] in its chunk's buffer.
    const size_t chunks = chunk_count(nf, 4096, threads);
    std::vector<std::vector<SmallSpan>> parts(chunks);
    std::vector<uint32_t> span_end(nf, 0);
    parallel_chunks(
        nf, chunks, threads,
        [&](size_t chunk, size_t begin, size_t end) {
            std::vector<Span> spans;
            std::vector<SmallSpan>& part = parts[chunk];
            for (size_t k = begin; k < end; ++k) {
                const uint32_t f = order[k];
                facet_required_spans(g, m, corners, f, facet_xform[f], spans);
                out.facet_required[f] = span_texels(spans);
                for (const Span& s : spans) part.push_back({int32_t(s.j), int32_t(s.a), int32_t(s.b)});
                span_end[k] = uint32_t(part.size());
            }
        },
        [&](size_t, size_t) { progress("pack", 0.0); });  // lets a long setup be cancelled
    // Per chart: the union of its facets' spans, bucketed by row, each row
    // sorted by first column and merged.
    auto chunk_of = [&](size_t k) {  // the chunk (of parallel_chunks' ranges) holding position k
        size_t c = size_t((uint64_t(k) * chunks) / nf);
        while (c + 1 < chunks && nf * (c + 1) / chunks <= k) ++c;
        while (c > 0 && nf * c / chunks > k) --c;
        return c;
    };
    parallel_chunks(chart_count, chunk_count(chart_count, 16, threads), threads, [&](size_t, size_t begin, size_t end) {
        std::vector<SmallSpan> all, sorted;
        std::vector<uint32_t> row_start;
        for (size_t c = begin; c < end; ++c) {
            all.clear();
            int32_t j0 = INT32_MAX, j1 = INT32_MIN;
            for (uint32_t k = start[c]; k < start[c + 1]; ++k) {
                const size_t chunk = chunk_of(k);
                const bool first_in_chunk = k == nf * chunk / chunks;
                const uint32_t b = first_in_chunk ? 0 : span_end[k - 1], e = span_end[k];
                for (uint32_t q = b; q < e; ++q) {
                    const SmallSpan& s = parts[chunk][q];
                    all.push_back(s);
                    j0 = std::min(j0, s.j), j1 = std::max(j1, s.j);
                }
            }
            if (all.empty()) continue;
            const size_t rows = size_t(int64_t(j1) - j0 + 1);
            row_start.assign(rows + 1, 0);
            for (const SmallSpan& s : all) ++row_start[size_t(s.j - j0) + 1];
            for (size_t r = 0; r < rows; ++r) row_start[r + 1] += row_start[r];
            sorted.resize(all.size());
            {
                std::vector<uint32_t> fill(row_start.begin(), row_start.end() - 1);
                for (const SmallSpan& s : all) sorted[fill[size_t(s.j - j0)]++] = s;
            }
            SpanFootprint& fp = out.chart[c];
            for (size_t r = 0; r < rows; ++r) {
                SmallSpan* rb = sorted.data() + row_start[r];
                SmallSpan* re = sorted.data() + row_start[r + 1];
                std::sort(rb, re, [](const SmallSpan& x, const SmallSpan& y) { return x.a < y.a; });
                const size_t row_first = fp.size();
                for (const SmallSpan* s = rb; s < re; ++s) {
                    if (fp.size() > row_first && s->a <= fp.back().b + 1) fp.back().b = std::max<i64>(fp.back().b, s->b);
                    else fp.push_back({s->j, s->a, s->b});
                }
            }
        }
    });
    return out;
}

}  // namespace iseam
