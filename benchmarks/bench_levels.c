/*
 * Adaptive resolution benchmark (not a test; DESIGN §4.5, issue 12). For a
 * generated cube-sphere and nefertiti_100k_gpp (../shared/gpp; skipped with a
 * message when absent), compares a uniform build (every facet level 0) with
 * a build whose facets get random levels 0-2 (splitmix64, fixed seed), at
 * scales chosen so that both have about the same number of texels: with m
 * the GPP-area-weighted mean of 4^level, the pair (k_u, k_a) with k_u within
 * a factor 2 of the uniform automatic scale and k_u^2 nearest m k_a^2 (ties:
 * k_u nearest the automatic one). Median of REPEAT builds from arrays: build
 * seconds, atlas, required texels, stitch rows, weighted rows and terms,
 * waves, fill ratio, build seconds per million required texels, and the
 * adaptive/uniform ratio of that (the target is <= 1.5: reported,
 * not asserted). Two more builds per mesh take their levels from
 * texel_density = ISEAM_TEXEL_DENSITY_AUTO, as a user would set them: on the
 * mesh as it is ("density") and on its positions stretched by 8^t, t the
 * vertex's x over the mesh's range, as in the levels oracle ("density8": the
 * surface size of a grid cell then varies 8x). Each is preceded by a uniform
 * build matched to it by the same rule (k_u^2 nearest m k^2, k its base
 * scale), against which its ratios are taken (the GPP, and so a uniform
 * build, does not depend on the positions).
 *
 * Then the stitch of each map on a random RGBA8 image: the reference
 * (iseam_stitch_map_apply) against the OpenCL runtime on a host image
 * (iseam_runtime_upload once, iseam_runtime_apply) and, when built with the
 * OpenCL headers (ISEAM_BENCH_OPENCL), on a device buffer
 * (iseam_runtime_apply_cl_buffer + iseam_runtime_finish), median of 5,
 * Mtex/s over the atlas, and whether all give the same bytes.
 *
 *   bench_levels [--filter F] [--repeat N] [--gpp DIR] [--cube N] [--seed S]
 */
#if !defined(_WIN32)
#define _POSIX_C_SOURCE 200809L
#endif
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifdef ISEAM_BENCH_OPENCL
#define CL_TARGET_OPENCL_VERSION 120
#include <CL/cl.h>
#endif

#include "common/models.h"
#include "iseam/iseam.h"

#ifndef ISEAM_SHARED_GPP_DIR
#define ISEAM_SHARED_GPP_DIR "../shared/gpp"
#endif

#define MAX_REPEAT 15
#define STITCH_REPEAT 5

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int cmp_double(const void* a, const void* b) {
    double x = *(const double*)a, y = *(const double*)b;
    return (x > y) - (x < y);
}

static double median(double* v, int n) {
    qsort(v, (size_t)n, sizeof(double), cmp_double);
    return v[n / 2];
}

