// Stage 5 (DESIGN §4.5): adaptive resolution.
#include "build/levels.hpp"

#include "bits.hpp"
#include "build/parallel.hpp"
#include "error.hpp"
#include "radix_sort.hpp"
#include "build/build_stitch_map.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>

namespace iseam {

namespace {

// One-step refinement (DESIGN §4.5) in one dimension: the level l - 1
// indices and weights that give level l's texel index f. Integer-texel
// filters: coarse texel i sits at fine 2i; centred ones: coarse cell i is
// fine cells 2i and 2i + 1.
struct Mask {
    int n = 0;
    i64 index[3];
    float weight[3];
    void add(i64 i, float w) { index[n] = i, weight[n] = w, ++n; }
};

Mask refinement_mask(iseam_filter filter, i64 f) {
    const i64 i = floor_div(f, 2);
    const bool even = f - 2 * i == 0;
    Mask m;
    switch (filter) {
        case ISEAM_FILTER_NEAREST: m.add(i, 1.0f); break;
        case ISEAM_FILTER_BILINEAR:
            if (even) m.add(i, 1.0f);
            else m.add(i, 0.5f), m.add(i + 1, 0.5f);
            break;
        case ISEAM_FILTER_BIQUADRATIC:  // Chaikin
            if (even) m.add(i - 1, 0.25f), m.add(i, 0.75f);
            else m.add(i, 0.75f), m.add(i + 1, 0.25f);
            break;
        default:  // cubic B-spline: vertex and edge points
            if (even) m.add(i - 1, 0.125f), m.add(i, 0.75f), m.add(i + 1, 0.125f);
            else m.add(i, 0.5f), m.add(i + 1, 0.5f);
            break;
    }
    return m;
}

// Does texel t (at ij) of facet p meet the closed edge from corner c? The
// test of compute_classes.
bool meets_edge(const Mesh& m, const Connectivity& k, const vector<P2>& corners, const BorderTexels& tx,
                const FilterGeometry& g, uint32_t p, uint32_t c, uint32_t t, P2 ij) {
    const uint8_t bit = edge_bit(c - m.facet_offsets[p]);
    const bool all = !tx.simple[p];
    if (!all && !(tx.edges[t] & bit)) return false;
    if (!all && bit != 0x80) return true;
    return square_meets_segment(texel_centre(g, ij.x, ij.y), g.half_width, g.closed, corners[c], corners[k.next[c]]);
}

// One chunk's share of a CSR list built on the pool (weighted terms per
// class), appended in chunk order.
struct ChunkTerms {
    vector<uint32_t> cls, count;                // per class of the chunk that has terms
    vector<std::pair<uint32_t, float>> list;    // their terms, in class order
    void add(uint32_t c, size_t first) { cls.push_back(c), count.push_back(uint32_t(list.size() - first)); }
};

}  // namespace

TexelFrame scale_frame(const TexelFrame& base, unsigned l) {
    TexelFrame t;
    const i64 s = i64(1) << l, limit = kTexelLimit * kTexelOne / s;
    t.corners.resize(base.corners.size());
    for (size_t c = 0; c < t.corners.size(); ++c) {
        const P2 x = base.corners[c];
        ISEAM_CHECK(abs64(x.x) < limit && abs64(x.y) < limit, ISEAM_STATUS_LIMIT_EXCEEDED,
                    "corner %zu lies beyond 2^30 texels from the origin at facet level %u; lower the scale or the "
                    "levels",
                    c, l);
        t.corners[c] = {x.x * s, x.y * s};
    }
    t.transition.resize(base.transition.size());
    for (size_t c = 0; c < t.transition.size(); ++c) {
        const Xform& x = base.transition[c];
        t.transition[c] = {x.r, x.tx * s, x.ty * s};
    }
    return t;
}

AdaptiveTexels adaptive_texels(const Mesh& m, const Connectivity& k, const TexelFrame& base,
                               const vector<uint8_t>& levels, const FilterGeometry& g, unsigned threads,
                               const Progress& progress) {
    const size_t nf = m.facet_count();
    const unsigned top = *std::max_element(levels.begin(), levels.end());
    AdaptiveTexels out;
    struct Level {
        TexelFrame frame;
        BorderTexels texels;
        Classes classes;
    };
    vector<Level> lv(top + 1);
    out.offset.push_back(0);
    for (unsigned l = 0; l <= top; ++l) {
        vector<uint8_t> active(nf);
        for (size_t f = 0; f < nf; ++f) active[f] = levels[f] >= l;
        lv[l].frame = scale_frame(base, l);
        lv[l].texels = border_texels(m, lv[l].frame.corners, g, threads, progress, active);
        lv[l].classes = compute_classes(m, k, lv[l].frame, lv[l].texels, g, threads, progress,
                                        PointSets::automatic, active);
        out.offset.push_back(out.offset.back() + uint32_t(lv[l].classes.count));
        out.constrained_inner_classes += lv[l].classes.constrained_inner_classes;
        out.constrained_inner_texels += lv[l].classes.constrained_inner_texels;
    }
    const uint32_t classes = out.offset.back();

    // Determined classes, and per class the member that gives its formula:
    // the smallest texel id meeting an edge to a lower level.
    out.determined.assign(classes, 0);
    out.determined_index.assign(classes, UINT32_MAX);
    out.formula_start.push_back(0);
    for (unsigned l = 1; l <= top; ++l) {
        const Level& L = lv[l];
        vector<std::atomic<uint32_t>> source(L.classes.count);
        for (auto& s : source) s.store(UINT32_MAX, std::memory_order_relaxed);
        const size_t chunks = chunk_count(nf, 4096, threads);
        parallel_chunks(nf, chunks, threads, [&](size_t, size_t begin, size_t end) {
            for (uint32_t p = uint32_t(begin); p < end; ++p) {
                if (levels[p] < l) continue;
                for (uint32_t c = m.facet_offsets[p]; c < m.facet_offsets[p + 1]; ++c) {
                    const int32_t o = k.opposite[c];
                    if (o < 0 || levels[k.corner_facet[uint32_t(o)]] >= l) continue;
                    L.texels.for_each(p, [&](uint32_t t, P2 ij) {
                        if (!meets_edge(m, k, L.frame.corners, L.texels, g, p, c, t, ij)) return;
                        std::atomic<uint32_t>& s = source[L.classes.of[t]];
                        uint32_t seen = s.load(std::memory_order_relaxed);
                        while (t < seen && !s.compare_exchange_weak(seen, t, std::memory_order_relaxed)) {
                        }
                    });
                }
            }
        });
        // Each determined class's formula, in chunks of class ids on the
        // pool, appended in chunk order.
        const Level& C = lv[l - 1];
        const size_t nc = L.classes.count, parts = chunk_count(nc, 4096, threads);
        vector<ChunkTerms> part(parts);
        parallel_chunks(nc, parts, threads, [&](size_t chunk, size_t begin, size_t end) {
            ChunkTerms F;  // filled here, then moved to part[chunk] (see parallel.hpp)
            uint32_t p = 0;  // the facet of the last source: the next one is often the same or just after
            for (uint32_t cls = uint32_t(begin); cls < end; ++cls) {
                const uint32_t t = source[cls].load(std::memory_order_relaxed);
                if (t == UINT32_MAX) continue;
                p = L.texels.facet_near(t, p);
                const P2 ij = L.texels.at(p, t);
                const Mask mx = refinement_mask(g.filter, ij.x), my = refinement_mask(g.filter, ij.y);
                const size_t first = F.list.size();
                for (int b = 0; b < my.n; ++b)
                    for (int a = 0; a < mx.n; ++a) {
                        const int32_t u = C.texels.find(p, mx.index[a], my.index[b]);
                        ISEAM_CHECK(u >= 0, ISEAM_STATUS_INTERNAL_ERROR,
                                    "facet %u: texel (%lld, %lld) of level %u refines texel (%lld, %lld) of level %u, "
                                    "which is not a border texel there",
                                    p, (long long)ij.x, (long long)ij.y, l, (long long)mx.index[a],
                                    (long long)my.index[b], l - 1);
                        const uint32_t h = out.offset[l - 1] + C.classes.of[uint32_t(u)];
                        const float w = mx.weight[a] * my.weight[b];
                        bool merged = false;
                        for (size_t q = first; q < F.list.size() && !merged; ++q)
                            if (F.list[q].first == h) F.list[q].second += w, merged = true;
                        if (!merged) F.list.push_back({h, w});
                    }
                F.add(cls, first);
            }
            part[chunk] = std::move(F);
        });
        size_t determined = 0, terms = 0;
        for (const ChunkTerms& F : part) determined += F.cls.size(), terms += F.list.size();
        out.formula_start.reserve(out.formula_start.size() + determined);
        out.formula.reserve(out.formula.size() + terms);
        for (const ChunkTerms& F : part) {
            for (size_t i = 0; i < F.cls.size(); ++i) {
                const uint32_t global = out.offset[l] + F.cls[i];
                out.determined[global] = 1;
                out.determined_index[global] = uint32_t(out.formula_start.size() - 1);
                out.formula_start.push_back(out.formula_start.back() + F.count[i]);
            }
            out.formula.insert(out.formula.end(), F.list.begin(), F.list.end());
        }
        progress("levels", double(l) / top);
    }

    // Real texels: facet f's own level. Offsets first, then the facets'
    // copies in chunks on the pool (each writes only its facets' ranges).
    BorderTexels& R = out.texels;
    R.first.assign(nf + 1, 0);
    R.run_first.assign(nf + 1, 0);
    R.simple.assign(nf, 0);
    for (uint32_t f = 0; f < nf; ++f) {
        const BorderTexels& T = lv[levels[f]].texels;
        R.first[f + 1] = R.first[f] + (T.first[f + 1] - T.first[f]);
        R.run_first[f + 1] = R.run_first[f] + (T.run_first[f + 1] - T.run_first[f]);
    }
    R.edges.resize(R.first[nf]);
    R.runs.resize(R.run_first[nf]);
    vector<uint32_t> labels(R.first[nf]);
    out.frame.corners.resize(m.corner_count());
    out.frame.transition.resize(m.corner_count());
    parallel_chunks(nf, chunk_count(nf, 4096, threads), threads, [&](size_t, size_t begin, size_t end) {
        for (uint32_t f = uint32_t(begin); f < end; ++f) {
            const Level& L = lv[levels[f]];
            const BorderTexels& T = L.texels;
            R.simple[f] = T.simple[f];
            const uint32_t shift = R.first[f] - T.first[f];
            for (uint32_t r = T.run_first[f], o = R.run_first[f]; r < T.run_first[f + 1]; ++r, ++o)
                R.runs[o] = {T.runs[r].i, T.runs[r].j, T.runs[r].start + shift};
            for (uint32_t t = T.first[f], o = R.first[f]; t < T.first[f + 1]; ++t, ++o) {
                R.edges[o] = T.edges[t];
                labels[o] = out.offset[levels[f]] + L.classes.of[t];
            }
            for (uint32_t c = m.facet_offsets[f]; c < m.facet_offsets[f + 1]; ++c) {
                out.frame.corners[c] = L.frame.corners[c];
                out.frame.transition[c] = L.frame.transition[c];
            }
        }
    });
    R.runs.push_back({0, 0, uint32_t(R.edges.size())});
    out.classes.of = Labels::of(labels);
    out.classes.count = classes;
    out.classes.constrained_inner_classes = out.constrained_inner_classes;
    out.classes.constrained_inner_texels = out.constrained_inner_texels;
    return out;
}

StitchMap adaptive_stitch_map(iseam_filter filter, uint32_t W, uint32_t H, const Mesh& m, const AdaptiveTexels& at,
                              const SeamClasses& seams, const Placement& place, const FilterGeometry& g,
                              unsigned threads, AdaptiveRows& stats) {
    const size_t nf = m.facet_count();
    const uint32_t classes = at.offset.back();
    constexpr uint32_t kNone = UINT32_MAX;
    auto memory_of = [&](uint32_t f, P2 ij) {
        const P2 a = apply_index(g, place.facet_atlas[f], ij);
        ISEAM_CHECK(a.x >= 0 && a.y >= 0 && a.x < W && a.y < H, ISEAM_STATUS_INTERNAL_ERROR,
                    "texel of facet %u placed outside the atlas at (%lld, %lld)", f, (long long)a.x, (long long)a.y);
        return uint32_t((int64_t(H) - 1 - a.y) * W + a.x);
    };
    auto memory_of_chart = [&](const ChartTexel& t) {
        const P2 a = apply_index(g, place.chart_atlas[t.chart], P2{t.i, t.j});
        return uint32_t((int64_t(H) - 1 - a.y) * W + a.x);
    };
    // The atlas texel holding each class's value: the seam classes' value
    // texel, else the one chart texel all real members share. Determined
    // classes: the smallest atlas texel of their real members (rows write
    // them all), and the (dst, class) of every real member.
    vector<uint32_t> value(classes, kNone);
    vector<std::pair<uint32_t, uint32_t>> writes;
    for (uint32_t f = 0; f < nf; ++f)
        at.texels.for_each(f, [&](uint32_t t, P2 ij) {
            const uint32_t c = at.classes.of[t], a = memory_of(f, ij);
            if (at.determined[c]) {
                writes.push_back({a, c});
                value[c] = std::min(value[c], a);
            } else if (value[c] == kNone) {
                value[c] = a;
            }
        });
    for (size_t s = 0; s < seams.count(); ++s) value[seams.cls[s]] = memory_of_chart(seams.texel[seams.start[s]]);
    // By atlas texel; a texel's entries are all equal unless two classes share it.
    radix_sort(writes, [](const std::pair<uint32_t, uint32_t>& w) { return w.first; }, W * H - 1);
    writes.erase(std::unique(writes.begin(), writes.end()), writes.end());
    for (size_t i = 1; i < writes.size(); ++i)
        ISEAM_CHECK(writes[i].first != writes[i - 1].first, ISEAM_STATUS_INTERNAL_ERROR,
                    "atlas texel %u holds two determined classes", writes[i].first);

    // Each determined class's terms over atlas texels: a determined class
    // with real texels is read where a row writes it (one wave later), one
    // without is expanded (its own terms, weights multiplied); any other class
    // is read at its value texel. Terms of a class of level l lie below l, so
    // classes level by level find their terms' waves known.
    // As CSR over determined classes (their index order is class order).
    vector<uint32_t> term_start{0};
    vector<std::pair<uint32_t, float>> term_list;
    term_start.reserve(at.formula_start.size());
    term_list.reserve(at.formula.size());
    // Classes of one level do not read each other: each level's classes run
    // in chunks on the pool, appended in chunk order.
    vector<uint32_t> wave(classes, 0);
    for (size_t l = 0; l + 1 < at.offset.size(); ++l) {
        const uint32_t lo = at.offset[l], hi = at.offset[l + 1];
        const size_t parts = chunk_count(hi - lo, 4096, threads);
        vector<ChunkTerms> part(parts);
        parallel_chunks(hi - lo, parts, threads, [&](size_t chunk, size_t begin, size_t end) {
            ChunkTerms T;  // filled here, then moved to part[chunk] (see parallel.hpp)
            vector<std::pair<uint32_t, float>> stack, out;
            for (uint32_t c = lo + uint32_t(begin); c < lo + end; ++c) {
                if (!at.determined[c]) continue;
                out.clear();
                // Depth-first over formulas without real texels.
                stack.assign(1, {c, 1.0f});
                uint32_t w = 0;
                while (!stack.empty()) {
                    const auto [cls, weight] = stack.back();
                    stack.pop_back();
                    const uint32_t di = at.determined_index[cls];
                    for (uint32_t q = at.formula_start[di]; q < at.formula_start[di + 1]; ++q) {
                        const uint32_t h = at.formula[q].first;
                        const float wh = weight * at.formula[q].second;
                        ISEAM_CHECK(h < lo, ISEAM_STATUS_INTERNAL_ERROR, "class %u refines class %u of no lower level",
                                    cls, h);
                        if (at.determined[h] && value[h] == kNone) {
                            stack.push_back({h, wh});
                            continue;
                        }
                        ISEAM_CHECK(value[h] != kNone, ISEAM_STATUS_INTERNAL_ERROR,
                                    "class %u is read by a refinement but has no atlas texel", h);
                        if (at.determined[h]) w = std::max(w, wave[h] + 1);
                        out.push_back({value[h], wh});
                    }
                }
                std::sort(out.begin(), out.end());
                size_t n = 0;
                for (size_t q = 0; q < out.size(); ++q) {
                    if (n > 0 && out[n - 1].first == out[q].first) out[n - 1].second += out[q].second;
                    else out[n++] = out[q];
                }
                // (A row of no terms would read as a copy: see Row.)
                ISEAM_CHECK(n > 0, ISEAM_STATUS_INTERNAL_ERROR, "class %u refines to no texel", c);
                ISEAM_CHECK(n <= ISEAM_MAX_ROW_TERMS, ISEAM_STATUS_LIMIT_EXCEEDED,
                            "a refined texel reads %zu texels, more than %u; use fewer level differences between "
                            "neighbours",
                            n, ISEAM_MAX_ROW_TERMS);
                const size_t first = T.list.size();
                T.list.insert(T.list.end(), out.begin(), out.begin() + ptrdiff_t(n));
                T.add(c, first);
                wave[c] = w;
            }
            part[chunk] = std::move(T);
        });
        for (const ChunkTerms& T : part) {
            for (size_t i = 0; i < T.cls.size(); ++i) {
                ISEAM_CHECK(at.determined_index[T.cls[i]] == term_start.size() - 1, ISEAM_STATUS_INTERNAL_ERROR,
                            "determined classes out of order");
                term_start.push_back(term_start.back() + T.count[i]);
            }
            term_list.insert(term_list.end(), T.list.begin(), T.list.end());
        }
    }

    // Rows, wave by wave, each sorted by destination: copies in wave 0.
    struct Row {
        uint32_t wave, dst;
        uint32_t first, terms;  // terms 0: a copy from texel `first`, else term_list[first, first + terms)
    };
    // `writes` are in destination order already: their rows are dealt to
    // their waves in that order, and the seams' copies, sorted on their own,
    // merged into wave 0 (a copy first where both have one destination,
    // which checked_stitch_map refuses): the order of a stable sort of all
    // rows by destination, then by wave.
    vector<Row> copies;
    copies.reserve(seams.texel.size() - seams.count());
    for (size_t s = 0; s < seams.count(); ++s) {
        const uint32_t src = value[seams.cls[s]];
        for (uint32_t q = seams.start[s] + 1; q < seams.start[s + 1]; ++q)
            copies.push_back({0, memory_of_chart(seams.texel[q]), src, 0});
    }
    radix_sort(copies, [](const Row& r) { return r.dst; }, W * H - 1);
    // The determined rows dealt to their waves in `writes` order, in chunks
    // of writes on the pool: each chunk counts its rows per wave, then puts
    // them where the counts before it end (their lookups by class are cache
    // misses, a few per row).
    const size_t nw = writes.size(), deal_chunks = chunk_count(nw, 65536, threads);
    vector<vector<size_t>> deal(deal_chunks);  // per chunk and wave: its rows, then where the first goes
    parallel_chunks(nw, deal_chunks, threads, [&](size_t chunk, size_t begin, size_t end) {
        vector<size_t> n;
        for (size_t i = begin; i < end; ++i) {
            const uint32_t w = wave[writes[i].second];
            if (w >= n.size()) n.resize(w + 1, 0);
            ++n[w];
        }
        deal[chunk] = std::move(n);
    });
    size_t waves_used = 1;
    for (const vector<size_t>& n : deal) waves_used = std::max(waves_used, n.size());
    vector<size_t> wave_begin(waves_used + 1, 0);  // rows of wave w: [wave_begin[w], wave_begin[w + 1])
    wave_begin[1] = copies.size();
    for (vector<size_t>& n : deal) {
        n.resize(waves_used, 0);
        for (size_t w = 0; w < waves_used; ++w) wave_begin[w + 1] += n[w];
    }
    for (size_t w = 1; w < wave_begin.size(); ++w) wave_begin[w] += wave_begin[w - 1];
    // Wave 0's determined rows go to first_wave (merged with the copies below), the others to rows.
    vector<size_t> next(waves_used);
    next[0] = 0;
    for (size_t w = 1; w < waves_used; ++w) next[w] = wave_begin[w];
    for (vector<size_t>& n : deal)  // counts become positions
        for (size_t w = 0; w < waves_used; ++w) std::swap(n[w], next[w]), next[w] += n[w];
    vector<Row> rows(wave_begin.back()), first_wave(next[0]);
    parallel_chunks(nw, deal_chunks, threads, [&](size_t chunk, size_t begin, size_t end) {
        vector<size_t>& to = deal[chunk];
        for (size_t i = begin; i < end; ++i) {
            const auto& [dst, c] = writes[i];
            const uint32_t d = at.determined_index[c];
            const Row r{wave[c], dst, term_start[d], term_start[d + 1] - term_start[d]};
            if (r.wave == 0) first_wave[to[0]++] = r;
            else rows[to[r.wave]++] = r;
        }
    });
    std::merge(copies.begin(), copies.end(), first_wave.begin(), first_wave.end(), rows.begin(),
               [](const Row& a, const Row& b) { return a.dst < b.dst; });
    // Each wave's arrays sized from the rows' term counts, then filled in
    // chunks of rows on the pool.
    vector<StitchWave> waves;
    for (size_t i = 0; i < rows.size();) {
        StitchWave sw;
        const uint32_t w = rows[i].wave;
        size_t end = i;
        sw.offsets.push_back(0);
        for (; end < rows.size() && rows[end].wave == w; ++end)
            sw.offsets.push_back(sw.offsets.back() + std::max(rows[end].terms, 1u));
        const Row* wr = &rows[i];
        const size_t n = end - i, chunks = chunk_count(n, 16384, threads);
        sw.dst.resize(n), sw.src.resize(sw.offsets.back()), sw.weights.resize(sw.offsets.back());
        vector<AdaptiveRows> counts(chunks);
        parallel_chunks(n, chunks, threads, [&](size_t chunk, size_t begin, size_t stop) {
            AdaptiveRows count;
            for (size_t j = begin; j < stop; ++j) {
                // Rows go in texel order, their terms lie in class order: fetch ahead.
                if (j + 16 < stop && wr[j + 16].terms) prefetch(&term_list[wr[j + 16].first]);
                const Row& r = wr[j];
                const uint32_t o = sw.offsets[j];
                sw.dst[j] = r.dst;
                if (r.terms == 0) {
                    sw.src[o] = r.first, sw.weights[o] = 1.0f;
                    continue;
                }
                for (uint32_t q = 0; q < r.terms; ++q)
                    sw.src[o + q] = term_list[r.first + q].first, sw.weights[o + q] = term_list[r.first + q].second;
                if (r.terms > 1 || term_list[r.first].second != 1.0f)
                    ++count.weighted_rows, count.weighted_terms += r.terms;
            }
            counts[chunk] = count;
        });
        for (const AdaptiveRows& c : counts) stats.weighted_rows += c.weighted_rows, stats.weighted_terms += c.weighted_terms;
        waves.push_back(std::move(sw));
        i = end;
    }
    return checked_stitch_map(filter, W, H, std::move(waves));
}

namespace {

// Per facet: world units per grid unit, the square root of its 3D area over
// its GPP area (0 for a facet of no GPP area).
vector<double> surface_per_grid(const Mesh& m, const Gpp& gpp, vector<double>& gpp_area) {
    const size_t nf = m.facet_count();
    vector<double> s(nf, 0);
    gpp_area.assign(nf, 0);
    const double unit = double(kFixedOne);
    for (size_t f = 0; f < nf; ++f) {
        const uint32_t b = m.facet_offsets[f], e = m.facet_offsets[f + 1];
        double area3 = 0;
        i128 twice = 0;
        const double* o = &m.positions[3 * size_t(m.corners[b])];
        for (uint32_t c = b + 1; c + 1 < e; ++c) {
            const double* p = &m.positions[3 * size_t(m.corners[c])];
            const double* q = &m.positions[3 * size_t(m.corners[c + 1])];
            const double u[3] = {p[0] - o[0], p[1] - o[1], p[2] - o[2]}, v[3] = {q[0] - o[0], q[1] - o[1], q[2] - o[2]};
            const double x = u[1] * v[2] - u[2] * v[1], y = u[2] * v[0] - u[0] * v[2], z = u[0] * v[1] - u[1] * v[0];
            area3 += std::sqrt(x * x + y * y + z * z) / 2;
            twice += orient(gpp.fixed_uv[b], gpp.fixed_uv[c], gpp.fixed_uv[c + 1]);
        }
        gpp_area[f] = std::fabs(double(twice)) / 2 / unit / unit;
        s[f] = gpp_area[f] > 0 ? std::sqrt(area3 / gpp_area[f]) : 0;
    }
    return s;
}

// The smallest level r <= top with s / 2^r <= target (0 when s is 0).
uint8_t level_for(double s, double target, uint32_t top) {
    uint32_t r = 0;
    while (r < top && s > target * double(1u << r)) ++r;
    return uint8_t(r);
}

}  // namespace

vector<uint8_t> facet_levels(const Mesh& m, const Gpp& gpp, const vector<uint32_t>& input_offsets,
                             size_t input_facets, const BuildOptions& o, uint32_t k) {
    const size_t nf = m.facet_count();
    vector<uint8_t> levels(nf, 0);
    if (!o.facet_levels.empty()) {
        ISEAM_CHECK(o.facet_levels.size() == input_facets, ISEAM_STATUS_INVALID_ARGUMENT,
                    "facet_levels has %zu entries, the mesh has %zu facets", o.facet_levels.size(), input_facets);
        for (size_t f = 0; f < input_facets; ++f)
            ISEAM_CHECK(o.facet_levels[f] <= o.max_level, ISEAM_STATUS_INVALID_ARGUMENT,
                        "facet %zu has level %u, above max_level %u", f, unsigned(o.facet_levels[f]), o.max_level);
        if (input_offsets.empty()) {
            levels = o.facet_levels;
        } else {
            // One quad per input corner, in corner order (split_into_quads).
            for (size_t f = 0; f < input_facets; ++f)
                for (uint32_t q = input_offsets[f]; q < input_offsets[f + 1]; ++q) levels[q] = o.facet_levels[f];
        }
    } else if (o.texel_density > 0) {
        vector<double> area;
        const vector<double> s = surface_per_grid(m, gpp, area);
        // Level-0 spacing on the surface is s / k world units; at most 1 / density.
        const double target = double(k) / o.texel_density;
        for (size_t f = 0; f < nf; ++f) levels[f] = level_for(s[f], target, o.max_level);
    }
    return levels;
}

vector<uint8_t> automatic_density_levels(const Mesh& m, const Gpp& gpp, const BuildOptions& o) {
    vector<double> area;
    const vector<double> s = surface_per_grid(m, gpp, area);
    vector<uint32_t> order(s.size());
    for (uint32_t f = 0; f < order.size(); ++f) order[f] = f;
    std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return s[a] != s[b] ? s[a] < s[b] : a < b; });
    double total = 0, run = 0, median = 0;
    for (double a : area) total += a;
    for (uint32_t f : order) {
        run += area[f];
        if (run >= total / 2) {
            median = s[f];
            break;
        }
    }
    vector<uint8_t> levels(s.size(), 0);
    for (size_t f = 0; f < s.size(); ++f) levels[f] = median > 0 ? level_for(s[f], median, o.max_level) : 0;
    return levels;
}

}  // namespace iseam
