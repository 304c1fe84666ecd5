// Stage 7 (DESIGN §4.7): chart footprints placed in the atlas by integer
// translations and quarter turns (both keep the texel grid, hence the seams),
// without overlap.
#pragma once

#include "build/progress.hpp"
#include "build/spans.hpp"
#include "memory.hpp"

#include <cstdint>
#include <utility>

namespace iseam {

// From this many charts the packer places two halves of them side by side,
// in parallel (pack.cpp, pack_charts: split packing); not with a fixed size.
constexpr size_t kPackSplitCharts = 8192;

struct PackOptions {
    uint32_t max_size = 16384;   // largest atlas side, texels; ISEAM_STATUS_LIMIT_EXCEEDED beyond
    bool power_of_two = false;   // round each side up to a power of two
    uint32_t fixed_width = 0;    // fixed_width and fixed_height both nonzero: exactly this size
    uint32_t fixed_height = 0;   // (ISEAM_STATUS_LIMIT_EXCEEDED if the charts do not fit); wins over
                                 // square and power_of_two
    bool square = false;         // width == height
    bool rotate = true;          // allow quarter turns of charts
    uint32_t padding = 0;        // free texels kept between two footprints (0: they may touch; they
                                 // already carry their border texels); none at the atlas edges
    unsigned threads = 1;        // threads for preparing and placing the charts (the result does not depend on it)
    size_t split_from = kPackSplitCharts;  // split packing from this many charts (0: never; benchmarks and tests)
};

// Atlas texel index of chart texel (i, j) = R^r (i, j) + (dx, dy), where
// R (i, j) = (-j, i) is a quarter turn counter-clockwise.
struct ChartPlacement {
    int r = 0;  // 0..3
    int64_t dx = 0, dy = 0;
};

struct FootprintPacking {
    uint32_t width = 0, height = 0;
    vector<ChartPlacement> placed;  // per chart
};

// Chart texel (i, j) -> atlas texel index under placement p.
inline std::pair<int64_t, int64_t> place_texel(const ChartPlacement& p, int64_t i, int64_t j) {
    switch (p.r & 3) {
        case 1: return {-j + p.dx, i + p.dy};
        case 2: return {-i + p.dx, -j + p.dy};
        case 3: return {j + p.dx, -i + p.dy};
        default: return {i + p.dx, j + p.dy};
    }
}

// A chart's footprint: its required texels as merged spans (merge_spans) in
// the chart's own frame, any origin.
using SpanFootprint = vector<Span>;
// The same as a list of (i, j) texel indices (duplicates allowed).
using Footprint = vector<std::pair<int32_t, int32_t>>;
SpanFootprint spans_of(const Footprint& texels);

// The footprints of charts made of facets (DESIGN §4.7): the union of the
// required texels of each chart's facets, every facet rasterised from its
// exact polygon as it sits in the chart (facet_xform) or, for convex facets,
// from the hull of its border texels (texels), on `threads` threads.
// facet_required[f] counts facet f's own required texels.
struct ChartFootprints {
    vector<SpanFootprint> chart;     // per chart
    vector<uint64_t> facet_required; // #F
};
struct BorderTexels;
ChartFootprints chart_footprints(const FilterGeometry& g, const Mesh& mesh, const vector<P2>& corners,
                                 const BorderTexels& texels, const vector<uint32_t>& facet_chart,
                                 const vector<Xform>& facet_xform, size_t chart_count, unsigned threads,
                                 const Progress& progress);

// Raster packing of chart footprints (in the spirit of xatlas's bitmap packer).
// footprints[c]: the required texels of chart c (an empty footprint is placed
// at the identity and occupies nothing).
//
// Charts go in one by one, most texels first (ties: longer bounding-box side,
// then chart index), into a strip of a trial width. For each chart and each
// allowed quarter turn (r = 0..3; a turn giving the same texel set as a smaller
// r is skipped) the lowest row, then leftmost column, where the exact texel set
// meets no placed texel (and keeps `padding` free texels to them) is found on a
// bitmap of the atlas; of these the chart takes the one with the smallest
// resulting atlas height, then lowest row, leftmost column, smallest r. Trial
// widths start at the side of a square of the expected area and are refined by
// the measured utilisation; up to 1000 charts try more widths, up to 200 also a
// second order (largest bounding box first). The smallest final atlas is kept
// (ties: squarer, then narrower, then the earlier trial). One heuristic step:
// an atlas block of 16 rows that 16 charts in a row passed over is skipped by
// charts of more than 3/4 of the texels of the last of them (see pack.cpp).
// From options.split_from charts (no fixed size) each trial is split: the charts
// are dealt, in order, to two lists of about equal padded area, each list is
// packed into half the width (the two on two threads), and the halves are set
// side by side, `padding` apart; when that does not fit max_size, the widest
// strip is tried in one piece.
//
// Every footprint texel lands in [0, width) x [0, height); no two footprints
// share a texel. Deterministic. Calls progress("pack", fraction) now and then.
// Throws ISEAM_STATUS_LIMIT_EXCEEDED when a side would exceed max_size or the
// charts do not fit the fixed size (the message gives the area needed and the
// area available), ISEAM_STATUS_INVALID_ARGUMENT for inconsistent options,
// ISEAM_STATUS_CANCELLED when the progress callback asks.
FootprintPacking pack_footprints(const vector<SpanFootprint>& footprints, const PackOptions& options,
                                 const Progress& progress);
FootprintPacking pack_footprints(const vector<Footprint>& footprints, const PackOptions& options,
                                 const Progress& progress);

}  // namespace iseam
