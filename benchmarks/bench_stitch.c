/* Stitch benchmark (issue "Run", DESIGN §6): memcpy bandwidth and an identity
 * gather over as many texels as the map constrains, then the OpenCL runtime
 * and the reference path on RGBA8 atlases of 1K² .. 8K². Not a test; run
 * through benchmarks/bench_stitch.sh.
 *
 * The maps are crafted like real ones: the atlas is tiled with C x C charts
 * (C = 40 gives ~10 % constrained texels, C = 16 ~ 25 %), every chart's border
 * texel is a row whose source is an inner texel of another chart, read along a
 * side of that chart (forwards or backwards, like a quarter turn), so rows and
 * their sources are coherent runs. Variant "weighted": 20 % of the rows become
 * 4-term rows (a bilinear footprint, as adaptive resolution produces) in a
 * second wave. Rows are sorted by destination, as the pipeline emits them.
 *
 *   bench_stitch [--sizes 1024,2048,...] [--chart C] [--map FILE.ism]...   the table
 *     [--cube N:K]...  also pipeline maps: a stitch map file (`iseam build`), or a cube of
 *     6 N x N quads built here at scale K without coalescing (--sizes '' for no crafted maps)
 *   bench_stitch --first-call                          runtime create + upload + first apply
 *   bench_stitch --region S [--sizes ...] [--cube N:K]... [--map F]...   partial re-stitch:
 *     an S x S dirty rectangle at random places vs a full stitch, reference and OpenCL
 *   --huge-pages: host images (CLhost, ref) on 2 MiB pages where the kernel allows it
 *     (madvise(MADV_HUGEPAGE)); the device-buffer columns are unchanged
 */
#define _DEFAULT_SOURCE /* madvise */
#define _POSIX_C_SOURCE 200112L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>

#ifndef CL_TARGET_OPENCL_VERSION
#define CL_TARGET_OPENCL_VERSION 120
#endif
#include <CL/cl.h>

