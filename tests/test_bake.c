/*
 * Baking into an atlas through the public API (iseam.h, "Baking and
 * rendering"): procedural patterns, textured sources, vertex colours, and the
 * errors of bad inputs. Model: a cube-sphere of 6 x 3 x 3 quads whose GPP is
 * re-randomised per facet (examples/common/models.h), so seams run everywhere.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "iseam/iseam.h"
#include "models.h"

static model_mesh g_model;

static int setup(void** state) {
    model_mesh sphere;
    (void)state;
    if (model_cube_sphere(3, &sphere) != 0) return -1;
    if (model_rerandomize(&sphere, 7, 20, &g_model) != 0) return -1;
    model_free(&sphere);
    return 0;
}

static int teardown(void** state) {
    (void)state;
    model_free(&g_model);
    return 0;
}

static iseam_atlas* build(iseam_filter filter, uint32_t scale) {
    iseam_build_options o;
    iseam_atlas* atlas = NULL;
    iseam_mesh_desc desc = model_desc(&g_model);
    iseam_build_options_init(&o);
    o.filter = filter;
    o.scale = scale;
    if (iseam_atlas_build(&desc, &o, &atlas) != ISEAM_STATUS_OK) fail_msg("build: %s", iseam_last_error());
    return atlas;
}

/* A float RGBA image of the atlas size, filled with `fill`. */
static iseam_image new_image(uint32_t w, uint32_t h, uint32_t channels, float fill) {
    iseam_image im;
    size_t i;
    memset(&im, 0, sizeof im);
    im.width = w;
    im.height = h;
    im.channels = channels;
    im.format = ISEAM_FORMAT_FLOAT32;
    im.data = malloc((size_t)w * h * channels * sizeof(float));
    assert_non_null(im.data);
    for (i = 0; i < (size_t)w * h * channels; ++i) ((float*)im.data)[i] = fill;
    return im;
}

static float texel(const iseam_image* im, uint32_t i, uint32_t j, uint32_t c) {
    return ((const float*)im->data)[((size_t)(im->height - 1 - j) * im->width + i) * im->channels + c];
}

/* DESIGN §8 with a baked pattern instead of random texels: after stitching
 * the seam error is 0 for every filter. Before stitching it is not (the B-spline
 * filters read extrapolated border texels), which shows the check can fail. */
static void procedural_bake_then_stitch_has_no_seam_error(void** state) {
    static const iseam_filter filters[] = {ISEAM_FILTER_NEAREST, ISEAM_FILTER_BILINEAR, ISEAM_FILTER_BIQUADRATIC,
                                           ISEAM_FILTER_BICUBIC};
    size_t k;
    (void)state;
    for (k = 0; k < 4; ++k) {
        iseam_atlas* atlas = build(filters[k], 4);
        iseam_mesh_desc mesh;
        iseam_seam_error_result before, after;
        iseam_image im = new_image(iseam_atlas_width(atlas), iseam_atlas_height(atlas), 4, -1.0f);
        iseam_mesh_desc_init(&mesh);
        assert_int_equal(iseam_atlas_get_mesh(atlas, &mesh), ISEAM_STATUS_OK);
        assert_int_equal(iseam_atlas_bake_procedural(atlas, "noise", NULL, &im), ISEAM_STATUS_OK);
        assert_int_equal(iseam_seam_error(&mesh, &im, filters[k], NULL, &before), ISEAM_STATUS_OK);
        assert_int_equal(iseam_stitch_map_apply(iseam_atlas_stitch_map(atlas), 0, &im, NULL), ISEAM_STATUS_OK);
        assert_int_equal(iseam_seam_error(&mesh, &im, filters[k], NULL, &after), ISEAM_STATUS_OK);
        print_message("%-11s seam error before %.3g, after %.3g (%zu seam edges)\n", iseam_filter_name(filters[k]),
                      before.max_error, after.max_error, after.seam_edges);
        assert_true(after.seam_edges > 0);
        assert_true(after.max_error <= 1e-6);
        if (filters[k] == ISEAM_FILTER_BIQUADRATIC || filters[k] == ISEAM_FILTER_BICUBIC)
            assert_true(before.max_error > 1e-4);
        free(im.data);
        iseam_atlas_destroy(atlas);
    }
}

