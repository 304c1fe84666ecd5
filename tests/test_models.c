/* The generated models of examples/common/models.h are what the oracle and the
 * demo trust: check that each is a closed or open manifold of the expected
 * topology, counter-clockwise, with positive UV areas, exact grid-preserving
 * transitions and the expected singular vertices. Needs no library symbol. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "models.h"
#include "support/mesh_check.h"

/* Facet UVs, or unit squares for a quad model without UVs (the library's rule). */
static double* uvs_of(const model_mesh* m) {
    double* uvs = (double*)malloc(m->corner_count * 2 * sizeof(double));
    size_t f, c = 0;
    assert_non_null(uvs);
    if (m->uvs) {
        memcpy(uvs, m->uvs, m->corner_count * 2 * sizeof(double));
        return uvs;
    }
    for (f = 0; f < m->facet_count; ++f, c += 4) {
        const double sq[8] = {0, 0, 1, 0, 1, 1, 0, 1};
        assert_int_equal(m->facet_sizes[f], 4);
        memcpy(uvs + 2 * c, sq, sizeof sq);
    }
    return uvs;
}

enum centre { CENTRE_ORIGIN, CENTRE_AXIS, CENTRE_TORUS, CENTRE_PLANE };

typedef struct expected {
    long euler;
    size_t boundary_edges; /* (size_t)-1: any > 0 */
    size_t singular;
    enum centre centre;
} expected;

