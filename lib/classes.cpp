// Stages 3-4 (DESIGN §4.3-4.4): classes and value positions.
#include "classes.hpp"

#include "error.hpp"
#include "parallel.hpp"

#include <cmath>

namespace iseam {

DisjointSets::DisjointSets(size_t n) : parent_(n) {
    for (size_t x = 0; x < n; ++x) parent_[x].store(uint32_t(x), std::memory_order_relaxed);
}

// Lock-free union-find (linking by index, finding with path halving): every
// link points a root at a smaller index, so no cycle can form, and a link is
// a compare-and-swap on a root, so a root that another thread just linked is
// found again. The sets, not the trees, are the result.
uint32_t DisjointSets::find(uint32_t x) {
    for (;;) {
        uint32_t p = parent_[x].load(std::memory_order_acquire);
        if (p == x) return x;
        const uint32_t gp = parent_[p].load(std::memory_order_acquire);
        if (gp != p) parent_[x].compare_exchange_weak(p, gp, std::memory_order_acq_rel);
        x = gp;
    }
}

void DisjointSets::unite(uint32_t a, uint32_t b) {
    for (;;) {
        a = find(a), b = find(b);
        if (a == b) return;
        if (a > b) std::swap(a, b);
        uint32_t root = b;
        if (parent_[b].compare_exchange_strong(root, a, std::memory_order_acq_rel)) return;
    }
}

namespace {

// The offset from the closest point of segment [a, b] to (px, py).
void segment_offset(double px, double py, P2 a, P2 b, double& ex, double& ey) {
    const double ax = double(a.x), ay = double(a.y), dx = double(b.x) - ax, dy = double(b.y) - ay;
    const double len2 = dx * dx + dy * dy;
    double s = len2 > 0 ? ((px - ax) * dx + (py - ay) * dy) / len2 : 0;
    s = std::min(1.0, std::max(0.0, s));
    ex = px - (ax + s * dx), ey = py - (ay + s * dy);
}

// Distance from (px, py) to the boundary of facet corners [b, e): the least
// hypot() over the edges. hypot is taken only for edges whose squared
// distance is within 1e-6 of the least one; any other edge's hypot is larger
// by far more than its rounding, so the result is the same double.
double boundary_distance(double px, double py, const P2* corners, uint32_t n) {
    double ex[16], ey[16], sq[16];
    if (n > 16) {
        double d = INFINITY;
        for (uint32_t c = 0; c < n; ++c) {
            segment_offset(px, py, corners[c], corners[c + 1 < n ? c + 1 : 0], ex[0], ey[0]);
            d = std::min(d, std::hypot(ex[0], ey[0]));
        }
        return d;
    }
    double least = INFINITY;
    for (uint32_t c = 0; c < n; ++c) {
        segment_offset(px, py, corners[c], corners[c + 1 < n ? c + 1 : 0], ex[c], ey[c]);
        sq[c] = ex[c] * ex[c] + ey[c] * ey[c];
        least = std::min(least, sq[c]);
    }
    double d = INFINITY;
    for (uint32_t c = 0; c < n; ++c)
        if (sq[c] <= least * (1 + 1e-6)) d = std::min(d, std::hypot(ex[c], ey[c]));
    return d;
}

}  // namespace

Classes compute_classes(const Mesh& m, const Connectivity& k, const TexelFrame& frame, const BorderTexels& tx,
                        const FilterGeometry& g, unsigned threads, const Progress& progress) {
    const size_t n = tx.size();
    const std::vector<P2>& corners = frame.corners;
    DisjointSets classes(n), same_point(n);
    // Each interior edge's pairs are united as they are found, in parallel
    // per chunk of half-edges: the sets do not depend on the order of unions.
    const size_t nc = m.corner_count();
    parallel_chunks(
        nc, chunk_count(nc, 8192, threads), threads,
        [&](size_t, size_t begin, size_t end) {
            for (uint32_t c = uint32_t(begin); c < end; ++c) {
                const int32_t o = k.opposite[c];
                if (o < 0 || uint32_t(o) < c) continue;
                const uint32_t p = k.corner_facet[c], q = k.corner_facet[uint32_t(o)];
                const P2 a = corners[c], b = corners[k.next[c]];
                const Xform& tau = frame.transition[c];
                const uint8_t bit = edge_bit(c - m.facet_offsets[p]);
                const bool all = !tx.simple[p];
                for (uint32_t t = tx.first[p]; t < tx.first[p + 1]; ++t) {
                    if (!all && !(tx.edges[t] & bit)) continue;
                    const P2 ij = tx.at(t);
                    const P2 centre = texel_centre(g, ij.x, ij.y);
                    if ((all || bit == 0x80) && !square_meets_segment(centre, g.half_width, g.closed, a, b)) continue;
                    const P2 image = apply_index(g, tau, ij);
                    const int32_t u = tx.find(q, image.x, image.y);
                    ISEAM_CHECK(u >= 0, ISEAM_STATUS_INTERNAL_ERROR,
                                "texel (%lld, %lld) of facet %u meets the edge to facet %u, but its image (%lld, "
                                "%lld) is not a border texel there",
                                (long long)ij.x, (long long)ij.y, p, q, (long long)image.x, (long long)image.y);
                    classes.unite(t, uint32_t(u));
                    if (point_on_segment(centre, a, b)) same_point.unite(t, uint32_t(u));
                }
            }
        },
        [&](size_t done, size_t all) { progress("classes", 0.6 * double(done) / double(all)); });

    Classes out;
    out.of.resize(n);
    // A set's root is its smallest member, so classes are numbered in order
    // of their first texel as the texels are scanned.
    for (uint32_t t = 0; t < n; ++t) {
        const uint32_t r = classes.find(t);
        out.of[t] = r == t ? uint32_t(out.count++) : out.of[r];
    }
    classes = DisjointSets(0);
    // Members grouped by class (counting sort: class ids are dense), in id order.
    out.member_start.assign(out.count + 1, 0);
    out.members.resize(n);
    for (uint32_t t = 0; t < n; ++t) ++out.member_start[out.of[t] + 1];
    for (size_t c = 0; c < out.count; ++c) out.member_start[c + 1] += out.member_start[c];
    {
        std::vector<uint32_t> fill(out.member_start.begin(), out.member_start.end() - 1);
        for (uint32_t t = 0; t < n; ++t) out.members[fill[out.of[t]]++] = t;
    }

    // Per class, in parallel: do its inner members stand for two or more
    // distinct surface points (a constraint on the painted surface)?
    const size_t chunks = chunk_count(out.count, 16384, threads);
    std::vector<std::pair<size_t, size_t>> constrained(chunks, {0, 0});  // classes, inner texels
    parallel_chunks(out.count, chunks, threads, [&](size_t chunk, size_t begin, size_t end) {
        for (size_t cl = begin; cl < end; ++cl) {
            uint32_t first_point = UINT32_MAX, inner = 0;
            bool two_points = false;
            for (uint32_t idx = out.member_start[cl]; idx < out.member_start[cl + 1]; ++idx) {
                const uint32_t t = out.members[idx];
                if (!tx.inner[t]) continue;
                ++inner;
                const uint32_t pt = same_point.find(t);
                if (first_point == UINT32_MAX) first_point = pt;
                else if (first_point != pt) two_points = true;
            }
            if (two_points) ++constrained[chunk].first, constrained[chunk].second += inner;
        }
    });
    for (const auto& c : constrained) {
        out.constrained_inner_classes += c.first;
        out.constrained_inner_texels += c.second;
    }
    progress("classes", 1.0);
    return out;
}

uint32_t class_value_texel(const Mesh& m, const std::vector<P2>& corners, const BorderTexels& tx,
                           const FilterGeometry& g, const Classes& classes, uint32_t cl) {
    // Smallest signed distance, then (facet, j, i), which is member order,
    // so the first best member wins.
    const uint32_t* b = classes.members.data() + classes.member_start[cl];
    const uint32_t* e = classes.members.data() + classes.member_start[cl + 1];
    if (e - b == 1) return *b;
    const double unit = double(kTexelOne);
    double best = INFINITY;
    uint32_t value = *b, f = tx.facet_of(*b);
    for (const uint32_t* it = b; it < e; ++it) {
        const uint32_t t = *it;
        if (t >= tx.first[f + 1]) f = tx.facet_of(t);
        const uint32_t cb = m.facet_offsets[f], ce = m.facet_offsets[f + 1];
        const P2 centre = texel_centre(g, tx.index[t].i, tx.index[t].j);
        const double d = boundary_distance(double(centre.x), double(centre.y), corners.data() + cb, ce - cb) / unit;
        const double signed_d = tx.inner[t] ? -d : d;
        if (signed_d < best) best = signed_d, value = t;
    }
    return value;
}

}  // namespace iseam
