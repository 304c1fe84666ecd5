// Shared bits of the stage tests (C++ tests of lib/ internals with cmocka).
#pragma once

// lib/ headers first: cmocka defines a fail() macro.
#include "build/input.hpp"
#include "build/pack.hpp"
#include "common/models.h"
#include "error.hpp"

// cmocka needs these before its header.
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <setjmp.h>

extern "C" {
#include <cmocka.h>
}

#include <functional>
#include <string>

// Runs f and returns the iseam::Error it throws (fails the test if none).
inline iseam::Error expect_error(const std::function<void()>& f) {
    try {
        f();
    } catch (const iseam::Error& e) {
        return e;
    }
    fail_msg("expected an iseam::Error");
    return iseam::Error(ISEAM_STATUS_OK, "");
}

inline bool contains(const iseam::string& haystack, const char* needle) { return haystack.find(needle) != iseam::string::npos; }

inline iseam::Mesh mesh_of(const model_mesh& m) { return iseam::mesh_from_desc(model_desc(&m)); }

// Full w x h boxes through the footprint packer (no turns, no padding): the
// packer seen with rectangles, for the tests.
struct Rect {
    int64_t x = 0, y = 0;  // lower-left texel index
    int64_t w = 0, h = 0;  // texels
};
struct Packing {
    uint32_t width = 0, height = 0;
    iseam::vector<Rect> placed;  // per box: where it lands (w, h as given)
};
inline Packing pack_boxes(const iseam::vector<Rect>& boxes, uint32_t max_size) {
    iseam::PackOptions o;
    o.max_size = max_size;
    o.rotate = false;
    iseam::vector<iseam::SpanFootprint> footprints(boxes.size());
    for (size_t c = 0; c < boxes.size(); ++c)
        for (int64_t j = 0; j < boxes[c].h && boxes[c].w > 0; ++j)
            footprints[c].push_back({boxes[c].y + j, boxes[c].x, boxes[c].x + boxes[c].w - 1});
    const iseam::FootprintPacking f = iseam::pack_footprints(footprints, o, iseam::Progress(nullptr, nullptr));
    Packing out;
    out.width = f.width, out.height = f.height;
    for (size_t c = 0; c < boxes.size(); ++c) {
        const Rect& b = boxes[c];
        out.placed.push_back(b.w > 0 && b.h > 0 ? Rect{f.placed[c].dx + b.x, f.placed[c].dy + b.y, b.w, b.h}
                                                : Rect{0, 0, b.w, b.h});
    }
    return out;
}