#include "iseam/iseam.h"

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void die(const char* what, iseam_status s) {
    fprintf(stderr, "bench_stitch: %s: %s: %s\n", what, iseam_status_name(s), iseam_last_error());
    exit(1);
}
#define CHECK(call)                                   \
    do {                                              \
        iseam_status s_ = (call);                     \
        if (s_ != ISEAM_STATUS_OK) die(#call, s_);    \
    } while (0)
#define CL_CHECK(call)                                                        \
    do {                                                                      \
        cl_int e_ = (call);                                                   \
        if (e_ != CL_SUCCESS) {                                               \
            fprintf(stderr, "bench_stitch: %s: OpenCL error %d\n", #call, e_); \
            exit(1);                                                          \
        }                                                                     \
    } while (0)

static uint64_t rng_state = 88172645463325252ull;
static uint32_t rng(void) {
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (uint32_t)(rng_state >> 11);
}

/* Best time of a loop: f() repeated until `budget` seconds or `max` runs
 * have passed (at least 3). The best, not the median: this machine is shared,
 * and other processes only ever add time. */
typedef void (*timed_fn)(void* ctx);
static double best_time(timed_fn f, void* ctx, double budget, int max) {
    double t[64];
    int n = 0;
    const double start = now();
    while (n < 3 || (n < max && n < 64 && now() - start < budget)) {
        const double t0 = now();
        f(ctx);
        t[n++] = now() - t0;
    }
    for (int i = 1; i < n; ++i)
        for (int j = i; j > 0 && t[j] < t[j - 1]; --j) {
            const double x = t[j];
            t[j] = t[j - 1];
            t[j - 1] = x;
        }
    return t[0];
}

/* Median over `pairs` rounds of f then g, each timed alone, of time(f) /
 * time(g). The load of this shared machine drifts within seconds; a ratio
 * of two calls made one right after the other is far steadier than one of
 * best times taken seconds apart. */
static int cmp_double(const void* a, const void* b);
static double paired_ratio(timed_fn f, void* fc, timed_fn g, void* gc, int pairs) {
    double r[64];
    if (pairs > 64) pairs = 64;
    for (int i = 0; i < pairs; ++i) {
        double t0 = now();
        f(fc);
        const double tf = now() - t0;
        t0 = now();
        g(gc);
        r[i] = tf / (now() - t0);
    }
    qsort(r, (size_t)pairs, sizeof *r, cmp_double);
    return pairs % 2 ? r[pairs / 2] : 0.5 * (r[pairs / 2 - 1] + r[pairs / 2]);
}

/* Host images: 2 MiB aligned, on huge pages with --huge-pages (fewer TLB
 * misses for scattered texels; only a hint to the kernel). */
static int g_huge_pages;
static void* image_alloc(size_t bytes) {
    const size_t huge = (size_t)1 << 21, rounded = (bytes + huge - 1) / huge * huge;
    void* p = NULL;
    if (posix_memalign(&p, huge, rounded) != 0) {
        fprintf(stderr, "bench_stitch: out of memory (%zu bytes)\n", rounded);
        exit(1);
    }
    if (g_huge_pages) madvise(p, rounded, MADV_HUGEPAGE);
    return p;
}

/* ----------------------------------------------------------- crafted maps */

typedef struct wave_buf {
    uint32_t *dst, *offsets, *src;
    float* weights;
    uint32_t rows, terms, cap_rows, cap_terms;
} wave_buf;

static void wave_push(wave_buf* w, uint32_t dst, uint32_t n, const uint32_t* src, const float* weights) {
    if (w->rows + 1 >= w->cap_rows) {
        w->cap_rows = w->cap_rows ? 2 * w->cap_rows : 1024;
        w->dst = realloc(w->dst, w->cap_rows * sizeof *w->dst);
        w->offsets = realloc(w->offsets, (w->cap_rows + 1) * sizeof *w->offsets);
    }
    if (w->terms + n >= w->cap_terms) {
        w->cap_terms = w->cap_terms ? 2 * w->cap_terms + n : 1024 + n;
        w->src = realloc(w->src, w->cap_terms * sizeof *w->src);
        w->weights = realloc(w->weights, w->cap_terms * sizeof *w->weights);
    }
    if (w->rows == 0) w->offsets[0] = 0;
    w->dst[w->rows] = dst;
    for (uint32_t k = 0; k < n; ++k) {
        w->src[w->terms + k] = src[k];
        w->weights[w->terms + k] = weights[k];
    }
    w->terms += n;
    w->offsets[++w->rows] = w->terms;
}

static iseam_wave_view wave_view(const wave_buf* w) {
    iseam_wave_view v = {w->rows, w->terms, w->dst, w->offsets, w->src, w->weights};
    return v;
}

static void wave_free(wave_buf* w) {
    free(w->dst);
    free(w->offsets);
    free(w->src);
    free(w->weights);
}

/* Rows in destination order, as lib/build/build_stitch_map.cpp emits them. */
static const wave_buf* g_sort_wave;
static int by_dst(const void* a, const void* b) {
    const uint32_t x = g_sort_wave->dst[*(const uint32_t*)a], y = g_sort_wave->dst[*(const uint32_t*)b];
    return x < y ? -1 : x > y;
}
static void sort_rows(wave_buf* w) {
    if (w->rows == 0) return;
    uint32_t* perm = malloc(w->rows * sizeof *perm);
    for (uint32_t r = 0; r < w->rows; ++r) perm[r] = r;
    g_sort_wave = w;
    qsort(perm, w->rows, sizeof *perm, by_dst);
    wave_buf out = {0};
    for (uint32_t r = 0; r < w->rows; ++r) {
        const uint32_t k0 = w->offsets[perm[r]], k1 = w->offsets[perm[r] + 1];
        wave_push(&out, w->dst[perm[r]], k1 - k0, w->src + k0, w->weights + k0);
    }
    free(perm);
    wave_free(w);
    *w = out;
}

/* Border texels of C x C charts tiling a size x size atlas; weighted != 0
 * moves every fifth row into a second wave of 4-term rows. */
static iseam_stitch_map* chart_map(uint32_t size, uint32_t c, int weighted, uint64_t* rows_out) {
    wave_buf w0 = {0}, w1 = {0};
    const uint32_t charts = size / c;
    const float one = 1.0f, quarter[4] = {0.25f, 0.25f, 0.25f, 0.25f};
    uint32_t count = 0;
    for (uint32_t cy = 0; cy < charts; ++cy)
        for (uint32_t cx = 0; cx < charts; ++cx) {
            /* border texels in order around the chart, 4 sides of c - 1 */
            for (uint32_t side = 0; side < 4; ++side) {
                /* the source: a side of another chart, 2 texels inside, forwards or backwards */
                const uint32_t ox = rng() % charts, oy = rng() % charts, oside = rng() % 4, rev = rng() % 2;
                for (uint32_t t = 0; t < c - 1; ++t) {
                    uint32_t x, y;
                    switch (side) {
                        case 0: x = t, y = 0; break;
                        case 1: x = c - 1, y = t; break;
                        case 2: x = c - 1 - t, y = c - 1; break;
                        default: x = 0, y = c - 1 - t; break;
                    }
                    const uint32_t dst = (cy * c + y) * size + cx * c + x;
                    const uint32_t u = 2 + (rev ? c - 6 - (t * (c - 5)) / (c - 1) : (t * (c - 5)) / (c - 1));
                    uint32_t sx, sy;
                    switch (oside) {
                        case 0: sx = u, sy = 2; break;
                        case 1: sx = c - 3, sy = u; break;
                        case 2: sx = u, sy = c - 3; break;
                        default: sx = 2, sy = u; break;
                    }
                    const uint32_t src = (oy * c + sy) * size + ox * c + sx;
                    if (weighted && count % 5 == 4) {
                        const uint32_t s4[4] = {src, src + 1, src + size, src + size + 1};
                        wave_push(&w1, dst, 4, s4, quarter);
                    } else {
                        wave_push(&w0, dst, 1, &src, &one);
                    }
                    ++count;
                }
            }
        }
    sort_rows(&w0);
    sort_rows(&w1);
    iseam_wave_view views[2] = {wave_view(&w0), wave_view(&w1)};
    const uint32_t nwaves = weighted ? 2 : 1;
    iseam_stitch_map* map = NULL;
    CHECK(iseam_stitch_map_create(ISEAM_FILTER_BILINEAR, size, size, 1, &nwaves, views, &map));
    *rows_out = count;
    wave_free(&w0);
    wave_free(&w1);
    return map;
}

/* `waves` waves of one copy row each: the fixed cost per call and per wave. */
static iseam_stitch_map* tiny_map(uint32_t size, uint32_t waves) {
    uint32_t* dst = malloc(waves * sizeof *dst);
    uint32_t* src = malloc(waves * sizeof *src);
    uint32_t offsets[2] = {0, 1};
    float one = 1.0f;
    iseam_wave_view* views = malloc(waves * sizeof *views);
    for (uint32_t k = 0; k < waves; ++k) {
        dst[k] = k + 1;
        src[k] = k; /* reads what the previous wave wrote: a real chain */
        iseam_wave_view v = {1, 1, &dst[k], offsets, &src[k], &one};
        views[k] = v;
    }
    iseam_stitch_map* map = NULL;
    CHECK(iseam_stitch_map_create(ISEAM_FILTER_BILINEAR, size, size, 1, &waves, views, &map));
    free(dst);
    free(src);
    free(views);
    return map;
}

/* A pipeline map: a cube of 6 N x N quads (a pure quad mesh, so a GPP)
 * built by iseam_atlas_build at scale K without coalescing, so every facet is
 * a chart and the map has the texel statistics of a many-chart atlas. */
static iseam_stitch_map* cube_map(uint32_t n, uint32_t scale, double* seconds) {
    const uint32_t side = n + 1;
    int32_t* id = malloc((size_t)side * side * side * sizeof *id);
    for (size_t i = 0; i < (size_t)side * side * side; ++i) id[i] = -1;
    double* positions = malloc((size_t)6 * side * side * 3 * sizeof *positions);
    uint32_t* corners = malloc((size_t)6 * n * n * 4 * sizeof *corners);
    uint32_t* sizes = malloc((size_t)6 * n * n * sizeof *sizes);
    size_t nv = 0, nf = 0;
    static const int axes[6][3] = {{0, 1, 2}, {0, 1, 2}, {1, 2, 0}, {1, 2, 0}, {2, 0, 1}, {2, 0, 1}};
    for (int face = 0; face < 6; ++face) {
        const uint32_t level = face % 2 ? n : 0;
        uint32_t* grid = malloc((size_t)side * side * sizeof *grid);
        for (uint32_t i = 0; i <= n; ++i)
            for (uint32_t j = 0; j <= n; ++j) {
                uint32_t q[3];
                q[axes[face][0]] = i;
                q[axes[face][1]] = j;
                q[axes[face][2]] = level;
                const size_t key = ((size_t)q[0] * side + q[1]) * side + q[2];
                if (id[key] < 0) {
                    id[key] = (int32_t)nv;
                    for (int a = 0; a < 3; ++a) positions[3 * nv + a] = -1.0 + 2.0 * q[a] / n;
                    ++nv;
                }
                grid[i * side + j] = (uint32_t)id[key];
            }
        for (uint32_t i = 0; i < n; ++i)
            for (uint32_t j = 0; j < n; ++j) {
                uint32_t* c = corners + 4 * nf;
                c[0] = grid[i * side + j];
                c[2] = grid[(i + 1) * side + j + 1];
                /* counter-clockwise seen from outside */
                c[1] = face % 2 ? grid[(i + 1) * side + j] : grid[i * side + j + 1];
                c[3] = face % 2 ? grid[i * side + j + 1] : grid[(i + 1) * side + j];
                sizes[nf++] = 4;
            }
        free(grid);
    }
    iseam_mesh_desc desc;
    iseam_mesh_desc_init(&desc);
    desc.positions = positions;
    desc.vertex_count = nv;
    desc.facet_sizes = sizes;
    desc.corners = corners;
    desc.facet_count = nf;
    iseam_build_options o;
    iseam_build_options_init(&o);
    o.scale = scale;
    o.coalesce = 0;
    iseam_atlas* atlas = NULL;
    const double t0 = now();
    CHECK(iseam_atlas_build(&desc, &o, &atlas));
    *seconds = now() - t0;
    void* bytes = NULL;
    size_t size = 0;
    CHECK(iseam_stitch_map_save_memory(iseam_atlas_stitch_map(atlas), &bytes, &size));
    iseam_stitch_map* map = NULL;
    CHECK(iseam_stitch_map_load_memory(bytes, size, &map));
    iseam_free(bytes);
    iseam_atlas_destroy(atlas);
    free(id);
    free(positions);
    free(corners);
    free(sizes);
    return map;
}

/* ------------------------------------------------------- timed functions */

typedef struct bench_ctx {
    iseam_runtime* rt;
    cl_command_queue queue;
    cl_kernel gather;
    size_t gather_global, gather_local;
    iseam_device_map* dmap;
    const iseam_stitch_map* map;
    iseam_cl_image cl_image;
    iseam_image host_image;
    uint8_t *a, *b;
    size_t bytes;
    const uint32_t* idx;
    uint32_t* pixels_out;
    const uint32_t* pixels_in;
    uint32_t n;
    const iseam_stitch_options* options; /* NULL: the defaults */
} bench_ctx;

static void run_memcpy(void* p) {
    bench_ctx* c = p;
    memcpy(c->b, c->a, c->bytes);
}
static void run_host_gather(void* p) {
    bench_ctx* c = p;
    for (uint32_t i = 0; i < c->n; ++i) c->pixels_out[i] = c->pixels_in[c->idx[i]];
}
static void run_cl_gather(void* p) {
    bench_ctx* c = p;
    CL_CHECK(clEnqueueNDRangeKernel(c->queue, c->gather, 1, NULL, &c->gather_global, &c->gather_local, 0, NULL, NULL));
    CL_CHECK(clFinish(c->queue));
}
static void run_cl_buffer(void* p) {
    bench_ctx* c = p;
    CHECK(iseam_runtime_apply_cl_buffer(c->rt, c->dmap, 0, &c->cl_image, c->options));
    CHECK(iseam_runtime_finish(c->rt));
}
static void run_cl_host(void* p) {
    bench_ctx* c = p;
    CHECK(iseam_runtime_apply(c->rt, c->dmap, 0, &c->host_image, NULL));
}
static void run_reference(void* p) {
    bench_ctx* c = p;
    CHECK(iseam_stitch_map_apply(c->map, 0, &c->host_image, NULL));
}

/* gather: the identity gather (idx[i] = i). map_gather: the map's own copy
 * rows, image[dst[i]] = image[src[i]], with no checks: the cost of the
 * access pattern alone. line_sweep: reads and writes back every 64-byte line
 * the map touches (its rows' destinations and sources), once each, in address
 * order: the least memory traffic any stitch of this map can cause on a
 * row-major image, at the most favourable order. */
static const char* kGatherSource =
    "__kernel void gather(__global uint* dst, __global const uint* src, __global const uint* idx, uint n) {\n"
    "    uint i = get_global_id(0);\n"
    "    if (i < n) dst[i] = src[idx[i]];\n"
    "}\n"
    "__kernel void map_gather(__global uint* image, __global const uint* dst, __global const uint* src, uint n) {\n"
    "    uint i = get_global_id(0);\n"
    "    if (i < n) image[dst[i]] = image[src[i]];\n"
    "}\n"
    "__kernel void line_sweep(__global uint16* image, __global const uint* lines, uint n) {\n"
    "    uint i = get_global_id(0);\n"
    "    if (i < n) { uint16 v = image[lines[i]]; v.s0 += 1u; image[lines[i]] = v; }\n"
    "}\n";

static cl_kernel make_kernel(cl_context ctx, cl_device_id dev, const char* name) {
    cl_int e;
    cl_program p = clCreateProgramWithSource(ctx, 1, &kGatherSource, NULL, &e);
    CL_CHECK(e);
    CL_CHECK(clBuildProgram(p, 1, &dev, "", NULL, NULL));
    cl_kernel k = clCreateKernel(p, name, &e);
    CL_CHECK(e);
    clReleaseProgram(p);
    return k;
}

/* ------------------------------------------------------------ first call */

static int first_call(void) {
    const double t0 = now();
    iseam_runtime* rt = NULL;
    CHECK(iseam_runtime_create(NULL, &rt));
    const double t1 = now();
    uint64_t rows;
    iseam_stitch_map* map = chart_map(1024, 40, 0, &rows);
    const double t2 = now();
    iseam_device_map* dmap = NULL;
    CHECK(iseam_runtime_upload(rt, map, &dmap));
    const double t3 = now();
    const size_t bytes = 1024u * 1024u * 4u;
    uint8_t* img = malloc(bytes);
    for (size_t i = 0; i < bytes; ++i) img[i] = (uint8_t)rng();
    iseam_image image = {img, 1024, 1024, 4, ISEAM_FORMAT_UINT8, 0};
    CHECK(iseam_runtime_apply(rt, dmap, 0, &image, NULL));
    const double t4 = now();
    CHECK(iseam_runtime_apply(rt, dmap, 0, &image, NULL));
    const double t5 = now();
    /* a second runtime on the same context: the library's own program cache */
    iseam_runtime_info info;
    info.struct_size = sizeof info;
    CHECK(iseam_runtime_get_info(rt, &info));
    iseam_runtime* rt2 = NULL;
    const double t6 = now();
    CHECK(iseam_runtime_create_from_cl(info.context, info.command_queue, &rt2));
    const double t7 = now();
    iseam_runtime_info info2;
    info2.struct_size = sizeof info2;
    CHECK(iseam_runtime_get_info(rt2, &info2));
    printf("first_call device=\"%s\" create_ms=%.1f upload_ms=%.2f first_apply_ms=%.2f second_apply_ms=%.2f "
           "same_context_create_ms=%.2f reused=%d builds=%llu\n",
           info.device.name, 1e3 * (t1 - t0), 1e3 * (t3 - t2), 1e3 * (t4 - t3), 1e3 * (t5 - t4), 1e3 * (t7 - t6),
           info2.program_reused, (unsigned long long)info2.program_builds);
    iseam_runtime_destroy(rt2);
    iseam_device_map_destroy(dmap);
    iseam_stitch_map_destroy(map);
    iseam_runtime_destroy(rt);
    free(img);
    return 0;
}

/* The distinct 64-byte lines (16 RGBA8 texels) the map's rows write or
 * read, in address order. */
static int cmp_u32(const void* a, const void* b) {
    const uint32_t x = *(const uint32_t*)a, y = *(const uint32_t*)b;
    return x < y ? -1 : x > y;
}
static uint32_t* touched_lines(const iseam_stitch_map* map, uint32_t* count) {
    iseam_stitch_map_info mi;
    mi.struct_size = sizeof mi;
    CHECK(iseam_stitch_map_get_info(map, &mi));
    uint32_t* lines = malloc((mi.rows + mi.terms + 1) * sizeof *lines);
    size_t n = 0;
    for (uint32_t k = 0; k < iseam_stitch_map_level_waves(map, 0); ++k) {
        iseam_wave_view v;
        CHECK(iseam_stitch_map_get_wave(map, 0, k, &v));
        for (uint32_t r = 0; r < v.rows; ++r) lines[n++] = v.dst[r] / 16;
        for (uint32_t t = 0; t < v.terms; ++t) lines[n++] = v.src[t] / 16;
    }
    qsort(lines, n, sizeof *lines, cmp_u32);
    size_t d = 0;
    for (size_t i = 0; i < n; ++i)
        if (d == 0 || lines[i] != lines[d - 1]) lines[d++] = lines[i];
    *count = (uint32_t)d;
    return lines;
}

/* One table row: the baselines and the three stitch paths on an RGBA8 image
 * of the map's size. */
typedef struct bench_env {
    iseam_runtime* rt;
    cl_context ctx;
    cl_command_queue queue;
    cl_kernel gather, map_gather, line_sweep;
} bench_env;

static void bench_map(const bench_env* env, const char* label, const iseam_stitch_map* map) {
    iseam_stitch_map_info mi;
    mi.struct_size = sizeof mi;
    CHECK(iseam_stitch_map_get_info(map, &mi));
    const uint32_t w = mi.width, h = mi.height;
    const uint64_t rows = mi.rows;
    const size_t texels = (size_t)w * h, bytes = texels * 4;
    const int copies_only = mi.terms == mi.rows && mi.waves == 1;
    cl_context ctx = env->ctx;
    bench_ctx c;
    memset(&c, 0, sizeof c);
    c.rt = env->rt;
    c.queue = env->queue;
    c.gather = env->gather;
    c.map = map;
    c.a = image_alloc(bytes);
    c.b = image_alloc(bytes);
    for (size_t i = 0; i < bytes; ++i) c.a[i] = (uint8_t)rng();
    memcpy(c.b, c.a, bytes);
    c.bytes = bytes;
    const double t_memcpy = best_time(run_memcpy, &c, 0.3, 20);
    const double budget = 0.4;
    c.n = (uint32_t)rows;
    /* identity gather over as many texels as the map has rows */
    uint32_t* idx = malloc(rows * sizeof *idx);
    for (uint32_t i = 0; i < rows; ++i) idx[i] = i;
    c.idx = idx;
    c.pixels_in = (const uint32_t*)c.a;
    c.pixels_out = (uint32_t*)c.b;
    const double t_hgather = best_time(run_host_gather, &c, 0.3, 20);
    cl_int e;
    cl_mem g_src = clCreateBuffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, rows * 4, c.a, &e);
    CL_CHECK(e);
    cl_mem g_dst = clCreateBuffer(ctx, CL_MEM_WRITE_ONLY, rows * 4, NULL, &e);
    CL_CHECK(e);
    cl_mem g_idx = clCreateBuffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, rows * 4, idx, &e);
    CL_CHECK(e);
    cl_uint n = (cl_uint)rows;
    CL_CHECK(clSetKernelArg(env->gather, 0, sizeof g_dst, &g_dst));
    CL_CHECK(clSetKernelArg(env->gather, 1, sizeof g_src, &g_src));
    CL_CHECK(clSetKernelArg(env->gather, 2, sizeof g_idx, &g_idx));
    CL_CHECK(clSetKernelArg(env->gather, 3, sizeof n, &n));
    c.gather_local = 256;
    c.gather_global = (rows + 255) / 256 * 256;
    run_cl_gather(&c); /* warm */
    const double t_cgather = best_time(run_cl_gather, &c, 0.3, 20);

    /* the copy rows' own pattern without checks (one wave of copies only) */
    double t_mgather = 0;
    /* whole 64-byte lines, for line_sweep (c.a is 2 MiB-rounded) */
    cl_mem image = clCreateBuffer(ctx, CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR, (bytes + 63) / 64 * 64, c.a, &e);
    CL_CHECK(e);
    if (copies_only) {
        iseam_wave_view wv;
        CHECK(iseam_stitch_map_get_wave(map, 0, 0, &wv));
        cl_mem m_dst = clCreateBuffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, rows * 4, (void*)wv.dst, &e);
        CL_CHECK(e);
        cl_mem m_src = clCreateBuffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, rows * 4, (void*)wv.src, &e);
        CL_CHECK(e);
        CL_CHECK(clSetKernelArg(env->map_gather, 0, sizeof image, &image));
        CL_CHECK(clSetKernelArg(env->map_gather, 1, sizeof m_dst, &m_dst));
        CL_CHECK(clSetKernelArg(env->map_gather, 2, sizeof m_src, &m_src));
        CL_CHECK(clSetKernelArg(env->map_gather, 3, sizeof n, &n));
        bench_ctx mc = c;
        mc.gather = env->map_gather;
        run_cl_gather(&mc);
        t_mgather = best_time(run_cl_gather, &mc, 0.3, 20);
        clReleaseMemObject(m_dst);
        clReleaseMemObject(m_src);
    }

    /* the touched lines, each once, in address order */
    uint32_t nlines = 0;
    uint32_t* lines = touched_lines(map, &nlines);
    cl_mem m_lines = clCreateBuffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, nlines * 4, lines, &e);
    CL_CHECK(e);
    CL_CHECK(clSetKernelArg(env->line_sweep, 0, sizeof image, &image));
    CL_CHECK(clSetKernelArg(env->line_sweep, 1, sizeof m_lines, &m_lines));
    CL_CHECK(clSetKernelArg(env->line_sweep, 2, sizeof nlines, &nlines));
    bench_ctx sc = c;
    sc.gather = env->line_sweep;
    sc.gather_global = (nlines + 255) / 256 * 256;
    run_cl_gather(&sc);
    const double t_sweep = best_time(run_cl_gather, &sc, 0.3, 20);

    /* OpenCL stitch on a device buffer (the per-frame path) */
    CHECK(iseam_runtime_upload(env->rt, map, &c.dmap));
    iseam_cl_image ci = {image, 0, w, h, 4, ISEAM_FORMAT_UINT8, 0};
    c.cl_image = ci;
    run_cl_buffer(&c);
    const double t_cl = best_time(run_cl_buffer, &c, budget, 30);
    const double per_sweep = paired_ratio(run_cl_gather, &sc, run_cl_buffer, &c, 15);  /* t_sweep / t_cl */
    clReleaseMemObject(m_lines);
    free(lines);
    /* OpenCL stitch on host memory */
    iseam_image hi = {c.b, w, h, 4, ISEAM_FORMAT_UINT8, 0};
    c.host_image = hi;
    run_cl_host(&c);
    const double t_clhost = best_time(run_cl_host, &c, budget, 30);
    /* the reference path on the same host image */
    const double t_ref = best_time(run_reference, &c, budget, 30);

    const double r_cl = rows / t_cl, r_ref = rows / t_ref;
    const double r_cg = rows / t_cgather, r_hg = rows / t_hgather, r_sw = rows / t_sweep;
    char mg[16] = "-", mr[16] = "-", size[24];
    if (t_mgather > 0) {
        snprintf(mg, sizeof mg, "%.1f", rows / t_mgather / 1e6);
        snprintf(mr, sizeof mr, "%.2f", t_mgather / t_cl);
    }
    snprintf(size, sizeof size, "%ux%u", w, h);
    printf("%-9s %-8s %8llu %4.1f %2u %4.2f | %6.2f %8.1f %8.1f %8s %8.1f %5.2f | %7.3f %8.1f %5.2f %5s %5.2f %8.3f | "
           "%7.3f %8.1f %5.2f\n",
           size, label, (unsigned long long)rows, 100.0 * rows / texels, mi.waves, (double)nlines / rows,
           2.0 * bytes / t_memcpy / 1e9, r_cg / 1e6, r_hg / 1e6, mg, r_sw / 1e6, r_sw / r_cg, 1e3 * t_cl, r_cl / 1e6,
           r_cl / r_cg, mr, per_sweep, 1e3 * t_clhost, 1e3 * t_ref, r_ref / 1e6, r_ref / r_hg);
    fflush(stdout);
    clReleaseMemObject(image);
    clReleaseMemObject(g_src);
    clReleaseMemObject(g_dst);
    clReleaseMemObject(g_idx);
    iseam_device_map_destroy(c.dmap);
    free(idx);
    free(c.a);
    free(c.b);
}

