/* The C++ reference stitcher through the public API (DESIGN §5-§6), on maps
 * crafted with iseam_stitch_map_create(): bit copies for every format, the
 * documented rounding and clamping of weighted rows, the sRGB option, wave
 * order, row pitch, size checks, and the validation of crafted and
 * serialized maps. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "iseam/iseam.h"

/* ------------------------------------------------------------ helpers */

static uint64_t rng_state = 0x9e3779b97f4a7c15ull;
static uint64_t rng(void) {
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return rng_state;
}

static const iseam_format kFormats[4] = {ISEAM_FORMAT_UINT8, ISEAM_FORMAT_UINT16, ISEAM_FORMAT_HALF,
                                         ISEAM_FORMAT_FLOAT32};

typedef struct test_image {
    iseam_image image;
    uint8_t* bytes;
    size_t size;
    size_t pixel;
} test_image;

static test_image image_new(uint32_t w, uint32_t h, uint32_t channels, iseam_format format, size_t padding) {
    test_image t;
    t.pixel = channels * iseam_format_size(format);
    t.image.width = w;
    t.image.height = h;
    t.image.channels = channels;
    t.image.format = format;
    t.image.row_pitch = w * t.pixel + padding;
    t.size = t.image.row_pitch * h;
    t.bytes = malloc(t.size);
    assert_non_null(t.bytes);
    for (size_t i = 0; i < t.size; ++i) t.bytes[i] = (uint8_t)rng();
    t.image.data = t.bytes;
    return t;
}

static uint8_t* pixel_at(const test_image* t, uint32_t index) {
    return t->bytes + (index / t->image.width) * t->image.row_pitch + (index % t->image.width) * t->pixel;
}

/* A one-level map from one or more waves (views borrowed). */
static iseam_stitch_map* make_map(uint32_t w, uint32_t h, uint32_t wave_count, const iseam_wave_view* waves) {
    iseam_stitch_map* map = NULL;
    const iseam_status s = iseam_stitch_map_create(ISEAM_FILTER_BILINEAR, w, h, 1, &wave_count, waves, &map);
    if (s != ISEAM_STATUS_OK) print_error("iseam_stitch_map_create: %s\n", iseam_last_error());
    assert_int_equal(s, ISEAM_STATUS_OK);
    return map;
}

/* A one-row wave: dst <- sum of terms. Storage lives in the struct. */
typedef struct row_wave {
    uint32_t dst[16], offsets[17], src[64];
    float weights[64];
    iseam_wave_view view;
} row_wave;

static void row_wave_begin(row_wave* w) {
    memset(w, 0, sizeof *w);
}
static void row_wave_add(row_wave* w, uint32_t dst, uint32_t n, const uint32_t* src, const float* weights) {
    const uint32_t r = w->view.rows, k0 = w->offsets[r];
    w->dst[r] = dst;
    for (uint32_t k = 0; k < n; ++k) {
        w->src[k0 + k] = src[k];
        w->weights[k0 + k] = weights[k];
    }
    w->offsets[r + 1] = k0 + n;
    w->view.rows = r + 1;
    w->view.terms = k0 + n;
    w->view.dst = w->dst;
    w->view.offsets = w->offsets;
    w->view.src = w->src;
    w->view.weights = w->weights;
}

static uint16_t f2h_bits(float f) { /* only for exactly representable test values */
    uint32_t x;
    memcpy(&x, &f, 4);
    const uint32_t sign = (x >> 16) & 0x8000u, e = (x >> 23) & 0xffu, m = x & 0x7fffffu;
    if (f == 0.0f) return (uint16_t)sign;
    return (uint16_t)(sign | ((e - 112u) << 10) | (m >> 13));
}

static void stitch(iseam_stitch_map* map, const test_image* t, int srgb) {
    iseam_stitch_options o;
    iseam_stitch_options_init(&o);
    o.srgb = srgb;
    const iseam_status s = iseam_stitch_map_apply(map, 0, &t->image, &o);
    if (s != ISEAM_STATUS_OK) print_error("iseam_stitch_map_apply: %s\n", iseam_last_error());
    assert_int_equal(s, ISEAM_STATUS_OK);
}

/* ------------------------------------------------------------- copies */

/* Copy rows reading texels 0..R-1 and writing R..2R-1 (scattered), for every
 * format and channel count; floats include NaN payloads, -0 and subnormals. */
