/* The shared sampler (DESIGN §2) through iseam_sample(): texel placement,
 * memory-row order, clamp to edge, formats, and the B-spline identities the
 * seam oracle relies on (partition of unity, linear reproduction, support). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "iseam/iseam.h"

static const iseam_filter kFilters[4] = {ISEAM_FILTER_NEAREST, ISEAM_FILTER_BILINEAR, ISEAM_FILTER_BIQUADRATIC,
                                         ISEAM_FILTER_BICUBIC};

static uint64_t rng_state = 12345;
static double rng_uniform(void) {
    uint64_t z = (rng_state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return (double)(z >> 11) * 0x1p-53;
}

/* A tightly packed 1-channel float image; texel (i, j), j from the bottom. */
typedef struct fimage {
    float* data;
    iseam_image view;
} fimage;

static fimage fimage_make(uint32_t w, uint32_t h) {
    fimage f;
    f.data = (float*)calloc((size_t)w * h, sizeof(float));
    assert_non_null(f.data);
    f.view.data = f.data;
    f.view.width = w;
    f.view.height = h;
    f.view.channels = 1;
    f.view.format = ISEAM_FORMAT_FLOAT32;
    f.view.row_pitch = 0;
    return f;
}
static float* at(fimage* f, int i, int j) { return f->data + (size_t)(f->view.height - 1 - j) * f->view.width + i; }
static float get(fimage* f, int i, int j) {
    if (i < 0) i = 0;
    if (j < 0) j = 0;
    if (i >= (int)f->view.width) i = (int)f->view.width - 1;
    if (j >= (int)f->view.height) j = (int)f->view.height - 1;
    return *at(f, i, j);
}
static void fill_random(fimage* f) {
    size_t k;
    for (k = 0; k < (size_t)f->view.width * f->view.height; ++k) f->data[k] = (float)rng_uniform();
}
static float sample1(const iseam_image* img, iseam_filter filter, double x, double y) {
    float out[4] = {-1, -1, -1, -1};
    assert_int_equal(iseam_sample(img, filter, x, y, out), ISEAM_STATUS_OK);
    return out[0];
}

static void bilinear_reproduces_texels_at_integer_points(void** state) {
    fimage f = fimage_make(5, 4);
    int i, j;
    (void)state;
    fill_random(&f);
    for (j = 0; j < 4; ++j)
        for (i = 0; i < 5; ++i) {
            assert_true(sample1(&f.view, ISEAM_FILTER_BILINEAR, i, j) == *at(&f, i, j));
            /* nearest and biquadratic texels sit at cell centres */
            assert_true(sample1(&f.view, ISEAM_FILTER_NEAREST, i + 0.5, j + 0.5) == *at(&f, i, j));
        }
    free(f.data);
}

static void bilinear_is_linear_between_texels(void** state) {
    fimage f = fimage_make(6, 5);
    int k;
    (void)state;
    fill_random(&f);
    for (k = 0; k < 200; ++k) {
        const double x = rng_uniform() * 5, y = rng_uniform() * 4;
        const int i = (int)floor(x), j = (int)floor(y);
        const double a = x - i, b = y - j;
        const double expect = (1 - b) * ((1 - a) * get(&f, i, j) + a * get(&f, i + 1, j)) +
                              b * ((1 - a) * get(&f, i, j + 1) + a * get(&f, i + 1, j + 1));
        assert_true(fabs(sample1(&f.view, ISEAM_FILTER_BILINEAR, x, y) - expect) < 1e-6);
    }
    free(f.data);
}

static void nearest_picks_the_cell_containing_the_point(void** state) {
    fimage f = fimage_make(4, 1);
    (void)state;
    fill_random(&f);
    assert_true(sample1(&f.view, ISEAM_FILTER_NEAREST, 1.999, 0.5) == *at(&f, 1, 0));
    assert_true(sample1(&f.view, ISEAM_FILTER_NEAREST, 2.0, 0.5) == *at(&f, 2, 0));
    assert_true(sample1(&f.view, ISEAM_FILTER_NEAREST, 2.001, 0.999) == *at(&f, 2, 0));
    free(f.data);
}

static void texel_j_counts_rows_from_the_bottom(void** state) {
    fimage f = fimage_make(3, 4);
    (void)state;
    f.data[0] = 1.0f; /* memory row 0 = top row = texel (0, 3) */
    assert_true(sample1(&f.view, ISEAM_FILTER_NEAREST, 0.5, 3.5) == 1.0f);
    assert_true(sample1(&f.view, ISEAM_FILTER_NEAREST, 0.5, 0.5) == 0.0f);
    assert_true(sample1(&f.view, ISEAM_FILTER_BILINEAR, 0, 3) == 1.0f);
    assert_true(sample1(&f.view, ISEAM_FILTER_BILINEAR, 0, 2.5) == 0.5f);
    free(f.data);
}

