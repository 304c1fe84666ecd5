/* MIP chains (iseam.h "MIP chains", DESIGN §4.9): iseam_mip_level_count();
 * iseam_image_downsample() against a plain implementation written here from
 * the header's words (every format, channel count, sRGB, odd and 1-sized
 * sides, row padding); iseam_stitch_map_apply_mip_chain() against
 * downsample + apply level by level, with crafted maps of several levels;
 * the OpenCL runtime (host images and cl_mem buffers) bit for bit against
 * the reference path (skipped without a device); bad arguments refused with
 * every image untouched. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef CL_TARGET_OPENCL_VERSION
#define CL_TARGET_OPENCL_VERSION 120
#endif
#include <CL/cl.h>

#include "crafted.h"
#include "iseam/iseam.h"

static iseam_runtime* g_runtime = NULL; /* NULL: no OpenCL device; the OpenCL tests skip */
static cl_context g_context;
static cl_command_queue g_queue;

static const iseam_format kFormats[4] = {ISEAM_FORMAT_UINT8, ISEAM_FORMAT_UINT16, ISEAM_FORMAT_HALF,
                                         ISEAM_FORMAT_FLOAT32};

static void expect_ok(iseam_status s, const char* what) {
    if (s != ISEAM_STATUS_OK) print_error("%s: %s (%s)\n", what, iseam_status_name(s), iseam_last_error());
    assert_int_equal(s, ISEAM_STATUS_OK);
}

static void expect_status(iseam_status got, iseam_status want, const char* words) {
    if (got != want || (words && !strstr(iseam_last_error(), words)))
        print_error("expected %s with \"%s\", got %s: %s\n", iseam_status_name(want), words ? words : "",
                    iseam_status_name(got), iseam_last_error());
    assert_int_equal(got, want);
    if (words) assert_non_null(strstr(iseam_last_error(), words));
}

static uint32_t side(uint32_t s, uint32_t level) { return s >> level ? s >> level : 1; }

/* ------------------------------------------- the plain implementation */

static uint32_t bits_of(float f) {
    uint32_t b;
    memcpy(&b, &f, 4);
    return b;
}
static float float_of(uint32_t b) {
    float f;
    memcpy(&f, &b, 4);
    return f;
}

static float plain_half_to_float(uint16_t h) {
    const int e = (h >> 10) & 31, m = h & 1023;
    const double s = (h & 0x8000) ? -1.0 : 1.0;
    if (e == 31) return m ? float_of(((uint32_t)(h & 0x8000) << 16) | 0x7f800000u | ((uint32_t)m << 13))
                          : (float)(s * INFINITY);
    if (e == 0) return (float)(s * ldexp(m, -24));
    return (float)(s * ldexp(1024 + m, e - 25));
}

/* Round to nearest even through double (exact for every float), NaN -> 0x7e00. */
static uint16_t plain_float_to_half(float f) {
    if (f != f) return 0x7e00;
    const uint16_t sign = signbit(f) ? 0x8000 : 0;
    const double a = fabs((double)f);
    if (a >= 65520.0) return sign | 0x7c00;
    if (a < ldexp(1, -14)) return sign | (uint16_t)rint(a * ldexp(1, 24)); /* 0x400 = smallest normal */
    int k;
    frexp(a, &k);
    int e = k - 1; /* a in [2^e, 2^(e+1)) */
    double m = rint(ldexp(a, 10 - e));
    if (m == 2048.0) {
        m = 1024.0;
        ++e;
    }
    if (e > 15) return sign | 0x7c00;
    return sign | (uint16_t)((e + 15) << 10) | (uint16_t)(m - 1024.0);
}

static float g_decode[256], g_threshold[256]; /* sRGB, as the header's stitch rows do it */

static void make_srgb_tables(void) {
    for (int v = 0; v < 256; ++v) {
        const double c = v / 255.0;
        g_decode[v] = (float)(c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4));
        const double t = (v - 0.5) / 255.0;
        g_threshold[v] = v == 0 ? -INFINITY : (float)(t <= 0.04045 ? t / 12.92 : pow((t + 0.055) / 1.055, 2.4));
    }
}

/* The code whose decision interval holds x: thresholds passed, counted. */
static uint8_t plain_srgb_encode(float x) {
    int n = 0;
    for (int t = 1; t < 256; ++t)
        if (x >= g_threshold[t]) n = t;
    return (uint8_t)n;
}

