// Stage 7 (DESIGN §4.7): chart footprints placed in the atlas by integer
// translations, without overlap.
#pragma once

#include <cstdint>
#include <vector>

namespace iseam {

struct Rect {
    int64_t x = 0, y = 0;  // lower-left texel index
    int64_t w = 0, h = 0;  // texels
};

struct Packing {
    uint32_t width = 0, height = 0;
    std::vector<Rect> placed;  // per chart: where its footprint box lands (w, h as given)
};

// Skyline bottom-left packing of the charts' footprint boxes, tallest first
// (ties: wider, then chart index). The width is chosen close to the square root
// of the total box area (at least the widest box); the atlas then grows upwards.
// Throws ISEAM_STATUS_LIMIT_EXCEEDED, naming the sizes, when either side would
// exceed max_size.
Packing pack_boxes(const std::vector<Rect>& boxes, uint32_t max_size);

}  // namespace iseam
