// The extern "C" functions of include/iseam/iseam.h but those of the runtime
// (runtime_api.cpp) and of baking and rendering (bake_api.cpp), each
// behind the one exception barrier iseam::guarded() (STYLE.md: no exception
// crosses the ABI).
#include "iseam/iseam.h"

#include "api/handles.hpp"
#include "atomic_file.hpp"
#include "build/atlas.hpp"
#include "build/input.hpp"
#include "error.hpp"
#include "io/gltf_io.hpp"
#include "io/image_io.hpp"
#include "io/mesh_io.hpp"
#include "map/stitch_map.hpp"
#include "memory.hpp"
#include "run/reference.hpp"
#include "tools/sampler.hpp"
#include "tools/seam_metric.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>

using namespace iseam;

namespace {

iseam_mesh_desc desc_of(const Mesh& mesh) {
    iseam_mesh_desc d;
    iseam_mesh_desc_init(&d);
    d.positions = mesh.positions.data();
    d.vertex_count = mesh.vertex_count();
    d.facet_sizes = mesh.facet_sizes.data();
    d.corners = mesh.corners.data();
    d.facet_count = mesh.facet_count();
    d.uvs = mesh.has_uvs() ? mesh.uvs.data() : nullptr;
    return d;
}

BuildOptions build_options_of(const iseam_build_options* o) {
    const iseam_build_options resolved = options_or_defaults(o, iseam_build_options_init, "iseam_build_options");
    o = &resolved;
    ISEAM_CHECK(o->filter >= ISEAM_FILTER_NEAREST && o->filter <= ISEAM_FILTER_BICUBIC, ISEAM_STATUS_INVALID_ARGUMENT,
                "unknown filter %d", int(o->filter));
    ISEAM_CHECK(o->scale <= ISEAM_MAX_SCALE, ISEAM_STATUS_INVALID_ARGUMENT, "scale %u is too large (at most %u)",
                o->scale, ISEAM_MAX_SCALE);
    ISEAM_CHECK(o->max_size >= 1 && o->max_size <= ISEAM_MAX_ATLAS_SIDE, ISEAM_STATUS_INVALID_ARGUMENT,
                "max_size %u out of range [1, %u]", o->max_size, ISEAM_MAX_ATLAS_SIDE);
    ISEAM_CHECK(o->gpp_tolerance > 0 && o->gpp_tolerance < 0.5, ISEAM_STATUS_INVALID_ARGUMENT,
                "gpp_tolerance %g out of range (0, 0.5)", o->gpp_tolerance);
    ISEAM_CHECK((o->fixed_width == 0) == (o->fixed_height == 0), ISEAM_STATUS_INVALID_ARGUMENT,
                "fixed_width and fixed_height must be both zero or both nonzero (%u, %u)", o->fixed_width,
                o->fixed_height);
    ISEAM_CHECK(o->fixed_width <= o->max_size && o->fixed_height <= o->max_size, ISEAM_STATUS_INVALID_ARGUMENT,
                "fixed size %ux%u exceeds max_size %u", o->fixed_width, o->fixed_height, o->max_size);
    ISEAM_CHECK(o->threads <= 1024, ISEAM_STATUS_INVALID_ARGUMENT, "threads %u is too many (at most 1024)",
                o->threads);
    ISEAM_CHECK(o->mip_levels >= 1 && o->mip_levels <= ISEAM_MAX_STITCH_LEVELS, ISEAM_STATUS_INVALID_ARGUMENT,
                "mip_levels %u out of range [1, %u]", o->mip_levels, ISEAM_MAX_STITCH_LEVELS);
    // Level l is the atlas halved l times (DESIGN §4.9): every size and the
    // scale must halve exactly down to the coarsest seamless level.
    const uint32_t align = 1u << (o->mip_levels - 1);
    ISEAM_CHECK(o->max_size >= align, ISEAM_STATUS_INVALID_ARGUMENT,
                "mip_levels %u needs atlas sides that are multiples of %u, more than max_size %u allows", o->mip_levels,
                align, o->max_size);
    ISEAM_CHECK(o->scale % align == 0, ISEAM_STATUS_INVALID_ARGUMENT,
                "scale %u is not a multiple of %u, as mip_levels %u needs (2^(mip_levels-1)); choose a multiple or "
                "the automatic scale",
                o->scale, align, o->mip_levels);
    ISEAM_CHECK(o->fixed_width % align == 0 && o->fixed_height % align == 0, ISEAM_STATUS_INVALID_ARGUMENT,
                "fixed size %ux%u is not a multiple of %u, as mip_levels %u needs", o->fixed_width, o->fixed_height,
                align, o->mip_levels);
    BuildOptions b;
    b.filter = o->filter;
    b.threads = o->threads;
    b.max_memory = o->max_memory;
    b.firewalls = o->firewalls != 0;
    b.region_facets = o->region_facets;
    b.rotate_charts = o->rotate_charts != 0;
    b.power_of_two = o->power_of_two != 0;
    b.square = o->square != 0;
    b.fixed_width = o->fixed_width;
    b.fixed_height = o->fixed_height;
    b.scale = o->scale;
    b.max_size = o->max_size;
    b.coalesce = o->coalesce != 0;
    b.gpp_tolerance = o->gpp_tolerance;
    b.progress = o->progress;
    b.progress_user_data = o->progress_user_data;
    b.mip_levels = o->mip_levels;
    ISEAM_CHECK(o->max_level <= ISEAM_MAX_FACET_LEVEL, ISEAM_STATUS_INVALID_ARGUMENT,
                "max_level %u out of range [0, %u]", o->max_level, ISEAM_MAX_FACET_LEVEL);
    ISEAM_CHECK(std::isfinite(o->texel_density) && (o->texel_density >= 0 || o->texel_density == ISEAM_TEXEL_DENSITY_AUTO),
                ISEAM_STATUS_INVALID_ARGUMENT,
                "texel_density %g: expected a finite density > 0 (texels per world unit), "
                "ISEAM_TEXEL_DENSITY_AUTO, or 0 (off)",
                o->texel_density);
    ISEAM_CHECK(o->facet_levels != nullptr || o->facet_level_count == 0, ISEAM_STATUS_INVALID_ARGUMENT,
                "facet_level_count %zu with no facet_levels", o->facet_level_count);
    ISEAM_CHECK(o->facet_levels == nullptr || o->texel_density == 0, ISEAM_STATUS_INVALID_ARGUMENT,
                "facet_levels and texel_density are alternatives: give one");
    if (o->facet_levels) b.facet_levels.assign(o->facet_levels, o->facet_levels + o->facet_level_count);
    b.max_level = o->max_level;
    b.texel_density = o->texel_density;
    return b;
}


}  // namespace

