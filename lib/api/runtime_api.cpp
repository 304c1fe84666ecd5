// The "Runtime (OpenCL)" section of include/iseam/iseam.h, each function
// behind the exception barrier iseam::guarded() (STYLE.md).
#include "iseam/iseam.h"

#include "api/map_handles.hpp"
#include "api/mip_checks.hpp"
#include "api/runtime_handles.hpp"
#include "error.hpp"
#include "map/stitch_map.hpp"
#include "run/opencl.hpp"
#include "run/reference.hpp"
#include "run/regions.hpp"

#include <cstring>
#include <memory>

using namespace iseam;

namespace {


void copy_string(char* out, size_t capacity, const string& s) {
    const size_t n = std::min(capacity - 1, s.size());
    std::memcpy(out, s.data(), n);
    out[n] = '\0';
}

void fill_device_info(const opencl::Device& d, iseam_device_info* out) {
    iseam_device_info info;
    std::memset(&info, 0, sizeof info);
    info.struct_size = sizeof info;
    info.index = d.index;
    info.type = d.type;
    copy_string(info.name, sizeof info.name, d.name);
    copy_string(info.platform, sizeof info.platform, d.platform_name);
    copy_string(info.version, sizeof info.version, d.version);
    info.compute_units = d.compute_units;
    info.global_memory = d.global_memory;
    *out = info;
}


// An iseam_cl_image's geometry, row_pitch resolved, checked like an iseam_image.
opencl::ImageGeometry geometry_of(const iseam_cl_image& image, const char* what = "iseam_cl_image") {
    opencl::ImageGeometry g;
    g.width = image.width;
    g.height = image.height;
    g.channels = image.channels;
    g.format = image.format;
    g.row_pitch = image.row_pitch ? image.row_pitch : size_t(image.width) * g.pixel();
    check_image_layout(g.width, g.height, g.channels, g.format, g.row_pitch, what);
    return g;
}

}  // namespace

extern "C" {

iseam_status iseam_device_count(size_t* out_count) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(out_count != nullptr);
        *out_count = opencl::list_devices().size();
    });
}

iseam_status iseam_device_get_info(size_t index, iseam_device_info* out) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(out != nullptr);
        check_struct_size(*out, "iseam_device_info");
        const vector<opencl::Device> all = opencl::list_devices();
        ISEAM_CHECK(index < all.size(), ISEAM_STATUS_INVALID_ARGUMENT, "device index %zu: %zu OpenCL devices found",
                    index, all.size());
        fill_device_info(all[index], out);
    });
}

void iseam_runtime_options_init(iseam_runtime_options* o) {
    if (!o) return;
    zero_struct(o);
    o->device_type = ISEAM_DEVICE_DEFAULT;
    o->device_index = -1;
    o->device_name = nullptr;
}

iseam_status iseam_runtime_create(const iseam_runtime_options* options, iseam_runtime** out_runtime) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(out_runtime != nullptr);
        const iseam_runtime_options resolved =
            options_or_defaults(options, iseam_runtime_options_init, "iseam_runtime_options");
        options = &resolved;
        ISEAM_CHECK(options->device_type >= ISEAM_DEVICE_DEFAULT && options->device_type <= ISEAM_DEVICE_ANY,
                    ISEAM_STATUS_INVALID_ARGUMENT, "unknown device type %d", int(options->device_type));
        opencl::Selection sel;
        sel.type = options->device_type;
        sel.index = options->device_index;
        if (options->device_name) sel.name = options->device_name;
        auto handle = std::make_unique<iseam_runtime>();
        handle->rt = std::make_unique<opencl::Runtime>(sel);
        *out_runtime = handle.release();
    });
}

iseam_status iseam_runtime_create_from_cl(void* context, void* command_queue, iseam_runtime** out_runtime) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(out_runtime != nullptr);
        auto handle = std::make_unique<iseam_runtime>();
        handle->rt = std::make_unique<opencl::Runtime>(static_cast<cl_context>(context),
                                                       static_cast<cl_command_queue>(command_queue));
        *out_runtime = handle.release();
    });
}

void iseam_runtime_destroy(iseam_runtime* runtime) { delete runtime; }

iseam_status iseam_runtime_get_info(const iseam_runtime* runtime, iseam_runtime_info* out_info) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(runtime != nullptr && out_info != nullptr);
        check_struct_size(*out_info, "iseam_runtime_info");
        iseam_runtime_info info;
        std::memset(&info, 0, sizeof info);
        info.struct_size = sizeof info;
        fill_device_info(runtime->rt->device(), &info.device);
        info.owns_context = runtime->rt->owns_context() ? 1 : 0;
        info.program_reused = runtime->rt->program_reused() ? 1 : 0;
        info.program_builds = opencl::program_build_count();
        info.context = runtime->rt->context();
        info.command_queue = runtime->rt->queue();
        *out_info = info;
    });
}

iseam_status iseam_runtime_upload(iseam_runtime* runtime, const iseam_stitch_map* map, iseam_device_map** out_map) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(runtime != nullptr && map != nullptr && out_map != nullptr);
        auto handle = std::make_unique<iseam_device_map>();
        handle->map.reset(runtime->rt->upload(map->map));
        *out_map = handle.release();
    });
}

void iseam_device_map_destroy(iseam_device_map* map) { delete map; }

iseam_status iseam_runtime_apply(iseam_runtime* runtime, const iseam_device_map* map, uint32_t level,
                                 const iseam_image* image, const iseam_stitch_options* options) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(runtime != nullptr && map != nullptr);
        const bool srgb = srgb_of(options);
        const ImageView v = view_of(image);
        runtime->rt->apply_host(*map->map, level, v, srgb);
    });
}

