/*
 * Transfer of a painted atlas into another atlas of the same mesh (issue 12's
 * editing case: iseam_transfer(), iseam_atlas_transfer()) through the public
 * API. Model: a cube-sphere of 6 x 3 x 3 quads whose GPP is re-randomised per
 * facet (examples/common/models.h), so seams run everywhere; uniform atlases
 * at scales 4, 8 and 16 (every facet's texel size changes by 2^d, d = +-1,
 * +-2) and with and without chart rotation (d = 0 with quarter turns), and a
 * flat grid (one chart) for the refinement masks themselves.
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

#include <cmocka.h>

#include "iseam/iseam.h"
#include "models.h"

static model_mesh g_model;

static const iseam_filter kFilters[] = {ISEAM_FILTER_NEAREST, ISEAM_FILTER_BILINEAR, ISEAM_FILTER_BIQUADRATIC,
                                        ISEAM_FILTER_BICUBIC};
#define FILTER_COUNT 4
/* Cells of the noise pattern across the model: smooth at every scale here. */
#define FREQUENCY 2.0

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

static iseam_atlas* build_model(const model_mesh* model, iseam_filter filter, uint32_t scale, int rotate) {
    iseam_build_options o;
    iseam_atlas* atlas = NULL;
    iseam_mesh_desc desc = model_desc(model);
    iseam_build_options_init(&o);
    o.filter = filter;
    o.scale = scale;
    o.rotate_charts = rotate;
    if (iseam_atlas_build(&desc, &o, &atlas) != ISEAM_STATUS_OK) fail_msg("build: %s", iseam_last_error());
    return atlas;
}

static iseam_atlas* build(iseam_filter filter, uint32_t scale, int rotate) {
    return build_model(&g_model, filter, scale, rotate);
}

/* Adaptive resolution (DESIGN §4.5): facet f at level (f / 9) % 2 (whole cube
 * faces of 3 x 3 quads alternate), so one atlas holds two texel sizes. */
static iseam_atlas* build_adaptive(iseam_filter filter, uint32_t scale) {
    iseam_build_options o;
    iseam_atlas* atlas = NULL;
    iseam_mesh_desc desc = model_desc(&g_model);
    uint8_t* levels = malloc(g_model.facet_count);
    size_t f;
    assert_non_null(levels);
    for (f = 0; f < g_model.facet_count; ++f) levels[f] = (uint8_t)((f / 9) % 2);
    iseam_build_options_init(&o);
    o.filter = filter;
    o.scale = scale;
    o.facet_levels = levels;
    o.facet_level_count = g_model.facet_count;
    if (iseam_atlas_build(&desc, &o, &atlas) != ISEAM_STATUS_OK) fail_msg("adaptive build: %s", iseam_last_error());
    free(levels);
    return atlas;
}

static iseam_image new_image(const iseam_atlas* atlas, iseam_format format) {
    iseam_image im;
    memset(&im, 0, sizeof im);
    im.width = iseam_atlas_width(atlas);
    im.height = iseam_atlas_height(atlas);
    im.channels = 4;
    im.format = format;
    im.data = calloc((size_t)im.width * im.height * 4, iseam_format_size(format));
    assert_non_null(im.data);
    return im;
}

static size_t image_bytes(const iseam_image* im) {
    return (size_t)im->width * im->height * im->channels * iseam_format_size(im->format);
}

static iseam_mesh_desc mesh_of(const iseam_atlas* atlas) {
    iseam_mesh_desc d;
    iseam_mesh_desc_init(&d);
    assert_int_equal(iseam_atlas_get_mesh(atlas, &d), ISEAM_STATUS_OK);
    return d;
}

static uint64_t g_rng = 0x9E3779B97F4A7C15ull;
static double uniform(void) {
    g_rng = g_rng * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(g_rng >> 11) * 0x1p-53;
}

static iseam_bake_options pattern_options(void) {
    iseam_bake_options o;
    iseam_bake_options_init(&o);
    o.frequency = FREQUENCY;
    o.pattern_size = 2.0; /* the cube-sphere's side, so that bake and iseam_pattern_eval() agree */
    return o;
}

/* Sampler coordinates of uv (DESIGN §2): texels on integers for bilinear and
 * bicubic, at cell centres for nearest and biquadratic. */
