/*
 * Build-scale benchmark (not a test): how build time and memory follow the
 * chart borders, not the texel area (issue 10). In one run, for
 *   - nefertiti_100k at the automatic scale k and at 4k (about a 4K^2 atlas),
 *   - nefertiti_100k_ccquad (600K facets) at the automatic scale and at 8,
 *   - a generated cube-sphere of about 1M facets at k = 7 (about an 8K^2 atlas),
 * with 1 thread and with all cores, it prints facets, atlas size, required /
 * border / constrained texels, seconds per stage, the total, and the peak
 * resident memory of the build. Each build runs in a child process of its
 * own, so its peak RSS is its own (mesh arrays included; a file is read
 * before the build and its reading time is reported apart). Then cube-spheres
 * of 16K to 1M facets at k = 6 (36 texels per grid cell, so the texels per
 * facet stay fixed) give the exponent of build time against facets (a
 * least-squares slope of log time over log facets; 1 means linear).
 *
 *   bench_scale [--gpp DIR] [--threads N] [--repeat R] [--quick] [--only TEXT]
 *
 * --threads N sets "all cores" (default 0: every hardware thread); --quick
 * leaves out the 600K and 1M meshes; --only TEXT runs the rows whose name
 * contains TEXT (and no exponent series unless TEXT is "series"); --repeat R
 * builds each row R times and prints the run of median total time (its peak
 * RSS is the largest of the R).
 */
#define _DEFAULT_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "common/models.h"
#include "iseam/iseam.h"

#ifndef ISEAM_SHARED_GPP_DIR
#define ISEAM_SHARED_GPP_DIR "../shared/gpp"
#endif

static const char* kStages[] = {"input",    "transitions", "segment", "texels", "classes",
                                "coalesce", "footprints",  "seams",   "pack",   "stitch map"};
#define NSTAGES 10

typedef struct result {
    int ok;
    char error[256];
    double read_seconds, stage[NSTAGES], total;
    unsigned long long facets, required, border, constrained;
    unsigned width, height, scale;
    long rss_kb;
} result;

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double json_number(const char* json, const char* key) {
    char pattern[64];
    const char* p;
    snprintf(pattern, sizeof pattern, "\"%s\": ", key);
    p = strstr(json, pattern);
    return p ? strtod(p + strlen(pattern), NULL) : -1;
}

/* Peak RSS of a child that only loads the library (its dependencies' pages). */
static long baseline_rss_kb(void) {
    struct rusage ru;
    int status = 0;
    pid_t pid;
    fflush(stdout);
    pid = fork();
    if (pid == 0) {
        iseam_build_options o;
        iseam_build_options_init(&o);
        _exit(iseam_version_number() > 0 ? 0 : 1);
    }
    if (pid < 0 || wait4(pid, &status, 0, &ru) != pid) return 0;
    return ru.ru_maxrss;
}

/* One build: from the file `path`, or from a cube-sphere of n x n quads per
 * cube face when path is NULL. Runs in the child. */
static void build_once(const char* path, uint32_t cube_n, uint32_t scale, uint32_t threads, result* r) {
    iseam_mesh* mesh = NULL;
    model_mesh model;
    iseam_mesh_desc desc;
    iseam_build_options o;
    iseam_atlas* atlas = NULL;
    char* json;
    const char* sec;
    double t0 = now();
    int k;
    memset(&model, 0, sizeof model);
    if (path) {
        if (iseam_mesh_read(path, &mesh) != ISEAM_STATUS_OK || iseam_mesh_get_desc(mesh, &desc) != ISEAM_STATUS_OK) {
            snprintf(r->error, sizeof r->error, "%s", iseam_last_error());
            return;
        }
    } else {
        if (model_cube_sphere(cube_n, &model) != 0) {
            snprintf(r->error, sizeof r->error, "cannot generate the cube-sphere");
            return;
        }
        desc = model_desc(&model);
    }
    r->read_seconds = path ? now() - t0 : 0;
    iseam_build_options_init(&o);
    o.scale = scale;
    o.threads = threads;
    if (iseam_atlas_build(&desc, &o, &atlas) != ISEAM_STATUS_OK) {
        snprintf(r->error, sizeof r->error, "%s", iseam_last_error());
        return;
    }
    json = iseam_atlas_report_json(atlas);
    sec = strstr(json, "\"seconds\"");
    for (k = 0; k < NSTAGES; ++k) {
        char pattern[64];
        const char* p;
        snprintf(pattern, sizeof pattern, "\"%s\": ", kStages[k]);
        p = sec ? strstr(sec, pattern) : NULL;
        r->stage[k] = p ? strtod(p + strlen(pattern), NULL) : -1;
    }
    {
        const char* p = sec ? strstr(sec, "\"total\": ") : NULL;
        r->total = p ? strtod(p + 9, NULL) : -1;
    }
    r->facets = (unsigned long long)json_number(json, "facets");
    r->required = (unsigned long long)json_number(json, "required_texels");
    r->border = (unsigned long long)json_number(json, "border_texels");
    r->constrained = (unsigned long long)json_number(json, "constrained_texels");
    r->width = iseam_atlas_width(atlas);
    r->height = iseam_atlas_height(atlas);
    r->scale = iseam_atlas_scale(atlas);
    r->ok = 1;
    iseam_free(json);
    iseam_atlas_destroy(atlas);
    iseam_mesh_destroy(mesh);
    model_free(&model);
}

