// Stage 6 (DESIGN §4.6): coalescing.
#include "coalesce.hpp"

#include "error.hpp"

#include <array>
#include <queue>
#include <set>
#include <tuple>
#include <unordered_map>

namespace iseam {

namespace {

inline uint64_t key_of(i64 i, i64 j) { return (uint64_t(uint32_t(int32_t(i))) << 32) | uint32_t(int32_t(j)); }

i64 floor_div(i64 a, i64 b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

struct Chart {
    std::vector<uint32_t> facets;
    std::unordered_map<uint64_t, uint32_t> occupied;      // chart texel index -> class
    std::unordered_multimap<uint64_t, uint32_t> cells;    // coarse cell -> facet
};

class Coalescer {
public:
    Coalescer(const Mesh& m, const Gpp& gpp, const std::vector<P2>& corners, const TexelGrid& tx, const Classes& cl,
              const FilterGeometry& g, uint32_t k)
        : m_(m), gpp_(gpp), corners_(corners), tx_(tx), cl_(cl), g_(g), k_(k) {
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
            P2 lo = corners[m.facet_offsets[f]], hi = lo;
            for (uint32_t c = m.facet_offsets[f]; c < m.facet_offsets[f + 1]; ++c) {
                lo.x = std::min(lo.x, corners[c].x), lo.y = std::min(lo.y, corners[c].y);
                hi.x = std::max(hi.x, corners[c].x), hi.y = std::max(hi.y, corners[c].y);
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
        const Xform tau = texel_xform(gpp_.transition[c], k_);
        Xform q_to_p = compose(xform_[p], compose(inverse(tau), inverse(xform_[q])));
        // A failed pair stays failed as both charts grow (their conflicts
        // remain), and chart ids and frames persist: every other edge between
        // them with the same relative map is skipped.
        const Xform lo_to_hi = cq < cp ? q_to_p : inverse(q_to_p);
        const auto memo_key = std::make_tuple(std::min(cp, cq), std::max(cp, cq), lo_to_hi.r, lo_to_hi.sx, lo_to_hi.sy);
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
            ch.occupied.emplace(key_of(ij.x, ij.y), cl_.of[t]);
        }
        fan(f, xform_[f], tris_);
        for (const auto& tri : tris_) {
            i64 c0, c1, d0, d1;
            cell_range(tri, c0, c1, d0, d1);
            for (i64 d = d0; d <= d1; ++d)
                for (i64 c = c0; c <= c1; ++c) ch.cells.emplace(key_of(c, d), f);
        }
    }

    bool compatible(uint32_t big, uint32_t small, const Xform& small_to_big) {
        const Chart& B = charts_[big];
        for (uint32_t f : charts_[small].facets) {
            const Xform x = compose(small_to_big, xform_[f]);
            for (uint32_t t = tx_.first[f]; t < tx_.first[f + 1]; ++t) {
                P2 ij = apply_index(g_, x, tx_.index[t]);
                auto it = B.occupied.find(key_of(ij.x, ij.y));
                if (it != B.occupied.end() && it->second != cl_.of[t]) return false;
            }
        }
        std::vector<std::array<P2, 3>> mine;
        for (uint32_t f : charts_[small].facets) {
            fan(f, compose(small_to_big, xform_[f]), mine);
            for (const auto& tri : mine) {
                i64 c0, c1, d0, d1;
                cell_range(tri, c0, c1, d0, d1);
                for (i64 d = d0; d <= d1; ++d)
                    for (i64 c = c0; c <= c1; ++c) {
                        auto range = B.cells.equal_range(key_of(c, d));
                        for (auto it = range.first; it != range.second; ++it) {
                            fan(it->second, xform_[it->second], tris_);
                            for (const auto& other : tris_)
                                if (triangle_interiors_overlap(tri.data(), other.data())) return false;
                        }
                    }
            }
        }
        return true;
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
        std::unordered_map<uint64_t, uint32_t>().swap(S.occupied);
        std::unordered_multimap<uint64_t, uint32_t>().swap(S.cells);
    }

    const Mesh& m_;
    const Gpp& gpp_;
    const std::vector<P2>& corners_;
    const TexelGrid& tx_;
    const Classes& cl_;
    const FilterGeometry& g_;
    const uint32_t k_;
    std::vector<uint32_t> chart_of_;
    std::vector<Xform> xform_;
    std::vector<Chart> charts_;
    std::vector<std::array<P2, 3>> tris_;
    i64 cell_size_ = kTexelOne;
    std::set<std::tuple<uint32_t, uint32_t, int, i64, i64>> failed_;
};

}  // namespace

Charts coalesce_charts(const Mesh& m, const Connectivity& k, const Gpp& gpp, const std::vector<P2>& corners,
                       const TexelGrid& tx, const Classes& cl, const FilterGeometry& g, uint32_t scale, bool enabled,
                       const Progress& progress) {
    Coalescer co(m, gpp, corners, tx, cl, g, scale);
    if (enabled) {
        // Min-heap of (merged size, half-edge); stale entries are re-queued with
        // their current size, so each edge is tried once, when it is current.
        using Entry = std::pair<uint64_t, uint32_t>;
        std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap;
        const size_t nc = m.corner_count();
        for (uint32_t c = 0; c < nc; ++c) {
            int32_t o = k.opposite[c];
            if (o >= 0 && uint32_t(o) > c) heap.push({2, c});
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
            const uint64_t now = co.size(cp) + co.size(cq);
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
