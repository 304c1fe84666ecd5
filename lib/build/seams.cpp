// Stage 6b (DESIGN §4.4, §4.8): seam classes.
#include "build/seams.hpp"

#include "build/parallel.hpp"
#include "error.hpp"

#include <algorithm>

namespace iseam {

namespace {

// A member of a seam class, with the key of its chart texel.
struct Member {
    uint64_t key;
    uint32_t cls, texel, facet;
};

// The members of the classes that reach two chart texels, in texel id order.
// Key is the type of the per-class words of the first pass: 32 bits while
// every chart texel key fits, else 64.
template <class Key, class KeyOf>
vector<Member> seam_members(size_t facets, const BorderTexels& tx, const Classes& cl, const KeyOf& key_of,
                            unsigned threads, const vector<uint8_t>& skip) {
    // Pass 1, per class: does it reach two chart texels? One word a class
    // holds the key a member wrote first, with kTwo set once another
    // member's differs; the flag does not depend on the order of the writes.
    constexpr Key kTwo = Key(1) << (8 * sizeof(Key) - 1), kUnset = Key(kTwo - 1);
    vector<std::atomic<Key>> reach(cl.count);
    for (auto& r : reach) r.store(kUnset, std::memory_order_relaxed);
    const size_t chunks = chunk_count(facets, 4096, threads);
    parallel_chunks(facets, chunks, threads, [&](size_t, size_t begin, size_t end) {
        for (uint32_t f = uint32_t(begin); f < end; ++f)
            tx.for_each(f, [&](uint32_t t, P2 at) {
                if (!skip.empty() && skip[cl.of[t]]) return;
                const Key key = Key(key_of(f, at));
                std::atomic<Key>& r = reach[cl.of[t]];
                Key seen = r.load(std::memory_order_relaxed);
                if (seen == kUnset && r.compare_exchange_strong(seen, key, std::memory_order_relaxed)) return;
                if (!(seen & kTwo) && seen != key) r.fetch_or(kTwo, std::memory_order_relaxed);
            });
    });
    // Pass 2: the members of those classes, per chunk of facets (chunks are
    // in id order), concatenated.
    vector<vector<Member>> parts(chunks);
    parallel_chunks(facets, chunks, threads, [&](size_t chunk, size_t begin, size_t end) {
        vector<Member> part;  // filled here, then moved to parts[chunk] (see parallel.hpp)
        for (uint32_t f = uint32_t(begin); f < end; ++f)
            tx.for_each(f, [&](uint32_t t, P2 at) {
                const uint32_t c = cl.of[t];
                if (reach[c].load(std::memory_order_relaxed) & kTwo) part.push_back({key_of(f, at), c, t, f});
            });
        parts[chunk] = std::move(part);
    });
    vector<std::atomic<Key>>().swap(reach);
    size_t n = 0;
    for (const auto& p : parts) n += p.size();
    vector<Member> members;
    members.reserve(n);
    for (auto& p : parts) members.insert(members.end(), p.begin(), p.end()), vector<Member>().swap(p);
    return members;
}

}  // namespace

SeamClasses seam_classes(const Mesh& m, const vector<P2>& corners, const BorderTexels& tx, const Classes& cl,
                         const Charts& charts, const ChartFootprints& footprints, const FilterGeometry& g,
                         unsigned threads, bool wide_keys, const vector<uint8_t>& skip) {
    const size_t nf = m.facet_count(), nc = charts.count;
    // A key per chart texel: the chart's place in the concatenated bounding
    // boxes of all footprints, then the texel's row-major offset in its box.
    vector<uint64_t> base(nc + 1, 0);
    vector<i64> i0(nc, 0), j0(nc, 0), width(nc, 1);
    for (size_t c = 0; c < nc; ++c) {
        const SpanFootprint& fp = footprints.chart[c];
        i64 a = INT64_MAX, b = INT64_MIN;
        for (const Span& s : fp) a = std::min(a, s.a), b = std::max(b, s.b);
        const uint64_t area = fp.empty() ? 0 : uint64_t(b - a + 1) * uint64_t(fp.back().j - fp.front().j + 1);
        if (!fp.empty()) i0[c] = a, j0[c] = fp.front().j, width[c] = b - a + 1;
        ISEAM_CHECK(area < (uint64_t(1) << 62) && base[c] + area < (uint64_t(1) << 62), ISEAM_STATUS_LIMIT_EXCEEDED,
                    "the charts' bounding boxes cover more than 2^62 texels (lower the scale)");
        base[c + 1] = base[c] + area;
    }
    auto key_of = [&](uint32_t f, P2 at) {
        const uint32_t c = charts.facet_chart[f];
        const P2 ij = apply_index(g, charts.facet_xform[f], at);
        return base[c] + uint64_t(ij.y - j0[c]) * uint64_t(width[c]) + uint64_t(ij.x - i0[c]);
    };
    auto texel_of = [&](uint64_t key) {
        const uint32_t c = uint32_t(std::upper_bound(base.begin(), base.end(), key) - base.begin() - 1);
        const uint64_t off = key - base[c];
        return ChartTexel{c, int32_t(i0[c] + i64(off % uint64_t(width[c]))), int32_t(j0[c] + i64(off / uint64_t(width[c])))};
    };
    vector<Member> members = !wide_keys && base[nc] < (uint64_t(1) << 31) - 1
                                      ? seam_members<uint32_t>(nf, tx, cl, key_of, threads, skip)
                                      : seam_members<uint64_t>(nf, tx, cl, key_of, threads, skip);
    // Grouped by class, in texel id order within a class.
    std::sort(members.begin(), members.end(),
              [](const Member& a, const Member& b) { return a.cls != b.cls ? a.cls < b.cls : a.texel < b.texel; });
    vector<uint32_t> group{0};  // class groups: members[group[k] .. group[k + 1])
    for (uint32_t k = 1; k <= members.size(); ++k)
        if (k == members.size() || members[k].cls != members[k - 1].cls) group.push_back(k);

    // Per seam class: the value texel (over all members, in id order), then
    // its distinct chart texels, the value's first. In parallel per chunk of
    // classes, concatenated in order.
    const size_t seams = group.size() - 1, seam_chunks = chunk_count(seams, 4096, threads);
    struct Part {
        vector<uint32_t> sizes, cls;
        vector<ChartTexel> texel;
    };
    vector<Part> parts(seam_chunks);
    parallel_chunks(seams, seam_chunks, threads, [&](size_t chunk, size_t begin, size_t end) {
        vector<ClassMember> list;
        vector<uint64_t> keys;
        Part part;  // filled here, then moved to parts[chunk] (see parallel.hpp)
        for (size_t s = begin; s < end; ++s) {
            list.clear(), keys.clear();
            for (uint32_t k = group[s]; k < group[s + 1]; ++k) {
                list.push_back({members[k].texel, members[k].facet});
                keys.push_back(members[k].key);
            }
            const uint64_t value = keys[class_value_texel(m, corners, tx, g, list.data(), list.size())];
            std::sort(keys.begin(), keys.end());
            keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
            part.texel.push_back(texel_of(value));
            for (uint64_t key : keys)
                if (key != value) part.texel.push_back(texel_of(key));
            part.sizes.push_back(uint32_t(keys.size()));
            part.cls.push_back(members[group[s]].cls);
        }
        parts[chunk] = std::move(part);
    });
    SeamClasses out;
    out.start.push_back(0);
    for (Part& p : parts) {
        for (uint32_t n : p.sizes) out.start.push_back(out.start.back() + n);
        out.texel.insert(out.texel.end(), p.texel.begin(), p.texel.end());
        out.cls.insert(out.cls.end(), p.cls.begin(), p.cls.end());
        p = Part();
    }
    return out;
}

}  // namespace iseam
