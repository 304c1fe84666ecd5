/* Partial re-stitch (iseam_stitch_map_apply_region, iseam_runtime_apply_region):
 * an image stitched in full, then changed inside random rectangles, must come
 * out of a region apply byte for byte as out of a full stitch of the changed
 * image -- reference path and OpenCL (where a device exists), every format,
 * channel count, sRGB and row padding, crafted maps of one or several waves and
 * weighted rows and maps from the pipeline. Rectangles placed on a texel
 * that later waves read check that the selection is closed over the waves. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef CL_TARGET_OPENCL_VERSION
#define CL_TARGET_OPENCL_VERSION 120
#endif
#include <CL/cl.h>

#include "crafted.h"
#include "iseam/iseam.h"
#include "models.h"

static iseam_runtime* g_runtime = NULL; /* NULL: no OpenCL device, reference only */
static cl_context g_context;
static cl_command_queue g_queue;


static const iseam_format kFormats[4] = {ISEAM_FORMAT_UINT8, ISEAM_FORMAT_UINT16, ISEAM_FORMAT_HALF,
                                         ISEAM_FORMAT_FLOAT32};

static void expect_ok(iseam_status s, const char* what) {
    if (s != ISEAM_STATUS_OK) print_error("%s: %s (%s)\n", what, iseam_status_name(s), iseam_last_error());
    assert_int_equal(s, ISEAM_STATUS_OK);
}

/* The region stitch of `bytes` (an image like img) in a cl_mem buffer of the
 * runtime's context, read back into out. */
static void region_in_cl_buffer(const iseam_device_map* dmap, uint32_t level, const host_image* img, const uint8_t* bytes,
                             const iseam_rect* rects, size_t n, const iseam_stitch_options* o, uint8_t* out) {
    cl_int e = CL_SUCCESS;
    cl_mem buffer = clCreateBuffer(g_context, CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR, img->size, (void*)bytes, &e);
    assert_int_equal(e, CL_SUCCESS);
    iseam_cl_image ci = {buffer, 0, img->image.width, img->image.height, img->image.channels, img->image.format,
                         img->image.row_pitch};
    expect_ok(iseam_runtime_apply_cl_buffer_region(g_runtime, dmap, level, &ci, rects, n, o),
              "iseam_runtime_apply_cl_buffer_region");
    expect_ok(iseam_runtime_finish(g_runtime), "iseam_runtime_finish");
    assert_int_equal(clEnqueueReadBuffer(g_queue, buffer, CL_TRUE, 0, img->size, out, 0, NULL, NULL), CL_SUCCESS);
    clReleaseMemObject(buffer);
}

/* Cases where the full stitch of the changed image rewrote some texel (the
 * comparison had work to check) and, of those, where it rewrote a texel that
 * no row touching the rectangles writes (only the closure over waves finds it). */
static int g_cases_with_work, g_cases_needing_closure;

/* Overwrites the rectangles of img's pixels with random (finite) values. */
static void change_inside(const host_image* img, const iseam_rect* rects, size_t n, int finite) {
    const size_t pixel = img->image.channels * iseam_format_size(img->image.format);
    for (size_t i = 0; i < n; ++i) {
        const size_t bytes = (size_t)rects[i].width * pixel;
        if (bytes == 0) continue;
        uint8_t* row = malloc(bytes);
        for (uint32_t y = rects[i].y; y < rects[i].y + rects[i].height; ++y) {
            fill_random(row, bytes, img->image.format, finite, bytes, bytes);
            memcpy(img->bytes + y * img->image.row_pitch + rects[i].x * pixel, row, bytes);
        }
        free(row);
    }
}

static int inside_any(uint32_t index, uint32_t width, const iseam_rect* rects, size_t n) {
    const uint32_t x = index % width, y = index / width;
    for (size_t i = 0; i < n; ++i)
        if (x - rects[i].x < rects[i].width && y - rects[i].y < rects[i].height) return 1;
    return 0;
}

