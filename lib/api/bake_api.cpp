// The extern "C" functions of the "Baking and rendering" section of iseam.h,
// each behind the one exception barrier (iseam::guarded). Outputs are computed
// in full before the caller's image is written, so a failed call leaves it
// untouched.
#include "api/handles.hpp"
#include "build/input.hpp"
#include "run/reference.hpp"
#include "tools/bake.hpp"
#include "tools/render.hpp"
#include "tools/transfer.hpp"

#include <cstring>

using namespace iseam;

namespace {

iseam_bake_options bake_options(const iseam_bake_options* options) {
    return options_or_defaults(options, iseam_bake_options_init, "iseam_bake_options");
}

Mesh atlas_mesh(const iseam_mesh_desc* desc) {
    ISEAM_REQUIRE_ARG(desc != nullptr);
    ISEAM_CHECK(desc->uvs != nullptr, ISEAM_STATUS_INVALID_MESH, "bake: the atlas mesh has no UVs");
    return mesh_from_desc(*desc);
}

void check_filter(iseam_filter filter) {
    ISEAM_CHECK(iseam_filter_name(filter) != nullptr, ISEAM_STATUS_INVALID_ARGUMENT, "unknown filter %d", int(filter));
}

void bake_procedural_into(const Mesh& mesh, iseam_filter filter, const char* pattern, const iseam_bake_options* options,
                          const iseam_image* out) {
    const iseam_bake_options o = bake_options(options);
    const Pattern p = parse_pattern(pattern, o.frequency, o.pattern_size, &mesh);
    check_filter(filter);
    const ImageView v = view_of(out, "bake");
    store_rgba(bake_procedural(mesh, filter, v.width, v.height, p), v);
}

// Transfer, then new_map's level 0 (checked first, so a map of another size
// fails before the new image is written).
void transfer_into(const Mesh& old_mesh, const iseam_image* old_image, const Mesh& new_mesh, iseam_filter filter,
                   const StitchMap* new_map, const iseam_image* new_image, const iseam_stitch_options* options) {
    const bool srgb = srgb_of(options);
    check_filter(filter);
    const ImageView from = view_of(old_image, "old image");
    const ImageView to = view_of(new_image, "new image");
    const StitchLevel* level = nullptr;
    if (new_map) {
        ISEAM_CHECK(new_map->filter == filter, ISEAM_STATUS_INVALID_ARGUMENT,
                    "transfer: the new stitch map is for the %s filter, not %s", iseam_filter_name(new_map->filter),
                    iseam_filter_name(filter));
        level = &checked_level(*new_map, 0, to);
    }
    transfer(old_mesh, from, new_mesh, to, filter, srgb);
    if (level) stitch_level_reference(*level, to, srgb);
}

Mesh transfer_mesh(const iseam_mesh_desc* desc, const char* which) {
    ISEAM_CHECK(desc != nullptr, ISEAM_STATUS_INVALID_ARGUMENT, "iseam_transfer: the %s mesh is NULL", which);
    ISEAM_CHECK(desc->uvs != nullptr, ISEAM_STATUS_INVALID_MESH, "transfer: the %s atlas mesh has no UVs", which);
    return mesh_from_desc(*desc);
}

}  // namespace

extern "C" {

void iseam_bake_options_init(iseam_bake_options* o) {
    if (!o) return;
    zero_struct(o);
    o->frequency = 8.0;
    o->max_distance = 0.0;
    o->pattern_size = 0.0;
}

iseam_status iseam_bake_procedural(const iseam_mesh_desc* mesh, iseam_filter filter, const char* pattern,
                                   const iseam_bake_options* options, const iseam_image* out) {
    return guarded([&] { bake_procedural_into(atlas_mesh(mesh), filter, pattern, options, out); });
}

iseam_status iseam_atlas_bake_procedural(const iseam_atlas* atlas, const char* pattern,
                                         const iseam_bake_options* options, const iseam_image* out) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(atlas != nullptr);
        ISEAM_REQUIRE_ARG(out != nullptr);
        ISEAM_CHECK(out->width == atlas->atlas.width && out->height == atlas->atlas.height, ISEAM_STATUS_SIZE_MISMATCH,
                    "bake: image is %ux%u but the atlas is %ux%u", out->width, out->height, atlas->atlas.width,
                    atlas->atlas.height);
        bake_procedural_into(atlas->atlas.mesh, atlas->atlas.filter, pattern, options, out);
    });
}

iseam_status iseam_pattern_eval(const char* pattern, const iseam_bake_options* options, const double* point,
                                float* out_rgb) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(point != nullptr && out_rgb != nullptr);
        const iseam_bake_options o = bake_options(options);
        const Pattern p = parse_pattern(pattern, o.frequency, o.pattern_size, nullptr);
        eval_pattern(p, point, out_rgb);
    });
}

void iseam_bake_source_init(iseam_bake_source* s) {
    if (!s) return;
    zero_struct(s);
}

