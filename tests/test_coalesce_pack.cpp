// Stages 6-7 (lib/build/coalesce.*, lib/build/pack.*) and the whole build (lib/build/atlas.*).
// DESIGN §4.6-4.8.
#include "build/atlas.hpp"
#include "build/pack.hpp"
#include "build/seams.hpp"
#include "build/segment.hpp"
#include "map/stitch_map.hpp"
#include "stage_test.hpp"

#include <cstring>

using namespace iseam;

static void packed_boxes_never_overlap_and_fit_the_atlas(void** state) {
    (void)state;
    iseam::vector<Rect> boxes;
    uint64_t s = 3;
    for (int i = 0; i < 300; ++i) {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        boxes.push_back({int64_t(s >> 60) - 7, 0, 1 + int64_t((s >> 33) % 40), 1 + int64_t((s >> 13) % 25)});
    }
    Packing p = pack_boxes(boxes, 4096);
    assert_int_equal(p.placed.size(), boxes.size());
    for (size_t a = 0; a < boxes.size(); ++a) {
        const Rect& r = p.placed[a];
        assert_int_equal(r.w, boxes[a].w);
        assert_int_equal(r.h, boxes[a].h);
        assert_true(r.x >= 0 && r.y >= 0 && r.x + r.w <= p.width && r.y + r.h <= p.height);
        for (size_t b = 0; b < a; ++b) {
            const Rect& q = p.placed[b];
            bool apart = r.x + r.w <= q.x || q.x + q.w <= r.x || r.y + r.h <= q.y || q.y + q.h <= r.y;
            assert_true(apart);
        }
    }
}

static void packing_beyond_the_maximum_size_is_an_error(void** state) {
    (void)state;
    iseam::vector<Rect> boxes(100, Rect{0, 0, 10, 10});
    Error e = expect_error([&] { pack_boxes(boxes, 64); });
    assert_int_equal(e.status(), ISEAM_STATUS_LIMIT_EXCEEDED);
    assert_true(contains(e.what(), "maximum size 64"));
    Packing p = pack_boxes(boxes, 128);
    assert_true(p.width <= 128 && p.height <= 128);
}

static Atlas build(const Mesh& mesh, iseam_filter filter, uint32_t k, bool coalesce = true) {
    BuildOptions o;
    o.filter = filter;
    o.scale = k;
    o.coalesce = coalesce;
    return build_atlas(mesh, o);
}

static void torus_coalesces_into_one_chart_without_firewalls(void** state) {
    (void)state;
    model_mesh m;
    assert_int_equal(model_torus(8, 5, &m), 0);
    BuildOptions o;
    o.scale = 4;
    o.firewalls = false;
    Atlas a = build_atlas(mesh_of(m), o);
    assert_int_equal(a.report.charts, 1);
    assert_int_equal(a.report.seam_edges, 8 + 5);  // the two wrap seams
    // Firewalls cut the torus into disks: at least two charts, every region
    // boundary a seam.
    o.firewalls = true;
    Atlas f = build_atlas(mesh_of(m), o);
    assert_true(f.report.regions >= 2);
    assert_true(f.report.charts >= f.report.regions);
    assert_true(f.report.seam_edges >= f.report.firewall_edges);
    Atlas b = build(mesh_of(m), ISEAM_FILTER_BILINEAR, 4, false);
    assert_int_equal(b.report.charts, 40);
    assert_int_equal(b.report.seam_edges, b.report.interior_edges);
    model_free(&m);
}

static void coalescing_refuses_a_fold(void** state) {
    (void)state;
    // A unit square cut along its diagonal; the second triangle's free corner
    // is pulled inside the first, flipping it over its neighbour in UV.
    Mesh mesh;
    mesh.positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    mesh.set_facet_sizes({3, 3});
    mesh.corners = {0, 1, 2, 0, 2, 3};
    mesh.uvs = {0, 0, 1, 0, 1, 1, 0, 0, 1, 1, 0.75, 0.25};
    for (uint32_t k : {1u, 8u}) {
        Atlas a = build(mesh, ISEAM_FILTER_BILINEAR, k);
        assert_int_equal(a.report.gpp_stats.flipped_facets, 1);
        assert_int_equal(a.report.charts, 2);
    }
    // Unflipped, the two halves merge.
    mesh.uvs[10] = 0, mesh.uvs[11] = 1;
    assert_int_equal(build(mesh, ISEAM_FILTER_BILINEAR, 8).report.charts, 1);
}