static void copies_move_bits_every_format_and_channel_count(void** state) {
    (void)state;
    enum { W = 9, H = 7, R = 20 };
    uint32_t dst[R], src[R], offsets[R + 1];
    float weights[R];
    for (uint32_t r = 0; r < R; ++r) {
        src[r] = (r * 7) % R;
        dst[r] = R + (r * 11) % (W * H - R);
        offsets[r] = r;
        weights[r] = 1.0f;
    }
    offsets[R] = R;
    const iseam_wave_view wave = {R, R, dst, offsets, src, weights};
    iseam_stitch_map* map = make_map(W, H, 1, &wave);
    const uint32_t specials[6] = {0x7fa12345u, 0xffc00001u, 0x80000000u, 0x00000001u, 0x7f800000u, 0x7fffffffu};
    for (int f = 0; f < 4; ++f)
        for (uint32_t c = 1; c <= 4; ++c)
            for (int srgb = 0; srgb <= 1; ++srgb) {
                test_image t = image_new(W, H, c, kFormats[f], 0);
                if (kFormats[f] == ISEAM_FORMAT_FLOAT32)
                    for (uint32_t r = 0; r < 6; ++r) memcpy(pixel_at(&t, src[r]), &specials[r], 4);
                uint8_t* before = malloc(t.size);
                memcpy(before, t.bytes, t.size);
                stitch(map, &t, srgb);
                for (uint32_t r = 0; r < R; ++r) {
                    const size_t s_off = (size_t)(pixel_at(&t, src[r]) - t.bytes);
                    assert_memory_equal(pixel_at(&t, dst[r]), before + s_off, t.pixel);
                    memcpy(before + (pixel_at(&t, dst[r]) - t.bytes), before + s_off, t.pixel);
                }
                /* everything else untouched */
                assert_memory_equal(t.bytes, before, t.size);
                free(before);
                free(t.bytes);
            }
    iseam_stitch_map_destroy(map);
}

/* ------------------------------------------------------- weighted rows */

static void weighted_uint8_rounds_and_clamps(void** state) {
    (void)state;
    test_image t = image_new(4, 4, 1, ISEAM_FORMAT_UINT8, 0);
    t.bytes[0] = 100;
    t.bytes[1] = 200;
    t.bytes[2] = 255;
    row_wave w;
    row_wave_begin(&w);
    const uint32_t s01[2] = {0, 1}, s22[2] = {2, 2}, s0[1] = {0}, s1[1] = {1};
    const float quarter[2] = {0.25f, 0.75f}, huge[2] = {3e38f, 3e38f}, neg_huge[2] = {-3e38f, -3e38f};
    const float twice[1] = {2.0f}, minus[1] = {-1.0f}, tenth[1] = {0.1f};
    row_wave_add(&w, 8, 2, s01, quarter);   /* 25 + 150 = 175 */
    row_wave_add(&w, 9, 1, s1, twice);      /* 400 -> 255 */
    row_wave_add(&w, 10, 1, s1, minus);     /* -200 -> 0 */
    row_wave_add(&w, 11, 2, s22, huge);     /* +inf -> 255 */
    row_wave_add(&w, 12, 2, s22, neg_huge); /* -inf -> 0 */
    row_wave_add(&w, 13, 1, s0, tenth);     /* 10 */
    iseam_stitch_map* map = make_map(4, 4, 1, &w.view);
    stitch(map, &t, 0);
    assert_int_equal(t.bytes[8], 175);
    assert_int_equal(t.bytes[9], 255);
    assert_int_equal(t.bytes[10], 0);
    assert_int_equal(t.bytes[11], 255);
    assert_int_equal(t.bytes[12], 0);
    assert_int_equal(t.bytes[13], 10);
    assert_int_equal(t.bytes[0], 100);
    iseam_stitch_map_destroy(map);
    free(t.bytes);
}

static void weighted_uint16_rounds_and_clamps(void** state) {
    (void)state;
    test_image t = image_new(4, 2, 1, ISEAM_FORMAT_UINT16, 0);
    uint16_t* p = (uint16_t*)t.bytes;
    p[0] = 40000;
    p[1] = 1000;
    row_wave w;
    row_wave_begin(&w);
    const uint32_t s0[1] = {0}, s01[2] = {0, 1};
    const float twice[1] = {2.0f}, minus[1] = {-0.5f}, half_half[2] = {0.5f, 0.5f};
    row_wave_add(&w, 4, 1, s0, twice);
    row_wave_add(&w, 5, 1, s0, minus);
    row_wave_add(&w, 6, 2, s01, half_half); /* 20500 */
    iseam_stitch_map* map = make_map(4, 2, 1, &w.view);
    stitch(map, &t, 1); /* sRGB has no effect on uint16 */
    assert_int_equal(p[4], 65535);
    assert_int_equal(p[5], 0);
    assert_int_equal(p[6], 20500);
    iseam_stitch_map_destroy(map);
    free(t.bytes);
}