/* The default frequency counts cells across the model, so the same atlas
 * baked on the model scaled 256 times gives the same image (a power of two:
 * exactly); counted per world unit (pattern_size 1) it does not. */
static void pattern_frequency_follows_the_model_size(void** state) {
    iseam_atlas* atlas = build(ISEAM_FILTER_BILINEAR, 4);
    const uint32_t w = iseam_atlas_width(atlas), h = iseam_atlas_height(atlas);
    iseam_image small = new_image(w, h, 4, 0.0f), large = new_image(w, h, 4, 0.0f);
    iseam_mesh_desc mesh, scaled;
    iseam_bake_options per_unit;
    double* positions;
    size_t k;
    (void)state;
    iseam_mesh_desc_init(&mesh);
    iseam_atlas_get_mesh(atlas, &mesh);
    positions = malloc(3 * mesh.vertex_count * sizeof(double));
    assert_non_null(positions);
    for (k = 0; k < 3 * mesh.vertex_count; ++k) positions[k] = 256 * mesh.positions[k];
    scaled = mesh;
    scaled.positions = positions;
    assert_int_equal(iseam_bake_procedural(&mesh, ISEAM_FILTER_BILINEAR, "noise", NULL, &small), ISEAM_STATUS_OK);
    assert_int_equal(iseam_bake_procedural(&scaled, ISEAM_FILTER_BILINEAR, "noise", NULL, &large), ISEAM_STATUS_OK);
    assert_memory_equal(small.data, large.data, (size_t)w * h * 4 * sizeof(float));
    iseam_bake_options_init(&per_unit);
    per_unit.pattern_size = 1;
    assert_int_equal(iseam_bake_procedural(&scaled, ISEAM_FILTER_BILINEAR, "noise", &per_unit, &large), ISEAM_STATUS_OK);
    assert_true(memcmp(small.data, large.data, (size_t)w * h * 4 * sizeof(float)) != 0);
    per_unit.pattern_size = -1;
    assert_int_equal(iseam_bake_procedural(&mesh, ISEAM_FILTER_BILINEAR, "noise", &per_unit, &large),
                     ISEAM_STATUS_INVALID_ARGUMENT);
    free(positions);
    free(small.data);
    free(large.data);
    iseam_atlas_destroy(atlas);
}

/* Nearest reads the ring of texels just outside an edge that runs along a
 * cell boundary (its influence cells are closed): the bake fills it, so a
 * smooth pattern is already close to seamless before stitching (an unfilled
 * ring read as 0 gave errors near the pattern's whole range). */
static void nearest_bake_fills_the_ring_outside_cell_boundary_edges(void** state) {
    iseam_atlas* atlas;
    iseam_mesh_desc mesh;
    iseam_bake_options opt;
    iseam_seam_error_result before;
    iseam_image im;
    (void)state;
    atlas = build(ISEAM_FILTER_NEAREST, 8);
    im = new_image(iseam_atlas_width(atlas), iseam_atlas_height(atlas), 4, -1.0f);
    iseam_mesh_desc_init(&mesh);
    assert_int_equal(iseam_atlas_get_mesh(atlas, &mesh), ISEAM_STATUS_OK);
    iseam_bake_options_init(&opt);
    opt.frequency = 0.5;
    assert_int_equal(iseam_atlas_bake_procedural(atlas, "noise", &opt, &im), ISEAM_STATUS_OK);
    assert_int_equal(iseam_seam_error(&mesh, &im, ISEAM_FILTER_NEAREST, NULL, &before), ISEAM_STATUS_OK);
    print_message("nearest, smooth noise: seam error before stitching %.3g (%zu seam edges)\n", before.max_error,
                  before.seam_edges);
    assert_true(before.seam_edges > 0);
    assert_true(before.max_error < 0.2);
    free(im.data);
    iseam_atlas_destroy(atlas);
}

