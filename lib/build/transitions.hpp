// Stage 2 (DESIGN §3, §4.2): transitions across interior edges, singular
// vertices, and welding of the corner coordinates to exact fixed point.
#pragma once

#include "build/geometry.hpp"
#include "build/input.hpp"

namespace iseam {

// Maps one facet's GPP frame onto its neighbour's; shift in whole grid units.
using Transition = GridMap;

struct GppStats {
    size_t singular_vertices = 0;
    size_t plus_quarter = 0, minus_quarter = 0, half = 0;  // singular vertices by index
    double max_residual = 0;                              // grid units, over edges and welded corners
    size_t degenerate_edges = 0;                          // interior edges of zero UV length
    // Facets of negative / zero UV area. Flipped facets fold over their
    // neighbours, so a texel there stands for two surface points: the only
    // source of constrained inner texels for bilinear with even scale.
    size_t flipped_facets = 0, degenerate_facets = 0;
};

struct Gpp {
    // Per half-edge (corner) c with opposite o: maps facet(c)'s frame onto
    // facet(o)'s. Identity on boundary half-edges.
    vector<Transition> transition;
    // Welded corner coordinates, 2 per corner, units of 2^-20 grid units:
    // transition[c] maps the corners of c's edge exactly onto those of o.
    vector<P2> fixed_uv;
    GppStats stats;
};

// Rounds each transition to a quarter turn and integer shift, checks the
// residual against tolerance (grid units; the message names the edge, its facets
// and the residual), picks the rotation of zero-length edges so that the
// singularity indices of its endpoints stay smallest, and welds.
Gpp compute_gpp(const Mesh& mesh, const Connectivity& conn, double tolerance);

inline P2 apply_fixed(const Transition& t, P2 x) {
    P2 r = rotate(x, t.r);
    return {r.x + t.tx * kFixedOne, r.y + t.ty * kFixedOne};
}

}  // namespace iseam
