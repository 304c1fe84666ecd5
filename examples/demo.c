/*
 * iseam demo: the whole story on an embedded model, against the public header
 * only. The default model is generated (examples/common/models.c): a
 * cube-sphere of 6 x 8 x 8 quads whose GPP is re-randomised per facet, so that
 * seams run everywhere, as in a real quad-remesher's output.
 *
 *   iseam_demo OUTPUT_DIR [--filter F] [--scale K]
 *
 * Builds the atlas, fills it with random texels (the hardest texture for a
 * seam: no two neighbours agree), measures the seam error, stitches, measures
 * again, and writes OUTPUT_DIR/{atlas.obj, atlas.ism, report.json,
 * atlas-before.png, atlas-after.png}. Then the pictures of docs/pictures.md:
 * the "noise" pattern baked into a bicubic atlas, rendered close up at a seam
 * before and after stitching (seam-before.png, seam-after.png).
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "common/models.h"
#include "iseam/iseam.h"

static int fail(const char* what) {
    fprintf(stderr, "iseam_demo: %s: %s\n", what, iseam_last_error());
    return 1;
}

static int progress(void* user, const char* stage, double fraction) {
    (void)user;
    if (fraction == 0.0) fprintf(stderr, "  %s...\n", stage);
    return 0;
}

static uint64_t next_random(uint64_t* s) {
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static char* join(const char* dir, const char* name) {
    size_t n = strlen(dir) + strlen(name) + 2;
    char* p = malloc(n);
    if (p) snprintf(p, n, "%s/%s", dir, name);
    return p;
}

/* Renders the atlas mesh close up at its longest seam edge, textured with
 * image (unshaded, so only the texture shows), into a 320 x 240 PNG. */
static int render_picture(const iseam_mesh_desc* mesh, const iseam_image* image, iseam_filter filter,
                          const char* path) {
    iseam_render_options ro;
    iseam_image pic = {0};
    iseam_render_options_init(&ro);
    ro.filter = filter;
    ro.zoom_on_seams = 1;
    ro.shading = 0;
    pic.width = 320;
    pic.height = 240;
    pic.channels = 3;
    pic.format = ISEAM_FORMAT_UINT8;
    pic.data = malloc(320 * 240 * 3);
    if (!pic.data) return 0;
    int ok = iseam_render(mesh, image, &ro, &pic) == ISEAM_STATUS_OK && iseam_image_write(path, &pic) == ISEAM_STATUS_OK;
    free(pic.data);
    return ok;
}

/* The pictures of the README (docs/pictures.md): the smooth "noise" pattern
 * baked into a bicubic atlas of the same model (k = 2, 10 noise cells per
 * world unit), rendered close up at a seam before and after stitching.
 * Bicubic because a B-spline reads texels outside each facet, whose
 * values a baker can only extrapolate: that is where seams show. (With
 * bilinear and even k a baked smooth pattern has no visible seam to begin
 * with, DESIGN §4.4.) Returns 0 after a message on failure. */
static int seam_pictures(const char* out_dir, const iseam_mesh_desc* desc) {
    const double frequency = 10;
    iseam_build_options o;
    iseam_build_options_init(&o);
    o.filter = ISEAM_FILTER_BICUBIC;
    o.scale = 2;
    iseam_atlas* atlas = NULL;
    if (iseam_atlas_build(desc, &o, &atlas) != ISEAM_STATUS_OK) return fail("pictures: build"), 0;
    iseam_image image = {0};
    image.width = iseam_atlas_width(atlas);
    image.height = iseam_atlas_height(atlas);
    image.channels = 4;
    image.format = ISEAM_FORMAT_UINT8;
    image.data = malloc((size_t)image.width * image.height * 4);
    if (!image.data) return 0;
    iseam_bake_options bo;
    iseam_bake_options_init(&bo);
    bo.frequency = frequency;
    bo.pattern_size = 1; /* per world unit (the pictures were made so) */
    iseam_mesh_desc mesh;
    iseam_atlas_get_mesh(atlas, &mesh);
    iseam_seam_error_result before, after;
    char* paths[2] = {join(out_dir, "seam-before.png"), join(out_dir, "seam-after.png")};
    int ok = paths[0] && paths[1];
    if (ok && iseam_atlas_bake_procedural(atlas, "noise", &bo, &image) != ISEAM_STATUS_OK) ok = (fail("bake"), 0);
    if (ok && iseam_seam_error(&mesh, &image, o.filter, NULL, &before) != ISEAM_STATUS_OK) ok = (fail("seam error"), 0);
    if (ok && !render_picture(&mesh, &image, o.filter, paths[0])) ok = (fail("render"), 0);
    if (ok && iseam_stitch_map_apply(iseam_atlas_stitch_map(atlas), 0, &image, NULL) != ISEAM_STATUS_OK)
        ok = (fail("stitch"), 0);
    if (ok && iseam_seam_error(&mesh, &image, o.filter, NULL, &after) != ISEAM_STATUS_OK) ok = (fail("seam error"), 0);
    if (ok && !render_picture(&mesh, &image, o.filter, paths[1])) ok = (fail("render"), 0);
    if (ok) {
        printf("\nbaked \"noise\" into a bicubic atlas (k = %u, %u x %u), seam error (8-bit steps):\n", o.scale,
               image.width, image.height);
        printf("  before stitching: max %.3f  rms %.3f\n", before.max_error * 255.0, before.rms_error * 255.0);
        printf("  after stitching:  max %.3f  rms %.3f\n", after.max_error * 255.0, after.rms_error * 255.0);
        printf("wrote %s/{seam-before.png, seam-after.png}\n", out_dir);
    }
    for (int i = 0; i < 2; ++i) free(paths[i]);
    free(image.data);
    iseam_atlas_destroy(atlas);
    return ok;
}