/* Every texel whose centre lies in a facet holds the pattern at its surface
 * point; texels no facet needs stay 0 (the -1 fill is overwritten). */
static void procedural_bake_holds_the_pattern_inside_facets(void** state) {
    iseam_atlas* atlas = build(ISEAM_FILTER_BILINEAR, 4);
    const uint32_t w = iseam_atlas_width(atlas), h = iseam_atlas_height(atlas);
    iseam_image im = new_image(w, h, 4, -1.0f);
    iseam_mesh_desc mesh;
    size_t f, c0 = 0, checked = 0, zeros = 0, i;
    (void)state;
    iseam_bake_options across; /* the defaults count cells across the model's longest side */
    iseam_mesh_desc_init(&mesh);
    iseam_atlas_get_mesh(atlas, &mesh);
    assert_int_equal(iseam_atlas_bake_procedural(atlas, "checker", NULL, &im), ISEAM_STATUS_OK);
    iseam_bake_options_init(&across);
    {
        double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
        size_t v;
        int a;
        for (v = 0; v < mesh.vertex_count; ++v)
            for (a = 0; a < 3; ++a)
                lo[a] = fmin(lo[a], mesh.positions[3 * v + a]), hi[a] = fmax(hi[a], mesh.positions[3 * v + a]);
        for (a = 0; a < 3; ++a) across.pattern_size = fmax(across.pattern_size, hi[a] - lo[a]);
    }
    for (i = 0; i < (size_t)w * h; ++i) {
        const float* p = (const float*)im.data + 4 * i;
        assert_true(p[3] == 0.0f || p[3] == 1.0f);
        if (p[3] == 0.0f) {
            assert_true(p[0] == 0.0f && p[1] == 0.0f && p[2] == 0.0f);
            ++zeros;
        }
    }
    for (f = 0; f < mesh.facet_count; ++f) {
        /* Quads: the texel at the centre of the facet's first fan triangle. */
        const uint32_t* c = mesh.corners + c0;
        double x = 0, y = 0, p[3] = {0, 0, 0};
        int a, k;
        for (a = 0; a < 3; ++a) {
            x += (mesh.uvs[2 * (c0 + a)] * w - 0.5) / 3;
            y += (mesh.uvs[2 * (c0 + a) + 1] * h - 0.5) / 3;
        }
        {
            /* The nearest texel and its barycentrics in that triangle. */
            const double tx = floor(x + 0.5), ty = floor(y + 0.5);
            double t[3][2], l[3], area;
            float want[3];
            for (a = 0; a < 3; ++a) {
                t[a][0] = mesh.uvs[2 * (c0 + a)] * w - 0.5;
                t[a][1] = mesh.uvs[2 * (c0 + a) + 1] * h - 0.5;
            }
            area = (t[1][0] - t[0][0]) * (t[2][1] - t[0][1]) - (t[2][0] - t[0][0]) * (t[1][1] - t[0][1]);
            for (a = 0; a < 3; ++a) {
                const double* q = t[(a + 1) % 3];
                const double* r = t[(a + 2) % 3];
                l[a] = ((q[0] - tx) * (r[1] - ty) - (r[0] - tx) * (q[1] - ty)) / area;
            }
            if (l[0] < 0 || l[1] < 0 || l[2] < 0) {
                c0 += mesh.facet_sizes ? mesh.facet_sizes[f] : 3;
                continue;
            }
            for (a = 0; a < 3; ++a)
                for (k = 0; k < 3; ++k) p[k] += l[a] * mesh.positions[3 * c[a] + k];
            assert_int_equal(iseam_pattern_eval("checker", &across, p, want), ISEAM_STATUS_OK);
            for (k = 0; k < 3; ++k) assert_float_equal(texel(&im, (uint32_t)tx, (uint32_t)ty, k), want[k], 1e-6);
            ++checked;
        }
        c0 += mesh.facet_sizes ? mesh.facet_sizes[f] : 3;
    }
    assert_true(checked > mesh.facet_count / 2);
    assert_true(zeros > 0); /* the packer leaves gaps */
    free(im.data);
    iseam_atlas_destroy(atlas);
}