static void texel_point(iseam_filter filter, const iseam_image* im, double u, double v, double* x, double* y) {
    const double half = filter == ISEAM_FILTER_BILINEAR || filter == ISEAM_FILTER_BICUBIC ? 0.5 : 0.0;
    *x = u * im->width - half;
    *y = v * im->height - half;
}

/* A random point of facet f (a random fan triangle, uniform barycentrics
 * kept slightly inside): its 3D position and its UV in mesh. */
static void facet_point(const iseam_mesh_desc* mesh, size_t f, const uint32_t* offsets, double p[3], double uv[2]) {
    const uint32_t c0 = offsets[f], n = mesh->facet_sizes[f];
    const uint32_t k = 1 + (uint32_t)(uniform() * (n - 2));
    const uint32_t cs[3] = {c0, c0 + k, c0 + k + 1};
    double b[3], s;
    int a, t;
    b[0] = 0.02 + uniform(), b[1] = 0.02 + uniform(), b[2] = 0.02 + uniform();
    s = b[0] + b[1] + b[2];
    for (t = 0; t < 3; ++t) b[t] /= s;
    for (a = 0; a < 3; ++a) {
        p[a] = 0;
        for (t = 0; t < 3; ++t) p[a] += b[t] * mesh->positions[3 * (size_t)mesh->corners[cs[t]] + a];
    }
    for (a = 0; a < 2; ++a) {
        uv[a] = 0;
        for (t = 0; t < 3; ++t) uv[a] += b[t] * mesh->uvs[2 * (size_t)cs[t] + a];
    }
}

static uint32_t* facet_offsets(const iseam_mesh_desc* mesh) {
    uint32_t* o = malloc((mesh->facet_count + 1) * sizeof *o);
    size_t f;
    assert_non_null(o);
    o[0] = 0;
    for (f = 0; f < mesh->facet_count; ++f) o[f + 1] = o[f] + mesh->facet_sizes[f];
    return o;
}

typedef struct pattern_error {
    double max, rms;
} pattern_error;

/* How far the image, sampled with the filter at 32 random points of every
 * facet, is from the noise pattern at those points (RGB, normalised units). */
static pattern_error error_to_pattern(const iseam_atlas* atlas, const iseam_image* im) {
    const iseam_filter filter = iseam_atlas_filter(atlas);
    const iseam_mesh_desc mesh = mesh_of(atlas);
    const iseam_bake_options o = pattern_options();
    uint32_t* offsets = facet_offsets(&mesh);
    pattern_error e = {0, 0};
    double sum = 0;
    size_t count = 0, f;
    int k, c;
    g_rng = 12345;
    for (f = 0; f < mesh.facet_count; ++f)
        for (k = 0; k < 32; ++k) {
            double p[3], uv[2], x, y;
            float got[4], want[3];
            facet_point(&mesh, f, offsets, p, uv);
            texel_point(filter, im, uv[0], uv[1], &x, &y);
            assert_int_equal(iseam_sample(im, filter, x, y, got), ISEAM_STATUS_OK);
            assert_int_equal(iseam_pattern_eval("noise", &o, p, want), ISEAM_STATUS_OK);
            for (c = 0; c < 3; ++c) {
                const double d = fabs((double)got[c] - want[c]);
                e.max = d > e.max ? d : e.max;
                sum += d * d;
                ++count;
            }
        }
    e.rms = sqrt(sum / (double)count);
    free(offsets);
    return e;
}

/* A stitched bake of the pattern into the atlas. */
static iseam_image baked(const iseam_atlas* atlas, iseam_format format) {
    iseam_image im = new_image(atlas, format);
    const iseam_bake_options o = pattern_options();
    assert_int_equal(iseam_atlas_bake_procedural(atlas, "noise", &o, &im), ISEAM_STATUS_OK);
    assert_int_equal(iseam_stitch_map_apply(iseam_atlas_stitch_map(atlas), 0, &im, NULL), ISEAM_STATUS_OK);
    return im;
}

/* (a) and (b): a noise pattern baked at one scale and transferred to another
 * (d = -2 .. +2) stays as close to the pattern as the coarser of the two
 * atlases holds it when baked directly (refinement keeps the old texture, so
 * it cannot get closer than the old bake; averaging gives the new atlas's
 * resolution): within 2x that bake's error plus 2 steps of 8 bits (averaging a
 * finer bake smooths a little more than sampling the pattern). And the result
 * is seamless. */