void check_image_layout(uint32_t width, uint32_t height, uint32_t channels, iseam_format format, size_t row_pitch,
                        const char* what) {
    ISEAM_CHECK(width >= 1 && height >= 1, ISEAM_STATUS_INVALID_ARGUMENT, "%s: image size %ux%u is empty", what, width,
                height);
    ISEAM_CHECK(channels >= 1 && channels <= 4, ISEAM_STATUS_INVALID_ARGUMENT, "%s: image has %u channels, expected 1 to 4",
                what, channels);
    ISEAM_CHECK(format_bytes(format) != 0, ISEAM_STATUS_INVALID_ARGUMENT, "%s: unknown image format %d", what,
                int(format));
    const size_t row = size_t(width) * channels * format_bytes(format);
    ISEAM_CHECK(row_pitch >= row, ISEAM_STATUS_INVALID_ARGUMENT, "%s: row pitch %zu is smaller than a row (%zu bytes)",
                what, row_pitch, row);
}

ImageView view_of(const iseam_image* image, const char* what) {
    ISEAM_CHECK(image != nullptr && image->data != nullptr, ISEAM_STATUS_INVALID_ARGUMENT, "%s: no image (NULL)", what);
    ImageView v;
    v.data = static_cast<uint8_t*>(image->data);
    v.width = image->width;
    v.height = image->height;
    v.channels = image->channels;
    v.format = image->format;
    v.row_pitch = image->row_pitch ? image->row_pitch : size_t(image->width) * v.pixel_size();
    check_image_layout(v.width, v.height, v.channels, v.format, v.row_pitch, what);
    return v;
}

