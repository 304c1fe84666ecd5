// Stage 2 (DESIGN §3, §4.2): transitions, singularities, welding.
#include "build/transitions.hpp"

#include "error.hpp"

#include <cmath>

namespace iseam {

namespace {

struct D2 {
    double x, y;
};
D2 rotate_d(D2 p, int r) {
    switch (r & 3) {
        case 0: return p;
        case 1: return {-p.y, p.x};
        case 2: return {-p.x, -p.y};
        default: return {p.y, -p.x};
    }
}
double dist(D2 a, D2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

// Size of a rotation as a singularity: 0, 1 (a quarter turn either way) or 2.
int turn_size(int s) {
    s &= 3;
    return s == 3 ? 1 : s;
}

P2 fixed_point_of(const Transition& h) {
    // Solves x = R^s x + T exactly; T is a multiple of 2^20, so halves are integers.
    const i64 T1 = h.tx * kFixedOne, T2 = h.ty * kFixedOne;
    switch (h.r) {
        case 1: return {(T1 - T2) / 2, (T1 + T2) / 2};
        case 2: return {T1 / 2, T2 / 2};
        default: return {(T1 + T2) / 2, (T2 - T1) / 2};
    }
}

}  // namespace

Gpp compute_gpp(const Mesh& m, const Connectivity& k, double tol) {
    const size_t nc = m.corner_count();
    Gpp g;
    g.transition.assign(nc, Transition{});
    g.fixed_uv.assign(nc, P2{});
    auto uv = [&](uint32_t c) { return D2{m.uvs[2 * c], m.uvs[2 * c + 1]}; };
    auto edge_name = [&](uint32_t c) {
        uint32_t o = uint32_t(k.opposite[c]);
        return format("edge (%u, %u) between facets %u and %u", std::min(m.corners[c], m.corners[k.next[c]]),
                      std::max(m.corners[c], m.corners[k.next[c]]),
                      k.corner_facet[c], k.corner_facet[o]);
    };

    for (uint32_t c = 0; c < nc; ++c)
        ISEAM_CHECK(std::fabs(m.uvs[2 * c]) < 1e9 && std::fabs(m.uvs[2 * c + 1]) < 1e9, ISEAM_STATUS_LIMIT_EXCEEDED,
                    "facet %u corner at vertex %u: UV (%g, %g) beyond the supported range of 1e9 grid units",
                    k.corner_facet[c], m.corners[c], m.uvs[2 * c], m.uvs[2 * c + 1]);

    // 1. Rotation of every non-degenerate interior edge from its direction.
    vector<uint32_t> degenerate;
    for (uint32_t c = 0; c < nc; ++c) {
        const int32_t o = k.opposite[c];
        if (o < 0 || uint32_t(o) < c) continue;
        D2 ap = uv(c), bp = uv(k.next[c]), aq = uv(k.next[uint32_t(o)]), bq = uv(uint32_t(o));
        D2 dp{bp.x - ap.x, bp.y - ap.y}, dq{bq.x - aq.x, bq.y - aq.y};
        if (std::hypot(dp.x, dp.y) <= tol && std::hypot(dq.x, dq.y) <= tol) {
            degenerate.push_back(c);
            continue;
        }
        int best = 0;
        double best_d = INFINITY;
        for (int r = 0; r < 4; ++r) {
            double d = dist(rotate_d(dp, r), dq);
            if (d < best_d) best_d = d, best = r;
        }
        g.transition[c].r = best;
        g.transition[uint32_t(o)].r = (4 - best) & 3;
    }
    g.stats.degenerate_edges = degenerate.size();

    // 2. Zero-length edges: their rotation is only defined by the neighbouring
    //    facets; choose it so the endpoints' singularity indices stay smallest
    //    (ties: smallest r). Any choice keeps seams exact, since a quarter turn
    //    about the shared point maps the filter kernels onto themselves.
    //    Holonomy rotation of each interior vertex (sum of r walking its fan
    //    through outgoing half-edges), -1 for boundary vertices.
    auto fan_rotation = [&](uint32_t start) -> int {
        int s = 0;
        uint32_t cur = start;
        for (size_t steps = 0; steps <= nc; ++steps) {
            int32_t o = k.opposite[cur];
            if (o < 0) return -1;
            s += g.transition[cur].r;
            cur = k.next[uint32_t(o)];
            if (cur == start) return s & 3;
        }
        return -1;
    };
    for (uint32_t c : degenerate) {
        const uint32_t o = uint32_t(k.opposite[c]);
        const int sa = fan_rotation(c), sb = fan_rotation(o);  // o leaves vertex b
        int best = 0, best_cost = 1 << 30;
        for (int r = 0; r < 4; ++r) {
            int cost = (sa < 0 ? 0 : turn_size(sa + r)) + (sb < 0 ? 0 : turn_size(sb - r + 4));
            if (cost < best_cost) best_cost = cost, best = r;
        }
        g.transition[c].r = best;
        g.transition[o].r = (4 - best) & 3;
    }

    // 3. Integer shifts and residuals; opposite half-edges get the inverse.
    for (uint32_t c = 0; c < nc; ++c) {
        const int32_t o = k.opposite[c];
        if (o < 0 || uint32_t(o) < c) continue;
        Transition& t = g.transition[c];
        D2 ap = uv(c), bp = uv(k.next[c]), aq = uv(k.next[uint32_t(o)]), bq = uv(uint32_t(o));
        D2 ra = rotate_d(ap, t.r), rb = rotate_d(bp, t.r);
        t.tx = std::llround(aq.x - ra.x);
        t.ty = std::llround(aq.y - ra.y);
        double res = std::max(dist({ra.x + double(t.tx), ra.y + double(t.ty)}, aq),
                              dist({rb.x + double(t.tx), rb.y + double(t.ty)}, bq));
        ISEAM_CHECK(res <= tol, ISEAM_STATUS_NOT_GRID_PRESERVING,
                    "UVs are not grid-preserving at %s: the closest quarter turn (%d) and integer shift (%lld, %lld) "
                    "leave a residual of %.3g grid units (tolerance %.3g); UVs (%g, %g)-(%g, %g) against (%g, %g)-(%g, %g)",
                    edge_name(c).c_str(), t.r, (long long)t.tx, (long long)t.ty, res, tol, ap.x, ap.y, bp.x, bp.y,
                    aq.x, aq.y, bq.x, bq.y);
        g.stats.max_residual = std::max(g.stats.max_residual, res);
        g.transition[uint32_t(o)] = inverse(t);
    }

    // 4. Weld: quantise one corner per vertex fan and carry it around the fan
    //    through the transitions, so every edge maps exactly. A closed fan must
    //    come back to its start: at a singular vertex that pins the vertex to
    //    the fixed point of the holonomy, which is snapped exactly.
    auto quantise = [&](uint32_t c) {
        return P2{i64(std::llround(m.uvs[2 * c] * double(kFixedOne))),
                  i64(std::llround(m.uvs[2 * c + 1] * double(kFixedOne)))};
    };
    vector<uint8_t> done(nc, 0);
    for (uint32_t c0 = 0; c0 < nc; ++c0) {
        if (done[c0]) continue;
        const uint32_t v = m.corners[c0];
        // Fan start: walk backwards to a boundary; on a closed fan take the smallest corner.
        uint32_t start = c0, smallest = c0;
        bool closed = false;
        for (;;) {
            int32_t o = k.opposite[k.prev[start]];
            if (o < 0) break;
            if (uint32_t(o) == c0) {
                closed = true;
                break;
            }
            start = uint32_t(o);
            smallest = std::min(smallest, start);
        }
        if (closed) start = smallest;
        auto walk = [&](P2 x0, Transition& holonomy) {
            holonomy = Transition{};
            uint32_t cur = start;
            g.fixed_uv[cur] = x0;
            for (;;) {
                done[cur] = 1;
                int32_t o = k.opposite[cur];
                if (o < 0) return;
                holonomy = compose(g.transition[cur], holonomy);
                uint32_t nxt = k.next[uint32_t(o)];
                if (nxt == start) return;
                g.fixed_uv[nxt] = apply_fixed(g.transition[cur], g.fixed_uv[cur]);
                cur = nxt;
            }
        };
        Transition h;
        walk(quantise(start), h);
        if (!closed) continue;
        if (h.r == 0) {
            ISEAM_CHECK(h.tx == 0 && h.ty == 0, ISEAM_STATUS_NOT_GRID_PRESERVING,
                        "UVs are not grid-preserving around vertex %u: the transitions of its %s compose to a shift of "
                        "(%lld, %lld) grid units instead of the identity",
                        v, "facets", (long long)h.tx, (long long)h.ty);
            continue;
        }
        ++g.stats.singular_vertices;
        if (h.r == 3) ++g.stats.plus_quarter;
        else if (h.r == 1) ++g.stats.minus_quarter;
        else ++g.stats.half;
        P2 fp = fixed_point_of(h);
        if (fp != g.fixed_uv[start]) walk(fp, h);
    }

    for (size_t f = 0; f < m.facet_count(); ++f) {
        i128 twice = 0;
        const uint32_t b = m.facet_offsets[f], e = m.facet_offsets[f + 1];
        for (uint32_t c = b + 1; c + 1 < e; ++c) twice += orient(g.fixed_uv[b], g.fixed_uv[c], g.fixed_uv[c + 1]);
        if (twice < 0) ++g.stats.flipped_facets;
        if (twice == 0) ++g.stats.degenerate_facets;
    }

    // 5. Welded corners stay within tolerance of the input.
    for (uint32_t c = 0; c < nc; ++c) {
        D2 w{double(g.fixed_uv[c].x) / double(kFixedOne), double(g.fixed_uv[c].y) / double(kFixedOne)};
        double res = dist(w, uv(c));
        ISEAM_CHECK(res <= tol, ISEAM_STATUS_NOT_GRID_PRESERVING,
                    "UVs are not grid-preserving at vertex %u of facet %u: welding the transitions around it moves "
                    "its UV (%g, %g) by %.3g grid units (tolerance %.3g)",
                    m.corners[c], k.corner_facet[c], m.uvs[2 * c], m.uvs[2 * c + 1], res, tol);
        g.stats.max_residual = std::max(g.stats.max_residual, res);
    }
    return g;
}

}  // namespace iseam