static void transfer_across_scales_keeps_the_pattern_and_is_seamless(void** state) {
    static const uint32_t pairs[][2] = {{8, 4}, {8, 16}, {4, 16}, {16, 4}};
    size_t k, p;
    (void)state;
    for (k = 0; k < FILTER_COUNT; ++k)
        for (p = 0; p < sizeof pairs / sizeof pairs[0]; ++p) {
            iseam_atlas* old_atlas = build(kFilters[k], pairs[p][0], 1);
            iseam_atlas* new_atlas = build(kFilters[k], pairs[p][1], 1);
            iseam_image old_image = baked(old_atlas, ISEAM_FORMAT_UINT8);
            iseam_image direct = baked(new_atlas, ISEAM_FORMAT_UINT8);
            iseam_image moved = new_image(new_atlas, ISEAM_FORMAT_UINT8);
            const iseam_mesh_desc new_mesh = mesh_of(new_atlas);
            pattern_error old_base, new_base, base, got;
            iseam_seam_error_result seams;
            if (iseam_atlas_transfer(old_atlas, &old_image, new_atlas, &moved, NULL) != ISEAM_STATUS_OK)
                fail_msg("transfer: %s", iseam_last_error());
            old_base = error_to_pattern(old_atlas, &old_image);
            new_base = error_to_pattern(new_atlas, &direct);
            got = error_to_pattern(new_atlas, &moved);
            /* Refinement keeps the old atlas's texture, averaging gives the
             * new one's resolution: the coarser bake's error is the bound. */
            base.max = old_base.max > new_base.max ? old_base.max : new_base.max;
            base.rms = old_base.rms > new_base.rms ? old_base.rms : new_base.rms;
            assert_int_equal(iseam_seam_error(&new_mesh, &moved, kFilters[k], NULL, &seams), ISEAM_STATUS_OK);
            print_message("%-11s scale %2u -> %2u: error to the pattern max %.4f rms %.4f (bakes: old max %.4f rms "
                          "%.4f, new max %.4f rms %.4f), seam error %.3g over %zu edges\n",
                          iseam_filter_name(kFilters[k]), pairs[p][0], pairs[p][1], got.max, got.rms, old_base.max,
                          old_base.rms, new_base.max, new_base.rms, seams.max_error, seams.seam_edges);
            assert_true(got.max <= 2 * base.max + 2.0 / 255);
            assert_true(got.rms <= 2 * base.rms + 1.0 / 255);
            assert_true(seams.seam_edges > 0);
            assert_true(seams.max_error < 0.5 / 255);
            free(old_image.data), free(direct.data), free(moved.data);
            iseam_atlas_destroy(old_atlas);
            iseam_atlas_destroy(new_atlas);
        }
}

/* (a) and (b) with per-facet levels: uniform scale 8 into an adaptive atlas
 * at scale 4 with levels 0 and 1 (d = -1 and 0 in one transfer), and back
 * (d = +1 and 0). */
static void transfer_with_facet_levels_keeps_the_pattern_and_is_seamless(void** state) {
    size_t k, dir;
    (void)state;
    for (k = 0; k < FILTER_COUNT; ++k)
        for (dir = 0; dir < 2; ++dir) {
            iseam_atlas* uniform_atlas = build(kFilters[k], 8, 1);
            iseam_atlas* adaptive = build_adaptive(kFilters[k], 4);
            iseam_atlas* old_atlas = dir == 0 ? uniform_atlas : adaptive;
            iseam_atlas* new_atlas = dir == 0 ? adaptive : uniform_atlas;
            iseam_image old_image = baked(old_atlas, ISEAM_FORMAT_UINT8);
            iseam_image direct = baked(new_atlas, ISEAM_FORMAT_UINT8);
            iseam_image moved = new_image(new_atlas, ISEAM_FORMAT_UINT8);
            const iseam_mesh_desc new_mesh = mesh_of(new_atlas);
            /* The adaptive atlas is the coarser one wherever the two differ. */
            pattern_error base = error_to_pattern(adaptive, dir == 0 ? &direct : &old_image), got;
            iseam_seam_error_result seams;
            if (iseam_atlas_transfer(old_atlas, &old_image, new_atlas, &moved, NULL) != ISEAM_STATUS_OK)
                fail_msg("transfer: %s", iseam_last_error());
            got = error_to_pattern(new_atlas, &moved);
            assert_int_equal(iseam_seam_error(&new_mesh, &moved, kFilters[k], NULL, &seams), ISEAM_STATUS_OK);
            print_message("%-11s %s: error to the pattern max %.4f rms %.4f (adaptive bake: max %.4f rms %.4f), "
                          "seam error %.3g over %zu edges\n",
                          iseam_filter_name(kFilters[k]), dir == 0 ? "uniform 8 -> levels 4/8" : "levels 4/8 -> uniform 8",
                          got.max, got.rms, base.max, base.rms, seams.max_error, seams.seam_edges);
            assert_true(got.max <= 2 * base.max + 2.0 / 255);
            assert_true(got.rms <= 2 * base.rms + 1.0 / 255);
            assert_true(seams.seam_edges > 0);
            assert_true(seams.max_error < 0.5 / 255);
            free(old_image.data), free(direct.data), free(moved.data);
            iseam_atlas_destroy(uniform_atlas);
            iseam_atlas_destroy(adaptive);
        }
}