// A blob for the caller (freed with iseam_free): hook memory like the rest.
static void* copy_to_blob(const void* data, size_t size) {
    void* blob = allocate(size);
    if (size) std::memcpy(blob, data, size);
    return blob;
}

extern "C" {

unsigned iseam_version_number(void) { return ISEAM_VERSION_NUMBER; }

const char* iseam_version_string(void) {
#define ISEAM_STR2(x) #x
#define ISEAM_STR(x) ISEAM_STR2(x)
    return ISEAM_STR(ISEAM_VERSION_MAJOR) "." ISEAM_STR(ISEAM_VERSION_MINOR) "." ISEAM_STR(ISEAM_VERSION_PATCH);
}

const char* iseam_last_error(void) { return iseam::last_error(); }

const char* iseam_status_name(iseam_status status) {
    switch (status) {
#define ISEAM_CASE(x) \
    case x: return #x;
        ISEAM_CASE(ISEAM_STATUS_OK)
        ISEAM_CASE(ISEAM_STATUS_INVALID_ARGUMENT)
        ISEAM_CASE(ISEAM_STATUS_IO_ERROR)
        ISEAM_CASE(ISEAM_STATUS_INVALID_MESH)
        ISEAM_CASE(ISEAM_STATUS_NOT_GRID_PRESERVING)
        ISEAM_CASE(ISEAM_STATUS_LIMIT_EXCEEDED)
        ISEAM_CASE(ISEAM_STATUS_INVALID_STITCH_MAP)
        ISEAM_CASE(ISEAM_STATUS_SIZE_MISMATCH)
        ISEAM_CASE(ISEAM_STATUS_CANCELLED)
        ISEAM_CASE(ISEAM_STATUS_OUT_OF_MEMORY)
        ISEAM_CASE(ISEAM_STATUS_NO_DEVICE)
        ISEAM_CASE(ISEAM_STATUS_DEVICE_ERROR)
        ISEAM_CASE(ISEAM_STATUS_INTERNAL_ERROR)
        ISEAM_CASE(ISEAM_STATUS_UNSUPPORTED)
#undef ISEAM_CASE
        default: return "ISEAM_STATUS_UNKNOWN";
    }
}

void iseam_free(void* blob) { deallocate(blob); }

const char* iseam_filter_name(iseam_filter filter) {
    switch (filter) {
        case ISEAM_FILTER_NEAREST: return "nearest";
        case ISEAM_FILTER_BILINEAR: return "bilinear";
        case ISEAM_FILTER_BIQUADRATIC: return "biquadratic";
        case ISEAM_FILTER_BICUBIC: return "bicubic";
        default: return nullptr;
    }
}

iseam_status iseam_filter_parse(const char* name, iseam_filter* filter) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(name != nullptr && filter != nullptr);
        for (int f = ISEAM_FILTER_NEAREST; f <= ISEAM_FILTER_BICUBIC; ++f)
            if (std::strcmp(name, iseam_filter_name(iseam_filter(f))) == 0) {
                *filter = iseam_filter(f);
                return;
            }
        fail(ISEAM_STATUS_INVALID_ARGUMENT,
             format("unknown filter '%s' (expected nearest, bilinear, biquadratic or bicubic)", name));
    });
}

void iseam_mesh_desc_init(iseam_mesh_desc* desc) {
    if (!desc) return;
    zero_struct(desc);
}