/* Re-baking: pattern into atlas A (bilinear, k = 8), stitched; A's image as the
 * textured source of atlas B (nearest, k = 6) of the same mesh. B's texels
 * inside facets must match the exact pattern: the mean absolute difference
 * measured is 5.3e-3, max 6.5e-2 (bilinear resampling of a smooth pattern on an 8 x 8
 * texel grid per quad); asserted < 1e-2, max < 0.1. */
static void rebake_from_textured_source_reproduces_the_pattern(void** state) {
    iseam_atlas* a = build(ISEAM_FILTER_BILINEAR, 8);
    iseam_atlas* b = build(ISEAM_FILTER_NEAREST, 6);
    iseam_image ia = new_image(iseam_atlas_width(a), iseam_atlas_height(a), 3, 0.0f);
    iseam_image ib = new_image(iseam_atlas_width(b), iseam_atlas_height(b), 3, 0.0f);
    iseam_mesh_desc ma, mb;
    iseam_bake_source src;
    iseam_bake_options opt;
    size_t f, c0 = 0, n = 0;
    double sum = 0, worst = 0;
    const uint32_t w = ib.width, h = ib.height;
    (void)state;
    iseam_bake_options_init(&opt);
    opt.frequency = 2;
    opt.pattern_size = 1; /* per world unit: iseam_pattern_eval below has no mesh */
    iseam_mesh_desc_init(&ma);
    iseam_mesh_desc_init(&mb);
    iseam_atlas_get_mesh(a, &ma);
    iseam_atlas_get_mesh(b, &mb);
    assert_int_equal(iseam_atlas_bake_procedural(a, "noise", &opt, &ia), ISEAM_STATUS_OK);
    assert_int_equal(iseam_stitch_map_apply(iseam_atlas_stitch_map(a), 0, &ia, NULL), ISEAM_STATUS_OK);
    iseam_bake_source_init(&src);
    src.mesh = &ma;
    src.texture = &ia;
    if (iseam_bake_from_source(&mb, ISEAM_FILTER_NEAREST, &src, &opt, &ib) != ISEAM_STATUS_OK) fail_msg("%s", iseam_last_error());
    /* Nearest texels sit at cell centres: texel (i, j) at uv ((i+½)/W, (j+½)/H). */
    for (f = 0; f < mb.facet_count; ++f) {
        const uint32_t size = mb.facet_sizes ? mb.facet_sizes[f] : 3;
        uint32_t k;
        for (k = 1; k + 1 < size; ++k) {
            const uint32_t cs[3] = {(uint32_t)c0, (uint32_t)(c0 + k), (uint32_t)(c0 + k + 1)};
            double t[3][2], area, lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
            int a2, i, j;
            for (a2 = 0; a2 < 3; ++a2) {
                t[a2][0] = mb.uvs[2 * cs[a2]] * w - 0.5;
                t[a2][1] = mb.uvs[2 * cs[a2] + 1] * h - 0.5;
                for (i = 0; i < 2; ++i) lo[i] = fmin(lo[i], t[a2][i]), hi[i] = fmax(hi[i], t[a2][i]);
            }
            area = (t[1][0] - t[0][0]) * (t[2][1] - t[0][1]) - (t[2][0] - t[0][0]) * (t[1][1] - t[0][1]);
            for (j = (int)ceil(lo[1]); j <= (int)floor(hi[1]); ++j)
                for (i = (int)ceil(lo[0]); i <= (int)floor(hi[0]); ++i) {
                    double l[3], p[3] = {0, 0, 0};
                    float want[3];
                    int c;
                    for (a2 = 0; a2 < 3; ++a2) {
                        const double* q = t[(a2 + 1) % 3];
                        const double* r = t[(a2 + 2) % 3];
                        l[a2] = ((q[0] - i) * (r[1] - j) - (r[0] - i) * (q[1] - j)) / area;
                    }
                    if (l[0] < 1e-9 || l[1] < 1e-9 || l[2] < 1e-9) continue; /* strict interior */
                    for (a2 = 0; a2 < 3; ++a2)
                        for (c = 0; c < 3; ++c) p[c] += l[a2] * mb.positions[3 * mb.corners[cs[a2]] + c];
                    iseam_pattern_eval("noise", &opt, p, want);
                    for (c = 0; c < 3; ++c) {
                        const double d = fabs(texel(&ib, (uint32_t)i, (uint32_t)j, (uint32_t)c) - want[c]);
                        sum += d;
                        worst = fmax(worst, d);
                        ++n;
                    }
                }
        }
        c0 += size;
    }
    print_message("re-bake: %zu values, mean |diff| %.3g, max %.3g\n", n, sum / (double)n, worst);
    assert_true(n > 1000);
    assert_true(sum / (double)n < 1e-2);
    assert_true(worst < 0.1);
    free(ia.data);
    free(ib.data);
    iseam_atlas_destroy(a);
    iseam_atlas_destroy(b);
}