/* The weighted crafted map against the copies map of the same size (the
 * same rows, every fifth one a 4-term row in a second wave there), on the device
 * buffer path: out[0], out[1] the best times in ms, out[2] the paired ratio
 * of their rates (= t_copies / t_weighted, the rows being the same); out[3],
 * out[4] the same for the weighted map stitched with sRGB colour. */
static void weighted_pair(const bench_env* env, const iseam_stitch_map* copies, const iseam_stitch_map* weighted,
                          double out[5]) {
    iseam_stitch_map_info mi;
    mi.struct_size = sizeof mi;
    CHECK(iseam_stitch_map_get_info(copies, &mi));
    const size_t bytes = (size_t)mi.width * mi.height * 4;
    uint8_t* pixels = image_alloc(bytes);
    for (size_t i = 0; i < bytes; ++i) pixels[i] = (uint8_t)rng();
    cl_int e;
    cl_mem image = clCreateBuffer(env->ctx, CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR, bytes, pixels, &e);
    CL_CHECK(e);
    bench_ctx c[2];
    const iseam_stitch_map* maps[2] = {copies, weighted};
    for (int i = 0; i < 2; ++i) {
        memset(&c[i], 0, sizeof c[i]);
        c[i].rt = env->rt;
        c[i].map = maps[i];
        iseam_cl_image ci = {image, 0, mi.width, mi.height, 4, ISEAM_FORMAT_UINT8, 0};
        c[i].cl_image = ci;
        CHECK(iseam_runtime_upload(env->rt, maps[i], &c[i].dmap));
        run_cl_buffer(&c[i]);
    }
    out[0] = 1e3 * best_time(run_cl_buffer, &c[0], 0.3, 30);
    out[1] = 1e3 * best_time(run_cl_buffer, &c[1], 0.3, 30);
    out[2] = paired_ratio(run_cl_buffer, &c[0], run_cl_buffer, &c[1], 15);
    iseam_stitch_options srgb;
    iseam_stitch_options_init(&srgb);
    srgb.srgb = 1;
    c[1].options = &srgb;
    run_cl_buffer(&c[1]);
    out[3] = 1e3 * best_time(run_cl_buffer, &c[1], 0.3, 30);
    out[4] = paired_ratio(run_cl_buffer, &c[0], run_cl_buffer, &c[1], 15);
    for (int i = 0; i < 2; ++i) iseam_device_map_destroy(c[i].dmap);
    clReleaseMemObject(image);
    free(pixels);
}