/* Texels written by rows that touch (source or destination) a rectangle. */
static uint8_t* directly_touched(const iseam_stitch_map* map, uint32_t level, uint32_t w, uint32_t h,
                                 const iseam_rect* rects, size_t n) {
    uint8_t* out = calloc((size_t)w * h, 1);
    for (uint32_t k = 0; k < iseam_stitch_map_level_waves(map, level); ++k) {
        iseam_wave_view v;
        expect_ok(iseam_stitch_map_get_wave(map, level, k, &v), "iseam_stitch_map_get_wave");
        for (uint32_t r = 0; r < v.rows; ++r) {
            int touch = inside_any(v.dst[r], w, rects, n);
            for (uint32_t t = v.offsets[r]; t < v.offsets[r + 1] && !touch; ++t)
                touch = inside_any(v.src[t], w, rects, n);
            if (touch) out[v.dst[r]] = 1;
        }
    }
    return out;
}

/* Stitches img in full, changes the rectangles, and checks the region paths
 * against a full stitch of the changed image. */
static void check_region(const iseam_stitch_map* map, const iseam_device_map* dmap, uint32_t level,
                         const host_image* img, const iseam_rect* rects, size_t n, int srgb, int finite) {
    iseam_stitch_options o;
    iseam_stitch_options_init(&o);
    o.srgb = srgb;
    host_image changed = *img;
    changed.bytes = malloc(img->size);
    memcpy(changed.bytes, img->bytes, img->size);
    changed.image.data = changed.bytes;
    expect_ok(iseam_stitch_map_apply(map, level, &changed.image, &o), "full stitch");
    change_inside(&changed, rects, n, finite);

    uint8_t* full = malloc(img->size);
    uint8_t* part = malloc(img->size);
    memcpy(full, changed.bytes, img->size);
    memcpy(part, changed.bytes, img->size);
    iseam_image fi = img->image, pi = img->image;
    fi.data = full;
    pi.data = part;
    expect_ok(iseam_stitch_map_apply(map, level, &fi, &o), "full stitch of the changed image");
    expect_ok(iseam_stitch_map_apply_region(map, level, &pi, rects, n, &o), "iseam_stitch_map_apply_region");
    if (memcmp(full, part, img->size) != 0) {
        for (size_t i = 0; i < img->size; ++i)
            if (full[i] != part[i]) {
                print_error("reference: level %u format %d channels %u srgb %d pitch %zu, %zu rects: first "
                            "difference at byte %zu: full %02x, region %02x\n",
                            level, (int)img->image.format, img->image.channels, srgb, img->image.row_pitch, n, i,
                            full[i], part[i]);
                break;
            }
        fail();
    }
    if (dmap) {
        memcpy(part, changed.bytes, img->size);
        expect_ok(iseam_runtime_apply_region(g_runtime, dmap, level, &pi, rects, n, &o), "iseam_runtime_apply_region");
        if (memcmp(full, part, img->size) != 0) {
            print_error("runtime, host image: level %u format %d channels %u srgb %d: region differs from a full "
                        "stitch\n", level, (int)img->image.format, img->image.channels, srgb);
            fail();
        }
        region_in_cl_buffer(dmap, level, img, changed.bytes, rects, n, &o, part);
        if (memcmp(full, part, img->size) != 0) {
            print_error("OpenCL buffer: level %u format %d channels %u srgb %d: region differs from a full stitch\n",
                        level, (int)img->image.format, img->image.channels, srgb);
            fail();
        }
    }

    /* What the full stitch rewrote, and whether the closure was needed. */
    if (memcmp(full, changed.bytes, img->size) != 0) {
        ++g_cases_with_work;
        const uint32_t w = img->image.width, h = img->image.height;
        const size_t pixel = img->image.channels * iseam_format_size(img->image.format);
        uint8_t* direct = directly_touched(map, level, w, h, rects, n);
        for (uint32_t t = 0; t < w * h; ++t) {
            const size_t at = (size_t)(t / w) * img->image.row_pitch + (size_t)(t % w) * pixel;
            if (!direct[t] && memcmp(full + at, changed.bytes + at, pixel) != 0) {
                ++g_cases_needing_closure;
                break;
            }
        }
        free(direct);
    }
    free(full);
    free(part);
    free(changed.bytes);
}

/* 1 to 6 random rectangles inside w x h, some empty, some 1 x 1; several in
 * one call exercise the selection's test of a copy's destination against
 * every rectangle. */
