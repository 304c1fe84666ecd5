/*
 * The software renderer through the public API (iseam_render): it samples
 * with the library's sampler, so its pixels agree with iseam_sample() at the
 * UVs it interpolated; the diff mode measures |texture - pattern|; bad inputs
 * give errors and leave the picture untouched.
 */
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

static uint64_t next_random(uint64_t* s) {
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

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

static iseam_atlas* build_sphere(iseam_filter filter, uint32_t scale, model_mesh* model) {
    model_mesh sphere;
    iseam_build_options o;
    iseam_atlas* atlas = NULL;
    iseam_mesh_desc desc;
    assert_int_equal(model_cube_sphere(3, &sphere), 0);
    assert_int_equal(model_rerandomize(&sphere, 11, 20, model), 0);
    model_free(&sphere);
    desc = model_desc(model);
    iseam_build_options_init(&o);
    o.filter = filter;
    o.scale = scale;
    if (iseam_atlas_build(&desc, &o, &atlas) != ISEAM_STATUS_OK) fail_msg("build: %s", iseam_last_error());
    return atlas;
}

/* For every filter: a random texture rendered once as UVs and once as colour
 * (no shading); at random covered pixels the colour equals iseam_sample() at
 * the UV in texel space (x = u*W - ½ for bilinear / bicubic, u*W otherwise).
 * The UV picture holds floats, the renderer used doubles: bilinear differences
 * stay below 1e-4; the other filters are held to the same bound. */
static void render_samples_like_iseam_sample(void** state) {
    static const iseam_filter filters[] = {ISEAM_FILTER_BILINEAR, ISEAM_FILTER_NEAREST, ISEAM_FILTER_BIQUADRATIC,
                                           ISEAM_FILTER_BICUBIC};
    model_mesh model;
    iseam_atlas* atlas = build_sphere(ISEAM_FILTER_BILINEAR, 4, &model);
    iseam_mesh_desc mesh;
    iseam_image tex = new_image(iseam_atlas_width(atlas), iseam_atlas_height(atlas), 3, 0.0f);
    iseam_image uv = new_image(160, 120, 3, -1.0f), pic = new_image(160, 120, 3, -1.0f);
    iseam_render_options o;
    uint64_t seed = 5;
    size_t i, k, checked = 0, mismatched = 0;
    (void)state;
    for (i = 0; i < (size_t)tex.width * tex.height * 3; ++i)
        ((float*)tex.data)[i] = (float)(next_random(&seed) >> 40) / (float)(1 << 24);
    iseam_mesh_desc_init(&mesh);
    iseam_atlas_get_mesh(atlas, &mesh);
    for (k = 0; k < 4; ++k) {
        iseam_render_options_init(&o);
        o.filter = filters[k];
        o.shading = 0;
        o.output_uvs = 1;
        assert_int_equal(iseam_render(&mesh, &tex, &o, &uv), ISEAM_STATUS_OK);
        o.output_uvs = 0;
        assert_int_equal(iseam_render(&mesh, &tex, &o, &pic), ISEAM_STATUS_OK);
        for (i = 0; i < 400; ++i) {
            const size_t p = next_random(&seed) % ((size_t)uv.width * uv.height);
            const float* q = (const float*)uv.data + 3 * p;
            const float* got = (const float*)pic.data + 3 * p;
            const int integers = filters[k] == ISEAM_FILTER_BILINEAR || filters[k] == ISEAM_FILTER_BICUBIC;
            float want[3];
            int c;
            if (q[2] != 1.0f) {
                for (c = 0; c < 3; ++c) assert_float_equal(got[c], 0.2f, 0); /* background */
                continue;
            }
            assert_int_equal(iseam_sample(&tex, filters[k], q[0] * tex.width - (integers ? 0.5 : 0.0),
                                          q[1] * tex.height - (integers ? 0.5 : 0.0), want),
                             ISEAM_STATUS_OK);
            for (c = 0; c < 3; ++c)
                if (fabsf(got[c] - want[c]) > 1e-4f) ++mismatched;
            ++checked;
        }
    }
    print_message("%zu covered pixels checked, %zu channel values off by > 1e-4\n", checked, mismatched);
    assert_true(checked > 400);
    /* Nearest can flip to the neighbouring texel where the float UV rounds
     * across a texel boundary: allow a handful over all filters. */
    assert_true(mismatched <= 3);
    free(tex.data), free(uv.data), free(pic.data);
    iseam_atlas_destroy(atlas);
    model_free(&model);
}

/* Diff mode on a baked, stitched pattern: small everywhere the mesh is seen;
 * on an unrelated texture (all 0) it is large. Zoomed on a seam, the picture
 * is covered by the mesh. */
static void diff_mode_measures_texture_against_pattern(void** state) {
    model_mesh model;
    iseam_atlas* atlas = build_sphere(ISEAM_FILTER_BILINEAR, 16, &model);
    iseam_mesh_desc mesh;
    iseam_image tex = new_image(iseam_atlas_width(atlas), iseam_atlas_height(atlas), 4, 0.0f);
    iseam_image black = new_image(iseam_atlas_width(atlas), iseam_atlas_height(atlas), 4, 0.0f);
    iseam_image pic = new_image(120, 90, 3, -1.0f);
    iseam_render_options o;
    size_t i, covered = 0;
    double sum = 0, sum_black = 0;
    (void)state;
    iseam_mesh_desc_init(&mesh);
    iseam_atlas_get_mesh(atlas, &mesh);
    assert_int_equal(iseam_atlas_bake_procedural(atlas, "noise", NULL, &tex), ISEAM_STATUS_OK);
    assert_int_equal(iseam_stitch_map_apply(iseam_atlas_stitch_map(atlas), 0, &tex, NULL), ISEAM_STATUS_OK);
    iseam_render_options_init(&o);
    o.diff_pattern = "noise";
    o.diff_gain = 1;
    o.zoom_on_seams = 1;
    assert_int_equal(iseam_render(&mesh, &tex, &o, &pic), ISEAM_STATUS_OK);
    for (i = 0; i < (size_t)pic.width * pic.height * 3; ++i) {
        const float v = ((float*)pic.data)[i];
        if (v == 0.2f) continue;
        sum += v;
        ++covered;
    }
    assert_int_equal(iseam_render(&mesh, &black, &o, &pic), ISEAM_STATUS_OK);
    for (i = 0; i < (size_t)pic.width * pic.height * 3; ++i) sum_black += ((float*)pic.data)[i];
    print_message("zoomed diff: %zu covered values, mean %.3g; against black, mean %.3g\n", covered,
                  sum / (double)covered, sum_black / (double)(pic.width * pic.height * 3));
    assert_true(covered > pic.width * pic.height * 3 / 2);
    assert_true(sum / (double)covered < 0.02);
    assert_true(sum_black / (double)(pic.width * pic.height * 3) > 0.2);
    free(tex.data), free(black.data), free(pic.data);
    iseam_atlas_destroy(atlas);
    model_free(&model);
}

static void bad_inputs_give_errors(void** state) {
    model_mesh model;
    iseam_atlas* atlas = build_sphere(ISEAM_FILTER_BILINEAR, 4, &model);
    iseam_mesh_desc mesh, no_uvs;
    iseam_image tex = new_image(8, 8, 3, 0.5f), pic = new_image(16, 16, 3, 0.75f), grey = new_image(16, 16, 1, 0.0f);
    iseam_render_options o;
    size_t i;
    (void)state;
    iseam_mesh_desc_init(&mesh);
    iseam_atlas_get_mesh(atlas, &mesh);
    iseam_render_options_init(&o);
    o.diff_pattern = "plaid";
    assert_int_equal(iseam_render(&mesh, &tex, &o, &pic), ISEAM_STATUS_INVALID_ARGUMENT);
    assert_non_null(strstr(iseam_last_error(), "unknown pattern"));
    assert_int_equal(iseam_render(&mesh, &tex, NULL, &grey), ISEAM_STATUS_INVALID_ARGUMENT);
    assert_int_equal(iseam_render(&mesh, NULL, NULL, &pic), ISEAM_STATUS_INVALID_ARGUMENT);
    no_uvs = mesh;
    no_uvs.uvs = NULL;
    assert_int_equal(iseam_render(&no_uvs, &tex, NULL, &pic), ISEAM_STATUS_INVALID_MESH);
    iseam_render_options_init(&o);
    o.fov = 0;
    assert_int_equal(iseam_render(&mesh, &tex, &o, &pic), ISEAM_STATUS_INVALID_ARGUMENT);
    for (i = 0; i < 16 * 16 * 3; ++i) assert_true(((float*)pic.data)[i] == 0.75f);
    free(tex.data), free(pic.data), free(grey.data);
    iseam_atlas_destroy(atlas);
    model_free(&model);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(render_samples_like_iseam_sample),
        cmocka_unit_test(diff_mode_measures_texture_against_pattern),
        cmocka_unit_test(bad_inputs_give_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
