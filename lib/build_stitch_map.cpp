// Stage 8 (DESIGN §4.8).
#include "build_stitch_map.hpp"

#include "error.hpp"
#include "parallel.hpp"
#include "stitch_map.hpp"

#include <algorithm>

namespace iseam {

StitchMap build_uniform_stitch_map(iseam_filter filter, uint32_t width, uint32_t height, const Mesh& mesh,
                                   const std::vector<P2>& corners, const BorderTexels& texels,
                                   const Classes& classes, const FilterGeometry& g,
                                   const std::vector<Xform>& facet_atlas, unsigned threads) {
    const size_t nf = mesh.facet_count();
    const uint32_t W = width, H = height;
    // Atlas memory index (row * W + column, row 0 the top row) of a texel.
    auto memory_of = [&](uint32_t f, P2 at) {
        const P2 ij = apply_index(g, facet_atlas[f], at);
        ISEAM_CHECK(ij.x >= 0 && ij.y >= 0 && ij.x < W && ij.y < H, ISEAM_STATUS_INTERNAL_ERROR,
                    "texel of facet %u placed outside the atlas at (%lld, %lld)", f, (long long)ij.x, (long long)ij.y);
        return uint32_t((int64_t(H) - 1 - ij.y) * W + ij.x);
    };
    // Pass 1, per class: does it reach two atlas texels? One word a class
    // holds the memory index a member wrote first, with kTwo set once another
    // member's differs; the flag does not depend on the order of the writes.
    // Memory indices are below 2^28 (both sides at most 16384).
    constexpr uint32_t kUnset = 0x7fffffffu, kTwo = 0x80000000u;
    std::vector<std::atomic<uint32_t>> reach(classes.count);
    for (auto& r : reach) r.store(kUnset, std::memory_order_relaxed);
    const size_t chunks = chunk_count(nf, 4096, threads);
    parallel_chunks(nf, chunks, threads, [&](size_t, size_t begin, size_t end) {
        for (uint32_t f = uint32_t(begin); f < end; ++f)
            texels.for_each(f, [&](uint32_t t, P2 at) {
                const uint32_t mem = memory_of(f, at);
                std::atomic<uint32_t>& r = reach[classes.of[t]];
                uint32_t seen = r.load(std::memory_order_relaxed);
                if (seen == kUnset && r.compare_exchange_strong(seen, mem, std::memory_order_relaxed)) return;
                if (!(seen & kTwo) && seen != mem) r.fetch_or(kTwo, std::memory_order_relaxed);
            });
    });
    // Pass 2: the members of those classes, in texel id order per chunk of
    // facets (chunks are in id order), then grouped by class.
    struct Member {
        uint32_t cls, texel, facet, memory;
    };
    std::vector<std::vector<Member>> parts(chunks);
    parallel_chunks(nf, chunks, threads, [&](size_t chunk, size_t begin, size_t end) {
        for (uint32_t f = uint32_t(begin); f < end; ++f)
            texels.for_each(f, [&](uint32_t t, P2 at) {
                const uint32_t cl = classes.of[t];
                if (reach[cl].load(std::memory_order_relaxed) & kTwo) parts[chunk].push_back({cl, t, f, memory_of(f, at)});
            });
    });
    std::vector<std::atomic<uint32_t>>().swap(reach);
    std::vector<Member> members;
    for (auto& p : parts) members.insert(members.end(), p.begin(), p.end()), std::vector<Member>().swap(p);
    std::stable_sort(members.begin(), members.end(), [](const Member& a, const Member& b) { return a.cls < b.cls; });
    std::vector<uint32_t> group{0};  // class groups: members[group[k] .. group[k + 1])
    for (uint32_t k = 1; k <= members.size(); ++k)
        if (k == members.size() || members[k].cls != members[k - 1].cls) group.push_back(k);
    // Each class's distinct atlas texels other than its value texel's become
    // rows; per chunk of classes in parallel, concatenated in order.
    const size_t classes_with_rows = group.size() - 1, class_chunks = chunk_count(classes_with_rows, 4096, threads);
    std::vector<std::vector<std::pair<uint32_t, uint32_t>>> row_parts(class_chunks);  // (dst, src)
    parallel_chunks(classes_with_rows, class_chunks, threads, [&](size_t chunk, size_t begin, size_t end) {
        std::vector<ClassMember> list;
        std::vector<uint32_t> mem;
        for (size_t c = begin; c < end; ++c) {
            list.clear(), mem.clear();
            for (uint32_t k = group[c]; k < group[c + 1]; ++k) {
                list.push_back({members[k].texel, members[k].facet});
                mem.push_back(members[k].memory);
            }
            const uint32_t src = mem[class_value_texel(mesh, corners, texels, g, list.data(), list.size())];
            // Several facet texels of one chart share an atlas texel.
            std::sort(mem.begin(), mem.end());
            mem.erase(std::unique(mem.begin(), mem.end()), mem.end());
            for (uint32_t m : mem)
                if (m != src) row_parts[chunk].emplace_back(m, src);
        }
    });
    std::vector<std::pair<uint32_t, uint32_t>> rows;
    for (auto& p : row_parts)
        rows.insert(rows.end(), p.begin(), p.end()), std::vector<std::pair<uint32_t, uint32_t>>().swap(p);
    std::sort(rows.begin(), rows.end());
    StitchMap map;
    map.filter = filter;
    map.width = width;
    map.height = height;
    StitchLevel level;
    level.width = width;
    level.height = height;
    StitchWave wave;
    wave.dst.reserve(rows.size());
    wave.src.reserve(rows.size());
    wave.offsets.reserve(rows.size() + 1);
    wave.offsets.push_back(0);
    for (const auto& [dst, src] : rows) {
        wave.dst.push_back(dst);
        wave.src.push_back(src);
        wave.weights.push_back(1.0f);
        wave.offsets.push_back(uint32_t(wave.src.size()));
    }
    if (!wave.dst.empty()) level.waves.push_back(std::move(wave));
    map.levels.push_back(std::move(level));
    // A texel written twice would mean two classes share an atlas texel: a
    // coalescing or packing bug, never acceptable output.
    try {
        validate_stitch_map(map);
    } catch (const Error& e) {
        fail(ISEAM_STATUS_INTERNAL_ERROR, std::string("built an invalid stitch map: ") + e.what());
    }
    return map;
}

}  // namespace iseam
