/* iseam_atlas_get_report(): the struct and report.json say the same (the
 * JSON is printed from the struct), on models with and without a quad split
 * and with seamless MIP levels (per-level sizes, rows and waves);
 * a wrong struct_size or a NULL argument is refused. */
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

/* The number after "name": in json (fails the test when absent). */
static double json_number(const char* json, const char* name) {
    char key[96];
    snprintf(key, sizeof key, "\"%s\": ", name);
    const char* p = strstr(json, key);
    if (!p) fail_msg("report.json has no %s", name);
    return strtod(p + strlen(key), NULL);
}

static void check_model(const model_mesh* model, iseam_filter filter, int split, uint32_t mip_levels) {
    iseam_mesh_desc d = model_desc(model);
    iseam_build_options o;
    iseam_build_options_init(&o);
    o.filter = filter;
    o.mip_levels = mip_levels;
    iseam_atlas* atlas = NULL;
    assert_int_equal(iseam_atlas_build(&d, &o, &atlas), ISEAM_STATUS_OK);
    iseam_report r;
    memset(&r, 0xab, sizeof r);
    r.struct_size = sizeof r;
    assert_int_equal(iseam_atlas_get_report(atlas, &r), ISEAM_STATUS_OK);
    char* json = iseam_atlas_report_json(atlas);
    assert_non_null(json);

    assert_int_equal(r.struct_size, sizeof r);
    assert_string_equal(r.version, iseam_version_string());
    assert_int_equal(r.filter, filter);
    assert_true(strstr(json, iseam_filter_name(filter)) != NULL);
    assert_int_equal(r.width, iseam_atlas_width(atlas));
    assert_int_equal(r.height, iseam_atlas_height(atlas));
    assert_int_equal(r.scale, iseam_atlas_scale(atlas));
    assert_int_equal(r.quad_split != 0, split);
    assert_true(strstr(json, split ? "\"quad_split\": true" : "\"quad_split\": false") != NULL);
#define SAME(field) assert_true(json_number(json, #field) == (double)r.field)
    SAME(scale); SAME(width); SAME(height);
    SAME(facets); SAME(vertices); SAME(corners); SAME(interior_edges); SAME(boundary_edges); SAME(seam_edges);
    SAME(singular_vertices); SAME(singular_plus_quarter); SAME(singular_minus_quarter); SAME(singular_half);
    SAME(degenerate_edges); SAME(flipped_facets); SAME(degenerate_facets); SAME(gpp_max_residual);
    SAME(required_texels); SAME(border_texels); SAME(classes); SAME(constrained_texels);
    SAME(constrained_inner_classes); SAME(constrained_inner_texels); SAME(regions); SAME(non_disk_regions);
    SAME(firewall_edges); SAME(charts); SAME(largest_chart_facets); SAME(largest_chart_texels);
    SAME(fill_ratio); SAME(texel_utilisation); SAME(memory_estimate_bytes); SAME(stitch_waves);
    SAME(mip_levels);
#undef SAME
    /* per MIP level: size, rows and waves, as the stitch map has them */
    assert_int_equal(r.mip_levels, mip_levels);
    const char* level_json = strstr(json, "\"levels\": [");
    assert_non_null(level_json);
    uint64_t rows = 0;
    for (uint32_t l = 0; l < r.mip_levels; ++l) {
        char entry[160];
        snprintf(entry, sizeof entry, "{\"width\": %u, \"height\": %u, \"rows\": %llu, \"waves\": %u}",
                 r.level_width[l], r.level_height[l], (unsigned long long)r.level_rows[l], r.level_waves[l]);
        const char* p = strstr(level_json, entry);
        if (!p) fail_msg("level %u (%s) is not in report.json's levels", l, entry);
        level_json = p;
        assert_int_equal(r.level_width[l], r.width >> l);
        assert_int_equal(r.level_height[l], r.height >> l);
        assert_int_equal(r.level_waves[l], iseam_stitch_map_level_waves(iseam_atlas_stitch_map(atlas), l));
        rows += r.level_rows[l];
    }
    assert_int_equal(r.constrained_texels, r.level_rows[0]);
    iseam_stitch_map_info info;
    info.struct_size = sizeof info;
    assert_int_equal(iseam_stitch_map_get_info(iseam_atlas_stitch_map(atlas), &info), ISEAM_STATUS_OK);
    assert_int_equal(info.rows, rows);
    assert_int_equal(info.levels, mip_levels);
    /* the facet count is the built mesh's, charts those of facet_charts */
    iseam_mesh_desc m;
    iseam_mesh_desc_init(&m);
    assert_int_equal(iseam_atlas_get_mesh(atlas, &m), ISEAM_STATUS_OK);
    assert_int_equal(r.facets, m.facet_count);
    uint32_t charts = 0;
    for (size_t f = 0; f < m.facet_count; ++f)
        if (iseam_atlas_facet_charts(atlas)[f] + 1 > charts) charts = iseam_atlas_facet_charts(atlas)[f] + 1;
    assert_int_equal(r.charts, charts);
    assert_true(r.fill_ratio > 0.1 && r.fill_ratio <= 1.0);
    /* every stage, in the JSON's order, with its time */
    assert_true(r.stage_count >= 5 && r.stage_count <= ISEAM_REPORT_MAX_STAGES);
    const char* seconds = strstr(json, "\"seconds\": {");
    assert_non_null(seconds);
    for (uint32_t i = 0; i < r.stage_count; ++i) {
        char key[96];
        snprintf(key, sizeof key, "\"%s\": ", r.stage_names[i]);
        const char* p = strstr(seconds, key);
        if (!p) fail_msg("stage %s is not in report.json's seconds", r.stage_names[i]);
        assert_true(r.stage_seconds[i] >= 0.0);
        seconds = p;  /* in order */
    }
    iseam_free(json);

    /* another struct_size: refused, nothing written */
    iseam_report small;
    memset(&small, 0, sizeof small);
    small.struct_size = sizeof small - 8;
    assert_int_equal(iseam_atlas_get_report(atlas, &small), ISEAM_STATUS_INVALID_ARGUMENT);
    assert_non_null(strstr(iseam_last_error(), "iseam_report.struct_size"));
    assert_int_equal(small.width, 0);
    assert_int_equal(iseam_atlas_get_report(NULL, &r), ISEAM_STATUS_INVALID_ARGUMENT);
    assert_int_equal(iseam_atlas_get_report(atlas, NULL), ISEAM_STATUS_INVALID_ARGUMENT);
    iseam_atlas_destroy(atlas);
}

static void report_struct_and_json_agree(void** state) {
    (void)state;
    model_mesh m;
    assert_int_equal(model_cube_sphere(4, &m), 0);
    check_model(&m, ISEAM_FILTER_BICUBIC, 0, 1);
    check_model(&m, ISEAM_FILTER_NEAREST, 0, 3); /* seamless MIP levels */
    model_free(&m);
    assert_int_equal(model_mixed_polygons(&m), 0); /* no UVs, not all quads: split into quads */
    check_model(&m, ISEAM_FILTER_BILINEAR, 1, 1);
    model_free(&m);
}

int main(void) {
    const struct CMUnitTest tests[] = {cmocka_unit_test(report_struct_and_json_agree)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