/* The build in a child process; its result through a pipe, its peak RSS from wait4. */
static result run_child_once(const char* path, uint32_t cube_n, uint32_t scale, uint32_t threads) {
    result r;
    int fd[2];
    pid_t pid;
    struct rusage ru;
    int status = 0;
    memset(&r, 0, sizeof r);
    if (pipe(fd) != 0) {
        snprintf(r.error, sizeof r.error, "pipe failed");
        return r;
    }
    fflush(stdout);
    pid = fork();
    if (pid == 0) {
        close(fd[0]);
        build_once(path, cube_n, scale, threads, &r);
        if (write(fd[1], &r, sizeof r) != (ssize_t)sizeof r) _exit(2);
        _exit(0);
    }
    close(fd[1]);
    if (pid < 0 || read(fd[0], &r, sizeof r) != (ssize_t)sizeof r) {
        memset(&r, 0, sizeof r);
        snprintf(r.error, sizeof r.error, "the build process died");
    }
    close(fd[0]);
    if (pid > 0 && wait4(pid, &status, 0, &ru) == pid) r.rss_kb = ru.ru_maxrss;
    return r;
}

static int g_repeat = 1;

static int by_total(const void* a, const void* b) {
    const double x = ((const result*)a)->total, y = ((const result*)b)->total;
    return (x > y) - (x < y);
}

/* g_repeat builds; the one of median total time, with the largest peak RSS. */
static result run_child(const char* path, uint32_t cube_n, uint32_t scale, uint32_t threads) {
    result runs[15];
    long rss = 0;
    int n = 0, k;
    for (k = 0; k < g_repeat; ++k) {
        runs[n] = run_child_once(path, cube_n, scale, threads);
        if (!runs[n].ok) return runs[n];
        if (runs[n].rss_kb > rss) rss = runs[n].rss_kb;
        ++n;
    }
    qsort(runs, (size_t)n, sizeof runs[0], by_total);
    runs[n / 2].rss_kb = rss;
    return runs[n / 2];
}

static void print_header(void) {
    int k;
    printf("| input | threads | facets | k | atlas | required | border | constrained | read s |");
    for (k = 1; k < NSTAGES; ++k) printf(" %s |", kStages[k]);
    printf(" total s | peak RSS MB |\n|---|---|---|---|---|---|---|---|---|");
    for (k = 1; k < NSTAGES; ++k) printf("---|");
    printf("---|---|\n");
}

static const char* g_only = NULL;
static int selected(const char* name) { return !g_only || strstr(name, g_only) != NULL; }

static void print_row(const char* name, uint32_t threads, const result* r) {
    int k;
    if (!r->ok) {
        printf("| %s | %u | failed: %s |\n", name, threads, r->error);
        return;
    }
    char t[16];
    snprintf(t, sizeof t, threads ? "%u" : "all", threads);
    printf("| %s | %s | %llu | %u | %ux%u | %.2f M | %.3f M | %.3f M | %.2f |", name, t, r->facets, r->scale,
           r->width, r->height, r->required / 1e6, r->border / 1e6, r->constrained / 1e6, r->read_seconds);
    for (k = 1; k < NSTAGES; ++k) printf(" %.3f |", r->stage[k] + (k == 1 ? r->stage[0] : 0));
    printf(" %.2f | %.0f |\n", r->total, r->rss_kb / 1024.0);
    fflush(stdout);
}

static int exists(const char* path) {
    struct stat st;
    return stat(path, &st) == 0;
}