static uint64_t splitmix64(uint64_t* s) {
    uint64_t z = (*s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/* GPP area of each facet (shoelace over its UVs; 1 for a UV-less quad). */
static double mean_level_factor(const iseam_mesh_desc* d, const uint8_t* levels) {
    double total = 0, weighted = 0;
    size_t c = 0;
    for (size_t f = 0; f < d->facet_count; ++f) {
        const uint32_t n = d->facet_sizes[f];
        double a = 1;
        if (d->uvs) {
            a = 0;
            for (uint32_t j = 0; j < n; ++j) {
                const double* p = d->uvs + 2 * (c + j);
                const double* q = d->uvs + 2 * (c + (j + 1) % n);
                a += p[0] * q[1] - q[0] * p[1];
            }
            a = fabs(a) / 2;
        }
        total += a;
        weighted += a * (double)(1u << (2 * levels[f]));
        c += n;
    }
    return total > 0 ? weighted / total : 1;
}

typedef struct build_result {
    double seconds; /* median */
    double stage_seconds[ISEAM_REPORT_MAX_STAGES]; /* median of each stage (report.stage_names) */
    iseam_report report;
    iseam_atlas* atlas; /* of the last build, kept for the stitch */
} build_result;

static int timed_builds(const iseam_mesh_desc* d, const iseam_build_options* o, int repeat, build_result* out) {
    double t[MAX_REPEAT], stage[ISEAM_REPORT_MAX_STAGES][MAX_REPEAT];
    out->atlas = NULL;
    for (int r = 0; r < repeat; ++r) {
        iseam_atlas* atlas = NULL;
        const double t0 = now();
        if (iseam_atlas_build(d, o, &atlas) != ISEAM_STATUS_OK) {
            iseam_atlas_destroy(out->atlas);
            out->atlas = NULL;
            return 0;
        }
        t[r] = now() - t0;
        iseam_atlas_destroy(out->atlas);
        out->atlas = atlas;
        memset(&out->report, 0, sizeof out->report);
        out->report.struct_size = sizeof out->report;
        iseam_atlas_get_report(out->atlas, &out->report);
        for (uint32_t k = 0; k < out->report.stage_count; ++k) stage[k][r] = out->report.stage_seconds[k];
    }
    out->seconds = median(t, repeat);
    for (uint32_t k = 0; k < out->report.stage_count; ++k) out->stage_seconds[k] = median(stage[k], repeat);
    return 1;
}

/* The stages of one build, "name seconds" in build order. */
static void stages_row(const char* mesh, const char* kind, const build_result* b) {
    printf("| %-20s | %-8s |", mesh, kind);
    for (uint32_t k = 0; k < b->report.stage_count; ++k)
        printf(" %s %.3f%s", b->report.stage_names[k], b->stage_seconds[k], k + 1 < b->report.stage_count ? "," : "");
    printf(" |\n");
}

static void levels_text(const iseam_report* r, char* buf, size_t size) {
    size_t n = 0;
    buf[0] = '\0';
    for (unsigned l = 0; l <= ISEAM_MAX_FACET_LEVEL && n < size; ++l)
        if (r->facets_per_level[l])
            n += (size_t)snprintf(buf + n, size - n, "%s%u:%llu", n ? " " : "", l,
                                  (unsigned long long)r->facets_per_level[l]);
}

static double per_mtex(const build_result* b) { return b->seconds / (1e-6 * (double)b->report.required_texels); }
static double per_atlas_mtex(const build_result* b) {
    return b->seconds / (1e-6 * (double)b->report.width * b->report.height);
}

/* One build's row; its ratios against `uniform` (NULL: it is the uniform one). */
static void build_row(const char* mesh, const char* kind, const build_result* b, const build_result* uniform) {
    const iseam_report* r = &b->report;
    char levels[128];
    levels_text(r, levels, sizeof levels);
    printf("| %-20s | %-8s | %-22s | %5u | %7.3f | %5ux%-5u | %8.3f M | %8.3f M | %8llu | %8llu | %9llu | %5u | %6llu | "
           "%5.3f | %7.3f | ",
           mesh, kind, levels, r->scale, b->seconds, r->width, r->height, 1e-6 * (double)r->width * r->height,
           1e-6 * (double)r->required_texels, (unsigned long long)r->constrained_texels,
           (unsigned long long)r->weighted_rows, (unsigned long long)r->weighted_terms, r->stitch_waves,
           (unsigned long long)r->charts, r->fill_ratio, per_mtex(b));
    if (uniform) printf("%5.2f | %5.2f |\n", per_mtex(b) / per_mtex(uniform), per_atlas_mtex(b) / per_atlas_mtex(uniform));
    else printf(" 1.00 |  1.00 |\n");
    fflush(stdout);
}

typedef struct stitch_result {
    double ref, host, buffer; /* median seconds; < 0: not run */
    double upload;
    int same; /* 1: every path gave the reference's bytes; -1: nothing to compare */
    int have_buffer;
} stitch_result;

static void stitch_bench(iseam_runtime* rt, const iseam_atlas* atlas, stitch_result* s) {
    const iseam_stitch_map* map = iseam_atlas_stitch_map(atlas);
    const uint32_t W = iseam_atlas_width(atlas), H = iseam_atlas_height(atlas);
    const size_t bytes = (size_t)W * H * 4;
    uint8_t* painted = malloc(bytes);
    uint8_t* ref = malloc(bytes);
    uint8_t* dev = malloc(bytes);
    uint64_t seed = 0x5eedull;
    double t[STITCH_REPEAT];
    s->ref = s->host = s->buffer = s->upload = -1;
    s->same = -1;
    s->have_buffer = 0;
    for (size_t k = 0; k < bytes; k += 8) {
        const uint64_t v = splitmix64(&seed);
        for (size_t j = 0; j < 8 && k + j < bytes; ++j) painted[k + j] = (uint8_t)(v >> (8 * j));
    }
    for (int r = 0; r < STITCH_REPEAT; ++r) {
        iseam_image im = {ref, W, H, 4, ISEAM_FORMAT_UINT8, 0};
        memcpy(ref, painted, bytes);
        const double t0 = now();
        iseam_stitch_map_apply(map, 0, &im, NULL);
        t[r] = now() - t0;
    }
    s->ref = median(t, STITCH_REPEAT);
    iseam_device_map* dmap = NULL;
    if (rt) {
        const double t0 = now();
        if (iseam_runtime_upload(rt, map, &dmap) != ISEAM_STATUS_OK) dmap = NULL;
        s->upload = now() - t0;
    }
    if (dmap) {
        int ok = 1;
        for (int r = 0; r < STITCH_REPEAT && ok; ++r) {
            iseam_image im = {dev, W, H, 4, ISEAM_FORMAT_UINT8, 0};
            memcpy(dev, painted, bytes);
            const double t0 = now();
            ok = iseam_runtime_apply(rt, dmap, 0, &im, NULL) == ISEAM_STATUS_OK;
            t[r] = now() - t0;
        }
        if (ok) {
            s->host = median(t, STITCH_REPEAT);
            s->same = memcmp(ref, dev, bytes) == 0;
        } else {
            fprintf(stderr, "bench_levels: iseam_runtime_apply: %s\n", iseam_last_error());
        }
    }
#ifdef ISEAM_BENCH_OPENCL
    if (dmap) {
        iseam_runtime_info ri;
        ri.struct_size = sizeof ri;
        cl_int e = CL_SUCCESS;
        cl_mem buf = NULL;
        if (iseam_runtime_get_info(rt, &ri) == ISEAM_STATUS_OK)
            buf = clCreateBuffer((cl_context)ri.context, CL_MEM_READ_WRITE, bytes, NULL, &e);
        if (buf && e == CL_SUCCESS) {
            cl_command_queue q = (cl_command_queue)ri.command_queue;
            iseam_cl_image ci = {buf, 0, W, H, 4, ISEAM_FORMAT_UINT8, 0};
            int ok = 1;
            for (int r = 0; r < STITCH_REPEAT && ok; ++r) {
                ok = clEnqueueWriteBuffer(q, buf, CL_TRUE, 0, bytes, painted, 0, NULL, NULL) == CL_SUCCESS;
                const double t0 = now();
                ok = ok && iseam_runtime_apply_cl_buffer(rt, dmap, 0, &ci, NULL) == ISEAM_STATUS_OK &&
                     iseam_runtime_finish(rt) == ISEAM_STATUS_OK;
                t[r] = now() - t0;
            }
            if (ok) ok = clEnqueueReadBuffer(q, buf, CL_TRUE, 0, bytes, dev, 0, NULL, NULL) == CL_SUCCESS;
            if (ok) {
                s->buffer = median(t, STITCH_REPEAT);
                s->have_buffer = 1;
                if (memcmp(ref, dev, bytes) != 0) s->same = 0;
            } else {
                fprintf(stderr, "bench_levels: device buffer stitch failed: %s\n", iseam_last_error());
            }
            clReleaseMemObject(buf);
        }
    }
#endif
    if (dmap) iseam_device_map_destroy(dmap);
    free(painted);
    free(ref);
    free(dev);
}

static void stitch_row(const char* mesh, const char* kind, const build_result* b, const stitch_result* s) {
    const double texels = (double)b->report.width * b->report.height;
    printf("| %-20s | %-8s | %5ux%-5u | %8llu | %8llu | %5u | %8.2f | %7.1f |", mesh, kind, b->report.width,
           b->report.height, (unsigned long long)b->report.constrained_texels,
           (unsigned long long)b->report.weighted_rows, b->report.stitch_waves, 1e3 * s->ref, 1e-6 * texels / s->ref);
    if (s->host >= 0) printf(" %8.2f | %7.1f |", 1e3 * s->host, 1e-6 * texels / s->host);
    else printf(" - | - |");
    if (s->buffer >= 0) printf(" %8.2f | %7.1f |", 1e3 * s->buffer, 1e-6 * texels / s->buffer);
    else printf(" - | - |");
    if (s->upload >= 0) printf(" %6.1f |", 1e3 * s->upload);
    else printf(" - |");
    printf(" %s |\n", s->same < 0 ? "(no OpenCL device)" : s->same ? "yes" : "NO");
    fflush(stdout);
}

typedef struct input {
    char name[64];
    model_mesh model; /* generated */
    iseam_mesh* mesh; /* read */
} input;

static iseam_mesh_desc desc_of(const input* in) {
    iseam_mesh_desc d;
    if (in->mesh) iseam_mesh_get_desc(in->mesh, &d);
    else d = model_desc(&in->model);
    return d;
}

int main(int argc, char** argv) {
    iseam_build_options o;
    iseam_build_options_init(&o);
    int repeat = 3;
    uint32_t cube = 128;
    uint64_t seed = 12;
    const char* gpp = ISEAM_SHARED_GPP_DIR;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--filter") && i + 1 < argc) {
            if (iseam_filter_parse(argv[++i], &o.filter) != ISEAM_STATUS_OK)
                return fprintf(stderr, "%s\n", iseam_last_error()), 2;
        } else if (!strcmp(argv[i], "--repeat") && i + 1 < argc) {
            repeat = atoi(argv[++i]);
            if (repeat < 1 || repeat > MAX_REPEAT) return fprintf(stderr, "--repeat in 1..%d\n", MAX_REPEAT), 2;
        } else if (!strcmp(argv[i], "--gpp") && i + 1 < argc) {
            gpp = argv[++i];
        } else if (!strcmp(argv[i], "--cube") && i + 1 < argc) {
            cube = (uint32_t)atoi(argv[++i]);
            if (cube < 1 || cube > 1024) return fprintf(stderr, "--cube in 1..1024\n"), 2;
        } else if (!strcmp(argv[i], "--seed") && i + 1 < argc) {
            seed = strtoull(argv[++i], NULL, 10);
        } else {
            printf("usage: bench_levels [--filter F] [--repeat N] [--gpp DIR] [--cube N] [--seed S]\n");
            return strcmp(argv[i], "--help") ? 2 : 0;
        }
    }

    input inputs[2];
    int n = 0;
    memset(inputs, 0, sizeof inputs);
    if (model_cube_sphere(cube, &inputs[n].model) != 0) return fprintf(stderr, "cannot generate the cube-sphere\n"), 1;
    snprintf(inputs[n++].name, sizeof inputs[0].name, "gen: cube-sphere %u", cube);
    {
        char path[4096];
        snprintf(path, sizeof path, "%s/nefertiti_100k_gpp.obj", gpp);
        if (iseam_mesh_read(path, &inputs[n].mesh) == ISEAM_STATUS_OK) {
            snprintf(inputs[n++].name, sizeof inputs[0].name, "nefertiti_100k_gpp");
        } else {
            inputs[n].mesh = NULL;
            printf("(%s not read: %s; skipped)\n\n", path, iseam_last_error());
        }
    }

    printf("iseam %s adaptive resolution: filter %s, all threads, median of %d builds from arrays; adaptive = random "
           "levels 0-2 per facet (splitmix64, seed %llu); density = levels from texel_density auto; density8 = the "
           "same with the positions stretched by 8^t along x\n",
           iseam_version_string(), iseam_filter_name(o.filter), repeat, (unsigned long long)seed);
    printf("scales: with m the GPP-area-weighted mean of 4^level, k_u within [k_auto/2, 2 k_auto] and k_a with k_u^2 "
           "nearest m k_a^2; s/Mtex = build seconds per million required texels; ratio = adaptive s/Mtex over "
           "uniform s/Mtex (target <= 1.5); ratio (atlas): the same per atlas texel\n\n");
    printf("| %-20s | build    | facets per level       | scale | build s | atlas       | atlas tex  | required   | rows     "
           "| weighted | w. terms  | waves | charts | fill  | s/Mtex  | ratio | ratio (atlas) |\n",
           "mesh");
    printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");

    enum { UNIFORM, RANDOM, DENSITY, DENSITY8, KINDS };
    static const char* const kind[KINDS] = {"uniform", "adaptive", "density", "density8"};
    build_result results[2][KINDS];
    int have[2][KINDS];
    memset(have, 0, sizeof have);
    for (int i = 0; i < n; ++i) {
        const iseam_mesh_desc d = desc_of(&inputs[i]);
        uint8_t* levels = malloc(d.facet_count ? d.facet_count : 1);
        uint64_t s = seed;
        for (size_t f = 0; f < d.facet_count; ++f) levels[f] = (uint8_t)(splitmix64(&s) % 3);
        const double m = mean_level_factor(&d, levels);

        /* The uniform automatic scale. */
        iseam_atlas* probe = NULL;
        o.scale = 0;
        if (iseam_atlas_build(&d, &o, &probe) != ISEAM_STATUS_OK) {
            printf("| %-20s | build failed: %s |\n", inputs[i].name, iseam_last_error());
            free(levels);
            continue;
        }
        const uint32_t k_auto = iseam_atlas_scale(probe);
        iseam_atlas_destroy(probe);
        uint32_t k_u = k_auto, k_a = 1;
        double best = 1e300;
        for (uint32_t ku = k_auto / 2 ? k_auto / 2 : 1; ku <= 2 * k_auto; ++ku)
            for (uint32_t ka = 1; ka <= ku; ++ka) {
                const double miss = fabs((double)ku * ku - m * ka * ka) / ((double)ku * ku);
                const double tie = fabs((double)ku - k_auto) * 1e-9;
                if (miss + tie < best) best = miss + tie, k_u = ku, k_a = ka;
            }

        o.scale = k_u;
        o.facet_levels = NULL;
        o.facet_level_count = 0;
        if (!timed_builds(&d, &o, repeat, &results[i][0])) {
            printf("| %-20s | uniform build failed: %s |\n", inputs[i].name, iseam_last_error());
            free(levels);
            continue;
        }
        build_row(inputs[i].name, "uniform", &results[i][0], NULL);
        o.scale = k_a;
        o.facet_levels = levels;
        o.facet_level_count = d.facet_count;
        if (!timed_builds(&d, &o, repeat, &results[i][1])) {
            printf("| %-20s | adaptive build failed: %s |\n", inputs[i].name, iseam_last_error());
            iseam_atlas_destroy(results[i][0].atlas);
            free(levels);
            o.facet_levels = NULL;
            o.facet_level_count = 0;
            continue;
        }
        build_row(inputs[i].name, "adaptive", &results[i][1], &results[i][0]);
        o.facet_levels = NULL;
        o.facet_level_count = 0;
        free(levels);
        have[i][UNIFORM] = have[i][RANDOM] = 1;
        printf("|  | (m = %.3f, k_auto = %u; required texels adaptive/uniform %.3f, atlas area %.3f) |\n", m, k_auto,
               (double)results[i][1].report.required_texels / (double)results[i][0].report.required_texels,
               ((double)results[i][1].report.width * results[i][1].report.height) /
                   ((double)results[i][0].report.width * results[i][0].report.height));

        /* Levels from the automatic density, at the automatic base scale, each
         * after a uniform build of about the same texels. */
        double* stretched = model_stretched_positions(&d);
        for (int a = DENSITY; a <= DENSITY8; ++a) {
            iseam_mesh_desc dd = d;
            if (a == DENSITY8) {
                if (!stretched) break;
                dd.positions = stretched;
            }
            o.scale = 0;
            o.texel_density = ISEAM_TEXEL_DENSITY_AUTO;
            have[i][a] = timed_builds(&dd, &o, repeat, &results[i][a]);
            o.texel_density = 0;
            if (!have[i][a]) {
                printf("| %-20s | %s build failed: %s |\n", inputs[i].name, kind[a], iseam_last_error());
                continue;
            }
            const iseam_report* dr = &results[i][a].report;
            const double md = dr->facets == d.facet_count
                                  ? mean_level_factor(&d, iseam_atlas_facet_levels(results[i][a].atlas))
                                  : 1; /* a split mesh: no match, the first uniform build serves */
            const long km = lround(dr->scale * sqrt(md));
            build_result match;
            o.scale = (uint32_t)(km < 1 ? 1 : km);
            if (dr->facets != d.facet_count || o.scale == k_u) {
                match = results[i][0];
                match.atlas = NULL;
            } else if (!timed_builds(&d, &o, repeat, &match)) {
                printf("| %-20s | uniform build failed: %s |\n", inputs[i].name, iseam_last_error());
                continue;
            }
            const iseam_report* mr = &match.report;
            build_row(inputs[i].name, "uniform", &match, NULL);
            build_row(inputs[i].name, kind[a], &results[i][a], &match);
            printf("|  | (m = %.3f; required texels %s/uniform %.3f, atlas area %.3f) |\n", md, kind[a],
                   (double)dr->required_texels / (double)mr->required_texels,
                   ((double)dr->width * dr->height) / ((double)mr->width * mr->height));
            iseam_atlas_destroy(match.atlas);
        }
        free(stretched);
    }

    printf("\nStage seconds of the builds above (report.json's \"seconds\"; uniform: the first of each mesh), median of "
           "%d\n\n",
           repeat);
    printf("| %-20s | build    | stages |\n|---|---|---|\n", "mesh");
    for (int i = 0; i < n; ++i)
        for (int a = 0; a < KINDS; ++a)
            if (have[i][a]) stages_row(inputs[i].name, kind[a], &results[i][a]);

    iseam_runtime* rt = NULL;
    iseam_runtime_options ro;
    iseam_runtime_options_init(&ro);
    if (iseam_runtime_create(&ro, &rt) != ISEAM_STATUS_OK) rt = NULL;
    iseam_runtime_info ri;
    ri.struct_size = sizeof ri;
    printf("\nStitch of the maps above on a random RGBA8 image (level 0), median of %d; Mtex/s over the atlas; OpenCL: "
           "%s; host = iseam_runtime_apply on host memory, buffer = iseam_runtime_apply_cl_buffer + finish%s\n\n",
           STITCH_REPEAT, rt && iseam_runtime_get_info(rt, &ri) == ISEAM_STATUS_OK ? ri.device.name : "none",
#ifdef ISEAM_BENCH_OPENCL
           ""
#else
           " (not built: no OpenCL headers)"
#endif
    );
    printf("| %-20s | build    | atlas       | rows     | weighted | waves | reference ms | Mtex/s | CL host ms | Mtex/s | "
           "CL buffer ms | Mtex/s | upload ms | same bytes |\n",
           "mesh");
    printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (int i = 0; i < n; ++i)
        for (int a = 0; a < KINDS; ++a) {
            if (!have[i][a]) continue;
            stitch_result s;
            stitch_bench(rt, results[i][a].atlas, &s);
            stitch_row(inputs[i].name, kind[a], &results[i][a], &s);
            iseam_atlas_destroy(results[i][a].atlas);
        }
    if (rt) iseam_runtime_destroy(rt);
    for (int i = 0; i < n; ++i) {
        if (inputs[i].mesh) iseam_mesh_destroy(inputs[i].mesh);
        else model_free(&inputs[i].model);
    }
    return 0;
}