/* Random float texels in [0, 1) everywhere, then the map: the DESIGN §8 worst
 * case. */
static iseam_image random_stitched(const iseam_atlas* atlas) {
    iseam_image im = new_image(atlas, ISEAM_FORMAT_FLOAT32);
    size_t i;
    g_rng = 777;
    for (i = 0; i < (size_t)im.width * im.height * 4; ++i) ((float*)im.data)[i] = (float)uniform();
    assert_int_equal(iseam_stitch_map_apply(iseam_atlas_stitch_map(atlas), 0, &im, NULL), ISEAM_STATUS_OK);
    return im;
}

/* The texels some facet requires: alpha 1 in a float bake. */
static unsigned char* required_mask(const iseam_atlas* atlas) {
    iseam_image im = new_image(atlas, ISEAM_FORMAT_FLOAT32);
    const size_t n = (size_t)im.width * im.height;
    unsigned char* mask = malloc(n);
    size_t i;
    assert_non_null(mask);
    assert_int_equal(iseam_atlas_bake_procedural(atlas, "noise", NULL, &im), ISEAM_STATUS_OK);
    for (i = 0; i < n; ++i) mask[i] = ((const float*)im.data)[4 * i + 3] == 1.0f;
    free(im.data);
    return mask;
}

/* (c) d = 0, same packing: the required texels come back bit for bit (also
 * NaN payloads and -0: copies move bits), and the texels no facet requires
 * keep what the new image held. */
static void transfer_to_the_same_atlas_copies_bits(void** state) {
    size_t k, i;
    (void)state;
    for (k = 0; k < FILTER_COUNT; ++k) {
        iseam_atlas* old_atlas = build(kFilters[k], 8, 1);
        iseam_atlas* new_atlas = build(kFilters[k], 8, 1);
        iseam_image old_image = random_stitched(old_atlas);
        iseam_image moved = new_image(new_atlas, ISEAM_FORMAT_FLOAT32);
        const iseam_mesh_desc old_mesh = mesh_of(old_atlas), new_mesh = mesh_of(new_atlas);
        unsigned char* mask = required_mask(new_atlas);
        const size_t n = (size_t)moved.width * moved.height;
        size_t required = 0;
        const uint32_t odd_bits[2] = {0x7fc01234u, 0x80000000u}; /* a NaN with a payload, -0 */
        for (i = 0; i < 4 * n; ++i) ((float*)moved.data)[i] = -7.0f;
        for (i = 0; i < n && !mask[i]; ++i) {
        }
        if (i < n) memcpy((float*)old_image.data + 4 * i, odd_bits, sizeof odd_bits);
        if (iseam_transfer(&old_mesh, &old_image, &new_mesh, kFilters[k], NULL, &moved, NULL) != ISEAM_STATUS_OK)
            fail_msg("transfer: %s", iseam_last_error());
        for (i = 0; i < n; ++i) {
            const float* got = (const float*)moved.data + 4 * i;
            if (mask[i]) {
                assert_memory_equal(got, (const float*)old_image.data + 4 * i, 4 * sizeof(float));
                ++required;
            } else {
                assert_true(got[0] == -7.0f && got[3] == -7.0f);
            }
        }
        print_message("%-11s d = 0: %zu required texels of %zu copied bit for bit\n", iseam_filter_name(kFilters[k]),
                      required, n);
        assert_true(required > n / 4);
        free(mask);
        free(old_image.data), free(moved.data);
        iseam_atlas_destroy(old_atlas);
        iseam_atlas_destroy(new_atlas);
    }
}