static void weighted_half_rounds_to_nearest_even(void** state) {
    (void)state;
    test_image t = image_new(4, 2, 1, ISEAM_FORMAT_HALF, 0);
    uint16_t* p = (uint16_t*)t.bytes;
    p[0] = f2h_bits(1.0f);
    p[1] = f2h_bits(3.0f);
    p[2] = f2h_bits(60000.0f);
    p[3] = 0x3c01; /* 1 + 2^-10 */
    row_wave w;
    row_wave_begin(&w);
    const uint32_t s01[2] = {0, 1}, s2[1] = {2}, s3[1] = {3}, s0[1] = {0};
    const float half_half[2] = {0.5f, 0.5f}, twice[1] = {2.0f}, halfw[1] = {0.5f};
    const float below[1] = {1.0f + 1.0f / 4096.0f};       /* 1 + 2^-12: below half an ulp at 1 */
    const float tie_even[1] = {1.0f + 1.0f / 2048.0f};    /* 1 + 2^-11: tie, to even 1.0 */
    const float tie_odd[1] = {1.0f + 3.0f / 2048.0f};     /* tie between 1+2^-10 and 1+2^-9 */
    row_wave_add(&w, 4, 2, s01, half_half); /* 2.0 */
    row_wave_add(&w, 5, 1, s2, twice);      /* 120000 -> +inf */
    row_wave_add(&w, 6, 1, s3, halfw);      /* 0.5 + 2^-11: exact */
    row_wave_add(&w, 7, 1, s0, below);
    iseam_stitch_map* map = make_map(4, 2, 1, &w.view);
    stitch(map, &t, 0);
    assert_int_equal(p[4], 0x4000);
    assert_int_equal(p[5], 0x7c00);
    assert_int_equal(p[6], 0x3801);
    assert_int_equal(p[7], 0x3c00);
    iseam_stitch_map_destroy(map);
    row_wave_begin(&w);
    row_wave_add(&w, 4, 1, s0, tie_even);
    row_wave_add(&w, 5, 1, s0, tie_odd);
    map = make_map(4, 2, 1, &w.view);
    stitch(map, &t, 0);
    assert_int_equal(p[4], 0x3c00);
    assert_int_equal(p[5], 0x3c02);
    iseam_stitch_map_destroy(map);
    free(t.bytes);
}

static void weighted_float_sums_in_term_order(void** state) {
    (void)state;
    test_image t = image_new(4, 1, 2, ISEAM_FORMAT_FLOAT32, 0);
    float* p = (float*)t.bytes;
    p[0] = 1.0f, p[1] = 1e30f;  /* texel 0 */
    p[2] = 2.0f, p[3] = -1e30f; /* texel 1 */
    p[4] = 4.0f, p[5] = 1.0f;   /* texel 2 */
    row_wave w;
    row_wave_begin(&w);
    const uint32_t s012[3] = {0, 1, 2};
    const float wts[3] = {0.5f, 0.25f, 1.0f};
    row_wave_add(&w, 3, 3, s012, wts);
    iseam_stitch_map* map = make_map(4, 1, 1, &w.view);
    stitch(map, &t, 0);
    assert_true(p[6] == 5.0f); /* 0.5 + 0.5 + 4 */
    /* channel 1: (0.5e30 + -0.25e30) + 1 = 0.25e30 in float; summing the last
     * term first would give the same, so check the exact float value */
    assert_true(p[7] == (0.5f * 1e30f + 0.25f * -1e30f) + 1.0f);
    iseam_stitch_map_destroy(map);
    free(t.bytes);
}

/* A NaN result is the canonical quiet NaN, whatever the input payloads
 * (DESIGN §6: bit-identical on every device). */