enum { kMostRects = 6 };
static size_t random_rects(uint32_t w, uint32_t h, iseam_rect* out) {
    const size_t n = 1 + crafted_rng_below(kMostRects);
    for (size_t i = 0; i < n; ++i) {
        const uint32_t kind = crafted_rng_below(8);
        iseam_rect r;
        r.width = kind == 0 ? 0 : kind == 1 ? 1 : 1 + crafted_rng_below(w < 12 ? w : w / 3);
        r.height = kind == 0 ? 1 + crafted_rng_below(h) : kind == 1 ? 1 : 1 + crafted_rng_below(h < 12 ? h : h / 3);
        r.x = crafted_rng_below(w - r.width + 1);
        r.y = crafted_rng_below(h - r.height + 1);
        out[i] = r;
    }
    return n;
}

static void random_regions_every_format(const iseam_stitch_map* map, uint32_t levels, uint32_t width, uint32_t height,
                                        int trials) {
    iseam_device_map* dmap = NULL;
    if (g_runtime) expect_ok(iseam_runtime_upload(g_runtime, map, &dmap), "iseam_runtime_upload");
    for (uint32_t l = 0; l < levels; ++l) {
        const uint32_t w = width >> l ? width >> l : 1, h = height >> l ? height >> l : 1;
        for (int f = 0; f < 4; ++f)
            for (uint32_t c = 1; c <= 4; c += 3)
                for (int srgb = 0; srgb <= (kFormats[f] == ISEAM_FORMAT_UINT8); ++srgb)
                    for (int t = 0; t < trials; ++t) {
                        host_image img = host_image_new(w, h, c, kFormats[f], t % 2 ? 3 : 0, 1);
                        iseam_rect rects[kMostRects];
                        const size_t n = random_rects(w, h, rects);
                        check_region(map, dmap, l, &img, rects, n, srgb, 1);
                        free(img.bytes);
                    }
    }
    iseam_device_map_destroy(dmap);
}

static void crafted_maps_random_rectangles(void** state) {
    (void)state;
    g_cases_with_work = g_cases_needing_closure = 0;
    crafted_map copies = craft_map(47, 33, 1, 3, 0, 0.3);
    random_regions_every_format(copies.map, 1, 47, 33, 6);
    iseam_stitch_map_destroy(copies.map);
    /* one wave of copies per level, sources anywhere: the device selects */
    crafted_map one_wave = craft_map(70, 45, 2, 1, 0, 0.4);
    random_regions_every_format(one_wave.map, 2, 70, 45, 6);
    iseam_stitch_map_destroy(one_wave.map);
    crafted_map mixed = craft_map(64, 40, 2, 5, 2, 0.3);
    random_regions_every_format(mixed.map, 2, 64, 40, 6);
    iseam_stitch_map_destroy(mixed.map);
    printf("crafted maps: %d cases rewrote texels, %d of them texels only the closure over waves finds\n",
           g_cases_with_work, g_cases_needing_closure);
    assert_true(g_cases_with_work > 50);
    assert_true(g_cases_needing_closure > 10);
}

static int reads(const iseam_wave_view* v, uint32_t r, uint32_t texel) {
    for (uint32_t t = v->offsets[r]; t < v->offsets[r + 1]; ++t)
        if (v->src[t] == texel) return 1;
    return 0;
}

/* 1 x 1 rectangles on a free texel that a wave-0 row reads, whose result a
 * wave-1 row reads that does not read the texel itself: only the closure
 * over waves re-applies that wave-1 row, and a full stitch changes its texel. */
static void rectangles_on_texels_later_waves_read(void** state) {
    (void)state;
    g_cases_with_work = g_cases_needing_closure = 0;
    const uint32_t w = 50, h = 30;
    crafted_map cm = craft_map(w, h, 1, 4, 2, 0.3);
    const uint32_t waves = iseam_stitch_map_level_waves(cm.map, 0);
    uint8_t* written = calloc((size_t)w * h, 1);
    iseam_wave_view v[4];
    for (uint32_t k = 0; k < waves; ++k) {
        expect_ok(iseam_stitch_map_get_wave(cm.map, 0, k, &v[k]), "wave");
        for (uint32_t r = 0; r < v[k].rows; ++r) written[v[k].dst[r]] = 1;
    }
    iseam_device_map* dmap = NULL;
    if (g_runtime) expect_ok(iseam_runtime_upload(g_runtime, cm.map, &dmap), "iseam_runtime_upload");
    int chains = 0, carried = 0;
    for (uint32_t r0 = 0; r0 < v[0].rows && chains < 30; ++r0) {
        const uint32_t s0 = v[0].src[v[0].offsets[r0]];
        if (written[s0]) continue;
        int chain = 0;
        for (uint32_t r1 = 0; r1 < v[1].rows && !chain; ++r1)
            chain = reads(&v[1], r1, v[0].dst[r0]) && !reads(&v[1], r1, s0);
        if (!chain) continue;
        ++chains;
        const iseam_rect rect = {s0 % w, s0 / w, 1, 1};
        const int before = g_cases_needing_closure;
        for (int f = 0; f < 4; ++f) {
            host_image img = host_image_new(w, h, 4, kFormats[f], 0, 1);
            check_region(cm.map, dmap, 0, &img, &rect, 1, f == 0, 1);
            free(img.bytes);
        }
        carried += g_cases_needing_closure > before;
    }
    iseam_device_map_destroy(dmap);
    iseam_stitch_map_destroy(cm.map);
    free(written);
    printf("%d rectangles on a texel read through two waves; in %d the closure carried the change on\n", chains,
           carried);
    assert_true(chains >= 20);
    assert_true(carried >= chains / 2);
}