/* Whether some facet's texel coordinates turn between the two atlases. */
static int some_facet_turns(const iseam_atlas* a, const iseam_atlas* b) {
    const double* ta = iseam_atlas_texel_coords(a);
    const double* tb = iseam_atlas_texel_coords(b);
    const iseam_mesh_desc mesh = mesh_of(a);
    size_t f, c = 0;
    for (f = 0; f < mesh.facet_count; c += mesh.facet_sizes[f], ++f) {
        const double ax = ta[2 * c + 2] - ta[2 * c], ay = ta[2 * c + 3] - ta[2 * c + 1];
        const double bx = tb[2 * c + 2] - tb[2 * c], by = tb[2 * c + 3] - tb[2 * c + 1];
        if (ax != bx || ay != by) return 1;
    }
    return 0;
}

/* (c) d = 0 with another packing (charts turned): random texels, stitched,
 * transferred, look the same at random points of every facet (the sampler
 * sums in another order where a chart turned: 1e-6) and stay seamless. */
static void transfer_between_packings_keeps_every_sample(void** state) {
    size_t k, f;
    (void)state;
    for (k = 0; k < FILTER_COUNT; ++k) {
        iseam_atlas* old_atlas = build(kFilters[k], 8, 1);
        iseam_atlas* new_atlas = build(kFilters[k], 8, 0);
        iseam_image old_image = random_stitched(old_atlas);
        iseam_image moved = new_image(new_atlas, ISEAM_FORMAT_FLOAT32);
        const iseam_mesh_desc old_mesh = mesh_of(old_atlas), new_mesh = mesh_of(new_atlas);
        uint32_t* offsets = facet_offsets(&old_mesh);
        iseam_seam_error_result seams;
        double worst = 0;
        assert_true(some_facet_turns(old_atlas, new_atlas));
        if (iseam_atlas_transfer(old_atlas, &old_image, new_atlas, &moved, NULL) != ISEAM_STATUS_OK)
            fail_msg("transfer: %s", iseam_last_error());
        for (f = 0; f < old_mesh.facet_count; ++f) {
            int s, c;
            for (s = 0; s < 16; ++s) {
                double p[3], uv_old[2], uv_new[2], x, y;
                float a[4], b[4];
                const uint64_t seed = g_rng;
                facet_point(&old_mesh, f, offsets, p, uv_old);
                g_rng = seed;
                facet_point(&new_mesh, f, offsets, p, uv_new);
                texel_point(kFilters[k], &old_image, uv_old[0], uv_old[1], &x, &y);
                iseam_sample(&old_image, kFilters[k], x, y, a);
                texel_point(kFilters[k], &moved, uv_new[0], uv_new[1], &x, &y);
                iseam_sample(&moved, kFilters[k], x, y, b);
                for (c = 0; c < 4; ++c) worst = fabs(a[c] - b[c]) > worst ? fabs(a[c] - b[c]) : worst;
            }
        }
        assert_int_equal(iseam_seam_error(&new_mesh, &moved, kFilters[k], NULL, &seams), ISEAM_STATUS_OK);
        print_message("%-11s d = 0 with turns: largest sample difference %.3g, seam error %.3g\n",
                      iseam_filter_name(kFilters[k]), worst, seams.max_error);
        assert_true(worst <= 1e-6);
        assert_true(seams.max_error <= 1e-6);
        free(offsets);
        free(old_image.data), free(moved.data);
        iseam_atlas_destroy(old_atlas);
        iseam_atlas_destroy(new_atlas);
    }
}

/* The refinement masks (DESIGN §4.5) keep the filtered texture: on a flat
 * grid (one chart), random float texels refined once or twice sample to the
 * same values at random points of every facet, for every filter. */