static void weighted_nan_results_are_canonical(void** state) {
    (void)state;
    test_image t = image_new(4, 2, 1, ISEAM_FORMAT_FLOAT32, 0);
    uint32_t* p = (uint32_t*)t.bytes;
    const float inf = INFINITY;
    p[0] = 0xffa12345u; /* negative signalling-ish NaN with a payload */
    p[1] = 0x3f800000u; /* 1.0 */
    memcpy(&p[2], &inf, 4);
    row_wave w;
    row_wave_begin(&w);
    const uint32_t s01[2] = {0, 1}, s22[2] = {2, 2};
    const float hh[2] = {0.5f, 0.5f}, pm[2] = {1.0f, -1.0f};
    row_wave_add(&w, 4, 2, s01, hh); /* NaN + 0.5 */
    row_wave_add(&w, 5, 2, s22, pm); /* inf - inf */
    iseam_stitch_map* map = make_map(4, 2, 1, &w.view);
    stitch(map, &t, 0);
    assert_int_equal(p[4], 0x7fc00000u);
    assert_int_equal(p[5], 0x7fc00000u);
    free(t.bytes);
    test_image h = image_new(4, 2, 1, ISEAM_FORMAT_HALF, 0);
    uint16_t* q = (uint16_t*)h.bytes;
    q[0] = 0xfd01; /* NaN, payload 0x101 */
    q[1] = 0x3c00;
    q[2] = 0x7c00;
    stitch(map, &h, 0);
    assert_int_equal(q[4], 0x7e00);
    assert_int_equal(q[5], 0x7e00);
    free(h.bytes);
    iseam_stitch_map_destroy(map);
}

/* Convex random rows on uint8 / uint16 stay within one step of the exact
 * value computed in double. */
static void weighted_rows_close_to_exact(void** state) {
    (void)state;
    enum { W = 16, H = 16, R = 40 };
    for (int f = 0; f < 2; ++f) {
        const double maxv = f == 0 ? 255.0 : 65535.0;
        row_wave w;
        row_wave_begin(&w);
        for (uint32_t r = 0; r < 16; ++r) {
            uint32_t src[4];
            float wt[4];
            float sum = 0;
            for (int k = 0; k < 4; ++k) {
                src[k] = (uint32_t)(rng() % 128);
                wt[k] = (float)(rng() % 1000 + 1);
                sum += wt[k];
            }
            for (int k = 0; k < 4; ++k) wt[k] /= sum;
            row_wave_add(&w, 128 + r, 4, src, wt);
        }
        test_image t = image_new(W, H, 3, kFormats[f], 0);
        uint8_t* before = malloc(t.size);
        memcpy(before, t.bytes, t.size);
        iseam_stitch_map* map = make_map(W, H, 1, &w.view);
        stitch(map, &t, 0);
        for (uint32_t r = 0; r < 16; ++r)
            for (uint32_t c = 0; c < 3; ++c) {
                double exact = 0;
                for (uint32_t k = w.offsets[r]; k < w.offsets[r + 1]; ++k) {
                    const uint8_t* in = before + (pixel_at(&t, w.src[k]) - t.bytes);
                    double v;
                    if (f == 0) v = in[c];
                    else {
                        uint16_t u;
                        memcpy(&u, in + 2 * c, 2);
                        v = u;
                    }
                    exact += (double)w.weights[k] * v;
                }
                const uint8_t* out = pixel_at(&t, w.dst[r]);
                double got;
                if (f == 0) got = out[c];
                else {
                    uint16_t u;
                    memcpy(&u, out + 2 * c, 2);
                    got = u;
                }
                assert_true(fabs(got - exact) <= 0.5 + 1e-4 * maxv / 255.0);
            }
        iseam_stitch_map_destroy(map);
        free(before);
        free(t.bytes);
    }
}

/* sRGB: averaging codes 100 and 200 in linear light gives 160 (150 in
 * gamma space); black and white give 188; alpha (channel 3 of RGBA) stays
 * linear. */
