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

// The rows a partial re-stitch applies: for wave w, the indices into that
// wave rows[wave_begin[w] .. wave_begin[w + 1]), ascending. For a level of
// one wave of copies (every uniform build) the copies themselves instead,
// straight from the index, so that no row is read from the map: copy i is
// copy_list[i] <- copy_list[n + i] for n = copy_count(), the layout the
// OpenCL runtime sends as it is. A copy may be listed twice (both its texels
// in rectangles, or rectangles that overlap); within a wave a copy's source
// is no row's destination, so it then writes the same bytes again.
struct RowSelection {
    vector<uint32_t> rows;
    vector<uint32_t> wave_begin;  // waves + 1 entries
    vector<uint8_t> copies;       // per wave: copy rows only, src[r] the row's source
    bool direct = false;          // copy_list, not rows
    vector<uint32_t> copy_list;   // destinations, then sources
    size_t copy_count() const { return copy_list.size() / 2; }
    size_t wave_size(size_t w) const { return wave_begin[w + 1] - wave_begin[w]; }
    const uint32_t* wave_rows(size_t w) const { return rows.data() + wave_begin[w]; }
};

// Built once per level (O(terms)): for each 32 x 32 tile the rows with a
// texel in it and, per row, the rows of later waves that read its destination.
class RegionIndex : public Allocated {
public:
    explicit RegionIndex(const StitchLevel& level);
    // The selection for rects (each inside the level, checked by the caller).
    // Costs O(rows touching the rects' tiles + the closure), not O(map):
    // the bit sets it marks rows in are kept between calls and left clear.
    RowSelection select(const vector<TexelRect>& rects) const;

private:
    // Selected rows as bits over the level's global rows, and one summary bit
    // per word of them that may be non-zero; all zero between calls.
    struct Marks {
        vector<uint64_t> words, summary;
    };
    static constexpr uint32_t kTileShift = 5;  // 32 x 32 texels
    // Calls f(i) for each entry whose texel lies in a rect, or all(begin, end)
    // for the entries [begin, end) of a tile inside one.
    template <class F, class All>
    void each_entry_in(const vector<TexelRect>& rects, F&& f, All&& all) const;
    size_t entries_in(const vector<TexelRect>& rects) const;  // at least each_entry_in's calls
    // select() for levels of several waves or weighted rows: the rows marked, then walked in order.
    void select_rows(const vector<TexelRect>& rects, Marks& marks, RowSelection& out) const;
    uint32_t width_ = 0, tiles_x_ = 0;
    vector<uint32_t> wave_begin_;                 // wave w's rows are the global rows [begin[w], begin[w+1])
    vector<uint8_t> wave_copies_;                 // RowSelection::copies
    vector<uint32_t> tile_offsets_, tile_rows_;   // tile -> entries: the global row of each texel in it
    vector<uint16_t> tile_texels_;                // and that texel's place in the tile, y * 32 + x
    bool direct_ = false;                         // one wave of copies: RowSelection::direct
    vector<uint32_t> tile_dst_, tile_src_;        // then each entry's copy instead of its row
    vector<uint32_t> dep_offsets_, dep_rows_;     // global row -> later rows reading its destination (2+ waves)
    // A bit per global row (levels of several waves): it has readers. Most
    // rows have none, and the walk would take a cache miss on dep_offsets_
    // for each (half of a selection's time on a 4K² map of two waves).
    vector<uint64_t> has_readers_;
    // Clear mark sets for select(), one per call running at once (a handle
    // may be read from several threads); a set an exception interrupted is
    // dropped, not returned.
    mutable std::mutex marks_mutex_;
    mutable vector<std::unique_ptr<Marks>> free_marks_;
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

}  // namespace iseam