static float avg4(float a, float b, float c, float d) { return ((a + b) + (c + d)) * 0.25f; }

/* dst texel (i, j) from src texels (min(2i, w-1) .. min(2i+1, w-1)) and the same for rows. */
static void plain_downsample(const iseam_image* src, const iseam_image* dst, int srgb) {
    const size_t cb = iseam_format_size(src->format), pixel = src->channels * cb;
    const uint8_t* s = src->data;
    uint8_t* d = dst->data;
    for (uint32_t j = 0; j < dst->height; ++j)
        for (uint32_t i = 0; i < dst->width; ++i) {
            const uint32_t x0 = 2 * i < src->width ? 2 * i : src->width - 1;
            const uint32_t x1 = 2 * i + 1 < src->width ? 2 * i + 1 : src->width - 1;
            const uint32_t y0 = 2 * j < src->height ? 2 * j : src->height - 1;
            const uint32_t y1 = 2 * j + 1 < src->height ? 2 * j + 1 : src->height - 1;
            const uint8_t* p[4] = {s + y0 * src->row_pitch + x0 * pixel, s + y0 * src->row_pitch + x1 * pixel,
                                   s + y1 * src->row_pitch + x0 * pixel, s + y1 * src->row_pitch + x1 * pixel};
            uint8_t* out = d + j * dst->row_pitch + i * pixel;
            for (uint32_t c = 0; c < src->channels; ++c) {
                const size_t at = c * cb;
                if (src->format == ISEAM_FORMAT_UINT8) {
                    if (srgb && !(src->channels == 4 && c == 3))
                        out[at] = plain_srgb_encode(avg4(g_decode[p[0][at]], g_decode[p[1][at]], g_decode[p[2][at]],
                                                         g_decode[p[3][at]]));
                    else
                        out[at] = (uint8_t)((p[0][at] + p[1][at] + p[2][at] + p[3][at] + 2) / 4);
                } else if (src->format == ISEAM_FORMAT_UINT16) {
                    uint16_t v[4], r;
                    for (int k = 0; k < 4; ++k) memcpy(&v[k], p[k] + at, 2);
                    r = (uint16_t)(((uint32_t)v[0] + v[1] + v[2] + v[3] + 2) / 4);
                    memcpy(out + at, &r, 2);
                } else if (src->format == ISEAM_FORMAT_HALF) {
                    uint16_t v[4];
                    for (int k = 0; k < 4; ++k) memcpy(&v[k], p[k] + at, 2);
                    const uint16_t r = plain_float_to_half(avg4(plain_half_to_float(v[0]), plain_half_to_float(v[1]),
                                                                plain_half_to_float(v[2]), plain_half_to_float(v[3])));
                    memcpy(out + at, &r, 2);
                } else {
                    float v[4];
                    for (int k = 0; k < 4; ++k) memcpy(&v[k], p[k] + at, 4);
                    const float a = avg4(v[0], v[1], v[2], v[3]);
                    const uint32_t r = a != a ? 0x7fc00000u : bits_of(a);
                    memcpy(out + at, &r, 4);
                }
            }
        }
}

static void print_first_difference(const char* what, const uint8_t* want, const uint8_t* got, size_t size,
                                   const iseam_image* im, int srgb) {
    for (size_t i = 0; i < size; ++i)
        if (want[i] != got[i]) {
            print_error("%s: %ux%u format %d channels %u srgb %d pitch %zu: first difference at byte %zu (row %zu): "
                        "expected %02x, got %02x\n",
                        what, im->width, im->height, (int)im->format, im->channels, srgb, im->row_pitch, i,
                        i / im->row_pitch, want[i], got[i]);
            return;
        }
}

/* ----------------------------------------------------------- the tests */

static void level_counts(void** state) {
    (void)state;
    assert_int_equal(iseam_mip_level_count(1, 1), 1);
    assert_int_equal(iseam_mip_level_count(2, 1), 2);
    assert_int_equal(iseam_mip_level_count(1, 3), 2);
    assert_int_equal(iseam_mip_level_count(5, 3), 3);
    assert_int_equal(iseam_mip_level_count(1024, 1024), 11);
    assert_int_equal(iseam_mip_level_count(1023, 7), 10);
    assert_int_equal(iseam_mip_level_count(0xffffffffu, 1), 32);
    assert_int_equal(iseam_mip_level_count(0, 5), 0);
    assert_int_equal(iseam_mip_level_count(5, 0), 0);
}