static void atlas_facets_do_not_overlap(void** state) {
    (void)state;
    model_mesh m, r, t;
    assert_int_equal(model_cube_sphere(3, &m), 0);
    assert_int_equal(model_rerandomize(&m, 11, 20, &r), 0);
    assert_int_equal(model_triangulate(&r, &t), 0);
    for (iseam_filter f : {ISEAM_FILTER_NEAREST, ISEAM_FILTER_BICUBIC}) {
        Atlas a = build(mesh_of(t), f, 3);
        const double* x = a.texel_coords.data();
        auto corner = [&](size_t c) { return P2{i64(x[2 * c] * kTexelOne), i64(x[2 * c + 1] * kTexelOne)}; };
        for (size_t p = 0; p < a.mesh.facet_count(); ++p)
            for (size_t q = 0; q < p; ++q) {
                P2 tp[3] = {corner(3 * p), corner(3 * p + 1), corner(3 * p + 2)};
                P2 tq[3] = {corner(3 * q), corner(3 * q + 1), corner(3 * q + 2)};
                assert_false(triangle_interiors_overlap(tp, tq));
            }
    }
    model_free(&m), model_free(&r), model_free(&t);
}

static void builds_are_byte_identical(void** state) {
    (void)state;
    model_mesh m, r;
    assert_int_equal(model_cube_sphere(4, &m), 0);
    assert_int_equal(model_rerandomize(&m, 3, 50, &r), 0);
    Atlas a = build(mesh_of(r), ISEAM_FILTER_BIQUADRATIC, 2), b = build(mesh_of(r), ISEAM_FILTER_BIQUADRATIC, 2);
    assert_int_equal(a.texel_coords.size(), b.texel_coords.size());
    assert_memory_equal(a.texel_coords.data(), b.texel_coords.data(), a.texel_coords.size() * sizeof(double));
    iseam::vector<uint8_t> sa = serialize_stitch_map(a.stitch_map), sb = serialize_stitch_map(b.stitch_map);
    assert_int_equal(sa.size(), sb.size());
    assert_memory_equal(sa.data(), sb.data(), sa.size());
    model_free(&m), model_free(&r);
}

static void charts_never_cross_a_firewall(void** state) {
    (void)state;
    model_mesh m;
    assert_int_equal(model_cube_sphere(8, &m), 0);
    BuildOptions o;
    o.scale = 2;
    o.region_facets = 40;
    Mesh mesh = mesh_of(m);
    Atlas a = build_atlas(mesh, o);
    assert_true(a.report.regions >= 6);
    // The same segmentation the build used (deterministic).
    Mesh quads = mesh;
    Connectivity conn = build_connectivity(quads);
    SegmentOptions so;
    so.facets_per_region = 40;
    Segmentation seg = segment_surface(quads, conn, so, Progress(nullptr, nullptr));
    assert_int_equal(seg.regions, a.report.regions);
    iseam::vector<uint32_t> chart_region(a.report.charts, UINT32_MAX);
    for (size_t f = 0; f < mesh.facet_count(); ++f) {
        uint32_t& r = chart_region[a.facet_chart[f]];
        if (r == UINT32_MAX) r = seg.facet_region[f];
        assert_int_equal(r, seg.facet_region[f]);
    }
    model_free(&m);
}

static void fixed_size_too_small_is_an_error(void** state) {
    (void)state;
    model_mesh m;
    assert_int_equal(model_torus(8, 5, &m), 0);
    BuildOptions o;
    o.scale = 4;
    o.fixed_width = 16, o.fixed_height = 16;
    Error e = expect_error([&] { build_atlas(mesh_of(m), o); });
    assert_int_equal(e.status(), ISEAM_STATUS_LIMIT_EXCEEDED);
    o.fixed_width = 128, o.fixed_height = 64;
    Atlas a = build_atlas(mesh_of(m), o);
    assert_int_equal(a.width, 128);
    assert_int_equal(a.height, 64);
    o.fixed_width = o.fixed_height = 0;
    o.power_of_two = true;
    Atlas p = build_atlas(mesh_of(m), o);
    assert_int_equal(p.width & (p.width - 1), 0);
    assert_int_equal(p.height & (p.height - 1), 0);
    model_free(&m);
}

static int cancel_at_coalesce(void* user, const char* stage, double fraction) {
    (void)fraction;
    ++*static_cast<int*>(user);
    return std::strcmp(stage, "coalesce") == 0;
}

