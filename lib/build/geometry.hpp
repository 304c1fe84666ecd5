// Exact integer geometry (DESIGN §3). Points are fixed-point integers; every
// predicate works on them with 64-bit coordinates and 128-bit products
// (lib/build/int128.hpp, portable C++), so an edge gives the same answer seen from
// either of its facets. Callers keep |coordinates| below 2^58 (checked where
// coordinates are made).
#pragma once

#include "build/int128.hpp"

#include <algorithm>
#include <cstdint>

namespace iseam {

using i64 = int64_t;
using i128 = Int128;

constexpr int kFixedBits = 20;             // GPP coordinates: units of 2^-20 grid units
constexpr i64 kFixedOne = i64(1) << kFixedBits;
constexpr int kTexelBits = 21;             // texel space: units of 2^-21 texel (half texels are integers)
constexpr i64 kTexelOne = i64(1) << kTexelBits;
constexpr i64 kCoordinateLimit = i64(1) << 58;

struct P2 {
    i64 x = 0, y = 0;
};
inline bool operator==(P2 a, P2 b) { return a.x == b.x && a.y == b.y; }
inline bool operator!=(P2 a, P2 b) { return !(a == b); }
inline P2 operator+(P2 a, P2 b) { return {a.x + b.x, a.y + b.y}; }
inline P2 operator-(P2 a, P2 b) { return {a.x - b.x, a.y - b.y}; }

// Quarter turn r (counter-clockwise, r in 0..3) about the origin.
inline P2 rotate(P2 p, int r) {
    switch (r & 3) {
        case 0: return p;
        case 1: return {-p.y, p.x};
        case 2: return {-p.x, -p.y};
        default: return {p.y, -p.x};
    }
}

// (b - a) x (c - a): > 0 when a, b, c turn counter-clockwise.
inline i128 orient(P2 a, P2 b, P2 c) {
    const i64 ux = b.x - a.x, uy = b.y - a.y, vx = c.x - a.x, vy = c.y - a.y;
    // Most texel-space triangles span fewer than 2^31 units (1024 texels):
    // then both products and their difference fit 64 bits.
    if (Int128::small(ux) && Int128::small(uy) && Int128::small(vx) && Int128::small(vy)) return ux * vy - uy * vx;
    return Int128::mul(ux, vy) - Int128::mul(uy, vx);
}

inline i64 abs64(i64 v) { return v < 0 ? -v : v; }

// Rounds a / b towards minus infinity (b > 0).
inline i64 floor_div(i64 a, i64 b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

// Does the square of half-width h around c (open, or closed when `closed`)
// meet the closed segment [a, b]? Separating axes: x, y and the segment's normal.
inline bool square_meets_segment(P2 c, i64 h, bool closed, P2 a, P2 b) {
    const i64 lox = std::min(a.x, b.x), hix = std::max(a.x, b.x);
    const i64 loy = std::min(a.y, b.y), hiy = std::max(a.y, b.y);
    if (closed) {
        if (hix < c.x - h || lox > c.x + h || hiy < c.y - h || loy > c.y + h) return false;
    } else {
        if (hix <= c.x - h || lox >= c.x + h || hiy <= c.y - h || loy >= c.y + h) return false;
    }
    if (a == b) return true;
    i128 f = orient(a, b, c);
    if (f < 0) f = -f;
    const i128 reach = Int128::mul(h, abs64(b.x - a.x) + abs64(b.y - a.y));
    return closed ? f <= reach : f < reach;
}

// Does the square of half-width h around c (open, or closed) meet the closed
// triangle (a, b, d), of either orientation, degenerate ones included?
inline bool square_meets_triangle(P2 c, i64 h, bool closed, P2 a, P2 b, P2 d) {
    i128 o = orient(a, b, d);
    if (o == 0) {
        // Collinear: the triangle is its longest edge.
        auto len = [](P2 p, P2 q) { return abs64(p.x - q.x) + abs64(p.y - q.y); };
        i64 lab = len(a, b), lbd = len(b, d), lda = len(d, a);
        if (lab >= lbd && lab >= lda) return square_meets_segment(c, h, closed, a, b);
        if (lbd >= lda) return square_meets_segment(c, h, closed, b, d);
        return square_meets_segment(c, h, closed, d, a);
    }
    if (o < 0) std::swap(b, d);
    const i64 lox = std::min({a.x, b.x, d.x}), hix = std::max({a.x, b.x, d.x});
    const i64 loy = std::min({a.y, b.y, d.y}), hiy = std::max({a.y, b.y, d.y});
    if (closed) {
        if (hix < c.x - h || lox > c.x + h || hiy < c.y - h || loy > c.y + h) return false;
    } else {
        if (hix <= c.x - h || lox >= c.x + h || hiy <= c.y - h || loy >= c.y + h) return false;
    }
    const P2 v[3] = {a, b, d};
    for (int k = 0; k < 3; ++k) {
        P2 p0 = v[k], p1 = v[(k + 1) % 3];
        // Largest value of orient(p0, p1, .) over the square; the triangle is where it is >= 0.
        i128 sup = orient(p0, p1, c) + Int128::mul(h, abs64(p1.x - p0.x) + abs64(p1.y - p0.y));
        if (closed ? sup < 0 : sup <= 0) return false;
    }
    return true;
}

// x -> R^r x + (tx, ty): a quarter turn, then an integer shift — the maps that
// keep a grid (DESIGN §2). Exact to compose and invert. Its unit is the
// caller's: grid units for GPP transitions, whole texels in texel space.
struct GridMap {
    int r = 0;
    i64 tx = 0, ty = 0;
};
GridMap compose(const GridMap& outer, const GridMap& inner);
GridMap inverse(const GridMap& m);

// Is p on the closed segment [a, b]?
inline bool point_on_segment(P2 p, P2 a, P2 b) {
    if (orient(a, b, p) != 0) return false;
    return p.x >= std::min(a.x, b.x) && p.x <= std::max(a.x, b.x) && p.y >= std::min(a.y, b.y) &&
           p.y <= std::max(a.y, b.y);
}

// Is p in the closed triangle (a, b, d), either orientation, degenerate included?
inline bool point_in_triangle(P2 p, P2 a, P2 b, P2 d) {
    i128 o = orient(a, b, d);
    if (o == 0) return point_on_segment(p, a, b) || point_on_segment(p, b, d) || point_on_segment(p, d, a);
    if (o < 0) std::swap(b, d);
    return orient(a, b, p) >= 0 && orient(b, d, p) >= 0 && orient(d, a, p) >= 0;
}

// Do the open interiors of triangles t and u (either orientation) intersect?
// A degenerate triangle has no interior but is tested as a segment against the
// other's interior, so a collapsed facet lying inside another counts as an
// overlap (the map would not be one-to-one there).
bool triangle_interiors_overlap(const P2 t[3], const P2 u[3]);

}  // namespace iseam