static const uint32_t kSizes[][2] = {{1, 1}, {1, 7}, {7, 1}, {2, 2}, {2, 1}, {5, 3}, {16, 9}, {33, 17}, {64, 64}};

static void downsample_matches_a_plain_implementation(void** state) {
    (void)state;
    int compared = 0;
    for (size_t s = 0; s < sizeof kSizes / sizeof kSizes[0]; ++s)
        for (int f = 0; f < 4; ++f)
            for (uint32_t c = 1; c <= 4; ++c)
                for (int srgb = 0; srgb <= 1; ++srgb)
                    for (int pad = 0; pad <= 1; ++pad)
                        for (int finite = 0; finite <= 1; ++finite) {
                            const uint32_t w = kSizes[s][0], h = kSizes[s][1];
                            host_image src = host_image_new(w, h, c, kFormats[f], pad ? 5 : 0, finite);
                            host_image dst = host_image_new(side(w, 1), side(h, 1), c, kFormats[f], pad ? 3 : 0, 1);
                            uint8_t* want = malloc(dst.size);
                            uint8_t* src_before = malloc(src.size);
                            memcpy(want, dst.bytes, dst.size);
                            memcpy(src_before, src.bytes, src.size);
                            iseam_image wi = dst.image;
                            wi.data = want;
                            plain_downsample(&src.image, &wi, srgb);
                            iseam_stitch_options o;
                            iseam_stitch_options_init(&o);
                            o.srgb = srgb;
                            expect_ok(iseam_image_downsample(&src.image, &dst.image, &o), "iseam_image_downsample");
                            if (memcmp(want, dst.bytes, dst.size) != 0) {
                                print_first_difference("downsample", want, dst.bytes, dst.size, &dst.image, srgb);
                                fail();
                            }
                            assert_memory_equal(src_before, src.bytes, src.size);
                            ++compared;
                            free(want);
                            free(src_before);
                            free(src.bytes);
                            free(dst.bytes);
                        }
    /* options NULL = defaults (no sRGB) */
    host_image src = host_image_new(9, 4, 3, ISEAM_FORMAT_UINT8, 0, 1);
    host_image dst = host_image_new(4, 2, 3, ISEAM_FORMAT_UINT8, 0, 1);
    uint8_t* want = malloc(dst.size);
    iseam_image wi = dst.image;
    wi.data = want;
    plain_downsample(&src.image, &wi, 0);
    expect_ok(iseam_image_downsample(&src.image, &dst.image, NULL), "iseam_image_downsample(NULL options)");
    assert_memory_equal(want, dst.bytes, dst.size);
    free(want);
    free(src.bytes);
    free(dst.bytes);
    printf("%d downsamples equal the plain implementation\n", compared);
}

/* A chain of `count` levels for level 0 w x h: each level its own random
 * image (padding `pad` bytes per row), level 0's content random. */
typedef struct chain {
    host_image level[32];
    iseam_image images[32];
    uint32_t count;
} chain;

static chain chain_new(uint32_t w, uint32_t h, uint32_t channels, iseam_format format, uint32_t count, size_t pad,
                       int finite) {
    chain ch;
    ch.count = count;
    for (uint32_t l = 0; l < count; ++l) {
        ch.level[l] = host_image_new(side(w, l), side(h, l), channels, format, l % 2 ? pad : pad / 2, finite);
        ch.images[l] = ch.level[l].image;
    }
    return ch;
}

static chain chain_copy(const chain* from) {
    chain ch = *from;
    for (uint32_t l = 0; l < ch.count; ++l) {
        ch.level[l].bytes = malloc(from->level[l].size);
        memcpy(ch.level[l].bytes, from->level[l].bytes, from->level[l].size);
        ch.level[l].image.data = ch.level[l].bytes;
        ch.images[l] = ch.level[l].image;
    }
    return ch;
}

static void chain_free(chain* ch) {
    for (uint32_t l = 0; l < ch->count; ++l) free(ch->level[l].bytes);
}