static void refinement_keeps_the_filtered_texture(void** state) {
    static const uint32_t pairs[][2] = {{4, 8}, {4, 16}};
    model_mesh grid;
    size_t k, p, f;
    (void)state;
    assert_int_equal(model_grid(4, 3, &grid), 0);
    for (k = 0; k < FILTER_COUNT; ++k)
        for (p = 0; p < 2; ++p) {
            iseam_atlas* old_atlas = build_model(&grid, kFilters[k], pairs[p][0], 1);
            iseam_atlas* new_atlas = build_model(&grid, kFilters[k], pairs[p][1], 1);
            iseam_image old_image = random_stitched(old_atlas);
            iseam_image moved = new_image(new_atlas, ISEAM_FORMAT_FLOAT32);
            const iseam_mesh_desc old_mesh = mesh_of(old_atlas), new_mesh = mesh_of(new_atlas);
            uint32_t* offsets = facet_offsets(&old_mesh);
            double worst = 0;
            if (iseam_atlas_transfer(old_atlas, &old_image, new_atlas, &moved, NULL) != ISEAM_STATUS_OK)
                fail_msg("transfer: %s", iseam_last_error());
            for (f = 0; f < old_mesh.facet_count; ++f) {
                int s, c;
                for (s = 0; s < 32; ++s) {
                    double pt[3], uv_old[2], uv_new[2], x, y;
                    float a[4], b[4];
                    const uint64_t seed = g_rng;
                    facet_point(&old_mesh, f, offsets, pt, uv_old);
                    g_rng = seed;
                    facet_point(&new_mesh, f, offsets, pt, uv_new);
                    texel_point(kFilters[k], &old_image, uv_old[0], uv_old[1], &x, &y);
                    iseam_sample(&old_image, kFilters[k], x, y, a);
                    texel_point(kFilters[k], &moved, uv_new[0], uv_new[1], &x, &y);
                    iseam_sample(&moved, kFilters[k], x, y, b);
                    for (c = 0; c < 4; ++c) worst = fabs(a[c] - b[c]) > worst ? fabs(a[c] - b[c]) : worst;
                }
            }
            print_message("%-11s refined %u -> %u: largest sample difference %.3g\n", iseam_filter_name(kFilters[k]),
                          pairs[p][0], pairs[p][1], worst);
            assert_true(worst <= 1e-5);
            free(offsets);
            free(old_image.data), free(moved.data);
            iseam_atlas_destroy(old_atlas);
            iseam_atlas_destroy(new_atlas);
        }
    model_free(&grid);
}

/* Calls fn's transfer and checks status, that the message names `needle`
 * and that the new image was not touched. */
static void expect_refused(iseam_status got, iseam_status want, const char* needle, const iseam_image* im,
                           const unsigned char* before) {
    if (got != want) fail_msg("expected %s, got %s: %s", iseam_status_name(want), iseam_status_name(got),
                              got == ISEAM_STATUS_OK ? "" : iseam_last_error());
    if (!strstr(iseam_last_error(), needle)) fail_msg("message '%s' does not say '%s'", iseam_last_error(), needle);
    print_message("refused: %s\n", iseam_last_error());
    assert_memory_equal(im->data, before, image_bytes(im));
}