static void samples_clamp_to_the_edge(void** state) {
    fimage f = fimage_make(4, 3);
    int k;
    (void)state;
    fill_random(&f);
    for (k = 0; k < 4; ++k) {
        /* Far outside, every tap reads the corner texel. */
        assert_true(fabs(sample1(&f.view, kFilters[k], -30, -30) - *at(&f, 0, 0)) < 1e-6);
        assert_true(fabs(sample1(&f.view, kFilters[k], 1e9, 1e9) - *at(&f, 3, 2)) < 1e-6);
        assert_true(fabs(sample1(&f.view, kFilters[k], -1e300, 1e300) - *at(&f, 0, 2)) < 1e-6);
    }
    /* Bilinear just left of the image reads column 0 only. */
    assert_true(fabs(sample1(&f.view, ISEAM_FILTER_BILINEAR, -0.5, 1) - *at(&f, 0, 1)) < 1e-7);
    free(f.data);
}

static void bsplines_are_a_partition_of_unity(void** state) {
    fimage f = fimage_make(7, 6);
    int k, n;
    (void)state;
    for (k = 0; k < 42; ++k) f.data[k] = 0.375f;
    for (n = 0; n < 4; ++n)
        for (k = 0; k < 100; ++k) {
            const double x = rng_uniform() * 9 - 1, y = rng_uniform() * 8 - 1;
            assert_true(fabs(sample1(&f.view, kFilters[n], x, y) - 0.375) < 1e-7);
        }
    free(f.data);
}

/* Texel value = a + b*cx + c*cy at the texel's own position: every filter but
 * nearest reproduces the linear function away from the border. */
static void bsplines_reproduce_linear_ramps(void** state) {
    int n, k;
    (void)state;
    for (n = 1; n < 4; ++n) {
        fimage f = fimage_make(12, 10);
        const double off = (kFilters[n] == ISEAM_FILTER_BIQUADRATIC) ? 0.5 : 0.0;
        int i, j;
        for (j = 0; j < 10; ++j)
            for (i = 0; i < 12; ++i) *at(&f, i, j) = (float)(0.25 + 0.0625 * (i + off) - 0.03125 * (j + off));
        for (k = 0; k < 200; ++k) {
            const double x = 3 + rng_uniform() * 6, y = 3 + rng_uniform() * 4;
            assert_true(fabs(sample1(&f.view, kFilters[n], x, y) - (0.25 + 0.0625 * x - 0.03125 * y)) < 1e-6);
        }
        free(f.data);
    }
}

/* The B-splines do not interpolate: at a texel's own position they blend it
 * with its neighbours by the masks (1 4 1)/6 and (1 6 1)/8. */
static void bsplines_smooth_by_their_masks_at_texel_positions(void** state) {
    fimage f = fimage_make(5, 1);
    int i;
    (void)state;
    fill_random(&f);
    for (i = 1; i < 4; ++i) {
        const double l = *at(&f, i - 1, 0), c = *at(&f, i, 0), r = *at(&f, i + 1, 0);
        assert_true(fabs(sample1(&f.view, ISEAM_FILTER_BICUBIC, i, 0) - (l + 4 * c + r) / 6) < 1e-6);
        assert_true(fabs(sample1(&f.view, ISEAM_FILTER_BIQUADRATIC, i + 0.5, 0.5) - (l + 6 * c + r) / 8) < 1e-6);
    }
    free(f.data);
}

/* A single non-zero texel is seen exactly inside its open influence square of
 * half-width 1/2, 1, 3/2, 2. */
static void texel_influence_is_the_open_square_of_the_filter(void** state) {
    static const double h[4] = {0.5, 1.0, 1.5, 2.0};
    int n;
    (void)state;
    for (n = 0; n < 4; ++n) {
        fimage f = fimage_make(12, 12);
        const double c = (kFilters[n] == ISEAM_FILTER_BILINEAR || kFilters[n] == ISEAM_FILTER_BICUBIC) ? 6.0 : 6.5;
        *at(&f, 6, 6) = 1.0f;
        assert_true(sample1(&f.view, kFilters[n], c, c) > 0);
        assert_true(sample1(&f.view, kFilters[n], c - h[n] + 1e-3, c) > 0);
        assert_true(sample1(&f.view, kFilters[n], c + h[n] - 1e-3, c + h[n] - 1e-3) > 0);
        assert_true(sample1(&f.view, kFilters[n], c, c + h[n] - 1e-3) > 0);
        assert_true(sample1(&f.view, kFilters[n], c + h[n] + 1e-3, c) == 0);
        assert_true(sample1(&f.view, kFilters[n], c, c - h[n] - 1e-3) == 0);
        if (n != 0) {
            /* The continuous filters vanish on the square's boundary itself. */
            assert_true(sample1(&f.view, kFilters[n], c - h[n], c) == 0);
            assert_true(sample1(&f.view, kFilters[n], c, c + h[n]) == 0);
        }
        free(f.data);
    }
}

