// Stage 3 (DESIGN §2, §4.3): required, border and inner texels of every facet,
// in exact texel-space fixed point (units of 2^-21 texel).
#pragma once

#include "progress.hpp"
#include "transitions.hpp"

namespace iseam {

// Where texels sit and how far they reach, per filter (DESIGN §2).
struct FilterGeometry {
    iseam_filter filter = ISEAM_FILTER_BILINEAR;
    bool centred = false;  // texels at cell centres (i+½, j+½): nearest, biquadratic
    i64 half_width = 0;    // influence half-width, units of 2^-21 texel
    // NEAREST uses the closed square: GL_NEAREST's cells are half-open, so when an
    // edge runs along a cell boundary (every edge of a quad-derived GPP does)
    // the texel beyond it is what one side's rounding reads.
    bool closed = false;
};
FilterGeometry filter_geometry(iseam_filter filter);

inline P2 texel_centre(const FilterGeometry& g, i64 i, i64 j) {
    const i64 o = g.centred ? kTexelOne / 2 : 0;
    return {i * kTexelOne + o, j * kTexelOne + o};
}

// A map between texel-space frames that keeps the texel grid: x -> R^r x + s,
// s in whole texels (DESIGN §4.6-4.7: quarter turns and integer translations).
using Xform = GridMap;
inline P2 apply(const Xform& x, P2 p) {
    P2 q = rotate(p, x.r);
    return {q.x + x.tx * kTexelOne, q.y + x.ty * kTexelOne};
}
// The same map on texel indices: for centred texels the quarter turn of
// (i+½, j+½) adds a shift of c_r.
P2 apply_index(const FilterGeometry& g, const Xform& x, P2 ij);
// A GPP transition at base scale k as a texel-space map.
inline Xform texel_xform(const Transition& t, uint32_t k) { return {t.r, t.tx * i64(k), t.ty * i64(k)}; }

struct TexelGrid {
    // Per facet: the box of its required texel indices and a dense slot array
    // over that box holding texel ids (-1 where a texel is not required).
    std::vector<i64> box;                 // 4 per facet: i0, j0, width, height
    std::vector<uint64_t> slot_offset;    // #F + 1
    std::vector<int32_t> slots;
    // Per texel (id order: facet, then row j, then column i).
    std::vector<uint32_t> facet;
    std::vector<P2> index;                // (i, j) in the facet's own frame
    std::vector<uint8_t> inner;           // centre inside the closed facet
    size_t size() const { return facet.size(); }

    int32_t find(uint32_t f, i64 i, i64 j) const {
        const i64* b = &box[4 * size_t(f)];
        i -= b[0];
        j -= b[1];
        if (i < 0 || j < 0 || i >= b[2] || j >= b[3]) return -1;
        return slots[slot_offset[f] + uint64_t(j * b[2] + i)];
    }
    std::vector<uint32_t> first;          // #F + 1: texels of facet f are [first[f], first[f+1])
};

// Facet corners in texel space: fixed GPP coordinates times 2k (units 2^-21 texel).
// Throws ISEAM_STATUS_LIMIT_EXCEEDED when they would overflow the exact range.
std::vector<P2> texel_space_corners(const Mesh& mesh, const Gpp& gpp, uint32_t scale);

// Does the influence square of texel (i, j) meet the closed facet f?
bool texel_meets_facet(const FilterGeometry& g, const Mesh& mesh, const std::vector<P2>& corners, uint32_t f, P2 ij);

TexelGrid required_texels(const Mesh& mesh, const std::vector<P2>& corners, const FilterGeometry& g,
                          const Progress& progress);

}  // namespace iseam