iseam_status iseam_mesh_read(const char* path, iseam_mesh** out_mesh) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(path != nullptr && out_mesh != nullptr);
        auto handle = std::make_unique<iseam_mesh>();
        handle->mesh = io::read_mesh(path);
        try {
            validate_mesh(handle->mesh);
        } catch (const Error& e) {
            fail(e.status(), format("%s: %s", path, e.what()));
        }
        *out_mesh = handle.release();
    });
}

void iseam_mesh_destroy(iseam_mesh* mesh) { delete mesh; }

iseam_status iseam_mesh_get_desc(const iseam_mesh* mesh, iseam_mesh_desc* out_desc) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(mesh != nullptr && out_desc != nullptr);
        *out_desc = desc_of(mesh->mesh);
    });
}

void iseam_build_options_init(iseam_build_options* o) {
    if (!o) return;
    zero_struct(o);
    o->filter = ISEAM_FILTER_BILINEAR;
    o->scale = 0;
    o->max_size = 16384;
    o->coalesce = 1;
    o->gpp_tolerance = 1e-4;
    o->progress = nullptr;
    o->progress_user_data = nullptr;
    o->firewalls = 1;
    o->region_facets = 0;
    o->rotate_charts = 1;
    o->power_of_two = 0;
    o->square = 0;
    o->fixed_width = 0;
    o->fixed_height = 0;
    o->threads = 0;
    o->mip_levels = 1;
    o->facet_levels = nullptr;
    o->facet_level_count = 0;
    o->max_level = ISEAM_MAX_FACET_LEVEL;
    o->texel_density = 0;
}

iseam_status iseam_atlas_build(const iseam_mesh_desc* desc, const iseam_build_options* options,
                               iseam_atlas** out_atlas) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(desc != nullptr && out_atlas != nullptr);
        check_struct_size(*desc, "iseam_mesh_desc");
        BuildOptions b = build_options_of(options);
        auto handle = std::make_unique<iseam_atlas>();
        handle->atlas = build_atlas(mesh_from_desc(*desc), b);
        handle->map_handle = new iseam_stitch_map(handle->atlas.stitch_map);
        *out_atlas = handle.release();
    });
}

iseam_status iseam_atlas_build_from_file(const char* path, const iseam_build_options* options,
                                         iseam_atlas** out_atlas) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(path != nullptr && out_atlas != nullptr);
        BuildOptions b = build_options_of(options);
        Mesh mesh = io::read_mesh(path);
        auto handle = std::make_unique<iseam_atlas>();
        handle->atlas = build_atlas(std::move(mesh), b);
        handle->map_handle = new iseam_stitch_map(handle->atlas.stitch_map);
        *out_atlas = handle.release();
    });
}

void iseam_atlas_destroy(iseam_atlas* atlas) {
    if (!atlas) return;
    delete atlas->map_handle;
    delete atlas;
}

uint32_t iseam_atlas_width(const iseam_atlas* a) { return a ? a->atlas.width : 0; }
uint32_t iseam_atlas_height(const iseam_atlas* a) { return a ? a->atlas.height : 0; }
iseam_filter iseam_atlas_filter(const iseam_atlas* a) { return a ? a->atlas.filter : ISEAM_FILTER_INVALID; }
uint32_t iseam_atlas_scale(const iseam_atlas* a) { return a ? a->atlas.scale : 0; }
size_t iseam_atlas_corner_count(const iseam_atlas* a) { return a ? a->atlas.mesh.corner_count() : 0; }
const double* iseam_atlas_uvs(const iseam_atlas* a) { return a ? a->atlas.mesh.uvs.data() : nullptr; }
const double* iseam_atlas_texel_coords(const iseam_atlas* a) { return a ? a->atlas.texel_coords.data() : nullptr; }
const uint32_t* iseam_atlas_facet_charts(const iseam_atlas* a) { return a ? a->atlas.facet_chart.data() : nullptr; }
const uint8_t* iseam_atlas_facet_levels(const iseam_atlas* a) { return a ? a->atlas.facet_levels.data() : nullptr; }

