// Stages 3-4 (lib/texels.*, lib/classes.*): required texels, classes, value
// positions. DESIGN §2, §4.3-4.4.
#include "classes.hpp"
#include "stage_test.hpp"

using namespace iseam;

struct Stages {
    Mesh mesh;
    Connectivity conn;
    Gpp gpp;
    FilterGeometry g;
    std::vector<P2> corners;
    TexelGrid texels;
    Classes classes;
};

static Stages run(Mesh mesh, iseam_filter filter, uint32_t k) {
    Stages s;
    s.mesh = std::move(mesh);
    if (!s.mesh.has_uvs()) assign_quad_uvs(s.mesh);
    s.conn = build_connectivity(s.mesh);
    s.gpp = compute_gpp(s.mesh, s.conn, 1e-4);
    s.g = filter_geometry(filter);
    s.corners = texel_space_corners(s.mesh, s.gpp, k);
    Progress none(nullptr, nullptr);
    s.texels = required_texels(s.mesh, s.corners, s.g, none);
    s.classes = compute_classes(s.mesh, s.conn, s.gpp, s.corners, s.texels, s.g, k, none);
    return s;
}

static Mesh unit_cell() {
    Mesh m;
    m.positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    m.set_facet_sizes({4});
    m.corners = {0, 1, 2, 3};
    return m;  // no UVs: the quad is one grid cell
}

static void required_texels_of_a_grid_cell_follow_the_influence_width(void** state) {
    (void)state;
    // Cell [0,2]^2 at k = 2. Bilinear: texels 0..2 (open squares of half-width 1).
    // Nearest: closed cells [i, i+1] touching [0, 2]: i = -1..2. Biquadratic:
    // (i-1, i+2) meets [0, 2]: i = -1..2. Bicubic: (i-2, i+2): i = -1..3.
    const iseam_filter filters[4] = {ISEAM_FILTER_NEAREST, ISEAM_FILTER_BILINEAR, ISEAM_FILTER_BIQUADRATIC,
                                     ISEAM_FILTER_BICUBIC};
    const size_t expected[4] = {16, 9, 16, 25};
    const size_t inner[4] = {4, 9, 4, 9};
    for (int f = 0; f < 4; ++f) {
        Stages s = run(unit_cell(), filters[f], 2);
        assert_int_equal(s.texels.size(), expected[f]);
        size_t n = 0;
        for (uint8_t x : s.texels.inner) n += x;
        assert_int_equal(n, inner[f]);
    }
}

static void bilinear_even_scale_leaves_inner_texels_unconstrained(void** state) {
    (void)state;
    model_mesh m;
    assert_int_equal(model_cube_sphere(3, &m), 0);
    for (uint32_t k : {2u, 4u}) {
        Stages s = run(mesh_of(m), ISEAM_FILTER_BILINEAR, k);
        assert_int_equal(s.classes.constrained_inner_texels, 0);
    }
    // Bicubic reaches two texels across each edge: around the valence-3
    // vertices some inner texels must share values.
    Stages s = run(mesh_of(m), ISEAM_FILTER_BICUBIC, 2);
    assert_true(s.classes.constrained_inner_texels > 0);
    model_free(&m);
}

static void texels_meeting_an_edge_share_a_class_with_their_image(void** state) {
    (void)state;
    model_mesh m, r;
    assert_int_equal(model_cube_sphere(2, &m), 0);
    assert_int_equal(model_rerandomize(&m, 5, 30, &r), 0);
    Stages s = run(mesh_of(r), ISEAM_FILTER_BICUBIC, 3);
    size_t checked = 0;
    for (uint32_t c = 0; c < s.mesh.corner_count(); ++c) {
        int32_t o = s.conn.opposite[c];
        if (o < 0) continue;
        const uint32_t p = s.conn.corner_facet[c], q = s.conn.corner_facet[uint32_t(o)];
        const Xform tau = texel_xform(s.gpp.transition[c], 3);
        for (uint32_t t = s.texels.first[p]; t < s.texels.first[p + 1]; ++t) {
            P2 ij = s.texels.index[t];
            if (!square_meets_segment(texel_centre(s.g, ij.x, ij.y), s.g.half_width, false, s.corners[c],
                                      s.corners[s.conn.next[c]]))
                continue;
            P2 image = apply_index(s.g, tau, ij);
            int32_t u = s.texels.find(q, image.x, image.y);
            assert_true(u >= 0);
            assert_int_equal(s.classes.of[t], s.classes.of[uint32_t(u)]);
            ++checked;
        }
    }
    assert_true(checked > 100);
    model_free(&m), model_free(&r);
}

static void texels_away_from_edges_are_alone_in_their_class(void** state) {
    (void)state;
    model_mesh m;
    assert_int_equal(model_torus(4, 4, &m), 0);
    Stages s = run(mesh_of(m), ISEAM_FILTER_BILINEAR, 8);
    std::vector<size_t> size(s.classes.count, 0);
    for (uint32_t cl : s.classes.of) ++size[cl];
    size_t alone = 0;
    for (uint32_t t = 0; t < s.texels.size(); ++t) {
        P2 ij = s.texels.index[t];
        // Cells are [8a, 8a+8]: texels strictly inside a cell meet no edge.
        bool inside = ij.x % 8 != 0 && ij.y % 8 != 0;
        if (inside) {
            assert_int_equal(size[s.classes.of[t]], 1);
            ++alone;
        } else {
            assert_true(size[s.classes.of[t]] >= 2);
        }
    }
    assert_true(alone > 0);
    model_free(&m);
}

static void value_texel_is_an_inner_member_when_the_class_has_one(void** state) {
    (void)state;
    model_mesh m;
    assert_int_equal(model_cube_sphere(2, &m), 0);
    Stages s = run(mesh_of(m), ISEAM_FILTER_BIQUADRATIC, 2);
    std::vector<uint8_t> has_inner(s.classes.count, 0);
    for (uint32_t t = 0; t < s.texels.size(); ++t)
        if (s.texels.inner[t]) has_inner[s.classes.of[t]] = 1;
    for (size_t cl = 0; cl < s.classes.count; ++cl) {
        const uint32_t v = s.classes.value_texel[cl];
        assert_int_equal(s.classes.of[v], cl);
        if (has_inner[cl]) assert_true(s.texels.inner[v]);
    }
    model_free(&m);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(required_texels_of_a_grid_cell_follow_the_influence_width),
        cmocka_unit_test(bilinear_even_scale_leaves_inner_texels_unconstrained),
        cmocka_unit_test(texels_meeting_an_edge_share_a_class_with_their_image),
        cmocka_unit_test(texels_away_from_edges_are_alone_in_their_class),
        cmocka_unit_test(value_texel_is_an_inner_member_when_the_class_has_one),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
