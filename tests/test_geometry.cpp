// Exact predicates (lib/build/geometry.hpp), DESIGN §3.
#include "build/geometry.hpp"
#include "stage_test.hpp"

using namespace iseam;

static P2 pt(double x, double y) { return {i64(x * kTexelOne), i64(y * kTexelOne)}; }

static void open_square_does_not_meet_triangle_touching_its_boundary(void** state) {
    (void)state;
    // Triangle with an edge on x = 1; a texel at x = 2 with half-width 1 only touches it.
    assert_false(square_meets_triangle(pt(2, 0), kTexelOne, false, pt(0, -1), pt(1, -1), pt(1, 1)));
    assert_true(square_meets_triangle(pt(2, 0), kTexelOne, true, pt(0, -1), pt(1, -1), pt(1, 1)));
    // One 2^-21 texel closer and it meets.
    P2 c = pt(2, 0);
    c.x -= 1;
    assert_true(square_meets_triangle(c, kTexelOne, false, pt(0, -1), pt(1, -1), pt(1, 1)));
}

static void square_meets_triangle_ignores_orientation(void** state) {
    (void)state;
    for (int i = -3; i <= 3; ++i)
        for (int j = -3; j <= 3; ++j) {
            P2 c = pt(i * 0.5, j * 0.5);
            bool ccw = square_meets_triangle(c, kTexelOne / 2, false, pt(0, 0), pt(1, 0), pt(0, 1));
            bool cw = square_meets_triangle(c, kTexelOne / 2, false, pt(0, 0), pt(0, 1), pt(1, 0));
            assert_int_equal(ccw, cw);
        }
}

static void square_meets_triangle_uses_the_diagonal_axis(void** state) {
    (void)state;
    // The box axes overlap, but the triangle's hypotenuse separates.
    assert_false(square_meets_triangle(pt(1.4, 1.4), kTexelOne / 4, false, pt(0, 0), pt(2, 0), pt(0, 2)));
    assert_true(square_meets_triangle(pt(1.2, 1.2), kTexelOne / 4, false, pt(0, 0), pt(2, 0), pt(0, 2)));
}

static void degenerate_triangle_is_its_longest_edge(void** state) {
    (void)state;
    // Collinear (0,0), (1,0), (3,0): the far end at x = 3 is part of it.
    assert_true(square_meets_triangle(pt(3.5, 0), kTexelOne, false, pt(0, 0), pt(1, 0), pt(3, 0)));
    assert_false(square_meets_triangle(pt(4, 0), kTexelOne, false, pt(0, 0), pt(1, 0), pt(3, 0)));
    assert_true(point_in_triangle(pt(2, 0), pt(0, 0), pt(1, 0), pt(3, 0)));
}

static void square_meets_segment_open_and_closed(void** state) {
    (void)state;
    assert_false(square_meets_segment(pt(1, 1), kTexelOne, false, pt(0, 0), pt(0, 2)));
    assert_true(square_meets_segment(pt(1, 1), kTexelOne, true, pt(0, 0), pt(0, 2)));
    // A segment passing near a corner of the square: the normal axis decides.
    assert_false(square_meets_segment(pt(0, 0), kTexelOne / 2, false, pt(1, 0), pt(0, 1)));
    assert_true(square_meets_segment(pt(0, 0), kTexelOne / 2, false, pt(0.9, 0), pt(0, 0.9)));
}

static void triangle_overlap_is_interior_only(void** state) {
    (void)state;
    P2 a[3] = {pt(0, 0), pt(1, 0), pt(0, 1)};
    P2 shared_edge[3] = {pt(1, 0), pt(1, 1), pt(0, 1)};
    P2 crossing[3] = {pt(0.5, 0.5), pt(0.1, 0.2), pt(2, 2)};
    P2 fold[3] = {pt(1, 0), pt(0, 1), pt(0.2, 0.2)};  // flipped onto a
    P2 sliver[3] = {pt(0.1, 0.1), pt(0.2, 0.2), pt(0.3, 0.3)};  // zero area inside a
    assert_false(triangle_interiors_overlap(a, shared_edge));
    assert_true(triangle_interiors_overlap(a, crossing));
    assert_true(triangle_interiors_overlap(a, fold));
    assert_true(triangle_interiors_overlap(a, sliver));
    assert_false(triangle_interiors_overlap(sliver, sliver));
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(open_square_does_not_meet_triangle_touching_its_boundary),
        cmocka_unit_test(square_meets_triangle_ignores_orientation),
        cmocka_unit_test(square_meets_triangle_uses_the_diagonal_axis),
        cmocka_unit_test(degenerate_triangle_is_its_longest_edge),
        cmocka_unit_test(square_meets_segment_open_and_closed),
        cmocka_unit_test(triangle_overlap_is_interior_only),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