/* ------------------------------------------------------- partial re-stitch */

static int cmp_double(const void* a, const void* b) {
    const double x = *(const double*)a, y = *(const double*)b;
    return x < y ? -1 : x > y;
}
static double median(double* t, int n) {
    qsort(t, (size_t)n, sizeof *t, cmp_double);
    return n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
}

/* Rows of level 0 whose destination lies in r: a lower bound on the rows a
 * region call applies (the closure adds readers), shown to size the work. */
static uint64_t rows_with_dst_in(const iseam_stitch_map* map, uint32_t width, const iseam_rect* r) {
    uint64_t n = 0;
    for (uint32_t k = 0; k < iseam_stitch_map_level_waves(map, 0); ++k) {
        iseam_wave_view v;
        CHECK(iseam_stitch_map_get_wave(map, 0, k, &v));
        for (uint32_t i = 0; i < v.rows; ++i) {
            const uint32_t x = v.dst[i] % width, y = v.dst[i] / width;
            n += x - r->x < r->width && y - r->y < r->height;
        }
    }
    return n;
}

/* Full stitch (median of 9) vs an S x S rectangle at 15 random places
 * (median, each call timed alone), on the host (iseam_stitch_map_apply_region;
 * iseam_runtime_apply_region is the same code) and on the device for an image
 * in a cl_mem buffer (iseam_runtime_apply_cl_buffer_region + finish); "first"
 * is the first region call on a fresh handle, which builds the level's index. */