iseam_status iseam_atlas_get_mesh(const iseam_atlas* atlas, iseam_mesh_desc* out_desc) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(atlas != nullptr && out_desc != nullptr);
        *out_desc = desc_of(atlas->atlas.mesh);
    });
}

iseam_status iseam_atlas_get_report(const iseam_atlas* atlas, iseam_report* out_report) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(atlas != nullptr && out_report != nullptr);
        check_struct_size(*out_report, "iseam_report");
        *out_report = make_report(atlas->atlas);
    });
}

char* iseam_atlas_report_json(const iseam_atlas* atlas) {
    char* out = nullptr;
    iseam_status s = guarded([&] {
        ISEAM_REQUIRE_ARG(atlas != nullptr);
        string json = report_json(atlas->atlas);
        out = static_cast<char*>(copy_to_blob(json.c_str(), json.size() + 1));
    });
    return s == ISEAM_STATUS_OK ? out : nullptr;
}

iseam_status iseam_atlas_write_obj(const iseam_atlas* atlas, const char* path) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(atlas != nullptr && path != nullptr);
        io::write_obj(path, atlas->atlas.mesh);
    });
}

iseam_status iseam_mesh_write_gltf(const char* path, const iseam_mesh_desc* mesh, iseam_filter filter,
                                   const char* texture_path) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(path != nullptr && mesh != nullptr);
        ISEAM_CHECK(filter >= ISEAM_FILTER_NEAREST && filter <= ISEAM_FILTER_BICUBIC, ISEAM_STATUS_INVALID_ARGUMENT,
                    "unknown filter %d", int(filter));
        io::write_gltf(path, mesh_from_desc(*mesh), filter, texture_path ? texture_path : "");
    });
}

const iseam_stitch_map* iseam_atlas_stitch_map(const iseam_atlas* atlas) { return atlas ? atlas->map_handle : nullptr; }

iseam_status iseam_stitch_map_load(const char* path, iseam_stitch_map** out_map) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(path != nullptr && out_map != nullptr);
        vector<uint8_t> data = read_whole_file(path);
        try {
            StitchMap map = deserialize_stitch_map(data.data(), data.size());
            *out_map = new iseam_stitch_map(std::move(map));
        } catch (const Error& e) {
            fail(e.status(), format("%s: %s", path, e.what()));
        }
    });
}

iseam_status iseam_stitch_map_load_memory(const void* data, size_t size, iseam_stitch_map** out_map) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(data != nullptr && out_map != nullptr);
        StitchMap map = deserialize_stitch_map(static_cast<const uint8_t*>(data), size);
        *out_map = new iseam_stitch_map(std::move(map));
    });
}

iseam_status iseam_stitch_map_save(const iseam_stitch_map* map, const char* path) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(map != nullptr && path != nullptr);
        vector<uint8_t> bytes = serialize_stitch_map(map->map);
        write_file_atomically(path, bytes.data(), bytes.size());
    });
}

iseam_status iseam_stitch_map_save_memory(const iseam_stitch_map* map, void** out_data, size_t* out_size) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(map != nullptr && out_data != nullptr && out_size != nullptr);
        vector<uint8_t> bytes = serialize_stitch_map(map->map);
        *out_data = copy_to_blob(bytes.data(), bytes.size());
        *out_size = bytes.size();
    });
}

void iseam_stitch_map_destroy(iseam_stitch_map* map) { delete map; }

iseam_status iseam_stitch_map_get_info(const iseam_stitch_map* map, iseam_stitch_map_info* info) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(map != nullptr && info != nullptr);
        check_struct_size(*info, "iseam_stitch_map_info");
        iseam_stitch_map_info out{};
        out.struct_size = sizeof out;
        out.filter = map->map.filter;
        out.width = map->map.width;
        out.height = map->map.height;
        out.levels = uint32_t(map->map.levels.size());
        for (const StitchLevel& level : map->map.levels) {
            out.waves += uint32_t(level.waves.size());
            for (const StitchWave& w : level.waves) {
                out.rows += w.dst.size();
                out.terms += w.src.size();
            }
        }
        *info = out;
    });
}

