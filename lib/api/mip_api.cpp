// The "MIP chains" section of include/iseam/iseam.h (reference path), each
// function behind the exception barrier iseam::guarded(); the checks its
// runtime twins share (api/mip_checks.hpp).
#include "iseam/iseam.h"

#include "api/map_handles.hpp"
#include "api/mip_checks.hpp"
#include "error.hpp"
#include "run/downsample.hpp"
#include "run/reference.hpp"

#include <cstdint>
#include <cstring>

using namespace iseam;

namespace {

// Do the byte ranges of a's and b's rows intersect? Both are rows of
// increasing addresses (pitch >= row), so one merge pass over them decides.
bool rows_overlap(const ChainLevel& a, const ChainLevel& b) {
    if (a.space != b.space) return false;
    const uint64_t row_a = uint64_t(a.width) * a.channels * format_bytes(a.format);
    const uint64_t row_b = uint64_t(b.width) * b.channels * format_bytes(b.format);
    // Quick answer: the spans from row 0 to the last byte do not meet.
    const uint64_t end_a = a.start + uint64_t(a.height - 1) * a.row_pitch + row_a;
    const uint64_t end_b = b.start + uint64_t(b.height - 1) * b.row_pitch + row_b;
    if (end_a <= b.start || end_b <= a.start) return false;
    uint32_t i = 0, j = 0;
    while (i < a.height && j < b.height) {
        const uint64_t a0 = a.start + uint64_t(i) * a.row_pitch, b0 = b.start + uint64_t(j) * b.row_pitch;
        if (a0 + row_a <= b0) ++i;
        else if (b0 + row_b <= a0) ++j;
        else return true;
    }
    return false;
}

}  // namespace

ChainLevel chain_level_of(const ImageView& v) {
    ChainLevel c;
    c.width = v.width;
    c.height = v.height;
    c.channels = v.channels;
    c.format = v.format;
    c.row_pitch = v.row_pitch;
    c.space = nullptr;
    c.start = uint64_t(reinterpret_cast<uintptr_t>(v.data));
    return c;
}

void check_chain(const ChainLevel* levels, uint32_t count, const char* function) {
    const ChainLevel& l0 = levels[0];
    const uint32_t full = mip_level_count(l0.width, l0.height);
    ISEAM_CHECK(count <= full, ISEAM_STATUS_INVALID_ARGUMENT,
                "%s: count %u: a %ux%u image has a chain of %u levels", function, count, l0.width, l0.height, full);
    for (uint32_t l = 1; l < count; ++l) {
        const ChainLevel& v = levels[l];
        const uint32_t w = mip_side(l0.width, l), h = mip_side(l0.height, l);
        ISEAM_CHECK(v.width == w && v.height == h, ISEAM_STATUS_SIZE_MISMATCH,
                    "%s: levels[%u] is %ux%u but level %u of a %ux%u image is %ux%u", function, l, v.width, v.height,
                    l, l0.width, l0.height, w, h);
        ISEAM_CHECK(v.channels == l0.channels && v.format == l0.format, ISEAM_STATUS_SIZE_MISMATCH,
                    "%s: levels[%u] has %u channels of format %d but levels[0] %u of format %d", function, l,
                    v.channels, int(v.format), l0.channels, int(l0.format));
    }
    for (uint32_t a = 0; a < count; ++a)
        for (uint32_t b = a + 1; b < count; ++b)
            ISEAM_CHECK(!rows_overlap(levels[a], levels[b]), ISEAM_STATUS_INVALID_ARGUMENT,
                        "%s: levels[%u] and levels[%u] share memory", function, a, b);
}

void host_chain(const iseam_image* levels, uint32_t count, const char* function, vector<ImageView>& views,
                vector<ChainLevel>& chain) {
    ISEAM_CHECK(count >= 1, ISEAM_STATUS_INVALID_ARGUMENT, "%s: count is 0 (at least level 0)", function);
    // count is bounded by the chain of level 0 before anything else is read.
    const ImageView v0 = view_of(&levels[0], "levels[0]");
    const uint32_t full = mip_level_count(v0.width, v0.height);
    ISEAM_CHECK(count <= full, ISEAM_STATUS_INVALID_ARGUMENT, "%s: count %u: a %ux%u image has a chain of %u levels",
                function, count, v0.width, v0.height, full);
    views.assign(count, ImageView());
    chain.assign(count, ChainLevel());
    for (uint32_t l = 0; l < count; ++l) {
        views[l] = l == 0 ? v0 : view_of(&levels[l], format("levels[%u]", l).c_str());
        chain[l] = chain_level_of(views[l]);
    }
    check_chain(chain.data(), count, function);
}

void check_downsample_pair(const ChainLevel& src, const ChainLevel& dst, const char* function) {
    const uint32_t w = mip_side(src.width, 1), h = mip_side(src.height, 1);
    ISEAM_CHECK(dst.width == w && dst.height == h, ISEAM_STATUS_SIZE_MISMATCH,
                "%s: dst is %ux%u but the next level of a %ux%u src is %ux%u", function, dst.width, dst.height,
                src.width, src.height, w, h);
    ISEAM_CHECK(dst.channels == src.channels && dst.format == src.format, ISEAM_STATUS_SIZE_MISMATCH,
                "%s: dst has %u channels of format %d but src %u of format %d", function, dst.channels,
                int(dst.format), src.channels, int(src.format));
    ISEAM_CHECK(!rows_overlap(src, dst), ISEAM_STATUS_INVALID_ARGUMENT, "%s: src and dst share memory", function);
}

extern "C" {

uint32_t iseam_mip_level_count(uint32_t width, uint32_t height) { return mip_level_count(width, height); }

iseam_status iseam_image_downsample(const iseam_image* src, const iseam_image* dst,
                                    const iseam_stitch_options* options) {
    return guarded([&] {
        const bool srgb = srgb_of(options);
        const ImageView s = view_of(src, "src"), d = view_of(dst, "dst");
        check_downsample_pair(chain_level_of(s), chain_level_of(d), "iseam_image_downsample");
        downsample_reference(s, d, srgb);
    });
}

iseam_status iseam_stitch_map_apply_mip_chain(const iseam_stitch_map* map, const iseam_image* levels, uint32_t count,
                                              const iseam_stitch_options* options) {
    return guarded([&] {
        static const char* const kFunction = "iseam_stitch_map_apply_mip_chain";
        ISEAM_REQUIRE_ARG(map != nullptr && levels != nullptr);
        const bool srgb = srgb_of(options);
        vector<ImageView> views;
        vector<ChainLevel> chain;
        host_chain(levels, count, kFunction, views, chain);
        const uint32_t stitched = checked_stitched_levels(map->map, chain.data(), count);
        for (uint32_t l = 0; l < count; ++l) {
            if (l > 0) downsample_reference(views[l - 1], views[l], srgb);
            if (l < stitched) stitch_level_reference(map->map.levels[l], views[l], srgb);
        }
    });
}

}  // extern "C"
