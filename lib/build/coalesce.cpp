// Stage 6 (DESIGN §4.6): coalescing.
#include "build/coalesce.hpp"

#include "build/parallel.hpp"
#include "error.hpp"

#include <algorithm>
#include <array>
#include <queue>
#include <set>
#include <tuple>

namespace iseam {

namespace {

inline uint64_t key_of(i64 i, i64 j) { return (uint64_t(uint32_t(int32_t(i))) << 32) | uint32_t(int32_t(j)); }

// The hash of the position maps below (the finaliser of MurmurHash3).
inline size_t mix(uint64_t k) {
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdull;
    k ^= k >> 33;
    return size_t(k);
}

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
    void clear() { vector<Slot>().swap(slots_), size_ = 0, mask_ = 0; }

private:
    struct Slot {
        uint64_t key;
        uint32_t value;
    };
    static size_t hash(uint64_t k) { return mix(k); }
    void grow() {
        vector<Slot> old;
        old.swap(slots_);
        slots_.assign(std::max<size_t>(16, 2 * old.size()), Slot{0, UINT32_MAX});
        mask_ = slots_.size() - 1;
        size_ = 0;
        for (const Slot& s : old)
            if (s.value != UINT32_MAX) insert(s.key, s.value);
    }
    vector<Slot> slots_;
    size_t size_ = 0, mask_ = 0;
};

// Chart texel position -> class of the live texels there, with their count:
// open addressing like FlatMap, with backward-shift deletion so that texels
// leave when they stop being live. Only looked up, never iterated.
class PositionClasses {
public:
    // One more live texel of class cls at key, unless a live texel of
    // another class is there: then false, and nothing changes. (Coalescing
    // keeps every position to one class.)
    bool add(uint64_t key, uint32_t cls) {
        if (2 * (size_ + 1) > slots_.size()) grow();
        for (size_t i = hash(key) & mask_;; i = (i + 1) & mask_) {
            if (slots_[i].count == 0) {
                slots_[i] = {key, cls, 1};
                ++size_;
                return true;
            }
            if (slots_[i].key == key) {
                if (slots_[i].cls != cls) return false;
                ++slots_[i].count;
                return true;
            }
        }
    }
    // One live texel fewer at key (present).
    void remove(uint64_t key) {
        size_t i = hash(key) & mask_;
        while (slots_[i].key != key || slots_[i].count == 0) i = (i + 1) & mask_;
        if (--slots_[i].count > 0) return;
        --size_;
        // Close the gap: move back every later slot of the run that may sit at i.
        for (size_t j = (i + 1) & mask_; slots_[j].count != 0; j = (j + 1) & mask_) {
            const size_t home = hash(slots_[j].key) & mask_;
            const bool stays = i <= j ? (i < home && home <= j) : (i < home || home <= j);
            if (stays) continue;
            slots_[i] = slots_[j];
            slots_[j].count = 0;
            i = j;
        }
    }
    void clear() { vector<Slot>().swap(slots_), size_ = 0, mask_ = 0; }

private:
    struct Slot {
        uint64_t key;
        uint32_t cls, count;  // count 0: empty slot
    };
    static size_t hash(uint64_t k) { return mix(k); }
    void grow() {
        vector<Slot> old;
        old.swap(slots_);
        slots_.assign(std::max<size_t>(16, 2 * old.size()), Slot{0, 0, 0});
        mask_ = slots_.size() - 1;
        for (const Slot& s : old)
            if (s.count != 0)
                for (size_t i = hash(s.key) & mask_;; i = (i + 1) & mask_)
                    if (slots_[i].count == 0) {
                        slots_[i] = s;
                        break;
                    }
    }
    vector<Slot> slots_;
    size_t size_ = 0, mask_ = 0;
};

struct Chart {
    vector<uint32_t> facets;
    bool indexed = false;
    // The chart's live texels: border texels that meet an open edge (below)
    // or belong to a facet that is not simple; one set per MIP level.
    vector<PositionClasses> live;
    FlatMap cells;     // coarse cell -> first node of its facet list
    struct Node {
        uint32_t facet, next;
    };
    vector<Node> nodes;
};

// A chart `small` taken into `big` through small_to_big (none: big = small = UINT32_MAX).
struct Merge {
    uint32_t big = UINT32_MAX, small = UINT32_MAX;
    Xform small_to_big;
};

// What one thread needs while it coalesces a region: scratch and the memo of
// chart pairs that failed to merge.
struct Worker {
    vector<std::array<P2, 3>> tris, mine;
    vector<std::pair<uint32_t, uint8_t>> closing;
    vector<std::pair<uint32_t, uint64_t>> added;  // (level, key)
    using Failed = std::tuple<uint32_t, uint32_t, int, i64, i64>;
    std::set<Failed, std::less<Failed>, Allocator<Failed>> failed;
};

class Coalescer {
public:
    Coalescer(const Mesh& m, const Connectivity& conn, const TexelFrame& frame, const BorderTexels& tx,
              const Classes& cl, const FilterGeometry& g, const vector<uint8_t>& firewall,
              const vector<FinerTexels>& finer)
        : m_(m), conn_(conn), frame_(frame), corners_(frame.corners), tx_(tx), g_(g), firewall_(firewall) {
        levels_.push_back({&frame, &tx, &cl, 0});
        levels_.insert(levels_.end(), finer.begin(), finer.end());
        const size_t nf = m.facet_count();
        chart_of_.resize(nf);
        xform_.assign(nf, Xform{});
        charts_.resize(nf);
        for (uint32_t f = 0; f < nf; ++f) {
            chart_of_[f] = f;
            charts_[f].facets.push_back(f);
            charts_[f].live.resize(levels_.size());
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
    bool try_merge(uint32_t c, uint32_t p, uint32_t q, Worker& w) {
        uint32_t cp = chart_of_[p], cq = chart_of_[q];
        if (cp == cq) return false;
        // chart(q) frame -> chart(p) frame: g_p . tau^-1 . g_q^-1.
        const Xform& tau = frame_.transition[c];
        Xform q_to_p = compose(xform_[p], compose(inverse(tau), inverse(xform_[q])));
        // A failed pair stays failed as both charts grow (their conflicts
        // remain), and chart ids and frames persist: every other edge between
        // them with the same relative map is skipped.
        const Xform lo_to_hi = cq < cp ? q_to_p : inverse(q_to_p);
        const auto memo_key = std::make_tuple(std::min(cp, cq), std::max(cp, cq), lo_to_hi.r, lo_to_hi.tx, lo_to_hi.ty);
        if (w.failed.count(memo_key)) return false;
        uint32_t big = cp, small = cq;
        Xform small_to_big = q_to_p;
        if (size(cq) > size(cp)) {
            big = cq, small = cp;
            small_to_big = inverse(q_to_p);
        }
        ensure_indexed(big, w);  // the smaller chart is read facet by facet
        if (!disjoint(big, small, small_to_big, w) || !add_live(big, small, small_to_big, w)) {
            w.failed.insert(memo_key);
            return false;
        }
        absorb(big, small, small_to_big, w);
        return true;
    }

    Charts result() const {
        Charts out;
        const size_t nf = m_.facet_count();
        out.facet_chart.assign(nf, UINT32_MAX);
        out.facet_xform = xform_;
        vector<uint32_t> dense(nf, UINT32_MAX);
        for (uint32_t f = 0; f < nf; ++f) {
            uint32_t c = chart_of_[f];
            if (dense[c] == UINT32_MAX) dense[c] = uint32_t(out.count++);
            out.facet_chart[f] = dense[c];
        }
        return out;
    }

private:
    void fan(uint32_t f, const Xform& x, vector<std::array<P2, 3>>& out) const {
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

    // An edge of a chart is open unless both its facets are in the chart,
    // simple, and placed as the edge's transition says. Every point of the
    // boundary of the chart's union of facets lies on an open edge or on a
    // facet that is not simple, so a texel whose influence area meets the
    // chart but none of those lies inside the union: any texel of another
    // chart landing on it means overlapping interiors (found exactly by the
    // overlap test). Only live texels need their classes compared.
    // With a merge given, the edge is open as it will be after that merge.
    bool edge_open(uint32_t c, const Merge& mg = Merge()) const {
        const int32_t o = conn_.opposite[c];
        // A firewall edge leads to another region, which another thread may
        // be coalescing: nothing of the far side is read.
        if (o < 0 || (!firewall_.empty() && firewall_[c])) return true;
        const uint32_t p = conn_.corner_facet[c], q = conn_.corner_facet[uint32_t(o)];
        auto chart = [&](uint32_t f) { return chart_of_[f] == mg.small ? mg.big : chart_of_[f]; };
        auto place = [&](uint32_t f) {
            return chart_of_[f] == mg.small ? compose(mg.small_to_big, xform_[f]) : xform_[f];
        };
        if (chart(p) != chart(q) || !tx_.simple[p] || !tx_.simple[q]) return true;
        const Xform xp = place(p), via = compose(place(q), frame_.transition[c]);
        return via.r != xp.r || via.tx != xp.tx || via.ty != xp.ty;
    }
    // The open edges of facet f as BorderTexels::edges bits (edges from
    // corner 7 on always count as open).
    uint8_t open_edges(uint32_t f, const Merge& mg = Merge()) const {
        const uint32_t b = m_.facet_offsets[f], e = std::min(m_.facet_offsets[f + 1], b + 7);
        uint8_t open = 0x80;
        for (uint32_t c = b; c < e; ++c)
            if (edge_open(c, mg)) open |= edge_bit(c - b);
        return open;
    }
    // Facet simplicity and the texels' edge bits keep their meaning at every
    // level (refine_frame scales and shifts a facet, never turns it over).
    bool live(const BorderTexels& tx, uint32_t f, uint32_t t, uint8_t open) const {
        return !tx.simple[f] || (tx.edges[t] & open) != 0;
    }
    // Facet frame -> chart frame of facet f at level l.
    Xform level_xform(const FinerTexels& l, const Xform& x) const { return l.n ? refine_xform(g_, x, l.n) : x; }
    // Can facet f have a live texel with these open edges? A simple facet
    // whose edges are all closed has none (most facets inside a chart).
    bool may_have_live(uint32_t f, uint8_t open) const {
        const uint32_t n = m_.facet_offsets[f + 1] - m_.facet_offsets[f];
        return !tx_.simple[f] || n > 7 || (open & ((1u << n) - 1)) != 0;
    }

    // Charts are indexed lazily: a one-facet chart that never takes part in a
    // merge costs nothing.
    void ensure_indexed(uint32_t chart, Worker& w) {
        Chart& ch = charts_[chart];
        if (ch.indexed) return;
        ch.indexed = true;
        for (uint32_t f : ch.facets) {
            const uint8_t open = open_edges(f);
            if (may_have_live(f, open))
                for (size_t l = 0; l < levels_.size(); ++l) {
                    const FinerTexels& lv = levels_[l];
                    const Xform x = level_xform(lv, xform_[f]);
                    lv.texels->for_each(f, [&](uint32_t t, P2 at) {
                        if (!live(*lv.texels, f, t, open)) return;
                        const P2 ij = apply_index(g_, x, at);
                        const bool one_class = ch.live[l].add(key_of(ij.x, ij.y), lv.classes->of[t]);
                        ISEAM_CHECK(one_class, ISEAM_STATUS_INTERNAL_ERROR, "chart %u holds two classes at one texel",
                                    chart);
                    });
                }
            index_cells(ch, f, w);
        }
    }

    // Enters facet f (placed by xform_[f]) in the chart's cells.
    void index_cells(Chart& ch, uint32_t f, Worker& w) {
        fan(f, xform_[f], w.tris);
        for (const auto& tri : w.tris) {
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

    // No facet of the small chart overlaps one of the big chart, and the
    // texels of facets that are not simple agree (texels_agree).
    bool disjoint(uint32_t big, uint32_t small, const Xform& small_to_big, Worker& w) {
        const Chart& B = charts_[big];
        for (uint32_t f : charts_[small].facets) {
            const Xform x = compose(small_to_big, xform_[f]);
            fan(f, x, w.mine);
            for (const auto& tri : w.mine) {
                i64 c0, c1, d0, d1;
                cell_range(tri, c0, c1, d0, d1);
                for (i64 d = d0; d <= d1; ++d)
                    for (i64 c = c0; c <= c1; ++c) {
                        for (uint32_t n = B.cells.find(key_of(c, d)); n != UINT32_MAX; n = B.nodes[n].next) {
                            const uint32_t other_facet = B.nodes[n].facet;
                            fan(other_facet, xform_[other_facet], w.tris);
                            for (const auto& other : w.tris)
                                if (triangle_interiors_overlap(tri.data(), other.data())) return false;
                            for (const FinerTexels& lv : levels_)
                                if ((!tx_.simple[f] && !texels_agree(lv, f, x, other_facet, xform_[other_facet])) ||
                                    (!tx_.simple[other_facet] &&
                                     !texels_agree(lv, other_facet, xform_[other_facet], f, x)))
                                    return false;
                        }
                    }
            }
        }
        return true;
    }

    // The class test, and the small chart's share of the merged live set in
    // one pass: each small-chart texel that is live after the merge goes into
    // the big chart's live set, unless a live texel of another class is there
    // (then every texel added is taken out again, and false). The texels that
    // the merge stops being live need no test: each lies on an edge the merge
    // closes, where the big chart holds its image, of its own class, at the
    // same place. A small texel that is live after the merge landing on
    // another small texel meets its own class there (the small chart's live
    // set holds both). So the test decides as comparing every live texel of
    // both charts did. With MIP levels, at every level.
    bool add_live(uint32_t big, uint32_t small, const Xform& small_to_big, Worker& w) {
        Chart& B = charts_[big];
        const Merge mg{big, small, small_to_big};
        w.added.clear();
        for (uint32_t f : charts_[small].facets) {
            const Xform coarse = compose(small_to_big, xform_[f]);
            const uint8_t open = open_edges(f, mg);
            if (!may_have_live(f, open)) continue;
            bool agree = true;
            for (uint32_t l = 0; l < levels_.size() && agree; ++l) {
                const FinerTexels& lv = levels_[l];
                const Xform x = level_xform(lv, coarse);
                lv.texels->for_each(f, [&](uint32_t t, P2 at) {
                    if (!agree || !live(*lv.texels, f, t, open)) return;
                    const P2 ij = apply_index(g_, x, at);
                    const uint64_t key = key_of(ij.x, ij.y);
                    if (B.live[l].add(key, lv.classes->of[t])) w.added.push_back({l, key});
                    else agree = false;
                });
            }
            if (!agree) {
                for (const auto& [l, key] : w.added) B.live[l].remove(key);
                return false;
            }
        }
        return true;
    }

    // A facet that is not simple stores all its required texels, and its
    // fan need not bound them, so the overlap test does not stand in for the
    // class test of its texels: each of them that lands on a required texel
    // of facet b must find b's texel stored there with its class. (Such a
    // facet and the facets whose texels it would meet unseen share a cell,
    // so the callers' cell walk reaches every pair.) xa, xb: the facets'
    // frames -> one chart frame.
    bool texels_agree(const FinerTexels& lv, uint32_t a, const Xform& xa, uint32_t b, const Xform& xb) const {
        const Xform a_to_b = level_xform(lv, compose(inverse(xb), xa));
        const BorderTexels& tx = *lv.texels;
        const Classes& cl = *lv.classes;
        bool agree = true;
        tx.for_each(a, [&](uint32_t t, P2 at) {
            if (!agree) return;
            const P2 q = apply_index(g_, a_to_b, at);
            if (!texel_meets_facet(g_, m_, lv.frame->corners, b, q)) return;
            const int32_t u = tx.find(b, q.x, q.y);
            if (u < 0 || cl.of[uint32_t(u)] != cl.of[t]) agree = false;
        });
        return agree;
    }

    void absorb(uint32_t big, uint32_t small, const Xform& small_to_big, Worker& w) {
        Chart& B = charts_[big];
        Chart& S = charts_[small];
        // Edges between the two charts that the merge closes, as (big facet,
        // its edge bit); the big facets' texels that were live only through
        // them leave the live set.
        w.closing.clear();
        for (uint32_t f : S.facets) {
            if (!tx_.simple[f]) continue;
            const Xform x = compose(small_to_big, xform_[f]);
            for (uint32_t c = m_.facet_offsets[f]; c < m_.facet_offsets[f + 1]; ++c) {
                const int32_t o = conn_.opposite[c];
                if (o < 0 || (!firewall_.empty() && firewall_[c])) continue;
                const uint32_t q = conn_.corner_facet[uint32_t(o)], k = uint32_t(o) - m_.facet_offsets[q];
                if (chart_of_[q] != big || !tx_.simple[q] || k >= 7) continue;
                const Xform via = compose(xform_[q], frame_.transition[c]);
                if (via.r == x.r && via.tx == x.tx && via.ty == x.ty) w.closing.push_back({q, edge_bit(k)});
            }
        }
        std::sort(w.closing.begin(), w.closing.end());
        for (size_t i = 0; i < w.closing.size();) {
            const uint32_t q = w.closing[i].first;
            uint8_t closed = 0;
            for (; i < w.closing.size() && w.closing[i].first == q; ++i) closed |= w.closing[i].second;
            const uint8_t before = open_edges(q), after = uint8_t(before & ~closed);
            for (size_t l = 0; l < levels_.size(); ++l) {
                const FinerTexels& lv = levels_[l];
                const Xform x = level_xform(lv, xform_[q]);
                const BorderTexels& tx = *lv.texels;
                tx.for_each(q, [&](uint32_t t, P2 at) {
                    if ((tx.edges[t] & before) && !(tx.edges[t] & after)) {
                        const P2 ij = apply_index(g_, x, at);
                        B.live[l].remove(key_of(ij.x, ij.y));
                    }
                });
            }
        }
        for (uint32_t f : S.facets) {
            xform_[f] = compose(small_to_big, xform_[f]);
            chart_of_[f] = big;
        }
        for (uint32_t f : S.facets) {
            index_cells(B, f, w);
            B.facets.push_back(f);
        }
        Chart().facets.swap(S.facets);
        vector<PositionClasses>().swap(S.live);
        S.cells.clear();
        vector<Chart::Node>().swap(S.nodes);
    }

    const Mesh& m_;
    const Connectivity& conn_;
    const TexelFrame& frame_;
    const vector<P2>& corners_;
    const BorderTexels& tx_;
    const FilterGeometry& g_;
    const vector<uint8_t>& firewall_;
    vector<FinerTexels> levels_;  // the coarse level (n = 0), then the finer ones
    vector<uint32_t> chart_of_;
    vector<Xform> xform_;
    vector<Chart> charts_;
    i64 cell_size_ = kTexelOne;
};

}  // namespace

Charts coalesce_charts(const Mesh& m, const Connectivity& k, const TexelFrame& frame, const BorderTexels& tx,
                       const Classes& cl, const FilterGeometry& g, const Segmentation& regions, bool enabled,
                       unsigned threads, const Progress& progress, const vector<FinerTexels>& finer) {
    Coalescer co(m, k, frame, tx, cl, g, regions.firewall, finer);
    if (enabled) {
        // Charts never cross a firewall, so each region coalesces on its own:
        // the greedy order restricted to a region's edges, and its result, do
        // not depend on the other regions, and regions run in parallel.
        const size_t nc = m.corner_count(), nr = std::max<size_t>(regions.regions, 1);
        const vector<uint8_t>& firewall = regions.firewall;
        vector<uint32_t> start(nr + 1, 0), edges;
        auto region_of = [&](uint32_t c) {
            return regions.facet_region.empty() ? 0u : regions.facet_region[k.corner_facet[c]];
        };
        auto mergeable = [&](uint32_t c) {
            const int32_t o = k.opposite[c];
            return o >= 0 && uint32_t(o) > c && (firewall.empty() || !firewall[c]);
        };
        for (uint32_t c = 0; c < nc; ++c)
            if (mergeable(c)) ++start[region_of(c) + 1];
        for (size_t r = 0; r < nr; ++r) start[r + 1] += start[r];
        edges.resize(start[nr]);
        {
            vector<uint32_t> fill(start.begin(), start.end() - 1);
            for (uint32_t c = 0; c < nc; ++c)
                if (mergeable(c)) edges[fill[region_of(c)]++] = c;
        }
        parallel_chunks(
            nr, chunk_count(nr, 1, threads), threads,
            [&](size_t, size_t begin, size_t end) {
                Worker w;
                for (size_t r = begin; r < end; ++r) {
                    // Min-heap of (merged size, half-edge); stale entries are
                    // re-queued with their current size, so each edge is tried
                    // once, when it is current.
                    using Entry = std::pair<uint64_t, uint32_t>;
                    std::priority_queue<Entry, vector<Entry>, std::greater<Entry>> heap;
                    for (uint32_t e = start[r]; e < start[r + 1]; ++e) heap.push({1, edges[e]});
                    while (!heap.empty()) {
                        auto [key, c] = heap.top();
                        heap.pop();
                        const uint32_t p = k.corner_facet[c], q = k.corner_facet[uint32_t(k.opposite[c])];
                        const uint32_t cp = co.chart_of(p), cq = co.chart_of(q);
                        if (cp == cq) continue;
                        const uint64_t now = std::min(co.size(cp), co.size(cq));
                        if (now != key) {
                            heap.push({now, c});
                            continue;
                        }
                        co.try_merge(c, p, q, w);
                    }
                    w.failed.clear();
                }
            },
            [&](size_t done, size_t all) { progress("coalesce", double(done) / double(all)); });
    }
    progress("coalesce", 1.0);
    return co.result();
}

}  // namespace iseam