/* Builds the model with o, checks its map has at least min_waves waves, then
 * random rectangles in every format; at least min_cases of them must rewrite
 * texels. */
static void pipeline_regions(const char* label, const model_mesh* model, const iseam_build_options* o,
                             uint32_t min_waves, int trials, int min_cases) {
    g_cases_with_work = 0;
    iseam_mesh_desc d = model_desc(model);
    iseam_atlas* atlas = NULL;
    expect_ok(iseam_atlas_build(&d, o, &atlas), "iseam_atlas_build");
    assert_true(iseam_stitch_map_level_waves(iseam_atlas_stitch_map(atlas), 0) >= min_waves);
    random_regions_every_format(iseam_atlas_stitch_map(atlas), 1, iseam_atlas_width(atlas), iseam_atlas_height(atlas),
                                trials);
    printf("%s map %ux%u: %d cases rewrote texels\n", label, iseam_atlas_width(atlas), iseam_atlas_height(atlas),
           g_cases_with_work);
    assert_true(g_cases_with_work > min_cases);
    iseam_atlas_destroy(atlas);
}

/* A map from the pipeline (one wave of copies, charts' borders), bicubic. */
static void pipeline_map_random_rectangles(void** state) {
    (void)state;
    model_mesh model;
    assert_int_equal(model_cube_sphere(5, &model), 0);
    iseam_build_options o;
    iseam_build_options_init(&o);
    o.filter = ISEAM_FILTER_BICUBIC;
    pipeline_regions("pipeline", &model, &o, 1, 4, 10);
    model_free(&model);
}

/* An adaptive build (per-facet levels 0-2): weighted rows in several waves
 * from the pipeline, so the closure over later waves on real maps. */
static void adaptive_map_random_rectangles(void** state) {
    (void)state;
    model_mesh model;
    assert_int_equal(model_cube_sphere(4, &model), 0);
    const size_t facets = model_desc(&model).facet_count;
    uint8_t* levels = malloc(facets);
    assert_non_null(levels);
    for (size_t f = 0; f < facets; ++f) levels[f] = (uint8_t)((f * 7 + f / 5) % 3);
    iseam_build_options o;
    iseam_build_options_init(&o);
    o.filter = ISEAM_FILTER_BILINEAR;
    o.facet_levels = levels;
    o.facet_level_count = facets;
    o.max_level = 2;
    pipeline_regions("adaptive", &model, &o, 2, 2, 5);
    free(levels);
    model_free(&model);
}

