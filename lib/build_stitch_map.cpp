// Stage 8 (DESIGN §4.8).
#include "build_stitch_map.hpp"

#include "error.hpp"
#include "parallel.hpp"
#include "stitch_map.hpp"

#include <algorithm>

namespace iseam {

StitchMap build_uniform_stitch_map(iseam_filter filter, uint32_t width, uint32_t height, const Classes& classes,
                                   const std::vector<uint32_t>& texel_memory,
                                   const std::function<uint32_t(uint32_t)>& value_texel, unsigned threads) {
    // Each class's distinct atlas texels other than its value texel's become
    // rows; found per chunk of classes in parallel, concatenated in order.
    const size_t chunks = chunk_count(classes.count, 16384, threads);
    std::vector<std::vector<std::pair<uint32_t, uint32_t>>> parts(chunks);  // (dst, src)
    parallel_chunks(classes.count, chunks, threads, [&](size_t chunk, size_t begin, size_t end) {
        std::vector<uint32_t> mem;
        for (size_t cl = begin; cl < end; ++cl) {
            const uint32_t b = classes.member_start[cl], e = classes.member_start[cl + 1];
            if (e - b < 2) continue;
            // Several facet texels of one chart share an atlas texel.
            mem.clear();
            for (uint32_t k = b; k < e; ++k) mem.push_back(texel_memory[classes.members[k]]);
            std::sort(mem.begin(), mem.end());
            mem.erase(std::unique(mem.begin(), mem.end()), mem.end());
            if (mem.size() < 2) continue;
            const uint32_t src = texel_memory[value_texel(uint32_t(cl))];
            for (uint32_t m : mem)
                if (m != src) parts[chunk].emplace_back(m, src);
        }
    });
    std::vector<std::pair<uint32_t, uint32_t>> rows;
    for (auto& p : parts) rows.insert(rows.end(), p.begin(), p.end()), std::vector<std::pair<uint32_t, uint32_t>>().swap(p);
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
