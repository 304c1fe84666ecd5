// Stage 6 (DESIGN §4.6): coalescing.
#include "coalesce.hpp"

#include "error.hpp"

#include <array>
#include <queue>
#include <set>
#include <tuple>

namespace iseam {

namespace {

inline uint64_t key_of(i64 i, i64 j) { return (uint64_t(uint32_t(int32_t(i))) << 32) | uint32_t(int32_t(j)); }

// Open-addressing hash map from packed (i, j) keys to uint32 values (UINT32_MAX
// marks an empty slot): the coalescer's hot path, several times faster than
// std::unordered_map. Only looked up, never iterated, so its layout cannot
// leak into the output.
class FlatMap {
public:
    uint32_t find(uint64_t key) const {
        if (slots_.empty()) return UINT32_MAX;
        for (size_t i = hash(key) & mask_;; i = (i + 1) & mask_) {
            if (slots_[i].value == UINT32_MAX) return UINT32_MAX;
            if (slots_[i].key == key) return slots_[i].value;
        }
    }
    // Inserts key -> value unless key is present; returns the stored value.
    uint32_t insert(uint64_t key, uint32_t value) {
        if (2 * (size_ + 1) > slots_.size()) grow();
        for (size_t i = hash(key) & mask_;; i = (i + 1) & mask_) {
            if (slots_[i].value == UINT32_MAX) {
                slots_[i] = {key, value};
                ++size_;
                return value;
            }
            if (slots_[i].key == key) return slots_[i].value;
        }
    }
    // Replaces the value of a present key.
    void set(uint64_t key, uint32_t value) {
        for (size_t i = hash(key) & mask_;; i = (i + 1) & mask_)
            if (slots_[i].key == key && slots_[i].value != UINT32_MAX) {
                slots_[i].value = value;
                return;
            }
    }
    bool empty() const { return size_ == 0; }
    void clear() { std::vector<Slot>().swap(slots_), size_ = 0, mask_ = 0; }

private:
    struct Slot {
        uint64_t key;
        uint32_t value;
    };
    static size_t hash(uint64_t k) {
        k ^= k >> 33;
        k *= 0xff51afd7ed558ccdull;
        k ^= k >> 33;
        return size_t(k);
    }
    void grow() {
        std::vector<Slot> old;
        old.swap(slots_);
        slots_.assign(std::max<size_t>(16, 2 * old.size()), Slot{0, UINT32_MAX});
        mask_ = slots_.size() - 1;
        size_ = 0;
        for (const Slot& s : old)
            if (s.value != UINT32_MAX) insert(s.key, s.value);
    }
    std::vector<Slot> slots_;
    size_t size_ = 0, mask_ = 0;
};

struct Chart {
    std::vector<uint32_t> facets;
    FlatMap occupied;  // chart texel index -> class
    FlatMap cells;     // coarse cell -> first node of its facet list
    struct Node {
        uint32_t facet, next;
    };
    std::vector<Node> nodes;
};

class Coalescer {
public:
    Coalescer(const Mesh& m, const TexelFrame& frame, const BorderTexels& tx, const Classes& cl, const FilterGeometry& g)
        : m_(m), frame_(frame), corners_(frame.corners), tx_(tx), cl_(cl), g_(g) {
        const size_t nf = m.facet_count();
        chart_of_.resize(nf);
        xform_.assign(nf, Xform{});
        charts_.resize(nf);
        for (uint32_t f = 0; f < nf; ++f) {
            chart_of_[f] = f;
            charts_[f].facets.push_back(f);
        }
        // Facets are indexed for overlap queries by square cells about the size
        // of an average facet, so a query meets a handful of candidates.
        double extent = 0;
        for (uint32_t f = 0; f < nf; ++f) {
            P2 lo = corners_[m.facet_offsets[f]], hi = lo;
            for (uint32_t c = m.facet_offsets[f]; c < m.facet_offsets[f + 1]; ++c) {
                lo.x = std::min(lo.x, corners_[c].x), lo.y = std::min(lo.y, corners_[c].y);
                hi.x = std::max(hi.x, corners_[c].x), hi.y = std::max(hi.y, corners_[c].y);
            }
            extent += double(std::max(hi.x - lo.x, hi.y - lo.y));
        }
        cell_size_ = std::max(kTexelOne / 4, i64(extent / double(std::max<size_t>(nf, 1))));
    }

    size_t size(uint32_t chart) const { return charts_[chart].facets.size(); }
    uint32_t chart_of(uint32_t f) const { return chart_of_[f]; }

