// Stitch map file format and validation (DESIGN §5).
//
// Layout, little-endian:
//   char magic[8] = "ISEAMSM\0"; u32 version = 1; u32 filter; u32 width; u32 height; u32 levels;
//   per level: u32 width; u32 height; u32 waves;
//     per wave: u32 rows; u32 terms; u32 dst[rows]; u32 offsets[rows + 1]; u32 src[terms]; f32 weights[terms]
//   u64 checksum: FNV-1a 64 of every byte before it.
#pragma once

#include "memory.hpp"
#include "types.hpp"

#include <cstddef>
#include <cstdint>

namespace iseam {

constexpr uint32_t kStitchMapVersion = 1;

// Checks everything a loaded or crafted map must satisfy before it is executed:
// level sizes, offsets monotone and closed, every index < W*H of its level, each
// texel written at most once per level, and wave order (no row reads a texel
// written by its own or a later wave). Throws ISEAM_STATUS_INVALID_STITCH_MAP.
void validate_stitch_map(const StitchMap& map);

vector<uint8_t> serialize_stitch_map(const StitchMap& map);
// Parses and validates; never reads past data + size.
StitchMap deserialize_stitch_map(const uint8_t* data, size_t size);

uint64_t fnv1a64(const uint8_t* data, size_t size);

}  // namespace iseam
