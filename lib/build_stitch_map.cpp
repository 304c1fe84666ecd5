// Stage 8 (DESIGN §4.8).
#include "build_stitch_map.hpp"

#include "error.hpp"
#include "stitch_map.hpp"

#include <algorithm>

namespace iseam {

StitchMap build_uniform_stitch_map(iseam_filter filter, uint32_t width, uint32_t height, const Classes& classes,
                                   const std::vector<uint32_t>& texel_memory) {
    // Distinct (class, atlas texel) pairs: several facet texels of one chart
    // share an atlas texel.
    std::vector<std::pair<uint32_t, uint32_t>> members(texel_memory.size());
    for (size_t t = 0; t < texel_memory.size(); ++t) members[t] = {classes.of[t], texel_memory[t]};
    std::sort(members.begin(), members.end());
    members.erase(std::unique(members.begin(), members.end()), members.end());

    std::vector<std::pair<uint32_t, uint32_t>> rows;  // (dst, src)
    for (const auto& [cl, mem] : members) {
        const uint32_t src = texel_memory[classes.value_texel[cl]];
        if (mem != src) rows.emplace_back(mem, src);
    }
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
