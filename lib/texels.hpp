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

#include "progress.hpp"
#include "spans.hpp"

namespace iseam {

// A texel index (i, j) in a facet's frame; texel_frame keeps every facet
// within 2^30 texels of the origin, so 32 bits hold it.
struct TexelIndex {
    int32_t i, j;
};

struct BorderTexels {
    // Per texel, in id order: facet, then row j, then column i.
    std::vector<TexelIndex> index;        // in the facet's own frame
    std::vector<uint8_t> inner;           // centre inside the closed facet
    // The facet edges the texel's influence area meets: bit k for the edge
    // from corner k to corner k+1 of its facet (k < 7); bit 7 for any edge
    // from corner 7 on.
    std::vector<uint8_t> edges;
    std::vector<uint32_t> first;          // #F + 1: texels of facet f are [first[f], first[f+1])
    // Per facet: 1 when its corner fan is a simple polygon whose boundary is
    // its edges (see facet_is_simple). A facet that is not keeps all its
    // required texels here (they are all "border"; their edge bits may be 0).
    std::vector<uint8_t> simple;
    size_t size() const { return index.size(); }
    P2 at(size_t t) const { return {index[t].i, index[t].j}; }
    uint32_t facet_of(size_t t) const;  // binary search in first

    // Id of texel (i, j) of facet f, or -1 when it is not stored.
    int32_t find(uint32_t f, i64 i, i64 j) const;
};

// Bit of local edge k (from corner k to corner k + 1 of a facet) in BorderTexels::edges.
inline uint8_t edge_bit(uint32_t k) { return uint8_t(1u << std::min(k, 7u)); }

// Does the influence square of texel (i, j) meet the closed facet f?
bool texel_meets_facet(const FilterGeometry& g, const Mesh& mesh, const std::vector<P2>& corners, uint32_t f, P2 ij);

// Is the fan of facet f's corners (c0 c_k c_k+1) a simple polygon bounded by
// its own edges: every fan triangle of one strict orientation, and the fan
// turning less than a full turn about c0? Then a texel whose influence square
// meets the facet but none of its edges lies in its interior (the coalescer's
// overlap test relies on it). Triangles always are, unless degenerate.
bool facet_is_simple(const Mesh& mesh, const std::vector<P2>& corners, uint32_t f);

// The required texels of facet f (influence square meets the closed facet) as
// merged spans in (j, i) order, with the facet's corners mapped by x: the
// texels of the facet as it sits in a chart frame.
void facet_required_spans(const FilterGeometry& g, const Mesh& mesh, const std::vector<P2>& corners, uint32_t f,
                          const Xform& x, std::vector<Span>& out);

// Border texels of every facet, on `threads` threads (byte-identical for any count).
BorderTexels border_texels(const Mesh& mesh, const std::vector<P2>& corners, const FilterGeometry& g,
                           unsigned threads, const Progress& progress);

}  // namespace iseam