static void bench_region(iseam_runtime* rt, cl_context ctx, const char* label, const iseam_stitch_map* map,
                         uint32_t s) {
    iseam_stitch_map_info mi;
    mi.struct_size = sizeof mi;
    CHECK(iseam_stitch_map_get_info(map, &mi));
    const uint32_t w = mi.width, h = mi.height, side = s < w && s < h ? s : (w < h ? w : h);
    const size_t bytes = (size_t)w * h * 4;
    uint8_t* pixels = image_alloc(bytes);
    for (size_t i = 0; i < bytes; ++i) pixels[i] = (uint8_t)rng();
    iseam_image img = {pixels, w, h, 4, ISEAM_FORMAT_UINT8, 0};
    cl_int e;
    cl_mem buffer = clCreateBuffer(ctx, CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR, bytes, pixels, &e);
    CL_CHECK(e);
    iseam_cl_image ci = {buffer, 0, w, h, 4, ISEAM_FORMAT_UINT8, 0};
    /* fresh copies of the map, so that their indices are not built yet */
    void* blob = NULL;
    size_t blob_size = 0;
    CHECK(iseam_stitch_map_save_memory(map, &blob, &blob_size));
    iseam_stitch_map* fresh = NULL;
    CHECK(iseam_stitch_map_load_memory(blob, blob_size, &fresh));
    iseam_free(blob);
    iseam_device_map* dmap = NULL;
    CHECK(iseam_runtime_upload(rt, fresh, &dmap));
    CHECK(iseam_runtime_apply_cl_buffer(rt, dmap, 0, &ci, NULL)); /* warm the kernels */
    CHECK(iseam_runtime_finish(rt));

    double full_ref[9], full_cl[9], part_ref[15], part_cl[15], rows[15];
    for (int i = 0; i < 9; ++i) {
        double t0 = now();
        CHECK(iseam_stitch_map_apply(fresh, 0, &img, NULL));
        full_ref[i] = now() - t0;
        t0 = now();
        CHECK(iseam_runtime_apply_cl_buffer(rt, dmap, 0, &ci, NULL));
        CHECK(iseam_runtime_finish(rt));
        full_cl[i] = now() - t0;
    }
    iseam_rect places[15];
    for (int i = 0; i < 15; ++i) {
        const iseam_rect r = {rng() % (w - side + 1), rng() % (h - side + 1), side, side};
        places[i] = r;
        rows[i] = (double)rows_with_dst_in(fresh, w, &r);
    }
    /* each path on its own, as a paint tool calls one per frame */
    for (int i = 0; i < 15; ++i) {
        const double t0 = now();
        CHECK(iseam_stitch_map_apply_region(fresh, 0, &img, &places[i], 1, NULL));
        part_ref[i] = now() - t0;
    }
    for (int i = 0; i < 15; ++i) {
        const double t0 = now();
        CHECK(iseam_runtime_apply_cl_buffer_region(rt, dmap, 0, &ci, &places[i], 1, NULL));
        CHECK(iseam_runtime_finish(rt));
        part_cl[i] = now() - t0;
    }
    /* the runtime's floor for a region call: a 1 x 1 rectangle at the
     * destination of a random row of the first wave (a row or two to apply) */
    double one_cl[15];
    iseam_wave_view v0;
    CHECK(iseam_stitch_map_get_wave(fresh, 0, 0, &v0));
    for (int i = 0; i < 15; ++i) {
        const uint32_t d = v0.dst[rng() % v0.rows];
        const iseam_rect r = {d % w, d / w, 1, 1};
        const double t0 = now();
        CHECK(iseam_runtime_apply_cl_buffer_region(rt, dmap, 0, &ci, &r, 1, NULL));
        CHECK(iseam_runtime_finish(rt));
        one_cl[i] = now() - t0;
    }
    const double first_ref = part_ref[0], first_cl = part_cl[0];
    /* the first call of each path built its index: the median is of the others */
    const double fr = median(full_ref, 9), fc = median(full_cl, 9);
    const double pr = median(part_ref + 1, 14), pc = median(part_cl + 1, 14);
    const double oc = median(one_cl, 15);
    printf("%-9s %-18s %9llu %8.0f | %8.3f %8.2f %8.3f %6.1f%% | %8.3f %8.2f %8.3f %6.1f%% %8.3f %6.1f%%\n", "", label,
           (unsigned long long)mi.rows, median(rows, 15), fr * 1e3, first_ref * 1e3, pr * 1e3, 100.0 * pr / fr,
           fc * 1e3, first_cl * 1e3, pc * 1e3, 100.0 * pc / fc, oc * 1e3, 100.0 * oc / fc);
    iseam_device_map_destroy(dmap);
    iseam_stitch_map_destroy(fresh);
    CL_CHECK(clReleaseMemObject(buffer));
    free(pixels);
}