/* (d) Bad input: a clear error, and the new image untouched. */
static void bad_input_is_refused_before_writing(void** state) {
    iseam_atlas* old_atlas = build(ISEAM_FILTER_BILINEAR, 8, 1);
    iseam_atlas* new_atlas = build(ISEAM_FILTER_BILINEAR, 4, 1);
    iseam_atlas* cubic = build(ISEAM_FILTER_BICUBIC, 4, 1);
    iseam_image old_image = baked(old_atlas, ISEAM_FORMAT_UINT8);
    iseam_image moved = new_image(new_atlas, ISEAM_FORMAT_UINT8);
    iseam_image as_float = new_image(new_atlas, ISEAM_FORMAT_FLOAT32);
    iseam_image small = moved;
    const iseam_mesh_desc old_mesh = mesh_of(old_atlas), new_mesh = mesh_of(new_atlas);
    iseam_mesh_desc fewer = new_mesh, moved_uvs = new_mesh;
    unsigned char* before = malloc(image_bytes(&moved));
    double* uvs = malloc(2 * iseam_atlas_corner_count(new_atlas) * sizeof(double));
    const iseam_stitch_map* old_map = iseam_atlas_stitch_map(old_atlas);
    size_t i;
    char needle[64];
    (void)state;
    assert_non_null(before);
    assert_non_null(uvs);
    for (i = 0; i < image_bytes(&moved); ++i) ((unsigned char*)moved.data)[i] = (unsigned char)(i * 7);
    memcpy(before, moved.data, image_bytes(&moved));

    /* Different facet counts. */
    fewer.facet_count -= 1;
    expect_refused(iseam_transfer(&old_mesh, &old_image, &fewer, ISEAM_FILTER_BILINEAR, NULL, &moved, NULL),
                   ISEAM_STATUS_INVALID_ARGUMENT, "facets", &moved, before);
    /* Image sizes: the new image is not the new atlas's size; the map is another size. */
    small.width -= 1;
    expect_refused(iseam_atlas_transfer(old_atlas, &old_image, new_atlas, &small, NULL), ISEAM_STATUS_SIZE_MISMATCH,
                   "new image", &moved, before);
    expect_refused(iseam_transfer(&old_mesh, &old_image, &new_mesh, ISEAM_FILTER_BILINEAR, old_map, &moved, NULL),
                   ISEAM_STATUS_SIZE_MISMATCH, "stitch map", &moved, before);
    expect_refused(iseam_atlas_transfer(new_atlas, &old_image, new_atlas, &moved, NULL), ISEAM_STATUS_SIZE_MISMATCH,
                   "old image", &moved, before);
    /* Formats. */
    memcpy(as_float.data, moved.data, image_bytes(&moved));
    {
        unsigned char* float_before = malloc(image_bytes(&as_float));
        assert_non_null(float_before);
        memcpy(float_before, as_float.data, image_bytes(&as_float));
        expect_refused(iseam_atlas_transfer(old_atlas, &old_image, new_atlas, &as_float, NULL),
                       ISEAM_STATUS_INVALID_ARGUMENT, "format", &as_float, float_before);
        free(float_before);
    }
    /* Filters. */
    expect_refused(iseam_atlas_transfer(old_atlas, &old_image, cubic, &moved, NULL), ISEAM_STATUS_INVALID_ARGUMENT,
                   "filter", &moved, before);
    /* The same buffer as old and new image. */
    expect_refused(iseam_transfer(&old_mesh, &old_image, &old_mesh, ISEAM_FILTER_BILINEAR, NULL, &old_image, NULL),
                   ISEAM_STATUS_INVALID_ARGUMENT, "memory", &moved, before);
    /* A facet whose UVs are not a grid map of its old ones: one corner moved by
     * a third of a texel; then a whole facet moved by a quarter of a new
     * texel, half an old one (a half of a new texel would be a whole old one:
     * the grids would still nest). */
    memcpy(uvs, new_mesh.uvs, 2 * iseam_atlas_corner_count(new_atlas) * sizeof(double));
    moved_uvs.uvs = uvs;
    {
        size_t f = 5, c = 0, k;
        for (k = 0; k < f; ++k) c += new_mesh.facet_sizes[k];
        uvs[2 * (c + 1)] += 1.0 / (3.0 * moved.width);
        snprintf(needle, sizeof needle, "facet %zu:", f);
        expect_refused(iseam_transfer(&old_mesh, &old_image, &moved_uvs, ISEAM_FILTER_BILINEAR, NULL, &moved, NULL),
                       ISEAM_STATUS_INVALID_ARGUMENT, needle, &moved, before);
        uvs[2 * (c + 1)] = new_mesh.uvs[2 * (c + 1)];
        for (k = 0; k < new_mesh.facet_sizes[f]; ++k) uvs[2 * (c + k)] += 0.25 / moved.width;
        expect_refused(iseam_transfer(&old_mesh, &old_image, &moved_uvs, ISEAM_FILTER_BILINEAR, NULL, &moved, NULL),
                       ISEAM_STATUS_INVALID_ARGUMENT, "whole texels", &moved, before);
    }
    /* NULL arguments. */
    expect_refused(iseam_atlas_transfer(NULL, &old_image, new_atlas, &moved, NULL), ISEAM_STATUS_INVALID_ARGUMENT,
                   "old atlas is NULL", &moved, before);
    expect_refused(iseam_transfer(&old_mesh, &old_image, NULL, ISEAM_FILTER_BILINEAR, NULL, &moved, NULL),
                   ISEAM_STATUS_INVALID_ARGUMENT, "NULL", &moved, before);
    free(uvs);
    free(before);
    free(old_image.data), free(moved.data), free(as_float.data);
    iseam_atlas_destroy(old_atlas);
    iseam_atlas_destroy(new_atlas);
    iseam_atlas_destroy(cubic);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(transfer_across_scales_keeps_the_pattern_and_is_seamless),
        cmocka_unit_test(transfer_with_facet_levels_keeps_the_pattern_and_is_seamless),
        cmocka_unit_test(transfer_to_the_same_atlas_copies_bits),
        cmocka_unit_test(transfer_between_packings_keeps_every_sample),
        cmocka_unit_test(refinement_keeps_the_filtered_texture),
        cmocka_unit_test(bad_input_is_refused_before_writing),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
