// Stage 8 (DESIGN §4.8).
#include "build/build_stitch_map.hpp"

#include "error.hpp"
#include "map/stitch_map.hpp"

#include <algorithm>

namespace iseam {

StitchMap build_uniform_stitch_map(iseam_filter filter, uint32_t width, uint32_t height, const SeamClasses& seams,
                                   const vector<Xform>& chart_atlas, const FilterGeometry& g) {
    const uint32_t W = width, H = height;
    // Atlas memory index (row * W + column, row 0 the top row) of a chart texel.
    auto memory_of = [&](const ChartTexel& t) {
        const P2 ij = apply_index(g, chart_atlas[t.chart], P2{t.i, t.j});
        ISEAM_CHECK(ij.x >= 0 && ij.y >= 0 && ij.x < W && ij.y < H, ISEAM_STATUS_INTERNAL_ERROR,
                    "texel of chart %u placed outside the atlas at (%lld, %lld)", t.chart, (long long)ij.x,
                    (long long)ij.y);
        return uint32_t((int64_t(H) - 1 - ij.y) * W + ij.x);
    };
    // Charts never share an atlas texel, so a seam class's distinct chart
    // texels are distinct atlas texels.
    vector<std::pair<uint32_t, uint32_t>> rows;  // (dst, src)
    rows.reserve(seams.texel.size() - seams.count());
    for (size_t s = 0; s < seams.count(); ++s) {
        const uint32_t src = memory_of(seams.texel[seams.start[s]]);
        for (uint32_t k = seams.start[s] + 1; k < seams.start[s + 1]; ++k) rows.emplace_back(memory_of(seams.texel[k]), src);
    }
    std::sort(rows.begin(), rows.end());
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
    vector<StitchWave> waves;
    if (!wave.dst.empty()) waves.push_back(std::move(wave));
    return checked_stitch_map(filter, width, height, std::move(waves));
}

StitchMap checked_stitch_map(iseam_filter filter, uint32_t width, uint32_t height, vector<StitchWave> waves) {
    StitchMap map;
    map.filter = filter;
    map.width = width;
    map.height = height;
    StitchLevel level;
    level.width = width;
    level.height = height;
    level.waves = std::move(waves);
    map.levels.push_back(std::move(level));
    // A texel written twice would mean two classes share an atlas texel: a
    // coalescing or packing bug, never acceptable output.
    try {
        validate_stitch_map(map);
    } catch (const Error& e) {
        fail(ISEAM_STATUS_INTERNAL_ERROR, string("built an invalid stitch map: ") + e.what());
    }
    return map;
}

}  // namespace iseam