/* Every byte of every level (padding included) equal, else print the first difference. */
static void expect_chains_equal(const char* what, const chain* want, const chain* got, int srgb) {
    for (uint32_t l = 0; l < want->count; ++l)
        if (memcmp(want->level[l].bytes, got->level[l].bytes, want->level[l].size) != 0) {
            print_error("%s, level %u:\n", what, l);
            print_first_difference(what, want->level[l].bytes, got->level[l].bytes, want->level[l].size,
                                   &want->images[l], srgb);
            fail();
        }
}

/* The chain by hand: apply level 0, then per level downsample and (while
 * the map has the level) apply. */
static void manual_chain(const iseam_stitch_map* map, uint32_t map_levels, chain* ch, int srgb) {
    iseam_stitch_options o;
    iseam_stitch_options_init(&o);
    o.srgb = srgb;
    for (uint32_t l = 0; l < ch->count; ++l) {
        if (l > 0) expect_ok(iseam_image_downsample(&ch->images[l - 1], &ch->images[l], &o), "downsample");
        if (l < map_levels) expect_ok(iseam_stitch_map_apply(map, l, &ch->images[l], &o), "apply");
    }
}

static void chain_equals_downsample_and_apply_per_level(void** state) {
    (void)state;
    const uint32_t w = 37, h = 21; /* levels 37x21, 18x10, 9x5, 4x2, 2x1, 1x1 */
    crafted_map cm = craft_map(w, h, 3, 3, 2, 0.3);
    assert_int_equal(iseam_mip_level_count(w, h), 6);
    const uint32_t counts[3] = {6, 2, 1};
    int changed = 0;
    for (int f = 0; f < 4; ++f)
        for (uint32_t c = 1; c <= 4; c += (c == 1 ? 2 : 1)) /* 1, 3, 4 */
            for (int srgb = 0; srgb <= (kFormats[f] == ISEAM_FORMAT_UINT8); ++srgb)
                for (int k = 0; k < 3; ++k) {
                    iseam_stitch_options o;
                    iseam_stitch_options_init(&o);
                    o.srgb = srgb;
                    chain got = chain_new(w, h, c, kFormats[f], counts[k], k == 1 ? 0 : 6, 1);
                    chain want = chain_copy(&got);
                    manual_chain(cm.map, 3, &want, srgb);
                    expect_ok(iseam_stitch_map_apply_mip_chain(cm.map, got.images, got.count, &o),
                              "iseam_stitch_map_apply_mip_chain");
                    expect_chains_equal("reference chain", &want, &got, srgb);
                    /* level 1 is stitched, not only downsampled: the comparison means something */
                    if (got.count > 1) {
                        host_image only = host_image_new(side(w, 1), side(h, 1), c, kFormats[f], 0, 1);
                        iseam_image oi = only.image;
                        oi.row_pitch = got.images[1].row_pitch;
                        uint8_t* plain = malloc(got.level[1].size);
                        oi.data = plain;
                        memcpy(plain, got.level[1].bytes, got.level[1].size);
                        expect_ok(iseam_image_downsample(&got.images[0], &oi, &o), "downsample of level 0");
                        changed += memcmp(plain, got.level[1].bytes, got.level[1].size) != 0;
                        free(plain);
                        free(only.bytes);
                    }
                    chain_free(&got);
                    chain_free(&want);
                }
    assert_true(changed > 10);
    iseam_stitch_map_destroy(cm.map);
}

/* Levels packed side by side in one image (a common MIP atlas layout: one
 * row pitch, level 1 to the right of level 0, level 2 below level 1): the
 * rows interleave without sharing a byte, so the chain is accepted and equals
 * one of separate images. */