static void srgb_averages_in_linear_light(void** state) {
    (void)state;
    test_image t = image_new(4, 2, 4, ISEAM_FORMAT_UINT8, 0);
    const uint8_t a[4] = {100, 0, 255, 0}, b[4] = {200, 255, 255, 254};
    memcpy(pixel_at(&t, 0), a, 4);
    memcpy(pixel_at(&t, 1), b, 4);
    row_wave w;
    row_wave_begin(&w);
    const uint32_t s01[2] = {0, 1};
    const float hh[2] = {0.5f, 0.5f};
    row_wave_add(&w, 4, 2, s01, hh);
    iseam_stitch_map* map = make_map(4, 2, 1, &w.view);
    stitch(map, &t, 1);
    const uint8_t* out = pixel_at(&t, 4);
    assert_int_equal(out[0], 160);
    assert_int_equal(out[1], 188);
    assert_int_equal(out[2], 255);
    assert_int_equal(out[3], 127);
    /* without sRGB: plain averages */
    memcpy(pixel_at(&t, 0), a, 4);
    memcpy(pixel_at(&t, 1), b, 4);
    stitch(map, &t, 0);
    assert_int_equal(out[0], 150);
    assert_int_equal(out[1], 128); /* 127.5 rounds to even */
    assert_int_equal(out[3], 127);
    iseam_stitch_map_destroy(map);
    free(t.bytes);
}

/* Half + half of the same code decodes and re-encodes to that code, for all
 * 256 codes: the decode table and the encode thresholds agree. */
static void srgb_round_trips_every_code(void** state) {
    (void)state;
    test_image t = image_new(16, 32, 1, ISEAM_FORMAT_UINT8, 0);
    for (uint32_t v = 0; v < 256; ++v) t.bytes[v] = (uint8_t)v;
    uint32_t dst[256], offsets[257], src[512];
    float weights[512];
    for (uint32_t v = 0; v < 256; ++v) {
        dst[v] = 256 + v;
        offsets[v] = 2 * v;
        src[2 * v] = src[2 * v + 1] = v;
        weights[2 * v] = weights[2 * v + 1] = 0.5f;
    }
    offsets[256] = 512;
    const iseam_wave_view wave = {256, 512, dst, offsets, src, weights};
    iseam_stitch_map* map = make_map(16, 32, 1, &wave);
    stitch(map, &t, 1);
    for (uint32_t v = 0; v < 256; ++v) assert_int_equal(t.bytes[256 + v], v);
    iseam_stitch_map_destroy(map);
    free(t.bytes);
}

/* ------------------------------------------------------ waves, pitch, size */

static void second_wave_reads_what_first_wrote(void** state) {
    (void)state;
    row_wave w0, w1;
    row_wave_begin(&w0);
    row_wave_begin(&w1);
    const uint32_t s0[1] = {0}, s5[1] = {5}, s01[2] = {0, 5};
    const float one[1] = {1.0f}, hh[2] = {0.5f, 0.5f};
    row_wave_add(&w0, 5, 1, s0, one);  /* texel 5 <- texel 0 */
    row_wave_add(&w1, 9, 1, s5, one);  /* texel 9 <- texel 5 (new value) */
    row_wave_add(&w1, 10, 2, s01, hh); /* texel 10 <- mean(0, 5) = texel 0 */
    const iseam_wave_view waves[2] = {w0.view, w1.view};
    iseam_stitch_map* map = make_map(4, 4, 2, waves);
    test_image t = image_new(4, 4, 1, ISEAM_FORMAT_UINT8, 0);
    t.bytes[0] = 77;
    t.bytes[5] = 3;
    stitch(map, &t, 0);
    assert_int_equal(t.bytes[5], 77);
    assert_int_equal(t.bytes[9], 77);
    assert_int_equal(t.bytes[10], 77);
    iseam_stitch_map_destroy(map);
    free(t.bytes);
}

static void row_pitch_padding_untouched(void** state) {
    (void)state;
    enum { W = 5, H = 6 };
    row_wave w;
    row_wave_begin(&w);
    const uint32_t s[2] = {0, 29}, s1[1] = {7};
    const float hh[2] = {0.5f, 0.5f}, one[1] = {1.0f};
    row_wave_add(&w, 4, 2, s, hh);   /* last column of row 0 */
    row_wave_add(&w, 25, 1, s1, one); /* first column of the last row */
    iseam_stitch_map* map = make_map(W, H, 1, &w.view);
    for (int f = 0; f < 4; ++f) {
        test_image packed = image_new(W, H, 3, kFormats[f], 0);
        test_image padded = image_new(W, H, 3, kFormats[f], 13);
        if (kFormats[f] >= ISEAM_FORMAT_HALF) { /* finite values for the weighted row */
            for (uint32_t i = 0; i < W * H * 3; ++i) {
                if (kFormats[f] == ISEAM_FORMAT_HALF) ((uint16_t*)packed.bytes)[i] = (uint16_t)(rng() % 0x7000);
                else ((float*)packed.bytes)[i] = (float)(rng() % 1000) / 7.0f;
            }
        }
        for (uint32_t i = 0; i < W * H; ++i) memcpy(pixel_at(&padded, i), pixel_at(&packed, i), packed.pixel);
        uint8_t* before = malloc(padded.size);
        memcpy(before, padded.bytes, padded.size);
        stitch(map, &packed, 0);
        stitch(map, &padded, 0);
        for (uint32_t row = 0; row < H; ++row) {
            const size_t pad0 = row * padded.image.row_pitch + W * padded.pixel;
            assert_memory_equal(padded.bytes + pad0, before + pad0, 13);
        }
        for (uint32_t i = 0; i < W * H; ++i) assert_memory_equal(pixel_at(&padded, i), pixel_at(&packed, i), packed.pixel);
        free(before);
        free(packed.bytes);
        free(padded.bytes);
    }
    iseam_stitch_map_destroy(map);
}