/* Vertex colours read from an OBJ ("v x y z r g b") and baked: colours linear
 * in the position are reproduced exactly (closest point on the same mesh is the
 * point itself, and barycentric interpolation of a linear function is exact). */
static void vertex_colors_from_obj_are_baked(void** state) {
    iseam_atlas* atlas = build(ISEAM_FILTER_BILINEAR, 4);
    iseam_mesh_desc ma, md;
    iseam_mesh* read = NULL;
    iseam_bake_source src;
    iseam_image im = new_image(iseam_atlas_width(atlas), iseam_atlas_height(atlas), 4, 0.0f);
    char path[64];
    const float* colors;
    FILE* file;
    size_t v, f, c0 = 0, i, baked = 0;
    (void)state;
    snprintf(path, sizeof path, "/tmp/iseam-test-bake-%ld.obj", (long)getpid());
    file = fopen(path, "w");
    assert_non_null(file);
    for (v = 0; v < g_model.vertex_count; ++v) {
        const double* p = g_model.positions + 3 * v;
        fprintf(file, "v %.17g %.17g %.17g %.9g %.9g %.9g\n", p[0], p[1], p[2], 0.5 + 0.4 * p[0], 0.5 + 0.4 * p[1],
                0.5 + 0.4 * p[2]);
    }
    for (f = 0; f < g_model.facet_count; ++f) {
        fprintf(file, "f");
        for (i = 0; i < g_model.facet_sizes[f]; ++i) fprintf(file, " %u", g_model.corners[c0 + i] + 1);
        fprintf(file, "\n");
        c0 += g_model.facet_sizes[f];
    }
    fclose(file);
    assert_int_equal(iseam_mesh_read(path, &read), ISEAM_STATUS_OK);
    unlink(path);
    colors = iseam_mesh_vertex_colors(read);
    assert_non_null(colors);
    assert_float_equal(colors[3 * 5 + 1], 0.5 + 0.4 * g_model.positions[3 * 5 + 1], 1e-6);
    iseam_mesh_desc_init(&md);
    iseam_mesh_desc_init(&ma);
    iseam_mesh_get_desc(read, &md);
    iseam_atlas_get_mesh(atlas, &ma);
    iseam_bake_source_init(&src);
    src.mesh = &md;
    src.vertex_colors = colors;
    if (iseam_bake_from_source(&ma, ISEAM_FILTER_BILINEAR, &src, NULL, &im) != ISEAM_STATUS_OK) fail_msg("%s", iseam_last_error());
    /* Each baked texel's colour decodes to a point on the unit sphere's hull:
     * |p| <= 1 and > 0.5 (the cube-sphere's facets are flat chords). */
    for (i = 0; i < (size_t)im.width * im.height; ++i) {
        const float* px = (const float*)im.data + 4 * i;
        double r2 = 0;
        int c;
        if (px[3] == 0.0f) continue;
        for (c = 0; c < 3; ++c) r2 += ((px[c] - 0.5) / 0.4) * ((px[c] - 0.5) / 0.4);
        assert_true(r2 <= 1.0 + 1e-4 && r2 > 0.25);
        ++baked;
    }
    assert_true(baked > 100);
    /* A mesh without colours says so. */
    assert_null(iseam_mesh_vertex_colors(NULL));
    free(im.data);
    iseam_mesh_destroy(read);
    iseam_atlas_destroy(atlas);
}

