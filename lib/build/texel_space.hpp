// Texel space (DESIGN §2): where texels sit and how far they reach per filter,
// and the grid-keeping maps between texel-space frames. Exact fixed point,
// units of 2^-21 texel.
#pragma once

#include "build/transitions.hpp"

#include "memory.hpp"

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

// The GPP at base scale k in texel space, computed once for every later stage.
struct TexelFrame {
    vector<P2> corners;       // per corner: fixed GPP coordinates times 2k (units 2^-21 texel)
    vector<Xform> transition; // per corner (half-edge): the GPP transition as a texel-space map
};

// Facet corners stay within this many texels of the origin of their frame.
constexpr i64 kTexelLimit = i64(1) << 30;

// Throws ISEAM_STATUS_LIMIT_EXCEEDED when a corner lies beyond kTexelLimit.
TexelFrame texel_frame(const Mesh& mesh, const Gpp& gpp, uint32_t scale);

// Seamless MIP levels (DESIGN §4.9). The build packs at the coarsest one.
// Level l - 1 has twice the texels of level l per grid unit, and the hardware
// puts texel centres at (i + ½) / W at every level, so one surface point sits
// at x_{l-1} = 2 x_l + ½ for the integer-texel filters and at 2 x_l for the
// centred ones. n levels finer, every frame is x -> 2^n x + h_n (h_n = (2^n -
// 1) / 2 texel in each coordinate, or 0), and a map between frames x -> R x +
// t becomes R x + 2^n t + h_n - R h_n: still a whole-texel shift, so
// transitions, chart transforms and placements stay grid-preserving, and a
// finer level is a uniform build of the same charts at the same places.
Xform refine_xform(const FilterGeometry& g, const Xform& x, unsigned n);
// The frame n levels finer; LIMIT_EXCEEDED when a corner leaves kTexelLimit.
TexelFrame refine_frame(const FilterGeometry& g, const TexelFrame& coarse, unsigned n);

}  // namespace iseam
