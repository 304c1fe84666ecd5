/* Concurrent use (iseam.h, "Thread safety"): 8 threads at once each build a
 * different atlas (with its own inner build threads), fill it with random
 * texels, stitch it with the reference path and, where an OpenCL device
 * exists, with a runtime of its own; meanwhile every thread also reads one
 * shared atlas and map (const use of one handle from several threads),
 * partial re-stitches included.
 * Each result must equal the one computed before, alone: the same stitch map
 * bytes, the same stitched image, seam error 0. scripts/test runs this under
 * ThreadSanitizer too. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "iseam/iseam.h"
#include "models.h"

enum { kThreads = 8 };

typedef struct job {
    int index;
    model_mesh model;
    iseam_filter filter;
    /* Results: the stitch map's bytes, the stitched image (reference and OpenCL). */
    void* map_bytes;
    size_t map_size;
    uint8_t* stitched;
    uint8_t* stitched_cl;  /* NULL without a device */
    size_t image_size;
    double seam_error;
    const iseam_atlas* shared;  /* read by every thread */
    char error[512];
} job;

static int g_have_device;

static uint64_t splitmix64(uint64_t* s) {
    uint64_t z = (*s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

#define JOB_CHECK(cond, what)                                                                    \
    do {                                                                                         \
        if (!(cond)) {                                                                           \
            snprintf(j->error, sizeof j->error, "job %d: %s: %s", j->index, what, iseam_last_error()); \
            goto done;                                                                           \
        }                                                                                        \
    } while (0)

/* A partial re-stitch with the shared (adaptive, several waves) map, which
 * every thread's calls select through at once (its region index and mark
 * sets): a random image stitched, a rectangle of it changed, re-stitched in
 * the rectangle; the bytes must be a full stitch's of the changed image. */
static int shared_region_restitch(job* j) {
    const iseam_stitch_map* map = iseam_atlas_stitch_map(j->shared);
    const uint32_t w = iseam_atlas_width(j->shared), h = iseam_atlas_height(j->shared);
    const size_t bytes = (size_t)w * h * 4;
    uint8_t* part = malloc(bytes);
    uint8_t* full = malloc(bytes);
    uint64_t seed = 77 + (uint64_t)j->index;
    iseam_image image = {part, w, h, 4, ISEAM_FORMAT_UINT8, 0};
    iseam_rect r;
    size_t i;
    uint32_t x, y;
    int bad = 1;
    if (!part || !full) goto out;
    for (i = 0; i < bytes; ++i) part[i] = (uint8_t)splitmix64(&seed);
    if (iseam_stitch_map_apply(map, 0, &image, NULL) != ISEAM_STATUS_OK) goto out;
    r.width = w / 3, r.height = h / 3;
    r.x = (uint32_t)(splitmix64(&seed) % (w - r.width + 1));
    r.y = (uint32_t)(splitmix64(&seed) % (h - r.height + 1));
    for (y = r.y; y < r.y + r.height; ++y)
        for (x = r.x; x < r.x + r.width; ++x) part[((size_t)y * w + x) * 4 + (x + y) % 4] ^= 0x5a;
    memcpy(full, part, bytes);
    if (iseam_stitch_map_apply_region(map, 0, &image, &r, 1, NULL) != ISEAM_STATUS_OK) goto out;
    image.data = full;
    if (iseam_stitch_map_apply(map, 0, &image, NULL) != ISEAM_STATUS_OK) goto out;
    bad = memcmp(part, full, bytes) != 0;
out:
    free(part);
    free(full);
    return bad;
}

/* The whole use of the library by one thread; fills j's results. */
static void* run_job(void* arg) {
    job* j = (job*)arg;
    iseam_mesh_desc d = model_desc(&j->model), atlas_mesh;
    iseam_build_options o;
    iseam_atlas* atlas = NULL;
    iseam_runtime* rt = NULL;
    iseam_device_map* dmap = NULL;
    uint8_t* pixels = NULL;
    uint64_t seed = 1000 + (uint64_t)j->index;
    iseam_image image;
    iseam_seam_error_result err;
    iseam_stitch_map_info info;
    size_t i;
    char* report;

    iseam_build_options_init(&o);
    o.filter = j->filter;
    o.threads = 2;
    JOB_CHECK(iseam_atlas_build(&d, &o, &atlas) == ISEAM_STATUS_OK, "build");
    JOB_CHECK(iseam_stitch_map_save_memory(iseam_atlas_stitch_map(atlas), &j->map_bytes, &j->map_size) ==
                  ISEAM_STATUS_OK, "save");
    j->image_size = (size_t)iseam_atlas_width(atlas) * iseam_atlas_height(atlas) * 4;
    pixels = malloc(j->image_size);
    j->stitched = malloc(j->image_size);
    JOB_CHECK(pixels && j->stitched, "malloc");
    for (i = 0; i < j->image_size; ++i) pixels[i] = (uint8_t)splitmix64(&seed);
    memcpy(j->stitched, pixels, j->image_size);
    image.data = j->stitched;
    image.width = iseam_atlas_width(atlas);
    image.height = iseam_atlas_height(atlas);
    image.channels = 4;
    image.format = ISEAM_FORMAT_UINT8;
    image.row_pitch = 0;
    JOB_CHECK(iseam_stitch_map_apply(iseam_atlas_stitch_map(atlas), 0, &image, NULL) == ISEAM_STATUS_OK, "apply");
    JOB_CHECK(iseam_atlas_get_mesh(atlas, &atlas_mesh) == ISEAM_STATUS_OK, "mesh");
    JOB_CHECK(iseam_seam_error(&atlas_mesh, &image, j->filter, NULL, &err) == ISEAM_STATUS_OK, "seam error");
    j->seam_error = err.max_error;

    if (g_have_device) {
        j->stitched_cl = malloc(j->image_size);
        JOB_CHECK(j->stitched_cl != NULL, "malloc");
        memcpy(j->stitched_cl, pixels, j->image_size);
        image.data = j->stitched_cl;
        JOB_CHECK(iseam_runtime_create(NULL, &rt) == ISEAM_STATUS_OK, "runtime");
        JOB_CHECK(iseam_runtime_upload(rt, iseam_atlas_stitch_map(atlas), &dmap) == ISEAM_STATUS_OK, "upload");
        JOB_CHECK(iseam_runtime_apply(rt, dmap, 0, &image, NULL) == ISEAM_STATUS_OK, "runtime apply");
    }

    /* Const use of the shared handle, concurrently with the other threads. */
    info.struct_size = sizeof info;
    JOB_CHECK(iseam_stitch_map_get_info(iseam_atlas_stitch_map(j->shared), &info) == ISEAM_STATUS_OK, "info");
    JOB_CHECK(info.width == iseam_atlas_width(j->shared), "shared width");
    report = iseam_atlas_report_json(j->shared);
    JOB_CHECK(report != NULL, "shared report");
    iseam_free(report);
    JOB_CHECK(shared_region_restitch(j) == 0, "shared region re-stitch");

done:
    iseam_device_map_destroy(dmap);
    iseam_runtime_destroy(rt);
    iseam_atlas_destroy(atlas);
    free(pixels);
    return NULL;
}

static void make_jobs(job* jobs, const iseam_atlas* shared) {
    static const iseam_filter filters[4] = {ISEAM_FILTER_NEAREST, ISEAM_FILTER_BILINEAR, ISEAM_FILTER_BIQUADRATIC,
                                            ISEAM_FILTER_BICUBIC};
    int t;
    memset(jobs, 0, sizeof(job) * kThreads);
    for (t = 0; t < kThreads; ++t) {
        jobs[t].index = t;
        jobs[t].filter = filters[t % 4];
        jobs[t].shared = shared;
        if (t % 2 == 0)
            assert_int_equal(model_cube_sphere(2 + (uint32_t)t, &jobs[t].model), 0);
        else
            assert_int_equal(model_torus(6 + (uint32_t)t, 4 + (uint32_t)t, &jobs[t].model), 0);
    }
}

static void free_jobs(job* jobs) {
    int t;
    for (t = 0; t < kThreads; ++t) {
        model_free(&jobs[t].model);
        iseam_free(jobs[t].map_bytes);
        free(jobs[t].stitched);
        free(jobs[t].stitched_cl);
    }
}

static void eight_threads_build_and_stitch_as_one_would_alone(void** state) {
    job alone[kThreads], together[kThreads];
    pthread_t threads[kThreads];
    model_mesh shared_model;
    iseam_mesh_desc shared_desc;
    iseam_build_options shared_options;
    uint8_t* shared_levels;
    iseam_atlas* shared = NULL;
    int t;
    (void)state;
    assert_int_equal(model_cube_sphere(3, &shared_model), 0);
    shared_desc = model_desc(&shared_model);
    /* levels 0-2: weighted rows in several waves (the region calls' marks) */
    shared_levels = malloc(shared_desc.facet_count);
    assert_non_null(shared_levels);
    for (t = 0; t < (int)shared_desc.facet_count; ++t) shared_levels[t] = (uint8_t)((t * 7 + t / 5) % 3);
    iseam_build_options_init(&shared_options);
    shared_options.facet_levels = shared_levels;
    shared_options.facet_level_count = shared_desc.facet_count;
    shared_options.max_level = 2;
    assert_int_equal(iseam_atlas_build(&shared_desc, &shared_options, &shared), ISEAM_STATUS_OK);
    assert_true(iseam_stitch_map_level_waves(iseam_atlas_stitch_map(shared), 0) > 1);

    make_jobs(alone, shared);
    make_jobs(together, shared);
    for (t = 0; t < kThreads; ++t) {
        run_job(&alone[t]);
        if (alone[t].error[0]) fail_msg("%s", alone[t].error);
    }
    for (t = 0; t < kThreads; ++t) assert_int_equal(pthread_create(&threads[t], NULL, run_job, &together[t]), 0);
    for (t = 0; t < kThreads; ++t) assert_int_equal(pthread_join(threads[t], NULL), 0);
    for (t = 0; t < kThreads; ++t) {
        const job* a = &alone[t];
        const job* b = &together[t];
        if (b->error[0]) fail_msg("%s", b->error);
        assert_int_equal(a->map_size, b->map_size);
        assert_memory_equal(a->map_bytes, b->map_bytes, a->map_size);
        assert_int_equal(a->image_size, b->image_size);
        assert_memory_equal(a->stitched, b->stitched, a->image_size);
        assert_true(b->seam_error == 0.0);
        if (g_have_device) assert_memory_equal(b->stitched_cl, b->stitched, b->image_size);
    }
    printf("%d threads: builds, stitch maps and stitched images equal to one thread's%s\n", kThreads,
           g_have_device ? "; OpenCL runtimes equal to the reference" : " (no OpenCL device: reference only)");
    free_jobs(alone);
    free_jobs(together);
    iseam_atlas_destroy(shared);
    model_free(&shared_model);
    free(shared_levels);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(eight_threads_build_and_stitch_as_one_would_alone),
    };
    size_t devices = 0;
    g_have_device = iseam_device_count(&devices) == ISEAM_STATUS_OK && devices > 0;
    return cmocka_run_group_tests(tests, NULL, NULL);
}
