// Stages 3-4 (DESIGN §4.3-4.4): classes and value positions.
#include "build/classes.hpp"

#include "build/parallel.hpp"
#include "error.hpp"

#include <algorithm>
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

Labels DisjointSets::take_labels(size_t& count) {
    // Every root is its set's smallest member, so in one pass upwards each
    // element's parent is already a root or points at one: point every
    // element at its root, then, upwards again, give each root the next
    // number and every other element its root's (already written) number.
    const size_t n = parent_.size();
    auto get = [&](size_t x) { return parent_[x].load(std::memory_order_relaxed); };
    auto put = [&](size_t x, uint32_t v) { parent_[x].store(v, std::memory_order_relaxed); };
    for (size_t x = 0; x < n; ++x) put(x, get(get(x)));
    count = 0;
    for (size_t x = 0; x < n; ++x) put(x, get(x) == x ? uint32_t(count++) : get(get(x)));
    Labels out;
    out.v_.swap(parent_);
    return out;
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

// Texels whose centres coincide on an edge are one surface point. Most GPPs
// have few such pairs, and then their sets are kept sparsely (the texels
// that have one, sorted, with a bit per texel to skip the others); on quad
// grids at some scales most edge texels have one, and a set per texel is
// cheaper.
class SamePoint {
public:
    SamePoint(size_t n, vector<vector<std::pair<uint32_t, uint32_t>>>& parts, PointSets kind) : dense_(0) {
        size_t pairs = 0;
        for (const auto& p : parts) pairs += p.size();
        if (pairs == 0) return;
        if (kind == PointSets::dense || (kind == PointSets::automatic && 32 * pairs >= n)) {
            dense_ = DisjointSets(n);
            for (auto& p : parts) {
                for (const auto& [a, b] : p) dense_.unite(a, b);
                vector<std::pair<uint32_t, uint32_t>>().swap(p);
            }
            is_dense_ = true;
            return;
        }
        for (const auto& p : parts)
            for (const auto& [a, b] : p) ids_.push_back(a), ids_.push_back(b);
        std::sort(ids_.begin(), ids_.end());
        ids_.erase(std::unique(ids_.begin(), ids_.end()), ids_.end());
        DisjointSets sets(ids_.size());
        for (auto& p : parts) {
            for (const auto& [a, b] : p) sets.unite(slot(a), slot(b));
            vector<std::pair<uint32_t, uint32_t>>().swap(p);
        }
        point_.resize(ids_.size());
        for (uint32_t k = 0; k < ids_.size(); ++k) point_[k] = ids_[sets.find(k)];
        has_.assign((n + 63) / 64, 0);
        for (uint32_t t : ids_) has_[t >> 6] |= uint64_t(1) << (t & 63);
    }
    // The point's smallest texel id (safe on several threads at once).
    uint32_t point(uint32_t t) {
        if (is_dense_) return dense_.find(t);
        if (has_.empty() || !(has_[t >> 6] >> (t & 63) & 1)) return t;
        return point_[slot(t)];
    }

private:
    uint32_t slot(uint32_t t) const { return uint32_t(std::lower_bound(ids_.begin(), ids_.end(), t) - ids_.begin()); }
    bool is_dense_ = false;
    DisjointSets dense_;
    vector<uint32_t> ids_, point_;
    vector<uint64_t> has_;
};

}  // namespace

