// Stage 7 (DESIGN §4.7): chart footprints, the packer's input, from the
// facets' exact polygons (only border texels are stored, so the required
// texels are rasterised here as row spans).
#include "pack.hpp"
#include "parallel.hpp"
#include "texels.hpp"

#include <algorithm>

namespace iseam {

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
    // Each facet's spans in its chart's frame, found per chunk of that order.
    const size_t chunks = chunk_count(nf, 4096, threads);
    std::vector<std::vector<Span>> parts(chunks);
    std::vector<uint32_t> facet_spans(nf + 1, 0);  // spans of order[k] in its chunk: [facet_spans[k], facet_spans[k+1])
    parallel_chunks(
        nf, chunks, threads,
        [&](size_t chunk, size_t begin, size_t end) {
            std::vector<Span> spans;
            std::vector<Span>& part = parts[chunk];
            for (size_t k = begin; k < end; ++k) {
                const uint32_t f = order[k];
                facet_required_spans(g, m, corners, f, facet_xform[f], spans);
                out.facet_required[f] = span_texels(spans);
                facet_spans[k] = uint32_t(part.size());
                part.insert(part.end(), spans.begin(), spans.end());
            }
        },
        [&](size_t, size_t) { progress("pack", 0.0); });  // lets a long setup be cancelled
    // Per chart: the union of its facets' spans.
    const auto chunk_of = [&](size_t k) {
        // The chunk holding position k of the order (the ranges of parallel_chunks).
        size_t c = size_t((uint64_t(k) * chunks) / nf);
        while (c + 1 < chunks && nf * (c + 1) / chunks <= k) ++c;
        while (c > 0 && nf * c / chunks > k) --c;
        return c;
    };
    parallel_chunks(chart_count, chunk_count(chart_count, 64, threads), threads, [&](size_t, size_t begin, size_t end) {
        for (size_t c = begin; c < end; ++c) {
            SpanFootprint& fp = out.chart[c];
            for (uint32_t k = start[c]; k < start[c + 1]; ++k) {
                const size_t chunk = chunk_of(k);
                const std::vector<Span>& part = parts[chunk];
                const size_t chunk_end = nf * (chunk + 1) / chunks;
                const uint32_t b = facet_spans[k], e = k + 1 < chunk_end ? facet_spans[k + 1] : uint32_t(part.size());
                fp.insert(fp.end(), part.begin() + b, part.begin() + e);
            }
            merge_spans(fp);
        }
    });
    return out;
}

}  // namespace iseam