iseam_status iseam_bake_from_source(const iseam_mesh_desc* mesh, iseam_filter filter, const iseam_bake_source* source,
                                    const iseam_bake_options* options, const iseam_image* out) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(source != nullptr);
        check_struct_size(*source, "iseam_bake_source");
        ISEAM_CHECK(source->mesh != nullptr, ISEAM_STATUS_INVALID_ARGUMENT, "bake: the source has no mesh");
        ISEAM_CHECK(source->texture != nullptr || source->vertex_colors != nullptr, ISEAM_STATUS_INVALID_ARGUMENT,
                    "bake: the source has neither a texture nor vertex colours");
        const iseam_bake_options o = bake_options(options);
        ISEAM_CHECK(o.max_distance >= 0, ISEAM_STATUS_INVALID_ARGUMENT, "bake: max_distance %g is negative",
                    o.max_distance);
        check_filter(filter);
        const Mesh target = atlas_mesh(mesh);
        const Mesh src = mesh_from_desc(*source->mesh);
        ImageView texture;
        BakeSource s;
        s.mesh = &src;
        if (source->texture) {
            texture = view_of(source->texture, "bake source texture");
            s.texture = &texture;
        } else {
            s.vertex_colors = source->vertex_colors;
        }
        const ImageView v = view_of(out, "bake");
        store_rgba(bake_from_source(target, filter, v.width, v.height, s, o.max_distance), v);
    });
}

iseam_status iseam_transfer(const iseam_mesh_desc* old_mesh, const iseam_image* old_image,
                            const iseam_mesh_desc* new_mesh, iseam_filter filter, const iseam_stitch_map* new_map,
                            const iseam_image* new_image, const iseam_stitch_options* options) {
    return guarded([&] {
        const Mesh from = transfer_mesh(old_mesh, "old");
        const Mesh to = transfer_mesh(new_mesh, "new");
        transfer_into(from, old_image, to, filter, new_map ? &new_map->map : nullptr, new_image, options);
    });
}

iseam_status iseam_atlas_transfer(const iseam_atlas* old_atlas, const iseam_image* old_image,
                                  const iseam_atlas* new_atlas, const iseam_image* new_image,
                                  const iseam_stitch_options* options) {
    return guarded([&] {
        ISEAM_CHECK(old_atlas != nullptr && new_atlas != nullptr, ISEAM_STATUS_INVALID_ARGUMENT,
                    "iseam_atlas_transfer: the %s atlas is NULL", old_atlas ? "new" : "old");
        ISEAM_CHECK(old_image != nullptr && new_image != nullptr, ISEAM_STATUS_INVALID_ARGUMENT,
                    "iseam_atlas_transfer: the %s image is NULL", old_image ? "new" : "old");
        const Atlas& from = old_atlas->atlas;
        const Atlas& to = new_atlas->atlas;
        ISEAM_CHECK(from.filter == to.filter, ISEAM_STATUS_INVALID_ARGUMENT,
                    "transfer: the old atlas is for the %s filter and the new one for %s: they must agree",
                    iseam_filter_name(from.filter), iseam_filter_name(to.filter));
        ISEAM_CHECK(old_image->width == from.width && old_image->height == from.height, ISEAM_STATUS_SIZE_MISMATCH,
                    "transfer: the old image is %ux%u but the old atlas is %ux%u", old_image->width,
                    old_image->height, from.width, from.height);
        ISEAM_CHECK(new_image->width == to.width && new_image->height == to.height, ISEAM_STATUS_SIZE_MISMATCH,
                    "transfer: the new image is %ux%u but the new atlas is %ux%u", new_image->width,
                    new_image->height, to.width, to.height);
        transfer_into(from.mesh, old_image, to.mesh, from.filter, &to.stitch_map, new_image, options);
    });
}

const float* iseam_mesh_vertex_colors(const iseam_mesh* mesh) {
    if (!mesh || mesh->mesh.colors.empty()) return nullptr;
    return mesh->mesh.colors.data();
}

void iseam_render_options_init(iseam_render_options* o) {
    if (!o) return;
    zero_struct(o);
    o->filter = ISEAM_FILTER_BILINEAR;
    o->azimuth = 30;
    o->elevation = 20;
    o->fov = 40;
    o->diff_gain = 8;
    o->frequency = 8;
    o->pattern_size = 0;
    o->shading = 1;
}

iseam_status iseam_render(const iseam_mesh_desc* mesh, const iseam_image* texture, const iseam_render_options* options,
                          const iseam_image* out) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(mesh != nullptr);
        const iseam_render_options resolved =
            options_or_defaults(options, iseam_render_options_init, "iseam_render_options");
        options = &resolved;
        check_filter(options->filter);
        ISEAM_CHECK(mesh->uvs != nullptr, ISEAM_STATUS_INVALID_MESH, "render: the mesh has no UVs");
        const Mesh m = mesh_from_desc(*mesh);
        const ImageView tex = view_of(texture, "render texture");
        const ImageView pic = view_of(out, "render picture");
        ISEAM_CHECK(pic.channels >= 3, ISEAM_STATUS_INVALID_ARGUMENT, "render: the picture needs 3 or 4 channels, not %u",
                    pic.channels);
        RenderOptions r;
        r.filter = options->filter;
        r.azimuth = options->azimuth;
        r.elevation = options->elevation;
        r.fov = options->fov;
        r.zoom_on_seams = options->zoom_on_seams != 0;
        r.diff_gain = options->diff_gain;
        r.shading = options->shading != 0 && !options->diff_pattern;
        r.output_uvs = options->output_uvs != 0;
        Pattern diff;
        if (options->diff_pattern) {
            diff = parse_pattern(options->diff_pattern, options->frequency, options->pattern_size, &m);
            r.diff = &diff;
        }
        const vector<float> rgb = render(m, tex, r, pic.width, pic.height);
        vector<float> rgba(size_t(pic.width) * pic.height * 4);
        for (size_t p = 0; p < size_t(pic.width) * pic.height; ++p) {
            for (int c = 0; c < 3; ++c) rgba[4 * p + c] = rgb[3 * p + c];
            rgba[4 * p + 3] = 1.0f;
        }
        store_rgba(rgba, pic);
    });
}

}  // extern "C"
