// The stitch map's C handle and the image check at the ABI barrier: what both
// halves of the API need (api.cpp, runtime_api.cpp), without anything of
// the build.
#pragma once

#include "iseam/iseam.h"

#include "error.hpp"
#include "map/stitch_map.hpp"
#include "run/regions.hpp"
#include "types.hpp"

struct iseam_stitch_map : iseam::Allocated {  // new/delete through the allocator hook
    explicit iseam_stitch_map(iseam::StitchMap m) : map(std::move(m)) {}
    iseam::StitchMap map;
    iseam::RegionIndexCache regions;  // partial re-stitch, built on first use
};

// The one image check of the ABI barrier, for iseam_image and iseam_cl_image
// alike: size, channels, format and row pitch (resolved: bytes); what names
// the argument in messages. The appliers behind the barrier trust it.
void check_image_layout(uint32_t width, uint32_t height, uint32_t channels, iseam_format format, size_t row_pitch,
                        const char* what);
// An iseam_image as a checked ImageView (row_pitch 0: tightly packed).
iseam::ImageView view_of(const iseam_image* image, const char* what = "image");

// The effective srgb of a stitch's options (NULL: the defaults).
inline bool srgb_of(const iseam_stitch_options* options) {
    return iseam::options_or_defaults(options, iseam_stitch_options_init, "iseam_stitch_options").srgb != 0;
}

// Level `level` of a map (a StitchMap, or a device map: anything with levels
// of a width and a height) for an image of width x height: INVALID_ARGUMENT
// for a level the map lacks, SIZE_MISMATCH for an image of another size.
template <class Map>
const auto& checked_level(const Map& map, uint32_t level, uint32_t width, uint32_t height) {
    ISEAM_CHECK(level < map.levels.size(), ISEAM_STATUS_INVALID_ARGUMENT, "level %u: the stitch map has %zu levels",
                level, map.levels.size());
    const auto& l = map.levels[level];
    ISEAM_CHECK(width == l.width && height == l.height, ISEAM_STATUS_SIZE_MISMATCH,
                "image is %ux%u but level %u of the stitch map is %ux%u", width, height, level, l.width, l.height);
    return l;
}
template <class Map>
const auto& checked_level(const Map& map, uint32_t level, const iseam::ImageView& image) {
    return checked_level(map, level, image.width, image.height);
}