static void size_mismatch_refused_image_untouched(void** state) {
    (void)state;
    row_wave w;
    row_wave_begin(&w);
    const uint32_t s[1] = {0};
    const float one[1] = {1.0f};
    row_wave_add(&w, 3, 1, s, one);
    iseam_stitch_map* map = make_map(4, 4, 1, &w.view);
    test_image t = image_new(4, 5, 1, ISEAM_FORMAT_UINT8, 0);
    uint8_t* before = malloc(t.size);
    memcpy(before, t.bytes, t.size);
    assert_int_equal(iseam_stitch_map_apply(map, 0, &t.image, NULL), ISEAM_STATUS_SIZE_MISMATCH);
    assert_true(strstr(iseam_last_error(), "4x5") != NULL);
    assert_memory_equal(t.bytes, before, t.size);
    t.image.width = 5, t.image.height = 4, t.image.row_pitch = 5;
    assert_int_equal(iseam_stitch_map_apply(map, 0, &t.image, NULL), ISEAM_STATUS_SIZE_MISMATCH);
    assert_memory_equal(t.bytes, before, t.size);
    free(before);
    free(t.bytes);
    iseam_stitch_map_destroy(map);
}

/* Level 1 of a two-level map applies to an image of half the size. */
static void level_one_uses_its_own_size(void** state) {
    (void)state;
    row_wave w0, w1;
    row_wave_begin(&w0);
    row_wave_begin(&w1);
    const uint32_t s0[1] = {0}, s1[1] = {1};
    const float one[1] = {1.0f};
    row_wave_add(&w0, 63, 1, s0, one); /* only valid at 8x8 */
    row_wave_add(&w1, 15, 1, s1, one); /* level 1 is 4x4 */
    const iseam_wave_view waves[2] = {w0.view, w1.view};
    const uint32_t per_level[2] = {1, 1};
    iseam_stitch_map* map = NULL;
    assert_int_equal(iseam_stitch_map_create(ISEAM_FILTER_BICUBIC, 8, 8, 2, per_level, waves, &map), ISEAM_STATUS_OK);
    test_image t = image_new(4, 4, 1, ISEAM_FORMAT_UINT8, 0);
    assert_int_equal(iseam_stitch_map_apply(map, 0, &t.image, NULL), ISEAM_STATUS_SIZE_MISMATCH);
    assert_int_equal(iseam_stitch_map_apply(map, 1, &t.image, NULL), ISEAM_STATUS_OK);
    assert_int_equal(t.bytes[15], t.bytes[1]);
    free(t.bytes);
    iseam_stitch_map_destroy(map);
}

/* ------------------------------------------------------------ validation */

static iseam_status create_one_level(uint32_t w, uint32_t h, uint32_t n, const iseam_wave_view* waves) {
    iseam_stitch_map* map = (iseam_stitch_map*)0x1; /* must stay untouched on failure */
    const iseam_status s = iseam_stitch_map_create(ISEAM_FILTER_BILINEAR, w, h, 1, &n, waves, &map);
    if (s == ISEAM_STATUS_OK) iseam_stitch_map_destroy(map);
    else assert_ptr_equal(map, (iseam_stitch_map*)0x1);
    return s;
}