static int region_table(int argc, char** argv, uint32_t s) {
    iseam_runtime* rt = NULL;
    CHECK(iseam_runtime_create(NULL, &rt));
    iseam_runtime_info info;
    info.struct_size = sizeof info;
    CHECK(iseam_runtime_get_info(rt, &info));
    printf("device: %s (%s); RGBA8 images; an %ux%u dirty rectangle at 15 random places, medians; full: whole\n"
           "stitch (median of 9); first: the first region call on a fresh map, which builds the level's index;\n"
           "region: later calls; %%: region / full; dst rows: rows whose destination is in the rectangle;\n"
           "host: iseam_stitch_map_apply[_region] (iseam_runtime_apply_region runs the same code); CL buffer:\n"
           "iseam_runtime_apply_cl_buffer[_region] + finish on an image in a cl_mem; 1 row: the same call\n"
           "for a 1x1 rectangle at a row's destination (median of 15), the runtime's floor for any region call\n\n",
           info.device.name, info.device.platform, s, s);
    printf("%-9s %-18s %9s %8s | %8s %8s %8s %7s | %8s %8s %8s %7s %8s %7s\n", "", "map", "rows", "dst rows", "host",
           "first", "region", "%", "CL buf", "first", "region", "%", "1 row", "%");
    printf("%-9s %-18s %9s %8s | %8s %8s %8s %7s | %8s %8s %8s %7s %8s %7s\n", "", "", "", "", "ms", "ms", "ms", "", "ms",
           "ms", "ms", "", "ms", "");
    for (int i = 1; i < argc; ++i) {
        uint32_t n, k;
        if (!strcmp(argv[i], "--cube") && i + 1 < argc && sscanf(argv[i + 1], "%u:%u", &n, &k) == 2) {
            double seconds;
            iseam_stitch_map* map = cube_map(n, k, &seconds);
            iseam_stitch_map_info mi;
            mi.struct_size = sizeof mi;
            CHECK(iseam_stitch_map_get_info(map, &mi));
            char label[40];
            snprintf(label, sizeof label, "cube%u:%u", n, k);
            printf("%ux%u\n", mi.width, mi.height);
            bench_region(rt, info.context, label, map, s);
            iseam_stitch_map_destroy(map);
        }
        if (!strcmp(argv[i], "--map") && i + 1 < argc) {
            iseam_stitch_map* map = NULL;
            CHECK(iseam_stitch_map_load(argv[i + 1], &map));
            iseam_stitch_map_info mi;
            mi.struct_size = sizeof mi;
            CHECK(iseam_stitch_map_get_info(map, &mi));
            const char* name = strrchr(argv[i + 1], '/');
            printf("%ux%u  %s\n", mi.width, mi.height, argv[i + 1]);
            bench_region(rt, info.context, name ? name + 1 : argv[i + 1], map, s);
            iseam_stitch_map_destroy(map);
        }
        if (!strcmp(argv[i], "--sizes") && i + 1 < argc) {
            char list[256];
            snprintf(list, sizeof list, "%s", argv[i + 1]);
            for (char* t = strtok(list, ","); t; t = strtok(NULL, ",")) {
                const uint32_t size = (uint32_t)atoi(t);
                for (int weighted = 0; weighted <= 1; ++weighted) {
                    uint64_t rows = 0;
                    iseam_stitch_map* map = chart_map(size, 40, weighted, &rows);
                    printf("%ux%u\n", size, size);
                    bench_region(rt, info.context, weighted ? "weighted" : "copies", map, s);
                    iseam_stitch_map_destroy(map);
                }
            }
        }
    }
    iseam_runtime_destroy(rt);
    return 0;
}

