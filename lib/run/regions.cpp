#include "run/regions.hpp"

#include "bits.hpp"
#include "error.hpp"

#include <algorithm>
#include <utility>

namespace iseam {

RegionIndex::RegionIndex(const StitchLevel& level)
    : width_(level.width), tiles_x_((level.width + (1u << kTileShift) - 1) >> kTileShift) {
    const uint32_t tiles_y = (level.height + (1u << kTileShift) - 1) >> kTileShift;
    const size_t tiles = size_t(tiles_x_) * tiles_y;
    wave_begin_.push_back(0);
    for (const StitchWave& w : level.waves) {
        wave_begin_.push_back(wave_begin_.back() + uint32_t(w.dst.size()));
        wave_copies_.push_back(w.copies_only() && w.src.size() == w.dst.size());
    }
    // Every texel a row touches (its destination and sources) as an entry of
    // that texel's tile: the row (for a level of one copy wave, the copy
    // itself) and the texel's place in the tile, so that a selection tests
    // texels without reading the rows. Two passes (count, fill); rows in
    // ascending order.
    direct_ = level.waves.size() == 1 && wave_copies_[0];
    auto each_texel = [&](auto&& f) {
        uint32_t g = 0;
        for (const StitchWave& w : level.waves)
            for (size_t r = 0; r < w.dst.size(); ++r, ++g) {
                f(g, w.dst[r]);
                for (uint32_t k = w.offsets[r]; k < w.offsets[r + 1]; ++k) f(g, w.src[k]);
            }
    };
    auto tile_of = [&](uint32_t x, uint32_t y) { return size_t(y >> kTileShift) * tiles_x_ + (x >> kTileShift); };
    constexpr uint32_t kMask = (1u << kTileShift) - 1;
    uint64_t entries = 0;
    for (const StitchWave& w : level.waves) entries += w.dst.size() + w.src.size();
    ISEAM_CHECK(entries < (uint64_t(1) << 32), ISEAM_STATUS_LIMIT_EXCEEDED,
                "partial re-stitch: a level with %llu rows and terms is more than its index holds (2^32)",
                (unsigned long long)entries);
    tile_offsets_.assign(tiles + 1, 0);
    each_texel([&](uint32_t, uint32_t index) { ++tile_offsets_[tile_of(index % width_, index / width_) + 1]; });
    for (size_t t = 0; t < tiles; ++t) tile_offsets_[t + 1] += tile_offsets_[t];
    if (direct_) {
        tile_dst_.resize(tile_offsets_.back());
        tile_src_.resize(tile_offsets_.back());
    } else {
        tile_rows_.resize(tile_offsets_.back());
    }
    tile_texels_.resize(tile_offsets_.back());
    vector<uint32_t> fill(tile_offsets_.begin(), tile_offsets_.end() - 1);
    each_texel([&](uint32_t g, uint32_t index) {
        const uint32_t x = index % width_, y = index / width_;
        const uint32_t i = fill[tile_of(x, y)]++;
        if (direct_) {
            tile_dst_[i] = level.waves[0].dst[g];
            tile_src_[i] = level.waves[0].src[g];
        } else {
            tile_rows_[i] = g;
        }
        tile_texels_[i] = uint16_t(((y & kMask) << kTileShift) | (x & kMask));
    });

    // Dependencies: the row that writes each texel (at most one per level) of
    // every wave but the last (a row reads only what earlier waves wrote), then
    // for every source of a later wave that one of them wrote, an edge writer
    // -> reader. A level of one wave (the uniform build's) has none.
    if (level.waves.size() < 2) return;
    const size_t rows = wave_begin_.back();
    dep_offsets_.assign(rows + 1, 0);
    vector<std::pair<uint32_t, uint32_t>> writer;  // (texel, global row), by texel
    writer.reserve(wave_begin_[level.waves.size() - 1]);
    for (size_t w = 0, g = 0; w + 1 < level.waves.size(); ++w)
        for (uint32_t d : level.waves[w].dst) writer.emplace_back(d, uint32_t(g++));
    std::sort(writer.begin(), writer.end());
    vector<std::pair<uint32_t, uint32_t>> edges;  // (writer row, reader row), readers ascending
    for (size_t w = 1; w < level.waves.size(); ++w) {
        const StitchWave& wave = level.waves[w];
        for (size_t r = 0; r < wave.dst.size(); ++r)
            for (uint32_t k = wave.offsets[r]; k < wave.offsets[r + 1]; ++k) {
                const auto it = std::lower_bound(writer.begin(), writer.end(), std::make_pair(wave.src[k], 0u));
                if (it != writer.end() && it->first == wave.src[k])
                    edges.emplace_back(it->second, wave_begin_[w] + uint32_t(r));
            }
    }
    // Readers by writer, by counting (a reader listed twice is marked twice: harmless).
    for (const auto& e : edges) ++dep_offsets_[e.first + 1];
    for (size_t r = 0; r < rows; ++r) dep_offsets_[r + 1] += dep_offsets_[r];
    dep_rows_.resize(edges.size());
    vector<uint32_t> next(dep_offsets_.begin(), dep_offsets_.end() - 1);
    for (const auto& e : edges) dep_rows_[next[e.first]++] = e.second;
    has_readers_.assign((rows + 63) / 64, 0);
    for (size_t r = 0; r < rows; ++r)
        if (dep_offsets_[r + 1] > dep_offsets_[r]) has_readers_[r >> 6] |= uint64_t(1) << (r & 63);
}

// From the entries of the tiles a rect overlaps: all of a tile inside it at
// once, else each entry's texel tested against this rect (a texel in another
// rect is found from that one's tiles).
template <class F, class All>
void RegionIndex::each_entry_in(const vector<TexelRect>& rects, F&& f, All&& all) const {
    constexpr uint32_t kTile = 1u << kTileShift, kMask = kTile - 1;
    for (const TexelRect& r : rects) {
        if (r.width == 0 || r.height == 0) continue;
        const uint32_t tx0 = r.x >> kTileShift, tx1 = (r.x + r.width - 1) >> kTileShift;
        const uint32_t ty0 = r.y >> kTileShift, ty1 = (r.y + r.height - 1) >> kTileShift;
        for (uint32_t ty = ty0; ty <= ty1; ++ty)
            for (uint32_t tx = tx0; tx <= tx1; ++tx) {
                const size_t t = size_t(ty) * tiles_x_ + tx;
                const uint32_t x0 = tx * kTile, y0 = ty * kTile;
                const bool covered = x0 >= r.x && y0 >= r.y && uint64_t(x0) + kTile <= uint64_t(r.x) + r.width &&
                                     uint64_t(y0) + kTile <= uint64_t(r.y) + r.height;
                if (covered) {
                    all(tile_offsets_[t], tile_offsets_[t + 1]);
                    continue;
                }
                for (uint32_t i = tile_offsets_[t]; i < tile_offsets_[t + 1]; ++i) {
                    const uint32_t x = x0 + (tile_texels_[i] & kMask);
                    const uint32_t y = y0 + ((tile_texels_[i] >> kTileShift) & kMask);
                    // unsigned: x >= r.x and x < r.x + width
                    if (x - r.x < r.width && y - r.y < r.height) f(i);
                }
            }
    }
}

size_t RegionIndex::entries_in(const vector<TexelRect>& rects) const {
    size_t n = 0;
    for (const TexelRect& r : rects) {
        if (r.width == 0 || r.height == 0) continue;
        for (uint32_t ty = r.y >> kTileShift; ty <= (r.y + r.height - 1) >> kTileShift; ++ty) {
            const size_t row = size_t(ty) * tiles_x_;
            n += tile_offsets_[row + ((r.x + r.width - 1) >> kTileShift) + 1] - tile_offsets_[row + (r.x >> kTileShift)];
        }
    }
    return n;
}

RowSelection RegionIndex::select(const vector<TexelRect>& rects) const {
    RowSelection out;
    if (direct_) {
        // One wave: no closure. Each entry in a rect is its copy (both
        // entries of a copy with both texels in rects: listed twice), the
        // entries of covered tiles copied as they are; nothing marked.
        out.direct = true;
        const size_t most = entries_in(rects);
        out.copy_list.resize(2 * most);
        uint32_t* const dst = out.copy_list.data();
        uint32_t* const src = dst + most;
        size_t n = 0;
        each_entry_in(
            rects,
            [&](uint32_t i) {
                dst[n] = tile_dst_[i];
                src[n] = tile_src_[i];
                ++n;
            },
            [&](uint32_t begin, uint32_t end) {
                std::copy(tile_dst_.begin() + begin, tile_dst_.begin() + end, dst + n);
                std::copy(tile_src_.begin() + begin, tile_src_.begin() + end, src + n);
                n += end - begin;
            });
        std::copy(src, src + n, dst + n);  // the sources right after the n destinations
        out.copy_list.resize(2 * n);
        return out;
    }

    // A clear mark set from the pool (or a new one).
    std::unique_ptr<Marks> marks;
    {
        std::lock_guard<std::mutex> lock(marks_mutex_);
        if (!free_marks_.empty()) {
            marks = std::move(free_marks_.back());
            free_marks_.pop_back();
        }
    }
    if (!marks) {
        const uint32_t rows = wave_begin_.back();
        marks.reset(new Marks);
        marks->words.assign((size_t(rows) + 63) / 64, 0);
        marks->summary.assign((marks->words.size() + 63) / 64, 0);
    }
    select_rows(rects, *marks, out);
    std::lock_guard<std::mutex> lock(marks_mutex_);
    free_marks_.push_back(std::move(marks));
    return out;
}

void RegionIndex::select_rows(const vector<TexelRect>& rects, Marks& marks, RowSelection& out) const {
    uint64_t* words = marks.words.data();
    uint64_t* summary = marks.summary.data();
    auto mark = [&](uint32_t g) {
        const uint32_t word = g >> 6;
        if (!words[word]) summary[word >> 6] |= uint64_t(1) << (word & 63);
        words[word] |= uint64_t(1) << (g & 63);
    };

    // Seeds: the rows with a texel in a rect.
    each_entry_in(
        rects, [&](uint32_t i) { mark(tile_rows_[i]); },
        [&](uint32_t begin, uint32_t end) {
            for (uint32_t i = begin; i < end; ++i) mark(tile_rows_[i]);
        });

    // The marked rows in ascending order, taking each lowest bit first and
    // clearing it: a row's readers, marked on the way, lie in later waves,
    // so at higher bits the walk has not passed yet (the closure). The walk
    // leaves every word clear for the next call.
    out.copies = wave_copies_;
    out.wave_begin.assign(1, 0);
    uint32_t wave = 0;
    for (size_t s = 0; s < marks.summary.size(); ++s)
        while (summary[s]) {
            const uint32_t word = uint32_t(s * 64 + size_t(count_trailing_zeros(summary[s])));
            summary[s] &= summary[s] - 1;
            while (words[word]) {
                const uint32_t g = word * 64 + uint32_t(count_trailing_zeros(words[word]));
                words[word] &= words[word] - 1;
                while (g >= wave_begin_[wave + 1]) {
                    out.wave_begin.push_back(uint32_t(out.rows.size()));
                    ++wave;
                }
                out.rows.push_back(g - wave_begin_[wave]);
                if (wave + 2 == wave_begin_.size()) continue;  // the last wave's rows have no readers
                if (!(has_readers_[word] >> (g & 63) & 1)) continue;
                for (uint32_t i = dep_offsets_[g]; i < dep_offsets_[g + 1]; ++i) mark(dep_rows_[i]);
            }
        }
    while (out.wave_begin.size() < wave_begin_.size()) out.wave_begin.push_back(uint32_t(out.rows.size()));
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

const RegionIndex& RegionIndexCache::get(const StitchMap& map, uint32_t level) const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (levels_.size() < map.levels.size()) levels_.resize(map.levels.size());
    if (!levels_[level]) levels_[level].reset(new RegionIndex(map.levels[level]));
    return *levels_[level];
}

}  // namespace iseam