    // Tries to merge across half-edge c (facet p) / o (facet q).
    bool try_merge(uint32_t c, uint32_t p, uint32_t q) {
        uint32_t cp = chart_of_[p], cq = chart_of_[q];
        if (cp == cq) return false;
        ensure_indexed(cp);
        ensure_indexed(cq);
        // chart(q) frame -> chart(p) frame: g_p . tau^-1 . g_q^-1.
        const Xform& tau = frame_.transition[c];
        Xform q_to_p = compose(xform_[p], compose(inverse(tau), inverse(xform_[q])));
        // A failed pair stays failed as both charts grow (their conflicts
        // remain), and chart ids and frames persist: every other edge between
        // them with the same relative map is skipped.
        const Xform lo_to_hi = cq < cp ? q_to_p : inverse(q_to_p);
        const auto memo_key = std::make_tuple(std::min(cp, cq), std::max(cp, cq), lo_to_hi.r, lo_to_hi.tx, lo_to_hi.ty);
        if (failed_.count(memo_key)) return false;
        uint32_t big = cp, small = cq;
        Xform small_to_big = q_to_p;
        if (size(cq) > size(cp)) {
            big = cq, small = cp;
            small_to_big = inverse(q_to_p);
        }
        if (!compatible(big, small, small_to_big)) {
            failed_.insert(memo_key);
            return false;
        }
        absorb(big, small, small_to_big);
        return true;
    }

    Charts result() const {
        Charts out;
        const size_t nf = m_.facet_count();
        out.facet_chart.assign(nf, UINT32_MAX);
        out.facet_xform = xform_;
        std::vector<uint32_t> dense(nf, UINT32_MAX);
        for (uint32_t f = 0; f < nf; ++f) {
            uint32_t c = chart_of_[f];
            if (dense[c] == UINT32_MAX) dense[c] = uint32_t(out.count++);
            out.facet_chart[f] = dense[c];
        }
        return out;
    }

private:
    void fan(uint32_t f, const Xform& x, std::vector<std::array<P2, 3>>& out) const {
        out.clear();
        const uint32_t b = m_.facet_offsets[f], e = m_.facet_offsets[f + 1];
        for (uint32_t c = b + 1; c + 1 < e; ++c)
            out.push_back({apply(x, corners_[b]), apply(x, corners_[c]), apply(x, corners_[c + 1])});
    }

    void cell_range(const std::array<P2, 3>& t, i64& c0, i64& c1, i64& d0, i64& d1) const {
        const i64 size = cell_size_;
        c0 = floor_div(std::min({t[0].x, t[1].x, t[2].x}), size);
        c1 = floor_div(std::max({t[0].x, t[1].x, t[2].x}), size);
        d0 = floor_div(std::min({t[0].y, t[1].y, t[2].y}), size);
        d1 = floor_div(std::max({t[0].y, t[1].y, t[2].y}), size);
    }

    // Charts are indexed lazily: a one-facet chart that never takes part in a
    // merge costs nothing.
    void ensure_indexed(uint32_t chart) {
        Chart& ch = charts_[chart];
        if (!ch.occupied.empty()) return;
        for (uint32_t f : ch.facets) insert_facet(ch, f);
    }

    void insert_facet(Chart& ch, uint32_t f) {
        for (uint32_t t = tx_.first[f]; t < tx_.first[f + 1]; ++t) {
            P2 ij = apply_index(g_, xform_[f], tx_.index[t]);
            ch.occupied.insert(key_of(ij.x, ij.y), cl_.of[t]);
        }
        fan(f, xform_[f], tris_);
        for (const auto& tri : tris_) {
            i64 c0, c1, d0, d1;
            cell_range(tri, c0, c1, d0, d1);
            for (i64 d = d0; d <= d1; ++d)
                for (i64 c = c0; c <= c1; ++c) {
                    const uint64_t key = key_of(c, d);
                    const uint32_t head = ch.cells.find(key);
                    ch.nodes.push_back({f, head});
                    const uint32_t node = uint32_t(ch.nodes.size() - 1);
                    if (head == UINT32_MAX) ch.cells.insert(key, node);
                    else ch.cells.set(key, node);
                }
        }
    }