static void levels_interleaved_in_one_image(void** state) {
    (void)state;
    const uint32_t w = 16, h = 12;
    crafted_map cm = craft_map(w, h, 2, 2, 2, 0.3);
    const size_t pixel = 4, pitch = (w + w / 2) * pixel;
    uint8_t* big = malloc(pitch * h);
    fill_random(big, pitch * h, ISEAM_FORMAT_UINT8, 1, pitch, pitch);
    iseam_image levels[4];
    const uint32_t xs[4] = {0, w, w, w + 4}, ys[4] = {0, 0, h / 2, h / 2};
    for (int l = 0; l < 4; ++l) {
        levels[l].data = big + ys[l] * pitch + xs[l] * pixel;
        levels[l].width = side(w, l);
        levels[l].height = side(h, l);
        levels[l].channels = 4;
        levels[l].format = ISEAM_FORMAT_UINT8;
        levels[l].row_pitch = pitch;
    }
    chain sep = chain_new(w, h, 4, ISEAM_FORMAT_UINT8, 4, 0, 1);
    for (uint32_t y = 0; y < h; ++y) memcpy(sep.level[0].bytes + y * w * pixel, big + y * pitch, w * pixel);
    expect_ok(iseam_stitch_map_apply_mip_chain(cm.map, levels, 4, NULL), "interleaved chain");
    expect_ok(iseam_stitch_map_apply_mip_chain(cm.map, sep.images, 4, NULL), "separate chain");
    for (uint32_t l = 0; l < 4; ++l)
        for (uint32_t y = 0; y < levels[l].height; ++y)
            assert_memory_equal((uint8_t*)levels[l].data + y * pitch,
                                sep.level[l].bytes + y * sep.images[l].row_pitch, levels[l].width * pixel);
    /* level 1 one texel to the left: it overlaps level 0's rows */
    levels[1].data = big + (w - 1) * pixel;
    expect_status(iseam_stitch_map_apply_mip_chain(cm.map, levels, 2, NULL), ISEAM_STATUS_INVALID_ARGUMENT,
                  "levels[0] and levels[1] share memory");
    chain_free(&sep);
    free(big);
    iseam_stitch_map_destroy(cm.map);
}

/* ------------------------------------------------------------- OpenCL */

/* The chain in cl_mem buffers: all levels in one buffer at odd offsets
 * (one_buffer) or each in its own; run, read back into `out`. */
static void chain_in_cl_buffers(const iseam_device_map* dmap, const chain* in, int one_buffer,
                                const iseam_stitch_options* o, chain* out) {
    cl_mem buffers[32];
    size_t offsets[32];
    iseam_cl_image images[32];
    size_t total = 0;
    for (uint32_t l = 0; l < in->count; ++l) {
        offsets[l] = one_buffer ? total + 3 * (l % 2) : 0;
        total = one_buffer ? offsets[l] + in->level[l].size : 0;
    }
    cl_int e = CL_SUCCESS;
    cl_mem shared = NULL;
    if (one_buffer) {
        shared = clCreateBuffer(g_context, CL_MEM_READ_WRITE, total, NULL, &e);
        assert_int_equal(e, CL_SUCCESS);
    }
    for (uint32_t l = 0; l < in->count; ++l) {
        if (one_buffer) {
            buffers[l] = shared;
            assert_int_equal(clEnqueueWriteBuffer(g_queue, shared, CL_TRUE, offsets[l], in->level[l].size,
                                                  in->level[l].bytes, 0, NULL, NULL),
                             CL_SUCCESS);
        } else {
            buffers[l] = clCreateBuffer(g_context, CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR, in->level[l].size,
                                        in->level[l].bytes, &e);
            assert_int_equal(e, CL_SUCCESS);
        }
        const iseam_image* im = &in->images[l];
        iseam_cl_image ci = {buffers[l], offsets[l], im->width, im->height, im->channels, im->format, im->row_pitch};
        images[l] = ci;
    }
    expect_ok(iseam_runtime_apply_mip_chain_cl_buffer(g_runtime, dmap, images, in->count, o),
              "iseam_runtime_apply_mip_chain_cl_buffer");
    expect_ok(iseam_runtime_finish(g_runtime), "iseam_runtime_finish");
    for (uint32_t l = 0; l < in->count; ++l)
        assert_int_equal(clEnqueueReadBuffer(g_queue, buffers[l], CL_TRUE, offsets[l], in->level[l].size,
                                             out->level[l].bytes, 0, NULL, NULL),
                         CL_SUCCESS);
    if (one_buffer) clReleaseMemObject(shared);
    else
        for (uint32_t l = 0; l < in->count; ++l) clReleaseMemObject(buffers[l]);
}