static void create_rejects_out_of_range_index(void** state) {
    (void)state;
    row_wave w;
    const uint32_t ok[1] = {0}, bad[1] = {16};
    const float one[1] = {1.0f};
    row_wave_begin(&w);
    row_wave_add(&w, 3, 1, bad, one);
    assert_int_equal(create_one_level(4, 4, 1, &w.view), ISEAM_STATUS_INVALID_STITCH_MAP);
    assert_true(strstr(iseam_last_error(), "16") != NULL);
    row_wave_begin(&w);
    row_wave_add(&w, 16, 1, ok, one);
    assert_int_equal(create_one_level(4, 4, 1, &w.view), ISEAM_STATUS_INVALID_STITCH_MAP);
    row_wave_begin(&w);
    row_wave_add(&w, 0xffffffffu, 1, ok, one);
    assert_int_equal(create_one_level(4, 4, 1, &w.view), ISEAM_STATUS_INVALID_STITCH_MAP);
    row_wave_begin(&w);
    row_wave_add(&w, 15, 1, ok, one);
    assert_int_equal(create_one_level(4, 4, 1, &w.view), ISEAM_STATUS_OK);
}

static void create_rejects_wave_order_violation(void** state) {
    (void)state;
    const float one[1] = {1.0f};
    const uint32_t s2[1] = {2}, s5[1] = {5}, s0[1] = {0};
    row_wave w0, w1;
    /* wave 0 reads texel 5, which wave 1 writes */
    row_wave_begin(&w0);
    row_wave_begin(&w1);
    row_wave_add(&w0, 2, 1, s5, one);
    row_wave_add(&w1, 5, 1, s0, one);
    iseam_wave_view waves[2] = {w0.view, w1.view};
    assert_int_equal(create_one_level(4, 4, 2, waves), ISEAM_STATUS_INVALID_STITCH_MAP);
    /* a row reading a texel its own wave writes */
    row_wave_begin(&w0);
    row_wave_add(&w0, 2, 1, s0, one);
    row_wave_add(&w0, 3, 1, s2, one);
    assert_int_equal(create_one_level(4, 4, 1, &w0.view), ISEAM_STATUS_INVALID_STITCH_MAP);
    /* a texel written twice */
    row_wave_begin(&w0);
    row_wave_begin(&w1);
    row_wave_add(&w0, 2, 1, s0, one);
    row_wave_add(&w1, 2, 1, s5, one);
    waves[0] = w0.view, waves[1] = w1.view;
    assert_int_equal(create_one_level(4, 4, 2, waves), ISEAM_STATUS_INVALID_STITCH_MAP);
    assert_non_null(strstr(iseam_last_error(), "writes texel 2 twice (waves 0 and 1)"));
    /* the same on a level of few rows over many texels (the sorted check, not
       the dense table), and twice within one wave on both */
    assert_int_equal(create_one_level(256, 256, 2, waves), ISEAM_STATUS_INVALID_STITCH_MAP);
    assert_non_null(strstr(iseam_last_error(), "writes texel 2 twice (waves 0 and 1)"));
    row_wave_add(&w0, 2, 1, s5, one);
    assert_int_equal(create_one_level(4, 4, 1, &w0.view), ISEAM_STATUS_INVALID_STITCH_MAP);
    assert_non_null(strstr(iseam_last_error(), "writes texel 2 twice (waves 0 and 0)"));
    assert_int_equal(create_one_level(256, 256, 1, &w0.view), ISEAM_STATUS_INVALID_STITCH_MAP);
    assert_non_null(strstr(iseam_last_error(), "writes texel 2 twice (waves 0 and 0)"));
    /* the same two rows in the right order are fine */
    row_wave_begin(&w0);
    row_wave_begin(&w1);
    row_wave_add(&w0, 5, 1, s0, one);
    row_wave_add(&w1, 2, 1, s5, one);
    waves[0] = w0.view, waves[1] = w1.view;
    assert_int_equal(create_one_level(4, 4, 2, waves), ISEAM_STATUS_OK);
}

static void create_rejects_non_finite_weight(void** state) {
    (void)state;
    row_wave w;
    const uint32_t s[2] = {0, 1};
    const float wts[2] = {0.5f, NAN};
    row_wave_begin(&w);
    row_wave_add(&w, 3, 2, s, wts);
    assert_int_equal(create_one_level(4, 4, 1, &w.view), ISEAM_STATUS_INVALID_STITCH_MAP);
}