/* Checks m against e; returns the number of seam edges (sides' UVs differ). */
static size_t check_model(const model_mesh* m, expected e) {
    mc_topology t;
    size_t f, k, seams = 0, singular;
    double* uvs;
    int* hol;
    size_t corners = 0;
    assert_non_null(m->positions);
    assert_true(m->facet_count > 0);
    for (f = 0; f < m->facet_count; ++f) corners += m->facet_sizes[f];
    assert_int_equal(corners, m->corner_count);
    for (k = 0; k < m->corner_count; ++k) assert_true(m->corners[k] < m->vertex_count);
    assert_int_equal(mc_topology_build(m->facet_sizes, m->corners, m->facet_count, m->vertex_count, &t), 0);
    assert_int_equal(t.bad_edges, 0);
    if (e.boundary_edges == (size_t)-1)
        assert_true(t.boundary_edges > 0);
    else
        assert_int_equal(t.boundary_edges, e.boundary_edges);
    assert_int_equal((long)m->vertex_count - (long)t.edges + (long)m->facet_count, e.euler);
    uvs = uvs_of(m);
    for (f = 0; f < m->facet_count; ++f) assert_true(mc_uv_area(&t, uvs, f) > 0);
    /* Outward orientation: the facet normal points away from the model's
     * centre set (origin, axis, the torus's core circle) or along +z. */
    for (f = 0; f < m->facet_count; ++f) {
        const double* a = m->positions + 3 * m->corners[t.facet_first[f]];
        const double* b = m->positions + 3 * m->corners[t.facet_first[f] + 1];
        const double* c = m->positions + 3 * m->corners[t.facet_first[f] + 2];
        const double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        const double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        const double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
        const double g[3] = {(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3, (a[2] + b[2] + c[2]) / 3};
        double o[3] = {0, 0, 0};
        if (e.centre == CENTRE_PLANE) {
            assert_true(n[2] > 0);
            continue;
        }
        if (e.centre == CENTRE_AXIS) o[2] = g[2];
        if (e.centre == CENTRE_TORUS) {
            const double l = sqrt(g[0] * g[0] + g[1] * g[1]);
            o[0] = g[0] / l;
            o[1] = g[1] / l;
        }
        assert_true(n[0] * (g[0] - o[0]) + n[1] * (g[1] - o[1]) + n[2] * (g[2] - o[2]) > 0);
    }
    for (k = 0; k < t.interior_edges; ++k) {
        const uint32_t c1 = t.edge_corner[k], n1 = t.next[c1];
        const uint32_t c2 = (uint32_t)t.opposite[c1], n2 = t.next[c2];
        int r;
        double tt[2];
        assert_true(mc_transition(uvs + 2 * c1, uvs + 2 * n1, uvs + 2 * n2, uvs + 2 * c2, &r, tt));
        if (memcmp(uvs + 2 * c1, uvs + 2 * n2, 16) != 0 || memcmp(uvs + 2 * n1, uvs + 2 * c2, 16) != 0) ++seams;
    }
    hol = (int*)malloc(m->vertex_count * sizeof(int));
    assert_non_null(hol);
    singular = mc_vertex_holonomy(&t, uvs, m->corners, hol);
    assert_int_equal(singular, e.singular);
    free(hol);
    free(uvs);
    mc_topology_free(&t);
    return seams;
}

static void cube_sphere_has_eight_valence_three_singularities(void** state) {
    uint32_t n;
    (void)state;
    for (n = 1; n <= 5; ++n) {
        model_mesh m;
        mc_topology t;
        int* hol;
        size_t v, seams;
        expected e = {2, 0, 8, CENTRE_ORIGIN};
        assert_int_equal(model_cube_sphere(n, &m), 0);
        assert_int_equal(m.facet_count, 6 * n * n);
        assert_int_equal(m.vertex_count, 6 * n * n + 2);
        seams = check_model(&m, e);
        /* Seams are exactly the cube's 12 edges, n mesh edges each. */
        assert_int_equal(seams, 12 * n);
        assert_int_equal(mc_topology_build(m.facet_sizes, m.corners, m.facet_count, m.vertex_count, &t), 0);
        hol = (int*)malloc(m.vertex_count * sizeof(int));
        mc_vertex_holonomy(&t, m.uvs, m.corners, hol);
        for (v = 0; v < m.vertex_count; ++v) {
            size_t c, valence = 0;
            for (c = 0; c < m.corner_count; ++c) valence += m.corners[c] == v;
            assert_int_equal(valence, hol[v] != 0 ? 3 : 4);
            /* the unit sphere */
            {
                const double* p = m.positions + 3 * v;
                const double r2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
                assert_true(r2 > 1 - 1e-12 && r2 < 1 + 1e-12);
            }
        }
        free(hol);
        mc_topology_free(&t);
        model_free(&m);
    }
}

static void torus_and_cylinder_have_shift_seams_only(void** state) {
    model_mesh m;
    expected torus = {0, 0, 0, CENTRE_TORUS}, cylinder = {0, (size_t)-1, 0, CENTRE_AXIS},
             grid = {1, (size_t)-1, 0, CENTRE_PLANE};
    (void)state;
    assert_int_equal(model_torus(7, 4, &m), 0);
    assert_int_equal(m.facet_count, 28);
    assert_int_equal(check_model(&m, torus), 7 + 4);
    model_free(&m);
    assert_int_equal(model_cylinder(6, 3, &m), 0);
    assert_int_equal(check_model(&m, cylinder), 3);
    model_free(&m);
    assert_int_equal(model_grid(4, 3, &m), 0);
    assert_int_equal(check_model(&m, grid), 0);
    model_free(&m);
    assert_int_not_equal(model_torus(2, 5, &m), 0);
    assert_null(m.positions);
}

static void catmull_clark_gives_quads_with_unit_squares(void** state) {
    model_mesh base, m, e;
    size_t k;
    expected closed = {2, 0, 8, CENTRE_ORIGIN};
    (void)state;
    assert_int_equal(model_tetrahedron(&base), 0);
    assert_int_equal(model_catmull_clark(&base, 0, &m), 0);
    assert_null(m.uvs);
    assert_int_equal(m.facet_count, 12);
    check_model(&m, closed);
    assert_int_equal(model_catmull_clark(&base, 1, &e), 0);
    assert_non_null(e.uvs);
    for (k = 0; k < e.facet_count; ++k) {
        const double sq[8] = {0, 0, 1, 0, 1, 1, 0, 1};
        assert_memory_equal(e.uvs + 8 * k, sq, sizeof sq);
    }
    assert_memory_equal(e.corners, m.corners, m.corner_count * sizeof(uint32_t));
    check_model(&e, closed);
    model_free(&m);
    model_free(&e);
    model_free(&base);
    assert_int_equal(model_octahedron(&base), 0);
    assert_int_equal(model_catmull_clark(&base, 1, &m), 0);
    assert_int_equal(m.facet_count, 24);
    check_model(&m, closed);
    model_free(&m);
    model_free(&base);
}

static void triangulation_and_rerandomisation_keep_the_gpp(void** state) {
    model_mesh m, t, r, r2, cc, base;
    size_t f, seams_before, seams_after;
    expected sphere = {2, 0, 8, CENTRE_ORIGIN};
    (void)state;
    assert_int_equal(model_cube_sphere(3, &m), 0);
    assert_int_equal(model_triangulate(&m, &t), 0);
    assert_int_equal(t.facet_count, 2 * m.facet_count);
    for (f = 0; f < t.facet_count; ++f) assert_int_equal(t.facet_sizes[f], 3);
    check_model(&t, sphere);
    seams_before = check_model(&m, sphere);
    assert_int_equal(model_rerandomize(&m, 7, 50, &r), 0);
    seams_after = check_model(&r, sphere);
    assert_true(seams_after > seams_before);
    /* Deterministic, and the seed matters. */
    assert_int_equal(model_rerandomize(&m, 7, 50, &r2), 0);
    assert_memory_equal(r.uvs, r2.uvs, r.corner_count * 2 * sizeof(double));
    model_free(&r2);
    assert_int_equal(model_rerandomize(&m, 8, 50, &r2), 0);
    assert_memory_not_equal(r.uvs, r2.uvs, r.corner_count * 2 * sizeof(double));
    model_free(&r2);
    /* Shifts stay in range, quarter turns of unit squares keep integer UVs. */
    for (f = 0; f < r.corner_count * 2; ++f) assert_true(r.uvs[f] >= -50 - 3 && r.uvs[f] <= 50 + 3 + 3);
    model_free(&r);
    /* A quad model without UVs is re-randomised from its unit squares. */
    assert_int_equal(model_octahedron(&base), 0);
    assert_int_equal(model_catmull_clark(&base, 0, &cc), 0);
    assert_int_equal(model_rerandomize(&cc, 3, 50, &r), 0);
    check_model(&r, sphere);
    model_free(&r);
    assert_int_equal(model_triangulate(&cc, &r), 0);
    check_model(&r, sphere);
    model_free(&r);
    /* Triangle models without UVs cannot be re-randomised. */
    assert_int_not_equal(model_rerandomize(&base, 3, 50, &r), 0);
    model_free(&cc);
    model_free(&base);
    model_free(&t);
    model_free(&m);
}

static void desc_views_the_arrays(void** state) {
    model_mesh m;
    iseam_mesh_desc d;
    (void)state;
    assert_int_equal(model_torus(5, 3, &m), 0);
    d = model_desc(&m);
    assert_int_equal(d.struct_size, sizeof(iseam_mesh_desc));
    assert_ptr_equal(d.positions, m.positions);
    assert_ptr_equal(d.corners, m.corners);
    assert_ptr_equal(d.uvs, m.uvs);
    assert_int_equal(d.facet_count, 15);
    assert_int_equal(d.vertex_count, 15);
    model_free(&m);
    assert_null(m.positions);
    model_free(NULL);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(cube_sphere_has_eight_valence_three_singularities),
        cmocka_unit_test(torus_and_cylinder_have_shift_seams_only),
        cmocka_unit_test(catmull_clark_gives_quads_with_unit_squares),
        cmocka_unit_test(triangulation_and_rerandomisation_keep_the_gpp),
        cmocka_unit_test(desc_views_the_arrays),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