int main(int argc, char** argv) {
    const char* gpp = ISEAM_SHARED_GPP_DIR;
    uint32_t all = 0;
    int quick = 0, a, i;
    char nef[1024], ccq[1024];
    const uint32_t series[] = {51, 102, 204, 408};
    double lx[4], ly[4];
    int points = 0;
    for (a = 1; a < argc; ++a) {
        if (strcmp(argv[a], "--gpp") == 0 && a + 1 < argc) gpp = argv[++a];
        else if (strcmp(argv[a], "--threads") == 0 && a + 1 < argc) all = (uint32_t)atoi(argv[++a]);
        else if (strcmp(argv[a], "--quick") == 0) quick = 1;
        else if (strcmp(argv[a], "--repeat") == 0 && a + 1 < argc) {
            g_repeat = atoi(argv[++a]);
            if (g_repeat < 1 || g_repeat > 15) g_repeat = 1;
        }
        else if (strcmp(argv[a], "--only") == 0 && a + 1 < argc) g_only = argv[++a];
        else {
            printf("usage: bench_scale [--gpp DIR] [--threads N] [--repeat R] [--quick] [--only TEXT]\n");
            return strcmp(argv[a], "--help") == 0 ? 0 : 2;
        }
    }
    printf("bench_scale: %ld hardware threads, \"all\" = %u threads; stage seconds from the build report "
           "(\"transitions\" includes the input checks); total = the whole build from arrays; the run of median "
           "total of %d\n\n",
           sysconf(_SC_NPROCESSORS_ONLN), all ? all : (unsigned)sysconf(_SC_NPROCESSORS_ONLN), g_repeat);
    printf("A process that only loads libiseam (and its dependencies) peaks at %.0f MB: it is part of every "
           "peak RSS below.\n\n", baseline_rss_kb() / 1024.0);
    print_header();
    snprintf(nef, sizeof nef, "%s/nefertiti_100k_gpp.obj", gpp);
    snprintf(ccq, sizeof ccq, "%s/nefertiti_100k_ccquad_gpp.obj.gz", gpp);
    for (i = 0; i < 2; ++i) {
        const uint32_t threads = i == 0 ? 1 : all;
        if (exists(nef) && selected("nefertiti_100k, ")) {
            result r = run_child(nef, 0, 0, threads);
            print_row("nefertiti_100k, automatic k", threads, &r);
            if (r.ok) {
                result r4 = run_child(nef, 0, 4 * r.scale, threads);
                print_row("nefertiti_100k, 4x automatic k", threads, &r4);
            }
        }
        if (!quick && exists(ccq) && selected("nefertiti_100k_ccquad")) {
            result r = run_child(ccq, 0, 0, threads);
            print_row("nefertiti_100k_ccquad, automatic k", threads, &r);
            r = run_child(ccq, 0, 8, threads);
            print_row("nefertiti_100k_ccquad, k = 8", threads, &r);
        }
        if (!quick && selected("cube-sphere 6x408^2, k = 7")) {
            result r = run_child(NULL, 408, 7, threads);
            print_row("cube-sphere 6x408^2, k = 7", threads, &r);
        }
    }

    if (!selected("series")) return 0;
    printf("\nTime against facets at k = 6 (36 texels per grid cell), all threads:\n\n");
    printf("| cube-sphere | facets | atlas | border | total s | peak RSS MB |\n|---|---|---|---|---|---|\n");
    for (i = 0; i < 4; ++i) {
        result r;
        if (quick && series[i] > 204) break;
        r = run_child(NULL, series[i], 6, all);
        if (!r.ok) {
            printf("| 6x%u^2 | failed: %s |\n", series[i], r.error);
            continue;
        }
        printf("| 6x%u^2 | %llu | %ux%u | %.3f M | %.3f | %.0f |\n", series[i], r.facets, r.width, r.height,
               r.border / 1e6, r.total, r.rss_kb / 1024.0);
        lx[points] = log((double)r.facets);
        ly[points] = log(r.total);
        ++points;
    }
    if (points >= 2) {
        double mx = 0, my = 0, sxy = 0, sxx = 0;
        for (i = 0; i < points; ++i) mx += lx[i] / points, my += ly[i] / points;
        for (i = 0; i < points; ++i) sxy += (lx[i] - mx) * (ly[i] - my), sxx += (lx[i] - mx) * (lx[i] - mx);
        printf("\nexponent of build time against facets (least squares over %d sizes): %.2f\n", points, sxy / sxx);
    }
    return 0;
}