static void formats_are_read_normalised(void** state) {
    uint8_t u8[4] = {0, 51, 255, 128};
    uint16_t u16[4] = {0, 13107, 65535, 1};
    /* half: 0.5, -2, smallest subnormal 2^-24, 65504 (largest finite) */
    uint16_t h[4] = {0x3800, 0xc000, 0x0001, 0x7bff};
    float f32[4] = {0.25f, -1.5f, 1e-30f, 3e38f};
    float out[4];
    iseam_image img = {u8, 1, 1, 4, ISEAM_FORMAT_UINT8, 0};
    (void)state;
    assert_int_equal(iseam_sample(&img, ISEAM_FILTER_NEAREST, 0.5, 0.5, out), ISEAM_STATUS_OK);
    assert_true(out[0] == 0.0f && out[1] == 51.0f / 255.0f && out[2] == 1.0f && out[3] == 128.0f / 255.0f);
    img.data = u16;
    img.format = ISEAM_FORMAT_UINT16;
    assert_int_equal(iseam_sample(&img, ISEAM_FILTER_NEAREST, 0.5, 0.5, out), ISEAM_STATUS_OK);
    assert_true(out[0] == 0.0f && out[1] == 13107.0f / 65535.0f && out[2] == 1.0f && out[3] == 1.0f / 65535.0f);
    img.data = h;
    img.format = ISEAM_FORMAT_HALF;
    assert_int_equal(iseam_sample(&img, ISEAM_FILTER_NEAREST, 0.5, 0.5, out), ISEAM_STATUS_OK);
    assert_true(out[0] == 0.5f && out[1] == -2.0f && out[2] == 0x1p-24f && out[3] == 65504.0f);
    img.data = f32;
    img.format = ISEAM_FORMAT_FLOAT32;
    assert_int_equal(iseam_sample(&img, ISEAM_FILTER_BILINEAR, 0, 0, out), ISEAM_STATUS_OK);
    assert_memory_equal(out, f32, sizeof f32);
}

static void channels_and_row_pitch_are_respected(void** state) {
    /* 3 x 2 RGB uint8 with 7 bytes of padding per row. */
    uint8_t px[2][16];
    float out[4] = {-1, -1, -1, -1};
    iseam_image img = {px, 3, 2, 3, ISEAM_FORMAT_UINT8, 16};
    int r, i, c;
    (void)state;
    memset(px, 0xee, sizeof px);
    for (r = 0; r < 2; ++r)
        for (i = 0; i < 3; ++i)
            for (c = 0; c < 3; ++c) px[r][3 * i + c] = (uint8_t)(10 * r + 3 * i + c);
    /* texel (2, 0) is in memory row 1 */
    assert_int_equal(iseam_sample(&img, ISEAM_FILTER_NEAREST, 2.5, 0.5, out), ISEAM_STATUS_OK);
    assert_true(out[0] == 16.0f / 255.0f && out[1] == 17.0f / 255.0f && out[2] == 18.0f / 255.0f);
    assert_true(out[3] == -1.0f); /* only image->channels values are written */
    /* bilinear between the rows: the padding is never read */
    assert_int_equal(iseam_sample(&img, ISEAM_FILTER_BILINEAR, 2, 0.5, out), ISEAM_STATUS_OK);
    assert_true(fabs(out[0] - (6.0 + 16.0) / 2 / 255.0) < 1e-7);
}

static void sample_rejects_bad_arguments(void** state) {
    float px = 0, out[4];
    iseam_image img = {&px, 1, 1, 1, ISEAM_FORMAT_FLOAT32, 0};
    (void)state;
    assert_int_equal(iseam_sample(&img, ISEAM_FILTER_BILINEAR, 0, 0, NULL), ISEAM_STATUS_INVALID_ARGUMENT);
    assert_int_equal(iseam_sample(NULL, ISEAM_FILTER_BILINEAR, 0, 0, out), ISEAM_STATUS_INVALID_ARGUMENT);
    assert_int_equal(iseam_sample(&img, (iseam_filter)7, 0, 0, out), ISEAM_STATUS_INVALID_ARGUMENT);
    img.channels = 5;
    assert_int_equal(iseam_sample(&img, ISEAM_FILTER_BILINEAR, 0, 0, out), ISEAM_STATUS_INVALID_ARGUMENT);
    img.channels = 1;
    img.row_pitch = 2; /* smaller than one float */
    assert_int_equal(iseam_sample(&img, ISEAM_FILTER_BILINEAR, 0, 0, out), ISEAM_STATUS_INVALID_ARGUMENT);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(bilinear_reproduces_texels_at_integer_points),
        cmocka_unit_test(bilinear_is_linear_between_texels),
        cmocka_unit_test(nearest_picks_the_cell_containing_the_point),
        cmocka_unit_test(texel_j_counts_rows_from_the_bottom),
        cmocka_unit_test(samples_clamp_to_the_edge),
        cmocka_unit_test(bsplines_are_a_partition_of_unity),
        cmocka_unit_test(bsplines_reproduce_linear_ramps),
        cmocka_unit_test(bsplines_smooth_by_their_masks_at_texel_positions),
        cmocka_unit_test(texel_influence_is_the_open_square_of_the_filter),
        cmocka_unit_test(formats_are_read_normalised),
        cmocka_unit_test(channels_and_row_pitch_are_respected),
        cmocka_unit_test(sample_rejects_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