uint32_t iseam_stitch_map_level_waves(const iseam_stitch_map* map, uint32_t level) {
    if (!map || level >= map->map.levels.size()) return 0;
    return uint32_t(map->map.levels[level].waves.size());
}

iseam_status iseam_stitch_map_get_wave(const iseam_stitch_map* map, uint32_t level, uint32_t wave,
                                       iseam_wave_view* out) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(map != nullptr && out != nullptr);
        ISEAM_CHECK(level < map->map.levels.size() && wave < map->map.levels[level].waves.size(),
                    ISEAM_STATUS_INVALID_ARGUMENT, "no wave %u at level %u", wave, level);
        const StitchWave& w = map->map.levels[level].waves[wave];
        out->rows = uint32_t(w.dst.size());
        out->terms = uint32_t(w.src.size());
        out->dst = w.dst.data();
        out->offsets = w.offsets.data();
        out->src = w.src.data();
        out->weights = w.weights.data();
    });
}

iseam_status iseam_stitch_map_create(iseam_filter filter, uint32_t width, uint32_t height, uint32_t levels,
                                     const uint32_t* waves_per_level, const iseam_wave_view* waves,
                                     iseam_stitch_map** out_map) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(out_map != nullptr && levels >= 1 && levels <= ISEAM_MAX_STITCH_LEVELS && waves_per_level != nullptr);
        StitchMap map;
        map.filter = filter;
        map.width = width;
        map.height = height;
        size_t k = 0;
        for (uint32_t l = 0; l < levels; ++l) {
            StitchLevel level;
            level.width = std::max(1u, width >> l);
            level.height = std::max(1u, height >> l);
            for (uint32_t i = 0; i < waves_per_level[l]; ++i, ++k) {
                ISEAM_REQUIRE_ARG(waves != nullptr);
                const iseam_wave_view& v = waves[k];
                ISEAM_CHECK(v.rows == 0 || (v.dst && v.offsets), ISEAM_STATUS_INVALID_ARGUMENT,
                            "wave %zu: NULL dst or offsets", k);
                StitchWave w;
                w.dst.assign(v.dst, v.dst + v.rows);
                if (v.offsets) w.offsets.assign(v.offsets, v.offsets + v.rows + 1);
                else w.offsets.assign(1, 0);
                uint32_t terms = w.offsets.back();
                ISEAM_CHECK(terms == v.terms, ISEAM_STATUS_INVALID_STITCH_MAP,
                            "wave %zu: offsets end at %u but terms is %u", k, terms, v.terms);
                ISEAM_CHECK(terms == 0 || (v.src && v.weights), ISEAM_STATUS_INVALID_ARGUMENT,
                            "wave %zu: NULL src or weights", k);
                w.src.assign(v.src, v.src + terms);
                w.weights.assign(v.weights, v.weights + terms);
                level.waves.push_back(std::move(w));
            }
            map.levels.push_back(std::move(level));
        }
        validate_stitch_map(map);
        *out_map = new iseam_stitch_map(std::move(map));
    });
}

size_t iseam_format_size(iseam_format format) { return format_bytes(format); }

iseam_status iseam_image_read(const char* path, iseam_image* out_image) {
    return iseam_image_read_level(path, 0, out_image);
}

iseam_status iseam_image_write(const char* path, const iseam_image* image) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(path != nullptr);
        io::write_image(path, view_of(image));
    });
}

iseam_status iseam_image_write_mip_chain(const char* path, const iseam_image* levels, uint32_t count) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(path != nullptr && levels != nullptr);
        // Bounded before any level is read: no image side exceeds 2^32 - 1, so
        // no chain has more than 32 levels (the writer checks the exact count).
        ISEAM_CHECK(count >= 1 && count <= 32, ISEAM_STATUS_INVALID_ARGUMENT,
                    "iseam_image_write_mip_chain: count %u: expected 1 to 32 levels", count);
        vector<ImageView> views(count);
        for (uint32_t l = 0; l < count; ++l) views[l] = view_of(&levels[l], format("levels[%u]", l).c_str());
        io::write_mip_chain(path, views.data(), count);
    });
}

