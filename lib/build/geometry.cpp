#include "build/geometry.hpp"

namespace iseam {

namespace {

// Does the closed segment [a, b] meet the open interior of the
// counter-clockwise triangle v? Axes: the triangle's edge normals and the
// segment's normal.
bool segment_meets_open_triangle(P2 a, P2 b, const P2 v[3]) {
    for (int k = 0; k < 3; ++k) {
        P2 p0 = v[k], p1 = v[(k + 1) % 3];
        if (orient(p0, p1, a) <= 0 && orient(p0, p1, b) <= 0) return false;
    }
    if (a == b) return true;
    bool all_ge = true, all_le = true;
    for (int k = 0; k < 3; ++k) {
        i128 s = orient(a, b, v[k]);
        all_ge = all_ge && s >= 0;
        all_le = all_le && s <= 0;
    }
    return !(all_ge || all_le);
}

void longest_edge(const P2 t[3], P2& a, P2& b) {
    auto len = [](P2 p, P2 q) { return abs64(p.x - q.x) + abs64(p.y - q.y); };
    i64 l0 = len(t[0], t[1]), l1 = len(t[1], t[2]), l2 = len(t[2], t[0]);
    if (l0 >= l1 && l0 >= l2) a = t[0], b = t[1];
    else if (l1 >= l2) a = t[1], b = t[2];
    else a = t[2], b = t[0];
}

// t and u counter-clockwise: is some edge of t a (weakly) separating axis?
bool separated_by_edges_of(const P2 t[3], const P2 u[3]) {
    for (int k = 0; k < 3; ++k) {
        P2 p0 = t[k], p1 = t[(k + 1) % 3];
        if (orient(p0, p1, u[0]) <= 0 && orient(p0, p1, u[1]) <= 0 && orient(p0, p1, u[2]) <= 0) return true;
    }
    return false;
}

}  // namespace

GridMap compose(const GridMap& a, const GridMap& b) {
    P2 t = rotate({b.tx, b.ty}, a.r);
    return {(a.r + b.r) & 3, t.x + a.tx, t.y + a.ty};
}

GridMap inverse(const GridMap& m) {
    int r = (4 - m.r) & 3;
    P2 s = rotate({-m.tx, -m.ty}, r);
    return {r, s.x, s.y};
}

bool triangle_interiors_overlap(const P2 t_in[3], const P2 u_in[3]) {
    // Boxes that are disjoint or only touch: no interior point in common.
    if (std::max({t_in[0].x, t_in[1].x, t_in[2].x}) <= std::min({u_in[0].x, u_in[1].x, u_in[2].x}) ||
        std::max({u_in[0].x, u_in[1].x, u_in[2].x}) <= std::min({t_in[0].x, t_in[1].x, t_in[2].x}) ||
        std::max({t_in[0].y, t_in[1].y, t_in[2].y}) <= std::min({u_in[0].y, u_in[1].y, u_in[2].y}) ||
        std::max({u_in[0].y, u_in[1].y, u_in[2].y}) <= std::min({t_in[0].y, t_in[1].y, t_in[2].y}))
        return false;
    P2 t[3] = {t_in[0], t_in[1], t_in[2]}, u[3] = {u_in[0], u_in[1], u_in[2]};
    i128 ot = orient(t[0], t[1], t[2]), ou = orient(u[0], u[1], u[2]);
    if (ot == 0 && ou == 0) return false;
    if (ot < 0) std::swap(t[1], t[2]);
    if (ou < 0) std::swap(u[1], u[2]);
    P2 a, b;
    if (ot == 0) {
        longest_edge(t, a, b);
        return segment_meets_open_triangle(a, b, u);
    }
    if (ou == 0) {
        longest_edge(u, a, b);
        return segment_meets_open_triangle(a, b, t);
    }
    return !separated_by_edges_of(t, u) && !separated_by_edges_of(u, t);
}

}  // namespace iseam