// The seam classes (what the stitch map is made of) are the same whatever
// the key width and the thread count; each holds distinct chart texels.
static void seam_classes_do_not_depend_on_key_width_or_threads(void** state) {
    (void)state;
    model_mesh m, r;
    assert_int_equal(model_cube_sphere(6, &m), 0);
    assert_int_equal(model_rerandomize(&m, 7, 50, &r), 0);
    Mesh mesh = mesh_of(r);
    const Connectivity conn = build_connectivity(mesh);
    const Gpp gpp = compute_gpp(mesh, conn, 1e-4);
    const TexelFrame frame = texel_frame(mesh, gpp, 4);
    const FilterGeometry g = filter_geometry(ISEAM_FILTER_BICUBIC);
    Progress none(nullptr, nullptr);
    SegmentOptions so;
    const Segmentation regions = segment_surface(mesh, conn, so, none);
    const BorderTexels tx = border_texels(mesh, frame.corners, g, 2, none);
    const Classes cl = compute_classes(mesh, conn, frame, tx, g, 2, none);
    const Charts charts = coalesce_charts(mesh, conn, frame, tx, cl, g, regions, true, 2, none);
    const ChartFootprints fp = chart_footprints(g, mesh, frame.corners, tx, charts.facet_chart, charts.facet_xform,
                                                charts.count, 2, none);
    const SeamClasses one = seam_classes(mesh, frame.corners, tx, cl, charts, fp, g, 1);
    assert_true(one.count() > 100);
    for (size_t s = 0; s < one.count(); ++s) {
        assert_true(one.start[s + 1] - one.start[s] >= 2);
        for (uint32_t a = one.start[s]; a < one.start[s + 1]; ++a)
            for (uint32_t b = one.start[s]; b < a; ++b) {
                const ChartTexel &x = one.texel[a], &y = one.texel[b];
                assert_false(x.chart == y.chart && x.i == y.i && x.j == y.j);
            }
    }
    for (unsigned threads : {2u, 8u})
        for (bool wide : {false, true}) {
            const SeamClasses other = seam_classes(mesh, frame.corners, tx, cl, charts, fp, g, threads, wide);
            assert_true(other.start == one.start);
            for (size_t k = 0; k < one.texel.size(); ++k)
                assert_true(other.texel[k].chart == one.texel[k].chart && other.texel[k].i == one.texel[k].i &&
                            other.texel[k].j == one.texel[k].j);
        }
    model_free(&m), model_free(&r);
}

// A scale whose texel area cannot fit the largest atlas fails before any
// per-texel work, naming the size it needs; an automatic scale is lowered.
static void a_scale_too_large_for_the_maximum_size_fails_up_front(void** state) {
    (void)state;
    model_mesh m;
    assert_int_equal(model_cube_sphere(4, &m), 0);
    BuildOptions o;
    o.scale = 4096;
    o.max_size = 64;
    Error e = expect_error([&] { build_atlas(mesh_of(m), o); });
    assert_int_equal(e.status(), ISEAM_STATUS_LIMIT_EXCEEDED);
    assert_true(contains(e.what(), "scale 4096 needs at least") && contains(e.what(), "maximum size 64 (64 x 64)"));
    o.fixed_width = 32, o.fixed_height = 16;
    e = expect_error([&] { build_atlas(mesh_of(m), o); });
    assert_true(contains(e.what(), "fixed size 32 x 16"));
    o.scale = 0, o.fixed_width = o.fixed_height = 0;
    const Atlas a = build_atlas(mesh_of(m), o);
    assert_true(a.width <= 64 && a.height <= 64);
    model_free(&m);
}

static void progress_callback_can_cancel(void** state) {
    (void)state;
    model_mesh m;
    assert_int_equal(model_cube_sphere(2, &m), 0);
    int calls = 0;
    BuildOptions o;
    o.progress = cancel_at_coalesce;
    o.progress_user_data = &calls;
    Error e = expect_error([&] { build_atlas(mesh_of(m), o); });
    assert_int_equal(e.status(), ISEAM_STATUS_CANCELLED);
    assert_true(contains(e.what(), "coalesce"));
    assert_true(calls >= 4);
    model_free(&m);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(packed_boxes_never_overlap_and_fit_the_atlas),
        cmocka_unit_test(packing_beyond_the_maximum_size_is_an_error),
        cmocka_unit_test(torus_coalesces_into_one_chart_without_firewalls),
        cmocka_unit_test(coalescing_refuses_a_fold),
        cmocka_unit_test(atlas_facets_do_not_overlap),
        cmocka_unit_test(builds_are_byte_identical),
        cmocka_unit_test(progress_callback_can_cancel),
        cmocka_unit_test(a_scale_too_large_for_the_maximum_size_fails_up_front),
        cmocka_unit_test(seam_classes_do_not_depend_on_key_width_or_threads),
        cmocka_unit_test(charts_never_cross_a_firewall),
        cmocka_unit_test(fixed_size_too_small_is_an_error),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