static void bad_rectangles_are_refused_and_the_image_untouched(void** state) {
    (void)state;
    crafted_map cm = craft_map(20, 10, 1, 2, 2, 0.3);
    host_image img = host_image_new(20, 10, 3, ISEAM_FORMAT_UINT8, 0, 1);
    uint8_t* before = malloc(img.size);
    memcpy(before, img.bytes, img.size);
    iseam_device_map* dmap = NULL;
    if (g_runtime) expect_ok(iseam_runtime_upload(g_runtime, cm.map, &dmap), "iseam_runtime_upload");
    const iseam_rect outside[3] = {{0, 0, 21, 1}, {19, 9, 1, 2}, {0xffffffffu, 0, 2, 1}};
    for (int i = 0; i < 3; ++i) {
        assert_int_equal(iseam_stitch_map_apply_region(cm.map, 0, &img.image, &outside[i], 1, NULL),
                         ISEAM_STATUS_INVALID_ARGUMENT);
        assert_non_null(strstr(iseam_last_error(), "is not inside the 20x10 image"));
        if (dmap)
            assert_int_equal(iseam_runtime_apply_region(g_runtime, dmap, 0, &img.image, &outside[i], 1, NULL),
                             ISEAM_STATUS_INVALID_ARGUMENT);
        if (dmap) {
            cl_int e = CL_SUCCESS;
            cl_mem buffer = clCreateBuffer(g_context, CL_MEM_READ_WRITE, img.size, NULL, &e);
            assert_int_equal(e, CL_SUCCESS);
            iseam_cl_image ci = {buffer, 0, 20, 10, 3, ISEAM_FORMAT_UINT8, 0};
            assert_int_equal(iseam_runtime_apply_cl_buffer_region(g_runtime, dmap, 0, &ci, &outside[i], 1, NULL),
                             ISEAM_STATUS_INVALID_ARGUMENT);
            ci.width = 21;
            assert_int_equal(iseam_runtime_apply_cl_buffer_region(g_runtime, dmap, 0, &ci, NULL, 0, NULL),
                             ISEAM_STATUS_SIZE_MISMATCH);
            clReleaseMemObject(buffer);
        }
    }
    assert_int_equal(iseam_stitch_map_apply_region(cm.map, 0, &img.image, NULL, 2, NULL),
                     ISEAM_STATUS_INVALID_ARGUMENT);
    assert_int_equal(iseam_stitch_map_apply_region(cm.map, 1, &img.image, outside, 0, NULL),
                     ISEAM_STATUS_INVALID_ARGUMENT); /* no level 1 */
    assert_int_equal(iseam_stitch_map_apply_region(NULL, 0, &img.image, outside, 0, NULL),
                     ISEAM_STATUS_INVALID_ARGUMENT);
    /* nothing dirty: nothing to do */
    expect_ok(iseam_stitch_map_apply_region(cm.map, 0, &img.image, NULL, 0, NULL), "no rects");
    const iseam_rect empty = {3, 3, 0, 5};
    expect_ok(iseam_stitch_map_apply_region(cm.map, 0, &img.image, &empty, 1, NULL), "an empty rect");
    if (dmap) expect_ok(iseam_runtime_apply_region(g_runtime, dmap, 0, &img.image, &empty, 1, NULL), "an empty rect");
    assert_memory_equal(before, img.bytes, img.size);
    /* an image of another size */
    host_image other = host_image_new(21, 10, 3, ISEAM_FORMAT_UINT8, 0, 1);
    const iseam_rect one = {0, 0, 1, 1};
    assert_int_equal(iseam_stitch_map_apply_region(cm.map, 0, &other.image, &one, 1, NULL), ISEAM_STATUS_SIZE_MISMATCH);
    if (dmap)
        assert_int_equal(iseam_runtime_apply_region(g_runtime, dmap, 0, &other.image, &one, 1, NULL),
                         ISEAM_STATUS_SIZE_MISMATCH);
    free(other.bytes);
    iseam_device_map_destroy(dmap);
    free(before);
    free(img.bytes);
    iseam_stitch_map_destroy(cm.map);
}

int main(void) {
    size_t devices = 0;
    if (iseam_device_count(&devices) == ISEAM_STATUS_OK && devices > 0) {
        expect_ok(iseam_runtime_create(NULL, &g_runtime), "iseam_runtime_create");
        iseam_runtime_info info;
        info.struct_size = sizeof info;
        expect_ok(iseam_runtime_get_info(g_runtime, &info), "iseam_runtime_get_info");
        g_context = (cl_context)info.context;
        g_queue = (cl_command_queue)info.command_queue;
    } else
        printf("no OpenCL device: the reference path only\n");
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(crafted_maps_random_rectangles),
        cmocka_unit_test(rectangles_on_texels_later_waves_read),
        cmocka_unit_test(pipeline_map_random_rectangles),
        cmocka_unit_test(adaptive_map_random_rectangles),
        cmocka_unit_test(bad_rectangles_are_refused_and_the_image_untouched),
    };
    const int failed = cmocka_run_group_tests(tests, NULL, NULL);
    iseam_runtime_destroy(g_runtime);
    return failed;
}
