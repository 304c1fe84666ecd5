#include "runtime/regions.hpp"

#include "error.hpp"

#include <algorithm>
#include <utility>

namespace iseam {

RegionIndex::RegionIndex(const StitchLevel& level)
    : width_(level.width), tiles_x_((level.width + (1u << kTileShift) - 1) >> kTileShift) {
    const uint32_t tiles_y = (level.height + (1u << kTileShift) - 1) >> kTileShift;
    const size_t tiles = size_t(tiles_x_) * tiles_y;
    wave_begin_.push_back(0);
    for (const StitchWave& w : level.waves) wave_begin_.push_back(wave_begin_.back() + uint32_t(w.dst.size()));
    auto tile_of = [&](uint32_t index) {
        return (index / width_ >> kTileShift) * tiles_x_ + ((index % width_) >> kTileShift);
    };

    // Rows by tile, in two passes over each row's distinct tiles (count, fill);
    // rows visited in ascending order, so each tile's list is ascending.
    vector<uint32_t> row_tiles;
    auto each_row = [&](auto&& f) {
        uint32_t g = 0;
        for (const StitchWave& w : level.waves)
            for (size_t r = 0; r < w.dst.size(); ++r, ++g) {
                row_tiles.assign(1, tile_of(w.dst[r]));
                for (uint32_t k = w.offsets[r]; k < w.offsets[r + 1]; ++k) row_tiles.push_back(tile_of(w.src[k]));
                std::sort(row_tiles.begin(), row_tiles.end());
                row_tiles.erase(std::unique(row_tiles.begin(), row_tiles.end()), row_tiles.end());
                f(g);
            }
    };
    tile_offsets_.assign(tiles + 1, 0);
    each_row([&](uint32_t) {
        for (uint32_t t : row_tiles) ++tile_offsets_[t + 1];
    });
    for (size_t t = 0; t < tiles; ++t) tile_offsets_[t + 1] += tile_offsets_[t];
    tile_rows_.resize(tile_offsets_.back());
    vector<uint32_t> fill(tile_offsets_.begin(), tile_offsets_.end() - 1);
    each_row([&](uint32_t g) {
        for (uint32_t t : row_tiles) tile_rows_[fill[t]++] = g;
    });

    // Dependencies: the row that writes each texel (at most one per level),
    // then for every source it finds, an edge writer -> reader.
    vector<std::pair<uint32_t, uint32_t>> writer;  // (texel, global row), by texel
    writer.reserve(wave_begin_.back());
    {
        uint32_t g = 0;
        for (const StitchWave& w : level.waves)
            for (uint32_t d : w.dst) writer.emplace_back(d, g++);
    }
    std::sort(writer.begin(), writer.end());
    vector<std::pair<uint32_t, uint32_t>> edges;  // (writer row, reader row)
    uint32_t g = 0;
    for (const StitchWave& w : level.waves)
        for (size_t r = 0; r < w.dst.size(); ++r, ++g)
            for (uint32_t k = w.offsets[r]; k < w.offsets[r + 1]; ++k) {
                const auto it = std::lower_bound(writer.begin(), writer.end(), std::make_pair(w.src[k], 0u));
                if (it != writer.end() && it->first == w.src[k]) edges.emplace_back(it->second, g);
            }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    dep_offsets_.assign(size_t(wave_begin_.back()) + 1, 0);
    for (const auto& e : edges) ++dep_offsets_[e.first + 1];
    for (size_t r = 0; r + 1 < dep_offsets_.size(); ++r) dep_offsets_[r + 1] += dep_offsets_[r];
    dep_rows_.resize(edges.size());
    for (size_t i = 0; i < edges.size(); ++i) dep_rows_[i] = edges[i].second;  // edges sorted by writer
}

vector<WaveRows> RegionIndex::select(const StitchLevel& level, const vector<TexelRect>& rects) const {
    auto inside = [&](uint32_t index) {
        const uint32_t x = index % width_, y = index / width_;
        for (const TexelRect& r : rects)
            if (x - r.x < r.width && y - r.y < r.height) return true;  // unsigned: x >= r.x and x < r.x + width
        return false;
    };
    auto wave_of = [&](uint32_t g) {
        return uint32_t(std::upper_bound(wave_begin_.begin(), wave_begin_.end(), g) - wave_begin_.begin()) - 1;
    };
    auto touches = [&](uint32_t g) {
        const uint32_t w = wave_of(g), r = g - wave_begin_[w];
        const StitchWave& wave = level.waves[w];
        if (inside(wave.dst[r])) return true;
        for (uint32_t k = wave.offsets[r]; k < wave.offsets[r + 1]; ++k)
            if (inside(wave.src[k])) return true;
        return false;
    };

    // Seeds: rows listed in a tile a rect overlaps that have a texel in a rect.
    vector<uint32_t> pending;
    for (const TexelRect& r : rects) {
        if (r.width == 0 || r.height == 0) continue;
        const uint32_t tx0 = r.x >> kTileShift, tx1 = (r.x + r.width - 1) >> kTileShift;
        const uint32_t ty0 = r.y >> kTileShift, ty1 = (r.y + r.height - 1) >> kTileShift;
        for (uint32_t ty = ty0; ty <= ty1; ++ty)
            for (uint32_t tx = tx0; tx <= tx1; ++tx) {
                const size_t t = size_t(ty) * tiles_x_ + tx;
                pending.insert(pending.end(), tile_rows_.begin() + tile_offsets_[t],
                               tile_rows_.begin() + tile_offsets_[t + 1]);
            }
    }
    std::sort(pending.begin(), pending.end());
    pending.erase(std::unique(pending.begin(), pending.end()), pending.end());
    pending.erase(std::remove_if(pending.begin(), pending.end(), [&](uint32_t g) { return !touches(g); }),
                  pending.end());

    // Closure, wave by wave: a selected row's readers (all in later waves)
    // join the pending rows, which stay sorted from the current wave on.
    vector<WaveRows> out(level.waves.size());
    size_t i = 0;
    for (size_t w = 0; w < level.waves.size(); ++w) {
        std::sort(pending.begin() + std::ptrdiff_t(i), pending.end());
        pending.erase(std::unique(pending.begin() + std::ptrdiff_t(i), pending.end()), pending.end());
        for (; i < pending.size() && pending[i] < wave_begin_[w + 1]; ++i) {
            const uint32_t g = pending[i];
            out[w].push_back(g - wave_begin_[w]);
            pending.insert(pending.end(), dep_rows_.begin() + dep_offsets_[g], dep_rows_.begin() + dep_offsets_[g + 1]);
        }
    }
    return out;
}

vector<TexelRect> checked_rects(const iseam_rect* rects, size_t count, uint32_t width, uint32_t height,
                                const char* what) {
    ISEAM_CHECK(rects != nullptr || count == 0, ISEAM_STATUS_INVALID_ARGUMENT, "%s: rects is NULL, count %zu", what,
                count);
    vector<TexelRect> out(count);
    for (size_t i = 0; i < count; ++i) {
        const iseam_rect& r = rects[i];
        ISEAM_CHECK(uint64_t(r.x) + r.width <= width && uint64_t(r.y) + r.height <= height,
                    ISEAM_STATUS_INVALID_ARGUMENT,
                    "%s: rectangle %zu (x %u, y %u, %u x %u) is not inside the %ux%u image", what, i, r.x, r.y,
                    r.width, r.height, width, height);
        out[i] = {r.x, r.y, r.width, r.height};
    }
    return out;
}

StitchLevel select_rows(const StitchLevel& level, const vector<WaveRows>& rows) {
    StitchLevel out;
    out.width = level.width;
    out.height = level.height;
    for (size_t w = 0; w < level.waves.size(); ++w) {
        if (rows[w].empty()) continue;  // an empty wave orders nothing
        const StitchWave& in = level.waves[w];
        StitchWave s;
        s.offsets.push_back(0);
        for (uint32_t r : rows[w]) {
            s.dst.push_back(in.dst[r]);
            s.src.insert(s.src.end(), in.src.begin() + in.offsets[r], in.src.begin() + in.offsets[r + 1]);
            s.weights.insert(s.weights.end(), in.weights.begin() + in.offsets[r],
                             in.weights.begin() + in.offsets[r + 1]);
            s.offsets.push_back(uint32_t(s.src.size()));
        }
        out.waves.push_back(std::move(s));
    }
    return out;
}

const RegionIndex& RegionIndexCache::get(const StitchMap& map, uint32_t level) const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (levels_.size() < map.levels.size()) levels_.resize(map.levels.size());
    if (!levels_[level]) levels_[level].reset(new RegionIndex(map.levels[level]));
    return *levels_[level];
}

}  // namespace iseam