/* Bad inputs: clear errors, and the output image is left untouched. */
static void bad_inputs_give_errors_and_leave_the_image(void** state) {
    iseam_atlas* atlas = build(ISEAM_FILTER_BILINEAR, 4);
    iseam_image im = new_image(iseam_atlas_width(atlas), iseam_atlas_height(atlas), 4, 0.25f);
    iseam_image small = new_image(3, 3, 4, 0.0f);
    iseam_mesh_desc ma, far;
    iseam_bake_source src;
    iseam_bake_options opt;
    double* moved;
    size_t i;
    (void)state;
    iseam_mesh_desc_init(&ma);
    iseam_atlas_get_mesh(atlas, &ma);

    assert_int_equal(iseam_atlas_bake_procedural(atlas, "plaid", NULL, &im), ISEAM_STATUS_INVALID_ARGUMENT);
    assert_non_null(strstr(iseam_last_error(), "unknown pattern 'plaid'"));
    iseam_bake_options_init(&opt);
    opt.frequency = 0;
    assert_int_equal(iseam_atlas_bake_procedural(atlas, "noise", &opt, &im), ISEAM_STATUS_INVALID_ARGUMENT);
    assert_int_equal(iseam_atlas_bake_procedural(atlas, "noise", NULL, &small), ISEAM_STATUS_SIZE_MISMATCH);

    /* No texture, no colours. */
    iseam_bake_source_init(&src);
    src.mesh = &ma;
    assert_int_equal(iseam_bake_from_source(&ma, ISEAM_FILTER_BILINEAR, &src, NULL, &im),
                     ISEAM_STATUS_INVALID_ARGUMENT);
    assert_non_null(strstr(iseam_last_error(), "neither a texture nor vertex colours"));

    /* A source far from the atlas surface: not the same surface. */
    far = ma;
    moved = (double*)malloc(ma.vertex_count * 3 * sizeof(double));
    assert_non_null(moved);
    for (i = 0; i < ma.vertex_count * 3; ++i) moved[i] = ma.positions[i] + (i % 3 == 0 ? 10.0 : 0.0);
    far.positions = moved;
    src.mesh = &far;
    src.texture = &small;
    assert_int_equal(iseam_bake_from_source(&ma, ISEAM_FILTER_BILINEAR, &src, NULL, &im), ISEAM_STATUS_INVALID_MESH);
    assert_non_null(strstr(iseam_last_error(), "same surface"));
    assert_non_null(strstr(iseam_last_error(), "atlas facet"));

    for (i = 0; i < (size_t)im.width * im.height * 4; ++i) assert_true(((float*)im.data)[i] == 0.25f);
    free(moved);
    free(im.data);
    free(small.data);
    iseam_atlas_destroy(atlas);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(pattern_frequency_follows_the_model_size),
        cmocka_unit_test(nearest_bake_fills_the_ring_outside_cell_boundary_edges),
        cmocka_unit_test(procedural_bake_then_stitch_has_no_seam_error),
        cmocka_unit_test(procedural_bake_holds_the_pattern_inside_facets),
        cmocka_unit_test(rebake_from_textured_source_reproduces_the_pattern),
        cmocka_unit_test(vertex_colors_from_obj_are_baked),
        cmocka_unit_test(bad_inputs_give_errors_and_leave_the_image),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