    bool compatible(uint32_t big, uint32_t small, const Xform& small_to_big) {
        const Chart& B = charts_[big];
        for (uint32_t f : charts_[small].facets) {
            const Xform x = compose(small_to_big, xform_[f]);
            for (uint32_t t = tx_.first[f]; t < tx_.first[f + 1]; ++t) {
                P2 ij = apply_index(g_, x, tx_.index[t]);
                const uint32_t there = B.occupied.find(key_of(ij.x, ij.y));
                if (there != UINT32_MAX && there != cl_.of[t]) return false;
            }
        }
        for (uint32_t f : charts_[small].facets) {
            const Xform x = compose(small_to_big, xform_[f]);
            fan(f, x, mine_);
            for (const auto& tri : mine_) {
                i64 c0, c1, d0, d1;
                cell_range(tri, c0, c1, d0, d1);
                for (i64 d = d0; d <= d1; ++d)
                    for (i64 c = c0; c <= c1; ++c) {
                        for (uint32_t n = B.cells.find(key_of(c, d)); n != UINT32_MAX; n = B.nodes[n].next) {
                            const uint32_t other_facet = B.nodes[n].facet;
                            fan(other_facet, xform_[other_facet], tris_);
                            for (const auto& other : tris_)
                                if (triangle_interiors_overlap(tri.data(), other.data())) return false;
                            if ((!tx_.simple[f] && lands_inside(f, x, other_facet, xform_[other_facet])) ||
                                (!tx_.simple[other_facet] && lands_inside(other_facet, xform_[other_facet], f, x)))
                                return false;
                        }
                    }
            }
        }
        return true;
    }

    // A facet that is not simple stores all its required texels, and its
    // fan need not bound them, so the overlap test does not cover a texel of
    // it landing on an inner (unstored) texel of another facet: does any?
    // (Such facets and what they meet share a cell, so the callers' cell
    // walk finds every pair.) xa, xb: the facets' frames -> one chart frame.
    bool lands_inside(uint32_t a, const Xform& xa, uint32_t b, const Xform& xb) const {
        const Xform a_to_b = compose(inverse(xb), xa);
        for (uint32_t t = tx_.first[a]; t < tx_.first[a + 1]; ++t) {
            const P2 q = apply_index(g_, a_to_b, tx_.index[t]);
            if (texel_meets_facet(g_, m_, corners_, b, q) && tx_.find(b, q.x, q.y) < 0) return true;
        }
        return false;
    }

    void absorb(uint32_t big, uint32_t small, const Xform& small_to_big) {
        Chart& B = charts_[big];
        Chart& S = charts_[small];
        for (uint32_t f : S.facets) {
            xform_[f] = compose(small_to_big, xform_[f]);
            chart_of_[f] = big;
            insert_facet(B, f);
            B.facets.push_back(f);
        }
        Chart().facets.swap(S.facets);
        S.occupied.clear();
        S.cells.clear();
        std::vector<Chart::Node>().swap(S.nodes);
    }

    const Mesh& m_;
    const TexelFrame& frame_;
    const std::vector<P2>& corners_;
    const BorderTexels& tx_;
    const Classes& cl_;
    const FilterGeometry& g_;
    std::vector<uint32_t> chart_of_;
    std::vector<Xform> xform_;
    std::vector<Chart> charts_;
    std::vector<std::array<P2, 3>> tris_, mine_;
    i64 cell_size_ = kTexelOne;
    std::set<std::tuple<uint32_t, uint32_t, int, i64, i64>> failed_;
};

}  // namespace

Charts coalesce_charts(const Mesh& m, const Connectivity& k, const TexelFrame& frame, const BorderTexels& tx,
                       const Classes& cl, const FilterGeometry& g, const std::vector<uint8_t>& firewall, bool enabled,
                       const Progress& progress) {
    Coalescer co(m, frame, tx, cl, g);
    if (enabled) {
        // Min-heap of (merged size, half-edge); stale entries are re-queued with
        // their current size, so each edge is tried once, when it is current.
        using Entry = std::pair<uint64_t, uint32_t>;
        std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap;
        const size_t nc = m.corner_count();
        for (uint32_t c = 0; c < nc; ++c) {
            int32_t o = k.opposite[c];
            if (o >= 0 && uint32_t(o) > c && (firewall.empty() || !firewall[c])) heap.push({1, c});
        }
        const size_t total = heap.size();
        size_t tried = 0;
        while (!heap.empty()) {
            auto [key, c] = heap.top();
            heap.pop();
            const uint32_t p = k.corner_facet[c], q = k.corner_facet[uint32_t(k.opposite[c])];
            const uint32_t cp = co.chart_of(p), cq = co.chart_of(q);
            if (cp == cq) {
                ++tried;
                continue;
            }
            const uint64_t now = std::min(co.size(cp), co.size(cq));
            if (now != key) {
                heap.push({now, c});
                continue;
            }
            co.try_merge(c, p, q);
            if ((++tried & 0x3fff) == 0) progress("coalesce", double(tried) / double(total));
        }
    }
    progress("coalesce", 1.0);
    return co.result();
}

}  // namespace iseam