static void opencl_chain_every_format(const crafted_map* cm, int finite) {
    iseam_device_map* dmap = NULL;
    expect_ok(iseam_runtime_upload(g_runtime, cm->map, &dmap), "iseam_runtime_upload");
    const uint32_t full = iseam_mip_level_count(cm->width, cm->height);
    int compared = 0;
    for (int f = 0; f < 4; ++f)
        for (uint32_t c = 1; c <= 4; ++c)
            for (int srgb = 0; srgb <= (kFormats[f] == ISEAM_FORMAT_UINT8); ++srgb)
                for (int pad = 0; pad <= 1; ++pad) {
                    iseam_stitch_options o;
                    iseam_stitch_options_init(&o);
                    o.srgb = srgb;
                    chain in = chain_new(cm->width, cm->height, c, kFormats[f], full, pad ? 7 : 0, finite);
                    chain ref = chain_copy(&in), host = chain_copy(&in), buf = chain_copy(&in);
                    expect_ok(iseam_stitch_map_apply_mip_chain(cm->map, ref.images, ref.count, &o), "reference");
                    expect_ok(iseam_runtime_apply_mip_chain(g_runtime, dmap, host.images, host.count, &o),
                              "iseam_runtime_apply_mip_chain");
                    expect_chains_equal("OpenCL, host images", &ref, &host, srgb);
                    chain_in_cl_buffers(dmap, &in, pad, &o, &buf);
                    expect_chains_equal(pad ? "OpenCL, one cl_mem at offsets" : "OpenCL, a cl_mem per level", &ref,
                                        &buf, srgb);
                    ++compared;
                    chain_free(&in);
                    chain_free(&ref);
                    chain_free(&host);
                    chain_free(&buf);
                }
    iseam_device_map_destroy(dmap);
    printf("%d chains of %u levels bit-identical on the device (finite %d)\n", compared, full, finite);
}

static void opencl_chains_match_reference(void** state) {
    (void)state;
    if (!g_runtime) skip();
    crafted_map odd = craft_map(45, 19, 3, 3, 2, 0.3); /* odd sides: 45x19 ... 1x1, 6 levels */
    opencl_chain_every_format(&odd, 1);
    opencl_chain_every_format(&odd, 0); /* NaN and infinity in half and float */
    iseam_stitch_map_destroy(odd.map);
    crafted_map thin = craft_map(1, 33, 2, 2, 1, 0.3); /* a side of 1 */
    opencl_chain_every_format(&thin, 1);
    iseam_stitch_map_destroy(thin.map);
    crafted_map copies = craft_map(64, 32, 1, 2, 0, 0.2); /* copy waves only, tight rows */
    opencl_chain_every_format(&copies, 1);
    iseam_stitch_map_destroy(copies.map);
}

/* ------------------------------------------------------- bad arguments */

static void expect_untouched(const chain* before, const chain* now) {
    for (uint32_t l = 0; l < before->count; ++l)
        assert_memory_equal(before->level[l].bytes, now->level[l].bytes, before->level[l].size);
}

/* Each refusal from the reference path and, where there is a device, the
 * runtime's two paths; nothing written anywhere. */
static void refuse(const iseam_stitch_map* map, const iseam_device_map* dmap, const iseam_image* levels,
                   uint32_t count, const iseam_stitch_options* o, iseam_status want, const char* words) {
    expect_status(iseam_stitch_map_apply_mip_chain(map, levels, count, o), want, words);
    if (!dmap) return;
    expect_status(iseam_runtime_apply_mip_chain(g_runtime, dmap, levels, count, o), want, words);
}

