// Plain structs the pipeline stages talk in (STYLE.md): no OpenMesh handles,
// no cl_mem. Shapes are written beside each field.
#pragma once

#include "iseam/iseam.h"
#include "memory.hpp"

#include <cstdint>

namespace iseam {

constexpr double kPi = 3.14159265358979323846;  // M_PI is POSIX, not ISO C++

// A polygon mesh with optional per-corner GPP coordinates.
struct Mesh {
    vector<double> positions;       // #V by 3
    vector<uint32_t> facet_sizes;   // #F corner counts
    vector<uint32_t> facet_offsets; // #F + 1; corners of facet f are [offsets[f], offsets[f+1])
    vector<uint32_t> corners;       // vertex index per corner
    vector<double> uvs;             // 2 per corner, or empty (no UVs)
    vector<float> colors;           // #V by 3 or empty (per-vertex colours, OBJ "v x y z r g b")

    size_t vertex_count() const { return positions.size() / 3; }
    size_t facet_count() const { return facet_offsets.empty() ? 0 : facet_offsets.size() - 1; }
    size_t corner_count() const { return corners.size(); }
    uint32_t facet_size(size_t f) const { return facet_offsets[f + 1] - facet_offsets[f]; }
    bool has_uvs() const { return !uvs.empty(); }
    // Sets facet_sizes and the matching facet_offsets.
    void set_facet_sizes(vector<uint32_t> sizes);
};

// Bytes of one channel of a pixel format, 0 outside the enum: the one table
// of format sizes (iseam_format_size() answers with it).
constexpr size_t format_bytes(iseam_format f) {
    return f == ISEAM_FORMAT_UINT8                             ? 1
           : f == ISEAM_FORMAT_UINT16 || f == ISEAM_FORMAT_HALF ? 2
           : f == ISEAM_FORMAT_FLOAT32                          ? 4
                                                                : 0;
}

// A view of pixels in host memory (iseam_image, with row_pitch resolved).
struct ImageView {
    uint8_t* data = nullptr;
    uint32_t width = 0, height = 0, channels = 0;
    iseam_format format = ISEAM_FORMAT_UINT8;
    size_t row_pitch = 0;  // bytes
    size_t pixel_size() const { return size_t(channels) * format_bytes(format); }
};

// One wave: rows that read only texels that are free or written by earlier waves
// (DESIGN §4.8). Row r: dst[r] = sum_{k in [offsets[r], offsets[r+1])} weights[k] * src[k].
struct StitchWave {
    vector<uint32_t> dst;      // memory index row * W + column of the level
    vector<uint32_t> offsets;  // dst.size() + 1, offsets[0] == 0
    vector<uint32_t> src;
    vector<float> weights;
    // True when every row is one term of weight 1 (a bit copy).
    bool copies_only() const;
};

struct StitchLevel {
    uint32_t width = 0, height = 0;
    vector<StitchWave> waves;
};

// DESIGN §5. Level l has size max(1, W >> l) x max(1, H >> l).
struct StitchMap {
    iseam_filter filter = ISEAM_FILTER_BILINEAR;
    uint32_t width = 0, height = 0;
    vector<StitchLevel> levels;
};

}  // namespace iseam