Classes compute_classes(const Mesh& m, const Connectivity& k, const TexelFrame& frame, const BorderTexels& tx,
                        const FilterGeometry& g, unsigned threads, const Progress& progress,
                        PointSets point_sets, const vector<uint8_t>& active) {
    const size_t n = tx.size();
    const vector<P2>& corners = frame.corners;
    DisjointSets classes(n);
    // Each interior edge's pairs are united as they are found, in parallel
    // per chunk of half-edges: the sets do not depend on the order of unions.
    const size_t nc = m.corner_count(), edge_chunks = chunk_count(nc, 8192, threads);
    vector<vector<std::pair<uint32_t, uint32_t>>> on_edge(edge_chunks);  // same-point pairs
    parallel_chunks(
        nc, edge_chunks, threads,
        [&](size_t chunk, size_t begin, size_t end) {
            vector<std::pair<uint32_t, uint32_t>> pairs;  // moved to on_edge[chunk] (see parallel.hpp)
            for (uint32_t c = uint32_t(begin); c < end; ++c) {
                const int32_t o = k.opposite[c];
                if (o < 0 || uint32_t(o) < c) continue;
                const uint32_t p = k.corner_facet[c], q = k.corner_facet[uint32_t(o)];
                if (!active.empty() && (!active[p] || !active[q])) continue;
                const P2 a = corners[c], b = corners[k.next[c]];
                const Xform& tau = frame.transition[c];
                const uint8_t bit = edge_bit(c - m.facet_offsets[p]);
                const bool all = !tx.simple[p];
                tx.for_each(p, [&](uint32_t t, P2 ij) {
                    if (!all && !(tx.edges[t] & bit)) return;
                    const P2 centre = texel_centre(g, ij.x, ij.y);
                    if ((all || bit == 0x80) && !square_meets_segment(centre, g.half_width, g.closed, a, b)) return;
                    const P2 image = apply_index(g, tau, ij);
                    const int32_t u = tx.find(q, image.x, image.y);
                    ISEAM_CHECK(u >= 0, ISEAM_STATUS_INTERNAL_ERROR,
                                "texel (%lld, %lld) of facet %u meets the edge to facet %u, but its image (%lld, "
                                "%lld) is not a border texel there",
                                (long long)ij.x, (long long)ij.y, p, q, (long long)image.x, (long long)image.y);
                    classes.unite(t, uint32_t(u));
                    if (point_on_segment(centre, a, b)) pairs.emplace_back(t, uint32_t(u));
                });
            }
            on_edge[chunk] = std::move(pairs);
        },
        [&](size_t done, size_t all) { progress("classes", 0.6 * double(done) / double(all)); });

    Classes out;
    // A set's root is its smallest member, so classes are numbered in order
    // of their first texel.
    out.of = classes.take_labels(out.count);
    SamePoint same_point(n, on_edge, point_sets);
    progress("classes", 0.7);

    // Per class, do its inner members (centre inside their facet) stand for
    // two or more distinct surface points (a constraint on the painted
    // surface)? point[c]: the point of an inner member, with kTwo set once
    // another member's differs. Written by several threads at once; whether
    // kTwo ends up set does not depend on the order of the writes.
    constexpr uint32_t kNone = 0x7fffffffu, kTwo = 0x80000000u;  // texel ids are below 2^31
    const size_t nf = m.facet_count(), facet_chunks = chunk_count(nf, 4096, threads);
    vector<uint8_t> inner(n);
    vector<std::atomic<uint32_t>> point(out.count);
    for (auto& p : point) p.store(kNone, std::memory_order_relaxed);
    parallel_chunks(nf, facet_chunks, threads, [&](size_t, size_t begin, size_t end) {
        for (uint32_t f = uint32_t(begin); f < end; ++f)
            tx.for_each(f, [&](uint32_t t, P2 ij) {
                inner[t] = centre_in_facet(g, m, corners, f, ij);
                if (!inner[t]) return;
                std::atomic<uint32_t>& p = point[out.of[t]];
                const uint32_t pt = same_point.point(t);
                uint32_t seen = p.load(std::memory_order_relaxed);
                if (seen == kNone && p.compare_exchange_strong(seen, pt, std::memory_order_relaxed)) return;
                if (!(seen & kTwo) && seen != pt) p.fetch_or(kTwo, std::memory_order_relaxed);
            });
    });
    vector<size_t> constrained(facet_chunks, 0);
    parallel_chunks(n, facet_chunks, threads, [&](size_t chunk, size_t begin, size_t end) {
        size_t count = 0;
        for (size_t t = begin; t < end; ++t)
            if (inner[t] && (point[out.of[t]].load(std::memory_order_relaxed) & kTwo)) ++count;
        constrained[chunk] = count;
    });
    for (size_t c : constrained) out.constrained_inner_texels += c;
    for (const auto& p : point)
        if (p.load(std::memory_order_relaxed) & kTwo) ++out.constrained_inner_classes;
    progress("classes", 1.0);
    return out;
}

size_t class_value_texel(const Mesh& m, const vector<P2>& corners, const BorderTexels& tx,
                         const FilterGeometry& g, const ClassMember* members, size_t count) {
    const double unit = double(kTexelOne);
    double best = INFINITY;
    size_t value = 0;
    for (size_t k = 0; k < count; ++k) {
        const uint32_t f = members[k].facet, cb = m.facet_offsets[f], ce = m.facet_offsets[f + 1];
        const P2 ij = tx.at(f, members[k].texel);
        const P2 centre = texel_centre(g, ij.x, ij.y);
        const double d = boundary_distance(double(centre.x), double(centre.y), corners.data() + cb, ce - cb) / unit;
        const double signed_d = centre_in_facet(g, m, corners, f, ij) ? -d : d;
        if (signed_d < best) best = signed_d, value = k;
    }
    return value;
}

}  // namespace iseam
