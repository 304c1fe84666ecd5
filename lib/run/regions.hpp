// Partial re-stitch (DESIGN §6, issue 15): after texels inside some
// rectangles of an already stitched image change, the rows to re-apply are
// those with a source or the destination in a rectangle, and, wave by wave,
// those that read a texel a selected row rewrote. Every other row would write
// the value its destination already holds, so applying the selection gives
// the bytes a full stitch of the changed image gives.
#pragma once

#include "types.hpp"

#include <cstdint>
#include <memory>
#include <mutex>

namespace iseam {

// A rectangle of texels in memory coordinates: columns [x, x + width), rows
// [y, y + height), row 0 the top row (iseam_image, the stitch map's indices).
struct TexelRect {
    uint32_t x = 0, y = 0, width = 0, height = 0;
};

// Rows of one wave, as indices into the wave, ascending.
using WaveRows = vector<uint32_t>;

// Built once per level (O(terms)): for each 32 x 32 tile the rows with a
// texel in it and, per row, the rows of later waves that read its destination.
class RegionIndex : public Allocated {
public:
    explicit RegionIndex(const StitchLevel& level);
    // The selection for rects (each inside the level, checked by the caller),
    // one WaveRows per wave. Costs O(rows touching the rects' tiles + the
    // closure), not O(map).
    vector<WaveRows> select(const StitchLevel& level, const vector<TexelRect>& rects) const;

private:
    static constexpr uint32_t kTileShift = 5;  // 32 x 32 texels
    uint32_t width_ = 0, tiles_x_ = 0;
    vector<uint32_t> wave_begin_;                 // wave w's rows are the global rows [begin[w], begin[w+1])
    vector<uint32_t> tile_offsets_, tile_rows_;   // tile -> entries: the global row of each texel in it
    vector<uint16_t> tile_texels_;                // and that texel's place in the tile, y * 32 + x
    vector<uint32_t> dep_offsets_, dep_rows_;     // global row -> later rows reading its destination
};

// Each level's RegionIndex, built on first use; thread-safe (a handle may be
// read from several threads at once).
class RegionIndexCache {
public:
    const RegionIndex& get(const StitchMap& map, uint32_t level) const;

private:
    mutable std::mutex mutex_;
    mutable vector<std::unique_ptr<RegionIndex>> levels_;
};

// Checks rects against a level of width x height (what names them in the
// message: the function), as TexelRects.
vector<TexelRect> checked_rects(const iseam_rect* rects, size_t count, uint32_t width, uint32_t height,
                                const char* what);

// A level with only the selected rows of each wave (the OpenCL path uploads
// it and runs the usual kernels on it).
StitchLevel select_rows(const StitchLevel& level, const vector<WaveRows>& rows);

}  // namespace iseam
