// Texel rasterisation of exact convex sets (DESIGN §3, §4.3). The texels of
// one row whose influence squares meet a convex set form an interval (the
// Minkowski sum of a convex set and a square is convex), so each row is found
// by a floating-point guess that is a superset of the interval, tightened at
// both ends with the exact predicate: the result is exact, at a cost of a few
// predicate calls per row instead of one per texel.
#pragma once

#include "build/texel_space.hpp"

#include "memory.hpp"

namespace iseam {

// Texels (a..b, j), both ends included, of one row.
struct Span {
    i64 j = 0, a = 0, b = 0;
};
inline bool operator==(const Span& x, const Span& y) { return x.j == y.j && x.a == y.a && x.b == y.b; }

// Appends, row by row upwards, the texels whose influence square meets the
// closed triangle (a, b, c) (either orientation, degenerate ones included).
void triangle_spans(const FilterGeometry& g, P2 a, P2 b, P2 c, vector<Span>& out);
// The same for the closed segment [a, b].
void segment_spans(const FilterGeometry& g, P2 a, P2 b, vector<Span>& out);
// The same for a closed convex polygon of n corners (is_convex_quad_or_triangle).
void convex_polygon_spans(const FilterGeometry& g, const P2* corners, int n, vector<Span>& out);
// Are the n corners a triangle or quadrilateral turning one way at every corner?
bool is_convex_quad_or_triangle(const P2* corners, int n);
// Sorts spans by (row, first column) and merges the overlapping or adjacent
// ones of each row: the result lists every texel once, in (j, i) order.
void merge_spans(vector<Span>& spans);
// Texels of a merged span list.
inline uint64_t span_texels(const vector<Span>& spans) {
    uint64_t n = 0;
    for (const Span& s : spans) n += uint64_t(s.b - s.a + 1);
    return n;
}

}  // namespace iseam
