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

double segment_distance(double px, double py, P2 a, P2 b) {
    const double ax = double(a.x), ay = double(a.y), dx = double(b.x) - ax, dy = double(b.y) - ay;
    const double len2 = dx * dx + dy * dy;
    double s = len2 > 0 ? ((px - ax) * dx + (py - ay) * dy) / len2 : 0;
    s = std::min(1.0, std::max(0.0, s));
    return std::hypot(px - (ax + s * dx), py - (ay + s * dy));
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
    out.of.assign(n, UINT32_MAX);
    std::vector<uint32_t> root_class(n, UINT32_MAX);
    for (uint32_t t = 0; t < n; ++t) {
        uint32_t r = classes.find(t);
        if (root_class[r] == UINT32_MAX) root_class[r] = uint32_t(out.count++);
        out.of[t] = root_class[r];
    }

    // Value positions: smallest signed distance, then (facet, j, i) — texel id
    // order is exactly that order, so the first best member wins.
    std::vector<double> distance(n);
    const double unit = double(kTexelOne);
    const size_t nf = m.facet_count();
    parallel_chunks(nf, chunk_count(nf, 4096, threads), threads, [&](size_t, size_t begin, size_t end) {
        for (uint32_t f = uint32_t(begin); f < end; ++f) {
            const uint32_t b = m.facet_offsets[f], e = m.facet_offsets[f + 1];
            for (uint32_t t = tx.first[f]; t < tx.first[f + 1]; ++t) {
                const P2 centre = texel_centre(g, tx.index[t].i, tx.index[t].j);
                const double px = double(centre.x), py = double(centre.y);
                double d = INFINITY;
                for (uint32_t c = b; c < e; ++c)
                    d = std::min(d, segment_distance(px, py, corners[c], corners[c + 1 < e ? c + 1 : b]));
                d /= unit;
                distance[t] = tx.inner[t] ? -d : d;
            }
        }
    });
    std::vector<double> best(out.count, INFINITY);
    out.value_texel.assign(out.count, UINT32_MAX);
    for (uint32_t t = 0; t < n; ++t) {
        const uint32_t cl = out.of[t];
        if (distance[t] < best[cl]) best[cl] = distance[t], out.value_texel[cl] = t;
    }

    // Constrained inner classes: inner members at two or more distinct surface points.
    std::vector<uint32_t> first_point(out.count, UINT32_MAX), inner_count(out.count, 0);
    std::vector<uint8_t> constrained(out.count, 0);
    for (uint32_t t = 0; t < n; ++t) {
        if (!tx.inner[t]) continue;
        const uint32_t cl = out.of[t], pt = same_point.find(t);
        ++inner_count[cl];
        if (first_point[cl] == UINT32_MAX) first_point[cl] = pt;
        else if (first_point[cl] != pt) constrained[cl] = 1;
    }
    for (size_t cl = 0; cl < out.count; ++cl)
        if (constrained[cl]) {
            ++out.constrained_inner_classes;
            out.constrained_inner_texels += inner_count[cl];
        }
    progress("classes", 1.0);
    return out;
}

}  // namespace iseam