static void bad_arguments_are_refused_and_nothing_written(void** state) {
    (void)state;
    const uint32_t w = 20, h = 12; /* 20x12, 10x6, 5x3, 2x1, 1x1: 5 levels */
    crafted_map cm = craft_map(w, h, 2, 2, 2, 0.3);
    iseam_device_map* dmap = NULL;
    if (g_runtime) expect_ok(iseam_runtime_upload(g_runtime, cm.map, &dmap), "iseam_runtime_upload");
    chain ch = chain_new(w, h, 3, ISEAM_FORMAT_UINT8, 5, 2, 1);
    chain before = chain_copy(&ch);
    iseam_image lv[5];
    memcpy(lv, ch.images, sizeof lv);

    refuse(cm.map, dmap, lv, 0, NULL, ISEAM_STATUS_INVALID_ARGUMENT, "count is 0");
    refuse(cm.map, dmap, lv, 6, NULL, ISEAM_STATUS_INVALID_ARGUMENT, "chain of 5 levels");
    refuse(cm.map, dmap, NULL, 1, NULL, ISEAM_STATUS_INVALID_ARGUMENT, NULL);
    expect_status(iseam_stitch_map_apply_mip_chain(NULL, lv, 1, NULL), ISEAM_STATUS_INVALID_ARGUMENT, NULL);
    iseam_stitch_options bad_options;
    iseam_stitch_options_init(&bad_options);
    bad_options.struct_size = 3;
    refuse(cm.map, dmap, lv, 5, &bad_options, ISEAM_STATUS_INVALID_ARGUMENT, "struct_size");

    iseam_image wrong[5];
    memcpy(wrong, lv, sizeof wrong);
    wrong[2].width = 4; /* level 2 is 5x3 */
    refuse(cm.map, dmap, wrong, 5, NULL, ISEAM_STATUS_SIZE_MISMATCH, "levels[2] is 4x3 but level 2");
    /* a count of 2 never looks at level 2: that chain runs; start again after it */
    expect_ok(iseam_stitch_map_apply_mip_chain(cm.map, wrong, 2, NULL), "a chain of 2 levels");
    chain_free(&ch);
    ch = chain_copy(&before);
    memcpy(lv, ch.images, sizeof lv);
    memcpy(wrong, lv, sizeof wrong);
    wrong[3].format = ISEAM_FORMAT_UINT16;
    wrong[3].row_pitch = 0;
    refuse(cm.map, dmap, wrong, 5, NULL, ISEAM_STATUS_SIZE_MISMATCH, "levels[3] has 3 channels of format 1");
    memcpy(wrong, lv, sizeof wrong);
    wrong[1].channels = 2;
    refuse(cm.map, dmap, wrong, 5, NULL, ISEAM_STATUS_SIZE_MISMATCH, "levels[1] has 2 channels");
    memcpy(wrong, lv, sizeof wrong);
    wrong[4].data = NULL;
    refuse(cm.map, dmap, wrong, 5, NULL, ISEAM_STATUS_INVALID_ARGUMENT, "levels[4]: no image");
    memcpy(wrong, lv, sizeof wrong);
    wrong[2].row_pitch = 1;
    refuse(cm.map, dmap, wrong, 5, NULL, ISEAM_STATUS_INVALID_ARGUMENT, "levels[2]: row pitch 1");
    memcpy(wrong, lv, sizeof wrong);
    wrong[3].data = wrong[1].data; /* two levels in the same memory */
    refuse(cm.map, dmap, wrong, 5, NULL, ISEAM_STATUS_INVALID_ARGUMENT, "levels[1] and levels[3] share memory");
    expect_untouched(&before, &ch);

    /* level 0 of another size than the map's */
    chain other = chain_new(w + 2, h, 3, ISEAM_FORMAT_UINT8, 3, 0, 1);
    chain other_before = chain_copy(&other);
    refuse(cm.map, dmap, other.images, 3, NULL, ISEAM_STATUS_SIZE_MISMATCH, "level 0 of the stitch map is 20x12");
    expect_untouched(&other_before, &other);
    chain_free(&other);
    chain_free(&other_before);

    /* downsample */
    iseam_image small = lv[2];
    small.height = 2;
    expect_status(iseam_image_downsample(&lv[1], &small, NULL), ISEAM_STATUS_SIZE_MISMATCH,
                  "dst is 5x2 but the next level of a 10x6 src is 5x3");
    small = lv[2];
    small.format = ISEAM_FORMAT_HALF;
    small.row_pitch = 0;
    expect_status(iseam_image_downsample(&lv[1], &small, NULL), ISEAM_STATUS_SIZE_MISMATCH, "format");
    expect_status(iseam_image_downsample(&lv[4], &lv[4], NULL), ISEAM_STATUS_INVALID_ARGUMENT, "share memory");
    expect_status(iseam_image_downsample(NULL, &lv[1], NULL), ISEAM_STATUS_INVALID_ARGUMENT, "src: no image");
    expect_status(iseam_image_downsample(&lv[0], &lv[1], &bad_options), ISEAM_STATUS_INVALID_ARGUMENT,
                  "struct_size");
    expect_untouched(&before, &ch);

    /* cl_mem levels: a buffer too small for level 2, a NULL buffer, a wrong size */
    if (dmap) {
        cl_int e = CL_SUCCESS;
        cl_mem buffers[5];
        iseam_cl_image ci[5];
        for (int l = 0; l < 5; ++l) {
            buffers[l] = clCreateBuffer(g_context, CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR, ch.level[l].size,
                                        ch.level[l].bytes, &e);
            assert_int_equal(e, CL_SUCCESS);
            iseam_cl_image c = {buffers[l], 0, lv[l].width, lv[l].height, 3, ISEAM_FORMAT_UINT8, lv[l].row_pitch};
            ci[l] = c;
        }
        iseam_cl_image bad[5];
        memcpy(bad, ci, sizeof bad);
        bad[2].offset = 4;
        expect_status(iseam_runtime_apply_mip_chain_cl_buffer(g_runtime, dmap, bad, 5, NULL),
                      ISEAM_STATUS_INVALID_ARGUMENT, "levels[2]: the cl_mem buffer holds");
        memcpy(bad, ci, sizeof bad);
        bad[4].buffer = NULL;
        expect_status(iseam_runtime_apply_mip_chain_cl_buffer(g_runtime, dmap, bad, 5, NULL),
                      ISEAM_STATUS_INVALID_ARGUMENT, "levels[4]");
        memcpy(bad, ci, sizeof bad);
        bad[1].height = 5;
        expect_status(iseam_runtime_apply_mip_chain_cl_buffer(g_runtime, dmap, bad, 5, NULL),
                      ISEAM_STATUS_SIZE_MISMATCH, "levels[1] is 10x5");
        memcpy(bad, ci, sizeof bad);
        bad[3].buffer = bad[2].buffer; /* same buffer, same offset */
        bad[3].row_pitch = bad[2].row_pitch;
        expect_status(iseam_runtime_apply_mip_chain_cl_buffer(g_runtime, dmap, bad, 4, NULL),
                      ISEAM_STATUS_INVALID_ARGUMENT, "levels[2] and levels[3] share memory");
        expect_status(iseam_runtime_apply_mip_chain_cl_buffer(g_runtime, dmap, ci, 0, NULL),
                      ISEAM_STATUS_INVALID_ARGUMENT, "count is 0");
        expect_status(iseam_runtime_apply_mip_chain_cl_buffer(g_runtime, dmap, ci, 6, NULL),
                      ISEAM_STATUS_INVALID_ARGUMENT, "chain of 5 levels");
        expect_ok(iseam_runtime_finish(g_runtime), "finish");
        for (int l = 0; l < 5; ++l) {
            uint8_t* back = malloc(ch.level[l].size);
            assert_int_equal(
                clEnqueueReadBuffer(g_queue, buffers[l], CL_TRUE, 0, ch.level[l].size, back, 0, NULL, NULL),
                CL_SUCCESS);
            assert_memory_equal(before.level[l].bytes, back, ch.level[l].size);
            free(back);
            clReleaseMemObject(buffers[l]);
        }
    }
    chain_free(&ch);
    chain_free(&before);
    iseam_device_map_destroy(dmap);
    iseam_stitch_map_destroy(cm.map);
}

int main(void) {
    make_srgb_tables();
    size_t devices = 0;
    if (iseam_device_count(&devices) == ISEAM_STATUS_OK && devices > 0 &&
        iseam_runtime_create(NULL, &g_runtime) == ISEAM_STATUS_OK) {
        iseam_runtime_info info;
        info.struct_size = sizeof info;
        expect_ok(iseam_runtime_get_info(g_runtime, &info), "iseam_runtime_get_info");
        g_context = (cl_context)info.context;
        g_queue = (cl_command_queue)info.command_queue;
    } else {
        g_runtime = NULL;
        printf("no OpenCL device: the OpenCL tests are skipped\n");
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(level_counts),
        cmocka_unit_test(downsample_matches_a_plain_implementation),
        cmocka_unit_test(chain_equals_downsample_and_apply_per_level),
        cmocka_unit_test(levels_interleaved_in_one_image),
        cmocka_unit_test(opencl_chains_match_reference),
        cmocka_unit_test(bad_arguments_are_refused_and_nothing_written),
    };
    const int failed = cmocka_run_group_tests(tests, NULL, NULL);
    iseam_runtime_destroy(g_runtime);
    return failed;
}
