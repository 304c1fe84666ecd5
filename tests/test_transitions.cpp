// Stage 2 (lib/build/transitions.*): transitions, singularities, welding. DESIGN §3, §4.2.
#include "build/transitions.hpp"
#include "stage_test.hpp"

#include <cmath>

using namespace iseam;

struct Built {
    Mesh mesh;
    Connectivity conn;
    Gpp gpp;
};

static Built gpp_of(Mesh mesh, double tol = 1e-4) {
    Built b;
    b.mesh = std::move(mesh);
    if (!b.mesh.has_uvs()) assign_quad_uvs(b.mesh);
    b.conn = build_connectivity(b.mesh);
    b.gpp = compute_gpp(b.mesh, b.conn, tol);
    return b;
}

// Every interior half-edge maps its edge's welded corners exactly onto the neighbour's.
static void assert_welded_exactly(const Built& b) {
    for (uint32_t c = 0; c < b.mesh.corner_count(); ++c) {
        int32_t o = b.conn.opposite[c];
        if (o < 0) continue;
        const Transition& t = b.gpp.transition[c];
        assert_true(apply_fixed(t, b.gpp.fixed_uv[c]) == b.gpp.fixed_uv[b.conn.next[uint32_t(o)]]);
        assert_true(apply_fixed(t, b.gpp.fixed_uv[b.conn.next[c]]) == b.gpp.fixed_uv[uint32_t(o)]);
    }
}

static void cube_sphere_has_eight_plus_quarter_singularities(void** state) {
    (void)state;
    model_mesh m;
    assert_int_equal(model_cube_sphere(3, &m), 0);
    Built b = gpp_of(mesh_of(m));
    assert_int_equal(b.gpp.stats.singular_vertices, 8);
    assert_int_equal(b.gpp.stats.plus_quarter, 8);
    assert_int_equal(b.gpp.stats.minus_quarter, 0);
    assert_welded_exactly(b);
    model_free(&m);
}

// A UV-less mesh of triangles, quads and a pentagon becomes a quad mesh
// (an n-gon: n quads through its centroid and edge midpoints), closed and
// manifold, with the singularities its valences give; a pure quad mesh is
// left as it is.
static void polygon_mesh_without_uvs_is_split_into_quads(void** state) {
    (void)state;
    model_mesh m;
    assert_int_equal(model_mixed_polygons(&m), 0);
    Mesh mesh = mesh_of(m);
    const Mesh before = mesh;
    assert_true(split_into_quads(mesh));
    // 1 pentagon, 5 quads, 5 triangles; 20 edges.
    assert_int_equal(mesh.facet_count(), 5 + 5 * 4 + 5 * 3);
    assert_int_equal(mesh.vertex_count(), 11 + 20 + 11);
    for (size_t f = 0; f < mesh.facet_count(); ++f) assert_int_equal(mesh.facet_size(f), 4);
    // Input vertices keep their positions; midpoints are edge averages.
    for (size_t k = 0; k < 3 * before.vertex_count(); ++k) assert_true(mesh.positions[k] == before.positions[k]);
    const uint32_t a = before.corners[0], b = before.corners[1], mid = mesh.corners[1];
    for (int d = 0; d < 3; ++d)
        assert_true(mesh.positions[3 * mid + d] == (before.positions[3 * a + d] + before.positions[3 * b + d]) / 2);
    Built q = gpp_of(mesh);
    assert_int_equal(q.conn.boundary_edges, 0);
    // Valence 3: the bottom ring and the triangle centroids; 5: the apex and the pentagon's centroid.
    assert_int_equal(q.gpp.stats.plus_quarter, 10);
    assert_int_equal(q.gpp.stats.minus_quarter, 2);
    assert_welded_exactly(q);
    model_free(&m);

    model_mesh cube;
    assert_int_equal(model_cube_sphere(2, &cube), 0);
    Mesh quads = mesh_of(cube);
    const size_t vertices = quads.vertex_count();
    assert_false(split_into_quads(quads));
    assert_int_equal(quads.vertex_count(), vertices);
    model_free(&cube);
}

// A facet of more than ISEAM_MAX_FACET_CORNERS corners is refused up front,
// naming it; one of exactly that many is accepted.
static void facets_beyond_the_corner_limit_are_refused(void** state) {
    (void)state;
    for (uint32_t n : {uint32_t(ISEAM_MAX_FACET_CORNERS), uint32_t(ISEAM_MAX_FACET_CORNERS + 1)}) {
        Mesh m;
        for (uint32_t k = 0; k < n; ++k) {
            const double a = 2 * M_PI * k / n;
            m.positions.insert(m.positions.end(), {std::cos(a), std::sin(a), 0.0});
            m.uvs.insert(m.uvs.end(), {3 * std::cos(a), 3 * std::sin(a)});
            m.corners.push_back(k);
        }
        m.set_facet_sizes({n});
        if (n == ISEAM_MAX_FACET_CORNERS) {
            validate_mesh(m);
            continue;
        }
        Error e = expect_error([&] { validate_mesh(m); });
        assert_int_equal(e.status(), ISEAM_STATUS_LIMIT_EXCEEDED);
        assert_true(contains(e.what(), "facet 0 has 1025 corners"));
    }
}

static void torus_transitions_are_integer_shifts(void** state) {
    (void)state;
    model_mesh m;
    assert_int_equal(model_torus(6, 5, &m), 0);
    Built b = gpp_of(mesh_of(m));
    assert_int_equal(b.gpp.stats.singular_vertices, 0);
    size_t shifted = 0;
    for (uint32_t c = 0; c < b.mesh.corner_count(); ++c) {
        assert_int_equal(b.gpp.transition[c].r, 0);
        if (b.gpp.transition[c].tx != 0 || b.gpp.transition[c].ty != 0) ++shifted;
    }
    assert_true(shifted > 0);  // the two wrap seams
    assert_welded_exactly(b);
    model_free(&m);
}