static void* serialized_small_map(size_t* size) {
    row_wave w0, w1;
    row_wave_begin(&w0);
    row_wave_begin(&w1);
    const uint32_t s0[1] = {0}, s12[2] = {1, 2}, s5[1] = {5};
    const float one[1] = {1.0f}, hh[2] = {0.5f, 0.5f};
    row_wave_add(&w0, 5, 1, s0, one);
    row_wave_add(&w0, 6, 2, s12, hh);
    row_wave_add(&w1, 9, 1, s5, one);
    const iseam_wave_view waves[2] = {w0.view, w1.view};
    iseam_stitch_map* map = make_map(4, 4, 2, waves);
    void* data = NULL;
    assert_int_equal(iseam_stitch_map_save_memory(map, &data, size), ISEAM_STATUS_OK);
    iseam_stitch_map_destroy(map);
    return data;
}

static void load_memory_round_trips(void** state) {
    (void)state;
    size_t size = 0;
    void* data = serialized_small_map(&size);
    iseam_stitch_map* map = NULL;
    assert_int_equal(iseam_stitch_map_load_memory(data, size, &map), ISEAM_STATUS_OK);
    iseam_stitch_map_info info;
    info.struct_size = sizeof info;
    assert_int_equal(iseam_stitch_map_get_info(map, &info), ISEAM_STATUS_OK);
    assert_int_equal(info.waves, 2);
    assert_int_equal(info.rows, 3);
    assert_int_equal(info.terms, 4);
    iseam_stitch_map_destroy(map);
    iseam_free(data);
}

static void load_memory_rejects_every_truncation(void** state) {
    (void)state;
    size_t size = 0;
    uint8_t* data = serialized_small_map(&size);
    for (size_t n = 0; n < size; ++n) {
        uint8_t* copy = malloc(n ? n : 1); /* exact size, so ASan sees any overread */
        memcpy(copy, data, n);
        iseam_stitch_map* map = (iseam_stitch_map*)0x1;
        assert_int_equal(iseam_stitch_map_load_memory(copy, n, &map), ISEAM_STATUS_INVALID_STITCH_MAP);
        assert_ptr_equal(map, (iseam_stitch_map*)0x1);
        free(copy);
    }
    iseam_free(data);
}

/* Every single-byte corruption (header, sizes, indices, weights or the
 * checksum itself) must be refused cleanly. */
static void load_memory_rejects_every_flipped_byte(void** state) {
    (void)state;
    size_t size = 0;
    uint8_t* data = serialized_small_map(&size);
    uint8_t* copy = malloc(size);
    for (size_t i = 0; i < size; ++i)
        for (int flip = 0; flip < 2; ++flip) {
            memcpy(copy, data, size);
            copy[i] ^= flip ? 0xffu : 0x01u;
            iseam_stitch_map* map = NULL;
            const iseam_status s = iseam_stitch_map_load_memory(copy, size, &map);
            if (s == ISEAM_STATUS_OK) print_error("byte %zu flipped by %d was accepted\n", i, flip);
            assert_int_equal(s, ISEAM_STATUS_INVALID_STITCH_MAP);
            assert_null(map);
            assert_true(iseam_last_error()[0] != '\0');
        }
    free(copy);
    iseam_free(data);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(copies_move_bits_every_format_and_channel_count),
        cmocka_unit_test(weighted_uint8_rounds_and_clamps),
        cmocka_unit_test(weighted_uint16_rounds_and_clamps),
        cmocka_unit_test(weighted_half_rounds_to_nearest_even),
        cmocka_unit_test(weighted_float_sums_in_term_order),
        cmocka_unit_test(weighted_nan_results_are_canonical),
        cmocka_unit_test(weighted_rows_close_to_exact),
        cmocka_unit_test(srgb_averages_in_linear_light),
        cmocka_unit_test(srgb_round_trips_every_code),
        cmocka_unit_test(second_wave_reads_what_first_wrote),
        cmocka_unit_test(row_pitch_padding_untouched),
        cmocka_unit_test(size_mismatch_refused_image_untouched),
        cmocka_unit_test(level_one_uses_its_own_size),
        cmocka_unit_test(create_rejects_out_of_range_index),
        cmocka_unit_test(create_rejects_wave_order_violation),
        cmocka_unit_test(create_rejects_non_finite_weight),
        cmocka_unit_test(load_memory_round_trips),
        cmocka_unit_test(load_memory_rejects_every_truncation),
        cmocka_unit_test(load_memory_rejects_every_flipped_byte),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