/* ------------------------------------------------------------------ table */

int main(int argc, char** argv) {
    uint32_t sizes[8] = {1024, 2048, 4096, 8192};
    int nsizes = 4;
    uint32_t chart = 40;
    const char* maps[8];
    int nmaps = 0, ncubes = 0;
    uint32_t cubes[8][2];
    for (int i = 1; i + 1 < argc; ++i)
        if (!strcmp(argv[i], "--region")) return region_table(argc, argv, (uint32_t)atoi(argv[i + 1]));
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--cube") && i + 1 < argc && ncubes < 8 &&
            sscanf(argv[++i], "%u:%u", &cubes[ncubes][0], &cubes[ncubes][1]) == 2)
            ++ncubes;
        if (!strcmp(argv[i], "--map") && i + 1 < argc && nmaps < 8) maps[nmaps++] = argv[++i];
        if (!strcmp(argv[i], "--first-call")) return first_call();
        if (!strcmp(argv[i], "--huge-pages")) g_huge_pages = 1;
        if (!strcmp(argv[i], "--chart") && i + 1 < argc) chart = (uint32_t)atoi(argv[++i]);
        if (!strcmp(argv[i], "--sizes") && i + 1 < argc) {
            nsizes = 0;
            if (!argv[i + 1][0]) {
                ++i;
                continue;
            }
            for (char* s = strtok(argv[++i], ","); s && nsizes < 8; s = strtok(NULL, ",")) sizes[nsizes++] = (uint32_t)atoi(s);
        }
    }
    iseam_runtime* rt = NULL;
    CHECK(iseam_runtime_create(NULL, &rt));
    iseam_runtime_info info;
    info.struct_size = sizeof info;
    CHECK(iseam_runtime_get_info(rt, &info));
    cl_context ctx = info.context;
    cl_command_queue queue = info.command_queue;
    cl_device_id dev;
    CL_CHECK(clGetCommandQueueInfo(queue, CL_QUEUE_DEVICE, sizeof dev, &dev, NULL));
    cl_kernel gather = make_kernel(ctx, dev, "gather");
    cl_kernel map_gather = make_kernel(ctx, dev, "map_gather");
    cl_kernel line_sweep = make_kernel(ctx, dev, "line_sweep");
    const bench_env env = {rt, ctx, queue, gather, map_gather, line_sweep};
    printf("device: %s (%s), %u compute units; host images on %s pages\n", info.device.name, info.device.platform,
           info.device.compute_units, g_huge_pages ? "huge (madvise)" : "normal");
    printf("maps: copies/weighted: crafted, %ux%u charts, border texels constrained, rows in dst order; 'weighted'\n"
           "  = 20%% of rows as 4-term rows in a 2nd wave; cubeN:K = iseam_atlas_build of a 6xNxN quad cube at\n"
           "  scale K, one chart per facet (the pipeline's own map); wv = waves\n",
           chart, chart);
    printf("rates in million constrained texels per second (Mtex/s), best of several calls; memcpy counts bytes read\n"
           "+ written; gatherCL / gatherC: identity gather (dst[i] = src[idx[i]], idx[i] = i) over as many texels\n"
           "as rows, OpenCL on the device / C on one host thread; mapgthr: the map's copy rows as a bare OpenCL\n"
           "gather (no checks); lines/row: distinct 64-byte lines the rows write or read, per row; sweep: every\n"
           "such line read and written once in address order (the least traffic any stitch of the map causes on\n"
           "a row-major image), ceil = sweep / gatherCL, the best ratio a kernel could reach; CL:\n"
           "iseam_runtime_apply_cl_buffer + finish; ratio: CL / gatherCL and ref / gatherC; /map: CL / mapgthr;\n"
           "/swp: CL / sweep, the median of 15 ratios of a sweep and a stitch run one right after the other\n"
           "(paired_ratio: steadier than the ratio of the two best-of columns); CLhost: iseam_runtime_apply on host\n"
           "memory; ref: iseam_stitch_map_apply (one thread)\n\n");
    printf("%-9s %-8s %8s %4s %2s %4s | %6s %8s %8s %8s %8s %5s | %7s %8s %5s %5s %5s %8s | %7s %8s %5s\n", "atlas",
           "map", "rows", "rows", "wv", "line", "memcpy", "gatherCL", "gatherC", "mapgthr", "sweep", "ceil", "CL ms",
           "CL", "ratio", "/map", "/swp", "CLhost", "ref ms", "ref", "ratio");
    printf("%-9s %-8s %8s %4s %2s %4s | %6s %8s %8s %8s %8s %5s | %7s %8s %5s %5s %5s %8s | %7s %8s %5s\n", "", "",
           "", "%", "", "/row", "GB/s", "Mtex/s", "Mtex/s", "Mtex/s", "Mtex/s", "", "", "Mtex/s", "", "", "", "ms", "",
           "Mtex/s", "");

    double weighted_pairs[8][5];  /* weighted_pair's */
    for (int si = 0; si < nsizes; ++si) {
        uint64_t rows = 0;
        const uint64_t seed = rng_state; /* both maps from the same draws: the same rows and sources */
        iseam_stitch_map* copies = chart_map(sizes[si], chart, 0, &rows);
        rng_state = seed;
        iseam_stitch_map* weighted = chart_map(sizes[si], chart, 1, &rows);
        bench_map(&env, "copies", copies);
        bench_map(&env, "weighted", weighted);
        weighted_pair(&env, copies, weighted, weighted_pairs[si]);
        iseam_stitch_map_destroy(copies);
        iseam_stitch_map_destroy(weighted);
    }
    for (int m = 0; m < ncubes; ++m) {
        double seconds = 0;
        iseam_stitch_map* map = cube_map(cubes[m][0], cubes[m][1], &seconds);
        char label[32];
        snprintf(label, sizeof label, "cube%u:%u", cubes[m][0], cubes[m][1]);
        bench_map(&env, label, map);
        iseam_stitch_map_destroy(map);
    }
    for (int m = 0; m < nmaps; ++m) {
        iseam_stitch_map* map = NULL;
        CHECK(iseam_stitch_map_load(maps[m], &map));
        bench_map(&env, "pipeline", map);
        iseam_stitch_map_destroy(map);
    }

    if (nsizes > 0) {
        printf("\nweighted / copies: the crafted maps' CL rates (Mtex/s of the whole map, both maps with the same\n"
               "rows), as the median of 15 ratios of the two maps stitched one right after the other on one image;\n"
               "sRGB: the weighted map stitched with sRGB colour channels (copies are the same bytes either way)\n");
        printf("%-9s %10s %11s %6s | %11s %6s\n", "atlas", "copies ms", "weighted ms", "ratio", "sRGB ms", "ratio");
        for (int si = 0; si < nsizes; ++si)
            printf("%4ux%-4u %10.3f %11.3f %6.2f | %11.3f %6.2f\n", sizes[si], sizes[si], weighted_pairs[si][0],
                   weighted_pairs[si][1], weighted_pairs[si][2], weighted_pairs[si][3], weighted_pairs[si][4]);
    }

    /* fixed costs: one row per wave, 1 vs 17 waves, on a 1K² image */
    {
        const uint32_t size = 1024;
        const size_t bytes = (size_t)size * size * 4;
        bench_ctx c;
        memset(&c, 0, sizeof c);
        c.rt = rt;
        uint8_t* host = calloc(bytes, 1);
        cl_int e;
        cl_mem image = clCreateBuffer(ctx, CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR, bytes, host, &e);
        CL_CHECK(e);
        iseam_cl_image ci = {image, 0, size, size, 4, ISEAM_FORMAT_UINT8, 0};
        iseam_image hi = {host, size, size, 4, ISEAM_FORMAT_UINT8, 0};
        double t_buf[2], t_host[2], t_ref[2];
        const uint32_t waves[2] = {1, 17};
        for (int i = 0; i < 2; ++i) {
            iseam_stitch_map* map = tiny_map(size, waves[i]);
            CHECK(iseam_runtime_upload(rt, map, &c.dmap));
            c.map = map;
            c.cl_image = ci;
            c.host_image = hi;
            run_cl_buffer(&c);
            t_buf[i] = best_time(run_cl_buffer, &c, 0.3, 64);
            t_host[i] = best_time(run_cl_host, &c, 0.3, 64);
            t_ref[i] = best_time(run_reference, &c, 0.1, 64);
            iseam_device_map_destroy(c.dmap);
            iseam_stitch_map_destroy(map);
        }
        printf("\nfixed cost (1K² RGBA8, one row per wave; best of up to 64 calls):\n");
        printf("  OpenCL, device buffer + finish: %8.1f us per call (1 wave), %6.1f us per extra wave\n",
               1e6 * t_buf[0], 1e6 * (t_buf[1] - t_buf[0]) / 16);
        printf("  OpenCL, host image:             %8.1f us per call (1 wave), %6.1f us per extra wave\n",
               1e6 * t_host[0], 1e6 * (t_host[1] - t_host[0]) / 16);
        printf("  reference:                      %8.2f us per call (1 wave), %6.2f us per extra wave\n",
               1e6 * t_ref[0], 1e6 * (t_ref[1] - t_ref[0]) / 16);
        clReleaseMemObject(image);
        free(host);
    }
    clReleaseKernel(gather);
    clReleaseKernel(map_gather);
    clReleaseKernel(line_sweep);
    iseam_runtime_destroy(rt);
    return 0;
}