iseam_status iseam_runtime_apply_region(iseam_runtime* runtime, const iseam_device_map* map, uint32_t level,
                                        const iseam_image* image, const iseam_rect* rects, size_t rect_count,
                                        const iseam_stitch_options* options) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(runtime != nullptr && map != nullptr);
        const bool srgb = srgb_of(options);
        const ImageView v = view_of(image);
        checked_level(*map->map, level, v);
        const opencl::HostRows& host = runtime->rt->host_rows(*map->map, level);
        const StitchLevel& l = host.level;
        const vector<TexelRect> r = checked_rects(rects, rect_count, l.width, l.height, "iseam_runtime_apply_region");
        // A host image: the selected rows run here, with the arithmetic the
        // kernels reproduce bit for bit. Through the device, a few thousand
        // rows would cost a transfer of the whole image each way (GPUs) or
        // the fixed cost of a launch (CPU devices), more than the rows.
        const RowSelection rows = host.index->select(r);
        stitch_level_reference(l, v, srgb, &rows);
    });
}

iseam_status iseam_runtime_apply_cl_buffer(iseam_runtime* runtime, const iseam_device_map* map, uint32_t level,
                                           const iseam_cl_image* image, const iseam_stitch_options* options) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(runtime != nullptr && map != nullptr && image != nullptr);
        const bool srgb = srgb_of(options);
        runtime->rt->apply_buffer(*map->map, level, static_cast<cl_mem>(image->buffer), image->offset,
                                  geometry_of(*image), srgb);
    });
}

iseam_status iseam_runtime_apply_cl_buffer_region(iseam_runtime* runtime, const iseam_device_map* map,
                                                  uint32_t level, const iseam_cl_image* image, const iseam_rect* rects,
                                                  size_t rect_count, const iseam_stitch_options* options) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(runtime != nullptr && map != nullptr && image != nullptr);
        const bool srgb = srgb_of(options);
        const opencl::ImageGeometry g = geometry_of(*image);
        checked_level(*map->map, level, g.width, g.height);
        const opencl::HostRows& host = runtime->rt->host_rows(*map->map, level);
        const StitchLevel& l = host.level;
        const vector<TexelRect> r =
            checked_rects(rects, rect_count, l.width, l.height, "iseam_runtime_apply_cl_buffer_region");
        // The map stays on the device: only the selected rows' indices go there.
        RowSelection rows = host.index->select(r);
        runtime->rt->apply_buffer(*map->map, level, static_cast<cl_mem>(image->buffer), image->offset, g, srgb,
                                  &rows);
    });
}

iseam_status iseam_runtime_apply_mip_chain(iseam_runtime* runtime, const iseam_device_map* map,
                                           const iseam_image* levels, uint32_t count,
                                           const iseam_stitch_options* options) {
    return guarded([&] {
        static const char* const kFunction = "iseam_runtime_apply_mip_chain";
        ISEAM_REQUIRE_ARG(runtime != nullptr && map != nullptr && levels != nullptr);
        const bool srgb = srgb_of(options);
        vector<ImageView> views;
        vector<ChainLevel> chain;
        host_chain(levels, count, kFunction, views, chain);
        const uint32_t stitched = checked_stitched_levels(*map->map, chain.data(), count);
        runtime->rt->apply_mip_chain_host(*map->map, views.data(), count, stitched, srgb);
    });
}

iseam_status iseam_runtime_apply_mip_chain_cl_buffer(iseam_runtime* runtime, const iseam_device_map* map,
                                                     const iseam_cl_image* levels, uint32_t count,
                                                     const iseam_stitch_options* options) {
    return guarded([&] {
        static const char* const kFunction = "iseam_runtime_apply_mip_chain_cl_buffer";
        ISEAM_REQUIRE_ARG(runtime != nullptr && map != nullptr && levels != nullptr);
        const bool srgb = srgb_of(options);
        ISEAM_CHECK(count >= 1, ISEAM_STATUS_INVALID_ARGUMENT, "%s: count is 0 (at least level 0)", kFunction);
        const opencl::ImageGeometry g0 = geometry_of(levels[0], "levels[0]");
        const uint32_t full = mip_level_count(g0.width, g0.height);
        ISEAM_CHECK(count <= full, ISEAM_STATUS_INVALID_ARGUMENT, "%s: count %u: a %ux%u image has a chain of %u levels",
                    kFunction, count, g0.width, g0.height, full);
        vector<opencl::ChainImage> images(count);
        vector<ChainLevel> chain(count);
        for (uint32_t l = 0; l < count; ++l) {
            opencl::ChainImage& c = images[l];
            c.buffer = static_cast<cl_mem>(levels[l].buffer);
            c.offset = levels[l].offset;
            c.geometry = l == 0 ? g0 : geometry_of(levels[l], format("levels[%u]", l).c_str());
            const opencl::ImageGeometry& g = c.geometry;
            chain[l] = ChainLevel{g.width, g.height, g.channels, g.format, g.row_pitch, levels[l].buffer, c.offset};
        }
        check_chain(chain.data(), count, kFunction);
        const uint32_t stitched = checked_stitched_levels(*map->map, chain.data(), count);
        runtime->rt->apply_mip_chain_buffers(*map->map, images.data(), count, stitched, srgb);
    });
}

iseam_status iseam_runtime_finish(iseam_runtime* runtime) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(runtime != nullptr);
        runtime->rt->finish();
    });
}

}  // extern "C"
