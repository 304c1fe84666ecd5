// The checks of MIP-chain arguments at the ABI barrier (iseam.h "MIP
// chains"), for host images (mip_api.cpp) and cl_mem buffers
// (runtime_api.cpp) alike: sizes, channels and formats of the levels, and
// that no two levels share memory (the chain reads one level while it writes
// the next). Nothing is written before they pass.
#pragma once

#include "iseam/iseam.h"

#include "api/map_handles.hpp"
#include "run/downsample.hpp"

#include <cstdint>

// One level as the checks see it: its layout (row_pitch resolved, already
// through check_image_layout) and where its row 0 lives -- `space` tells
// apart memories that cannot alias (a cl_mem; NULL for host memory), `start`
// the byte address in it.
struct ChainLevel {
    uint32_t width = 0, height = 0, channels = 0;
    iseam_format format = ISEAM_FORMAT_UINT8;
    size_t row_pitch = 0;
    const void* space = nullptr;
    uint64_t start = 0;
};

// count in 1 .. mip_level_count() of level 0 (INVALID_ARGUMENT); level l is
// mip_side(W, l) x mip_side(H, l) with level 0's channels and format
// (SIZE_MISMATCH naming the level); no two levels' texels share a byte
// (INVALID_ARGUMENT). `function` names the call in messages.
void check_chain(const ChainLevel* levels, uint32_t count, const char* function);

// A host image as a chain level (space NULL, start its address).
ChainLevel chain_level_of(const iseam::ImageView& v);

// The levels of a chain in host memory, checked: count against level 0's
// chain before any other level is read, then each level's layout and
// check_chain. views and chain get one entry per level.
void host_chain(const iseam_image* levels, uint32_t count, const char* function,
                iseam::vector<iseam::ImageView>& views, iseam::vector<ChainLevel>& chain);

// src -> dst of one downsample: dst is the next level of src with its
// channels and format (SIZE_MISMATCH), and the two do not overlap.
void check_downsample_pair(const ChainLevel& src, const ChainLevel& dst, const char* function);

// The levels a chain stitches: min(count, the map's levels), each checked
// with checked_level (a map of the same level 0 size as the chain's).
template <class Map>
uint32_t checked_stitched_levels(const Map& map, const ChainLevel* levels, uint32_t count) {
    const uint32_t stitched = count < map.levels.size() ? count : uint32_t(map.levels.size());
    for (uint32_t l = 0; l < stitched; ++l) checked_level(map, l, levels[l].width, levels[l].height);
    return stitched;
}
