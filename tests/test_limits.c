/* Hostile input and resource limits (issue 14): the header's limits are
 * enforced before the work they would cost, the memory budget refuses what
 * the build's estimate says it cannot hold (naming the figure) and lowers an
 * automatic scale, and accessors given NULL answer their documented invalid
 * value. Allocation failures themselves are tested through the command-line
 * tool under an address-space limit (tests/cli/bad_input.sh,
 * allocation_failure). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "iseam/iseam.h"
#include "models.h"

static void expect_status(iseam_status got, iseam_status want, const char* word) {
    if (got != want || (word && !strstr(iseam_last_error(), word)))
        print_error("got %s (%s), expected %s mentioning '%s'\n", iseam_status_name(got), iseam_last_error(),
                    iseam_status_name(want), word ? word : "");
    assert_int_equal(got, want);
    if (word) assert_non_null(strstr(iseam_last_error(), word));
}

static void null_handles_answer_documented_values(void** state) {
    iseam_stitch_map_info info;
    iseam_wave_view wave;
    iseam_mesh_desc desc;
    (void)state;
    assert_int_equal(iseam_atlas_width(NULL), 0);
    assert_int_equal(iseam_atlas_height(NULL), 0);
    assert_int_equal(iseam_atlas_scale(NULL), 0);
    assert_int_equal(iseam_atlas_corner_count(NULL), 0);
    assert_int_equal(iseam_atlas_filter(NULL), ISEAM_FILTER_INVALID);
    assert_null(iseam_filter_name(ISEAM_FILTER_INVALID));
    assert_null(iseam_atlas_uvs(NULL));
    assert_null(iseam_atlas_texel_coords(NULL));
    assert_null(iseam_atlas_facet_charts(NULL));
    assert_null(iseam_atlas_stitch_map(NULL));
    assert_null(iseam_atlas_report_json(NULL));
    assert_null(iseam_mesh_vertex_colors(NULL));
    assert_int_equal(iseam_stitch_map_level_waves(NULL, 0), 0);
    info.struct_size = sizeof info;
    expect_status(iseam_stitch_map_get_info(NULL, &info), ISEAM_STATUS_INVALID_ARGUMENT, NULL);
    expect_status(iseam_stitch_map_get_wave(NULL, 0, 0, &wave), ISEAM_STATUS_INVALID_ARGUMENT, NULL);
    expect_status(iseam_atlas_get_mesh(NULL, &desc), ISEAM_STATUS_INVALID_ARGUMENT, NULL);
    expect_status(iseam_mesh_get_desc(NULL, &desc), ISEAM_STATUS_INVALID_ARGUMENT, NULL);
    iseam_atlas_destroy(NULL);
    iseam_stitch_map_destroy(NULL);
    iseam_mesh_destroy(NULL);
}

/* Counts above the limits are refused before any array is read: the arrays
 * here are far shorter than the counts claim (ASan would see a read). */