int main(int argc, char** argv) {
    const char* out_dir = NULL;
    iseam_build_options options;
    iseam_build_options_init(&options);
    options.scale = 8;
    options.progress = progress;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--filter") && i + 1 < argc) {
            if (iseam_filter_parse(argv[++i], &options.filter) != ISEAM_STATUS_OK) return fail("--filter");
        } else if (!strcmp(argv[i], "--scale") && i + 1 < argc) {
            options.scale = (uint32_t)strtoul(argv[++i], NULL, 10);
            if (options.scale == 0) {
                fprintf(stderr, "iseam_demo: --scale must be >= 1\n");
                return 2;
            }
        } else if (!strcmp(argv[i], "--help")) {
            printf("usage: iseam_demo OUTPUT_DIR [--filter nearest|bilinear|biquadratic|bicubic] [--scale K]\n"
                   "Builds a seamless atlas for an embedded cube-sphere with a re-randomised GPP, fills it with\n"
                   "random texels, and prints the seam error before and after stitching (default bilinear, k = 8).\n");
            return 0;
        } else if (!out_dir && argv[i][0] != '-') {
            out_dir = argv[i];
        } else {
            fprintf(stderr, "iseam_demo: unknown argument '%s' (try --help)\n", argv[i]);
            return 2;
        }
    }
    if (!out_dir) out_dir = "demo-output";
    if (mkdir(out_dir, 0777) != 0 && errno != EEXIST) {
        perror(out_dir);
        return 1;
    }

    model_mesh sphere, model;
    if (model_cube_sphere(8, &sphere) != 0 || model_rerandomize(&sphere, 2010, 40, &model) != 0) {
        fprintf(stderr, "iseam_demo: could not generate the default model\n");
        return 1;
    }
    model_free(&sphere);
    iseam_mesh_desc desc = model_desc(&model);
    printf("iseam %s demo: cube-sphere, %zu quads, GPP re-randomised per facet, filter %s, scale %u\n",
           iseam_version_string(), desc.facet_count, iseam_filter_name(options.filter), options.scale);

    iseam_atlas* atlas = NULL;
    if (iseam_atlas_build(&desc, &options, &atlas) != ISEAM_STATUS_OK) return fail("build");
    char* report = iseam_atlas_report_json(atlas);
    printf("report:\n%s", report ? report : "");

    const uint32_t w = iseam_atlas_width(atlas), h = iseam_atlas_height(atlas);
    iseam_image image = {0};
    image.width = w;
    image.height = h;
    image.channels = 4;
    image.format = ISEAM_FORMAT_UINT8;
    image.data = malloc((size_t)w * h * 4);
    if (!image.data) return 1;
    uint64_t seed = 42;
    for (size_t i = 0; i < (size_t)w * h * 4; ++i) ((uint8_t*)image.data)[i] = (uint8_t)next_random(&seed);

    iseam_mesh_desc atlas_mesh;
    iseam_atlas_get_mesh(atlas, &atlas_mesh);
    iseam_seam_error_result before, after;
    if (iseam_seam_error(&atlas_mesh, &image, options.filter, NULL, &before) != ISEAM_STATUS_OK)
        return fail("seam error");

    char* before_png = join(out_dir, "atlas-before.png");
    char* after_png = join(out_dir, "atlas-after.png");
    char* obj = join(out_dir, "atlas.obj");
    char* ism = join(out_dir, "atlas.ism");
    char* json = join(out_dir, "report.json");
    if (iseam_image_write(before_png, &image) != ISEAM_STATUS_OK) return fail(before_png);
    if (iseam_stitch_map_apply(iseam_atlas_stitch_map(atlas), 0, &image, NULL) != ISEAM_STATUS_OK)
        return fail("stitch");
    if (iseam_seam_error(&atlas_mesh, &image, options.filter, NULL, &after) != ISEAM_STATUS_OK)
        return fail("seam error");
    if (iseam_image_write(after_png, &image) != ISEAM_STATUS_OK) return fail(after_png);
    if (iseam_atlas_write_obj(atlas, obj) != ISEAM_STATUS_OK) return fail(obj);
    if (iseam_stitch_map_save(iseam_atlas_stitch_map(atlas), ism) != ISEAM_STATUS_OK) return fail(ism);
    FILE* f = fopen(json, "wb");
    if (!f || fputs(report, f) < 0 || fclose(f) != 0) {
        perror(json);
        return 1;
    }

    printf("\nseam error on random texels, %zu seam edges, %zu samples (8-bit steps):\n", before.seam_edges,
           before.samples);
    printf("  before stitching: max %.3f  rms %.3f\n", before.max_error * 255.0, before.rms_error * 255.0);
    printf("  after stitching:  max %.3f  rms %.3f\n", after.max_error * 255.0, after.rms_error * 255.0);
    printf("wrote %s/{atlas.obj, atlas.ism, report.json, atlas-before.png, atlas-after.png}\n", out_dir);

    if (!seam_pictures(out_dir, &desc)) return 1;

    free(before_png), free(after_png), free(obj), free(ism), free(json);
    free(image.data);
    iseam_free(report);
    iseam_atlas_destroy(atlas);
    model_free(&model);
    return after.max_error == 0.0 ? 0 : 3;
}