static void rerandomised_gpp_keeps_its_singularities(void** state) {
    (void)state;
    model_mesh m, r;
    assert_int_equal(model_cube_sphere(3, &m), 0);
    assert_int_equal(model_rerandomize(&m, 99, 1000, &r), 0);
    Built b = gpp_of(mesh_of(r));
    assert_int_equal(b.gpp.stats.singular_vertices, 8);
    size_t turned = 0;
    for (const Transition& t : b.gpp.transition) turned += t.r != 0;
    assert_true(turned > 0);
    assert_welded_exactly(b);
    model_free(&m), model_free(&r);
}

static void welding_removes_rounding_noise_and_snaps_singular_vertices(void** state) {
    (void)state;
    model_mesh m;
    assert_int_equal(model_cube_sphere(2, &m), 0);
    Mesh mesh = mesh_of(m);
    uint64_t s = 7;
    for (double& u : mesh.uvs) {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        u += (double(s >> 11) / double(1ull << 53) - 0.5) * 2e-9;
    }
    Built b = gpp_of(mesh);
    assert_welded_exactly(b);
    // The input lattice is integral: welding recovers it exactly.
    for (const P2& x : b.gpp.fixed_uv) {
        assert_int_equal(x.x % kFixedOne, 0);
        assert_int_equal(x.y % kFixedOne, 0);
    }
    assert_true(b.gpp.stats.max_residual < 1e-8);
    model_free(&m);
}

static void non_grid_preserving_edge_is_named_with_its_residual(void** state) {
    (void)state;
    // Two triangles of a unit square; the second side of the diagonal is shifted by 0.3.
    Mesh mesh;
    mesh.positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    mesh.set_facet_sizes({3, 3});
    mesh.corners = {0, 1, 2, 0, 2, 3};
    mesh.uvs = {0, 0, 1, 0, 1, 1, 0.3, 0, 1.3, 1, 0.3, 1};
    validate_mesh(mesh);
    Connectivity conn = build_connectivity(mesh);
    Error e = expect_error([&] { compute_gpp(mesh, conn, 1e-4); });
    assert_int_equal(e.status(), ISEAM_STATUS_NOT_GRID_PRESERVING);
    assert_true(contains(e.what(), "edge (0, 2)"));
    assert_true(contains(e.what(), "residual of 0.3"));
}

static void compose_with_inverse_is_identity(void** state) {
    (void)state;
    for (int r = 0; r < 4; ++r)
        for (i64 tx = -2; tx <= 2; ++tx) {
            Transition t{r, tx, 3 - tx};
            Transition id = compose(t, inverse(t)), id2 = compose(inverse(t), t);
            assert_int_equal(id.r, 0), assert_int_equal(id.tx, 0), assert_int_equal(id.ty, 0);
            assert_int_equal(id2.r, 0), assert_int_equal(id2.tx, 0), assert_int_equal(id2.ty, 0);
            P2 x{12345, -678};
            assert_true(apply_fixed(inverse(t), apply_fixed(t, x)) == x);
        }
}

static void non_manifold_edge_and_vertex_are_rejected(void** state) {
    (void)state;
    Mesh fin;  // three triangles on edge (0, 1)
    fin.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1};
    fin.set_facet_sizes({3, 3, 3});
    fin.corners = {0, 1, 2, 1, 0, 3, 0, 1, 4};
    Error e = expect_error([&] { build_connectivity(fin); });
    assert_int_equal(e.status(), ISEAM_STATUS_INVALID_MESH);
    assert_true(contains(e.what(), "non-manifold edge (0, 1)"));

    Mesh bowtie;  // two triangles sharing only vertex 0
    bowtie.positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, -1, 0, 0, -1, -1, 0};
    bowtie.set_facet_sizes({3, 3});
    bowtie.corners = {0, 1, 2, 0, 3, 4};
    e = expect_error([&] { build_connectivity(bowtie); });
    assert_true(contains(e.what(), "non-manifold vertex 0"));
}

static void non_finite_uv_is_rejected_with_its_facet(void** state) {
    (void)state;
    Mesh mesh;
    mesh.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    mesh.set_facet_sizes({3});
    mesh.corners = {0, 1, 2};
    mesh.uvs = {0, 0, 1, 0, 0, INFINITY};
    Error e = expect_error([&] { validate_mesh(mesh); });
    assert_int_equal(e.status(), ISEAM_STATUS_INVALID_MESH);
    assert_true(contains(e.what(), "facet 0 corner 2"));
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(cube_sphere_has_eight_plus_quarter_singularities),
        cmocka_unit_test(polygon_mesh_without_uvs_is_split_into_quads),
        cmocka_unit_test(facets_beyond_the_corner_limit_are_refused),
        cmocka_unit_test(torus_transitions_are_integer_shifts),
        cmocka_unit_test(rerandomised_gpp_keeps_its_singularities),
        cmocka_unit_test(welding_removes_rounding_noise_and_snaps_singular_vertices),
        cmocka_unit_test(non_grid_preserving_edge_is_named_with_its_residual),
        cmocka_unit_test(compose_with_inverse_is_identity),
        cmocka_unit_test(non_manifold_edge_and_vertex_are_rejected),
        cmocka_unit_test(non_finite_uv_is_rejected_with_its_facet),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
