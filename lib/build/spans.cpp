// Texel rasterisation of exact convex sets (DESIGN §3, §4.3).
#include "build/spans.hpp"

#include <algorithm>
#include <cmath>

namespace iseam {

namespace {

// v[0..n) are the corners of a convex set (n = 2: a segment, 3: a triangle);
// meets(ij) is the exact test of texel ij against it.
template <class Meets>
void convex_spans(const FilterGeometry& g, const P2* v, int n, Meets meets, vector<Span>& out) {
    i64 lo_y = v[0].y, hi_y = v[0].y;
    for (int k = 1; k < n; ++k) lo_y = std::min(lo_y, v[k].y), hi_y = std::max(hi_y, v[k].y);
    const i64 one = kTexelOne, h = g.half_width, o = g.centred ? one / 2 : 0;
    const i64 j0 = floor_div(lo_y - h - o, one) - 1, j1 = floor_div(hi_y + h - o, one) + 1;
    // The guess clips the set to the row's band widened by 1/64 texel, far
    // more than the rounding of doubles at any coordinate below 2^58.
    const double margin = double(one) / 64, hd = double(h), od = double(o), oned = double(one);
    const int edges = n == 2 ? 1 : n;
    for (i64 j = j0; j <= j1; ++j) {
        const double yc = double(j * one + o), ylo = yc - hd - margin, yhi = yc + hd + margin;
        double xmin = INFINITY, xmax = -INFINITY;
        for (int k = 0; k < n; ++k) {
            const double px = double(v[k].x), py = double(v[k].y);
            if (py >= ylo && py <= yhi) xmin = std::min(xmin, px), xmax = std::max(xmax, px);
        }
        for (int k = 0; k < edges; ++k) {
            const P2 p = v[k], q = v[(k + 1) % n];
            if (p.y == q.y) continue;
            const double px = double(p.x), py = double(p.y), qx = double(q.x), qy = double(q.y);
            for (double y : {ylo, yhi})
                if ((y - py) * (y - qy) <= 0) {
                    const double x = px + (y - py) * (qx - px) / (qy - py);
                    xmin = std::min(xmin, x), xmax = std::max(xmax, x);
                }
        }
        if (!(xmin <= xmax)) continue;
        i64 a = i64(std::floor((xmin - hd - od) / oned)) - 1, b = i64(std::ceil((xmax + hd - od) / oned)) + 1;
        while (a <= b && !meets(P2{a, j})) ++a;
        if (a > b) continue;
        while (!meets(P2{b, j})) --b;
        out.push_back({j, a, b});
    }
}

}  // namespace

void triangle_spans(const FilterGeometry& g, P2 a, P2 b, P2 c, vector<Span>& out) {
    const P2 v[3] = {a, b, c};
    convex_spans(g, v, 3, [&](P2 ij) {
        return square_meets_triangle(texel_centre(g, ij.x, ij.y), g.half_width, g.closed, a, b, c);
    }, out);
}

void segment_spans(const FilterGeometry& g, P2 a, P2 b, vector<Span>& out) {
    const P2 v[2] = {a, b};
    convex_spans(g, v, 2, [&](P2 ij) {
        return square_meets_segment(texel_centre(g, ij.x, ij.y), g.half_width, g.closed, a, b);
    }, out);
}

void convex_polygon_spans(const FilterGeometry& g, const P2* v, int n, vector<Span>& out) {
    convex_spans(g, v, n, [&](P2 ij) {
        const P2 c = texel_centre(g, ij.x, ij.y);
        for (int k = 1; k + 1 < n; ++k)
            if (square_meets_triangle(c, g.half_width, g.closed, v[0], v[k], v[k + 1])) return true;
        return false;
    }, out);
}

bool is_convex_quad_or_triangle(const P2* v, int n) {
    // Turning one way at every corner: convex for 3 or 4 corners (the
    // exterior angles, each below a half turn, cannot add up to two turns).
    if (n < 3 || n > 4) return false;
    int sign = 0;
    for (int k = 0; k < n; ++k) {
        const i128 o = orient(v[k], v[(k + 1) % n], v[(k + 2) % n]);
        if (o == 0) return false;
        const int s = o > 0 ? 1 : -1;
        if (sign && s != sign) return false;
        sign = s;
    }
    return true;
}

void merge_spans(vector<Span>& s) {
    std::sort(s.begin(), s.end(), [](const Span& x, const Span& y) { return x.j < y.j || (x.j == y.j && x.a < y.a); });
    size_t n = 0;
    for (size_t k = 0; k < s.size(); ++k) {
        if (n > 0 && s[n - 1].j == s[k].j && s[k].a <= s[n - 1].b + 1) s[n - 1].b = std::max(s[n - 1].b, s[k].b);
        else s[n++] = s[k];
    }
    s.resize(n);
}

}  // namespace iseam
