// Stages 3-4 (DESIGN §4.3-4.4): classes and value positions.
#include "classes.hpp"

#include "error.hpp"
#include "parallel.hpp"

#include <cmath>
#include <numeric>

namespace iseam {

DisjointSets::DisjointSets(size_t n) : parent_(n), rank_(n, 0) { std::iota(parent_.begin(), parent_.end(), 0u); }

uint32_t DisjointSets::find(uint32_t x) {
    while (parent_[x] != x) {
        parent_[x] = parent_[parent_[x]];
        x = parent_[x];
    }
    return x;
}

void DisjointSets::unite(uint32_t a, uint32_t b) {
    a = find(a), b = find(b);
    if (a == b) return;
    if (rank_[a] < rank_[b] || (rank_[a] == rank_[b] && b < a)) std::swap(a, b);
    parent_[b] = a;
    if (rank_[a] == rank_[b]) ++rank_[a];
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
    // The pairs each interior edge unites, found in parallel per chunk of
    // half-edges, a batch of chunks at a time (bounded memory), then united;
    // the components do not depend on the order of unions.
    struct Pair {
        uint32_t t, u;
        bool same_point;
    };
    const size_t nc = m.corner_count();
    const size_t batch = size_t(1) << 18;
    std::vector<std::vector<Pair>> pairs;
    for (size_t first_corner = 0; first_corner < nc; first_corner += batch) {
        const size_t count = std::min(batch, nc - first_corner);
        const size_t chunks = chunk_count(count, 8192, threads);
        pairs.resize(chunks);
        parallel_chunks(count, chunks, threads, [&](size_t chunk, size_t begin, size_t end) {
            std::vector<Pair>& out = pairs[chunk];
            out.clear();
            for (uint32_t c = uint32_t(first_corner + begin); c < first_corner + end; ++c) {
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
                    out.push_back({t, uint32_t(u), point_on_segment(centre, a, b)});
                }
            }
        });
        for (const std::vector<Pair>& chunk : pairs)
            for (const Pair& pr : chunk) {
                classes.unite(pr.t, pr.u);
                if (pr.same_point) same_point.unite(pr.t, pr.u);
            }
        progress("classes", 0.6 * double(first_corner + count) / double(nc));
    }
    std::vector<std::vector<Pair>>().swap(pairs);

    Classes out;
    out.of.resize(n);
    {
        std::vector<uint32_t> root_class(n, UINT32_MAX);
        for (uint32_t t = 0; t < n; ++t) {
            uint32_t r = classes.find(t);
            if (root_class[r] == UINT32_MAX) root_class[r] = uint32_t(out.count++);
            out.of[t] = root_class[r];
        }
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
    // Surface points of inner texels, read below from several threads.
    std::vector<uint32_t> point(n);
    for (uint32_t t = 0; t < n; ++t) point[t] = tx.inner[t] ? same_point.find(t) : UINT32_MAX;
    same_point = DisjointSets(0);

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
                if (first_point == UINT32_MAX) first_point = point[t];
                else if (first_point != point[t]) two_points = true;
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