iseam_status iseam_image_read_level(const char* path, uint32_t level, iseam_image* out_image) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(path != nullptr && out_image != nullptr);
        io::Image img = io::read_image_level(path, level);
        out_image->data = copy_to_blob(img.pixels.data(), img.pixels.size());
        out_image->width = img.width;
        out_image->height = img.height;
        out_image->channels = img.channels;
        out_image->format = img.format;
        out_image->row_pitch = size_t(img.width) * img.channels * iseam_format_size(img.format);
    });
}

void iseam_stitch_options_init(iseam_stitch_options* o) {
    if (!o) return;
    zero_struct(o);
}

// The reference stitch behind both entry points. region: NULL for the whole
// level, else the name of the region call (for messages), whose rects select
// the rows to apply.
static iseam_status stitch_map_apply(const iseam_stitch_map* map, uint32_t level, const iseam_image* image,
                                     const iseam_rect* rects, size_t rect_count, const iseam_stitch_options* options,
                                     const char* region) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(map != nullptr);
        const bool srgb = srgb_of(options);
        const ImageView v = view_of(image);
        const StitchLevel& l = checked_level(map->map, level, v);
        if (!region) return stitch_level_reference(l, v, srgb);
        const vector<TexelRect> r = checked_rects(rects, rect_count, l.width, l.height, region);
        const RowSelection rows = map->regions.get(map->map, level).select(r);
        stitch_level_reference(l, v, srgb, &rows);
    });
}

iseam_status iseam_stitch_map_apply(const iseam_stitch_map* map, uint32_t level, const iseam_image* image,
                                    const iseam_stitch_options* options) {
    return stitch_map_apply(map, level, image, nullptr, 0, options, nullptr);
}

iseam_status iseam_stitch_map_apply_region(const iseam_stitch_map* map, uint32_t level, const iseam_image* image,
                                           const iseam_rect* rects, size_t rect_count,
                                           const iseam_stitch_options* options) {
    return stitch_map_apply(map, level, image, rects, rect_count, options, "iseam_stitch_map_apply_region");
}

iseam_status iseam_sample(const iseam_image* image, iseam_filter filter, double x, double y, float* out) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(out != nullptr);
        ImageView v = view_of(image);
        ISEAM_CHECK(iseam_filter_name(filter) != nullptr, ISEAM_STATUS_INVALID_ARGUMENT, "unknown filter %d",
                    int(filter));
        sample(v, filter, x, y, out);
    });
}

void iseam_seam_error_options_init(iseam_seam_error_options* o) {
    if (!o) return;
    zero_struct(o);
    o->samples_per_edge = 16;
    o->seed = 1;
}

iseam_status iseam_seam_error(const iseam_mesh_desc* desc, const iseam_image* image, iseam_filter filter,
                              const iseam_seam_error_options* options, iseam_seam_error_result* out_result) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(desc != nullptr && out_result != nullptr);
        ISEAM_CHECK(desc->uvs != nullptr, ISEAM_STATUS_INVALID_MESH, "seam error: the mesh has no UVs");
        const iseam_seam_error_options resolved =
            options_or_defaults(options, iseam_seam_error_options_init, "iseam_seam_error_options");
        options = &resolved;
        ISEAM_CHECK(iseam_filter_name(filter) != nullptr, ISEAM_STATUS_INVALID_ARGUMENT, "unknown filter %d",
                    int(filter));
        ImageView v = view_of(image);
        Mesh mesh = mesh_from_desc(*desc);
        *out_result = seam_error(mesh, v, filter, options->samples_per_edge, options->seed);
    });
}

}  // extern "C"
