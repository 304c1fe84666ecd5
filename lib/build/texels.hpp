// Stage 3 (DESIGN §2, §4.3): the border texels of every facet, in exact
// texel-space fixed point (units of 2^-21 texel).
//
// Only border texels are stored, as the paper does: a required texel whose
// influence area misses the facet's boundary is its own class, never written
// by a stitch, and its square lies inside the facet, so whatever needs the
// whole required set (packing footprints, the report) rasterises the facet's
// exact polygon on demand (facet_required_spans). Memory and time follow the
// total border length (facets x k), not the texel area (facets x k^2).
#pragma once

#include "build/progress.hpp"
#include "build/spans.hpp"

namespace iseam {

// Border texels of every facet. A facet's texels are stored as runs of
// consecutive columns of one row (5-6 texels a run at typical scales), so a
// texel costs about 3 bytes instead of the 8 of an (i, j) pair; texel ids stay
// dense, in order facet, row j, column i.
struct BorderTexels {
    // A run: texels [start, next run's start) are (i, j), (i + 1, j), ...
    // texel_frame keeps every facet within 2^30 texels of the origin, so 32
    // bits hold i and j. The last run is a sentinel whose start is size().
    struct Run {
        int32_t i, j;
        uint32_t start;
    };
    vector<Run> runs;                // per facet, in (j, i) order, then the sentinel
    vector<uint32_t> run_first;      // #F + 1: runs of facet f are [run_first[f], run_first[f+1])
    vector<uint32_t> first;          // #F + 1: texels of facet f are [first[f], first[f+1])
    // Per texel: the facet edges its influence area meets: bit k for the edge
    // from corner k to corner k+1 of its facet (k < 7); bit 7 for any edge
    // from corner 7 on.
    vector<uint8_t> edges;
    // Per facet: 1 when its corner fan is a simple polygon whose boundary is
    // its edges (see facet_is_simple). A facet that is not keeps all its
    // required texels here (they are all "border"; their edge bits may be 0).
    vector<uint8_t> simple;

    size_t size() const { return edges.size(); }
    uint32_t facet_of(size_t t) const;  // binary search in first
    // facet_of(t), looked for from facet `near` on first (a few facets
    // forward, then the binary search): for texels visited about in order.
    uint32_t facet_near(size_t t, uint32_t near) const;
    P2 at(uint32_t f, uint32_t t) const;  // (i, j) of texel t of facet f
    // Id of texel (i, j) of facet f, or -1 when it is not stored.
    int32_t find(uint32_t f, i64 i, i64 j) const;
    // Calls body(t, ij) for every texel of facet f, in id order.
    template <class Body>
    void for_each(uint32_t f, Body&& body) const {
        for (uint32_t r = run_first[f]; r < run_first[f + 1]; ++r) {
            const Run& run = runs[r];
            for (uint32_t t = run.start; t < runs[r + 1].start; ++t) body(t, P2{i64(run.i) + (t - run.start), run.j});
        }
    }
};

// Bit of local edge k (from corner k to corner k + 1 of a facet) in BorderTexels::edges.
inline uint8_t edge_bit(uint32_t k) { return uint8_t(1u << std::min(k, 7u)); }

// Is the centre of texel (i, j) inside the closed facet f (the texel is "inner")?
bool centre_in_facet(const FilterGeometry& g, const Mesh& mesh, const vector<P2>& corners, uint32_t f, P2 ij);

// Does the influence square of texel (i, j) meet the closed facet f?
bool texel_meets_facet(const FilterGeometry& g, const Mesh& mesh, const vector<P2>& corners, uint32_t f, P2 ij);

// Is the fan of facet f's corners (c0 c_k c_k+1) a simple polygon bounded by
// its own edges: every fan triangle of one strict orientation, and the fan
// turning less than a full turn about c0? Then a texel whose influence square
// meets the facet but none of its edges lies in its interior (the coalescer's
// overlap test relies on it). Triangles always are, unless degenerate.
bool facet_is_simple(const Mesh& mesh, const vector<P2>& corners, uint32_t f);

// The required texels of facet f (influence square meets the closed facet) as
// merged spans in (j, i) order, with the facet's corners mapped by x: the
// texels of the facet as it sits in a chart frame.
void facet_required_spans(const FilterGeometry& g, const Mesh& mesh, const vector<P2>& corners, uint32_t f,
                          const Xform& x, vector<Span>& out);

// Border texels of every facet, on `threads` threads (byte-identical for any count).
// active (non-empty): only facets with active[f] get texels (one level of an
// adaptive build, DESIGN §4.5); the others have none.
BorderTexels border_texels(const Mesh& mesh, const vector<P2>& corners, const FilterGeometry& g,
                           unsigned threads, const Progress& progress,
                           const vector<uint8_t>& active = vector<uint8_t>());

}  // namespace iseam