static void mesh_counts_are_checked_before_reading(void** state) {
    const double positions[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const uint32_t corners[3] = {0, 1, 2};
    uint32_t sizes[2] = {3, ISEAM_MAX_FACET_CORNERS + 1};
    iseam_mesh_desc d;
    iseam_atlas* atlas = NULL;
    (void)state;
    iseam_mesh_desc_init(&d);
    d.positions = positions;
    d.vertex_count = 3;
    d.corners = corners;
    d.facet_count = (size_t)ISEAM_MAX_FACETS + 1;
    expect_status(iseam_atlas_build(&d, NULL, &atlas), ISEAM_STATUS_LIMIT_EXCEEDED, "facets, at most 1073741823");
    d.facet_count = 1;
    d.vertex_count = (size_t)ISEAM_MAX_VERTICES + 1;
    expect_status(iseam_atlas_build(&d, NULL, &atlas), ISEAM_STATUS_LIMIT_EXCEEDED, "vertices, at most 2147483647");
    d.vertex_count = 3;
    d.facet_count = 2;
    d.facet_sizes = sizes;
    expect_status(iseam_atlas_build(&d, NULL, &atlas), ISEAM_STATUS_LIMIT_EXCEEDED,
                  "facet 1 has 1025 corners; at most 1024");
    sizes[1] = 2;
    expect_status(iseam_atlas_build(&d, NULL, &atlas), ISEAM_STATUS_INVALID_MESH, "facet 1 has 2 corners");
    assert_null(atlas);
}

static void option_ranges_are_the_header_limits(void** state) {
    model_mesh m;
    iseam_mesh_desc d;
    iseam_build_options o;
    iseam_atlas* atlas = NULL;
    (void)state;
    assert_int_equal(model_cube_sphere(2, &m), 0);
    d = model_desc(&m);
    iseam_build_options_init(&o);
    o.scale = ISEAM_MAX_SCALE + 1;
    expect_status(iseam_atlas_build(&d, &o, &atlas), ISEAM_STATUS_INVALID_ARGUMENT, "at most 4096");
    iseam_build_options_init(&o);
    o.max_size = ISEAM_MAX_ATLAS_SIDE + 1;
    expect_status(iseam_atlas_build(&d, &o, &atlas), ISEAM_STATUS_INVALID_ARGUMENT, "[1, 65536]");
    assert_null(atlas);
    model_free(&m);
}

/* An explicit scale the budget cannot hold fails in the transitions stage,
 * before any per-texel stage, naming its estimate; an automatic one is
 * lowered to fit; no budget (UINT64_MAX) and the default build the same. */
static int g_texel_stage_reached;
static int watch_stages(void* user, const char* stage, double fraction) {
    (void)user, (void)fraction;
    if (strcmp(stage, "texels") == 0) g_texel_stage_reached = 1;
    return 0;
}

static void memory_budget_fails_fast_or_lowers_the_scale(void** state) {
    model_mesh m;
    iseam_mesh_desc d;
    iseam_build_options o;
    iseam_atlas* atlas = NULL;
    uint32_t default_scale;
    (void)state;
    assert_int_equal(model_cube_sphere(4, &m), 0);
    d = model_desc(&m);

    iseam_build_options_init(&o);
    assert_int_equal(o.max_memory, 0);
    assert_int_equal(iseam_atlas_build(&d, &o, &atlas), ISEAM_STATUS_OK);
    default_scale = iseam_atlas_scale(atlas);
    iseam_atlas_destroy(atlas);
    atlas = NULL;
    o.max_memory = UINT64_MAX;
    assert_int_equal(iseam_atlas_build(&d, &o, &atlas), ISEAM_STATUS_OK);
    assert_int_equal(iseam_atlas_scale(atlas), default_scale);
    iseam_atlas_destroy(atlas);
    atlas = NULL;

    o.scale = 1024;
    o.max_size = ISEAM_MAX_ATLAS_SIDE;
    o.max_memory = 64u << 20;
    o.progress = watch_stages;
    g_texel_stage_reached = 0;
    expect_status(iseam_atlas_build(&d, &o, &atlas), ISEAM_STATUS_LIMIT_EXCEEDED, "more than the memory budget of 64 MiB");
    assert_non_null(strstr(iseam_last_error(), "scale 1024 needs about"));
    assert_false(g_texel_stage_reached);
    assert_null(atlas);

    /* Automatic: a budget below the default scale's estimate gives a smaller, even scale. */
    o.scale = 0;
    o.max_size = 16384;
    o.max_memory = 1u << 20;
    assert_int_equal(iseam_atlas_build(&d, &o, &atlas), ISEAM_STATUS_OK);
    assert_true(iseam_atlas_scale(atlas) < default_scale);
    assert_true(iseam_atlas_scale(atlas) == 1 || iseam_atlas_scale(atlas) % 2 == 0);
    iseam_atlas_destroy(atlas);
    atlas = NULL;
    o.max_memory = 1024;
    expect_status(iseam_atlas_build(&d, &o, &atlas), ISEAM_STATUS_LIMIT_EXCEEDED, "even at scale 1");
    model_free(&m);
}

/* A sliver 90,000 grid units tall (found by fuzz_build: 28 s under ASan before
 * the packer refused its chart) fails before the texels stage, naming the
 * facet, at the automatic scale and at an explicit one. */
static void a_facet_longer_than_the_atlas_fails_fast(void** state) {
    const double positions[9] = {3, 0, 1, 0, 0, 1, -4, 4, -3};
    const double uvs[6] = {-0.5, 90224.06446177154, -4, 3.5, -4, -4};
    const uint32_t corners[3] = {0, 1, 2};
    iseam_mesh_desc d;
    iseam_build_options o;
    iseam_atlas* atlas = NULL;
    (void)state;
    iseam_mesh_desc_init(&d);
    d.positions = positions;
    d.vertex_count = 3;
    d.corners = corners;
    d.facet_count = 1;
    d.uvs = uvs;
    iseam_build_options_init(&o);
    o.max_size = 512;
    o.progress = watch_stages;
    g_texel_stage_reached = 0;
    expect_status(iseam_atlas_build(&d, &o, &atlas), ISEAM_STATUS_LIMIT_EXCEEDED,
                  "facet 0 spans 90228 texels at scale 1, more than the atlas's maximum side of 512");
    o.scale = 2;
    expect_status(iseam_atlas_build(&d, &o, &atlas), ISEAM_STATUS_LIMIT_EXCEEDED, "facet 0 spans 180456 texels at scale 2");
    assert_false(g_texel_stage_reached);
    assert_null(atlas);
}

/* A row of more than ISEAM_MAX_ROW_TERMS terms is refused, at the limit accepted. */
static void stitch_rows_have_at_most_the_term_limit(void** state) {
    enum { W = 32, H = 32, T = ISEAM_MAX_ROW_TERMS + 1 };
    uint32_t dst[1] = {0}, offsets[2] = {0, T}, src[T];
    float weights[T];
    uint32_t waves = 1, t;
    iseam_wave_view wave;
    iseam_stitch_map* map = NULL;
    (void)state;
    for (t = 0; t < T; ++t) src[t] = 1 + t, weights[t] = 1.0f / 512;
    wave.rows = 1;
    wave.terms = T;
    wave.dst = dst;
    wave.offsets = offsets;
    wave.src = src;
    wave.weights = weights;
    expect_status(iseam_stitch_map_create(ISEAM_FILTER_BILINEAR, W, H, 1, &waves, &wave, &map),
                  ISEAM_STATUS_INVALID_STITCH_MAP, "257 terms, at most 256");
    assert_null(map);
    offsets[1] = wave.terms = ISEAM_MAX_ROW_TERMS;
    assert_int_equal(iseam_stitch_map_create(ISEAM_FILTER_BILINEAR, W, H, 1, &waves, &wave, &map), ISEAM_STATUS_OK);
    iseam_stitch_map_destroy(map);
    expect_status(iseam_stitch_map_create(ISEAM_FILTER_BILINEAR, ISEAM_MAX_ATLAS_SIDE + 1, 1, 1, &waves, &wave, &map),
                  ISEAM_STATUS_INVALID_STITCH_MAP, "out of range");
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(null_handles_answer_documented_values),
        cmocka_unit_test(mesh_counts_are_checked_before_reading),
        cmocka_unit_test(option_ranges_are_the_header_limits),
        cmocka_unit_test(memory_budget_fails_fast_or_lowers_the_scale),
        cmocka_unit_test(a_facet_longer_than_the_atlas_fails_fast),
        cmocka_unit_test(stitch_rows_have_at_most_the_term_limit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
