/*
 * Build benchmark (not a test): for the generated models and every mesh in
 * ../shared/gpp, builds the atlas REPEAT times and prints the median time of
 * each stage (from the report's "seconds"), the atlas size, the chart count and
 * the fill ratio. Mesh files are read once, outside the timing (I/O reported
 * separately), and built from arrays.
 *
 *   bench_build [--filter F] [--repeat N] [--gpp DIR] [--no-coalesce]
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <dirent.h>

#include "common/models.h"
#include "iseam/iseam.h"

#define MAX_REPEAT 15
static const char* stages[] = {"input",      "transitions", "segment", "texels", "classes", "coalesce", "footprints",
                               "seams",      "pack",        "stitch map", "total"};
#define NSTAGES 11

static double json_number(const char* json, const char* key) {
    char pattern[64];
    snprintf(pattern, sizeof pattern, "\"%s\": ", key);
    const char* p = strstr(json, pattern);
    return p ? strtod(p + strlen(pattern), NULL) : -1;
}

static int cmp_double(const void* a, const void* b) {
    double x = *(const double*)a, y = *(const double*)b;
    return (x > y) - (x < y);
}

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void row(const char* name, const iseam_mesh_desc* desc, double io_seconds, const iseam_build_options* o,
                int repeat) {
    double times[NSTAGES][MAX_REPEAT];
    char* report = NULL;
    for (int r = 0; r < repeat; ++r) {
        iseam_atlas* atlas = NULL;
        if (iseam_atlas_build(desc, o, &atlas) != ISEAM_STATUS_OK) {
            printf("| %-26s | build failed: %s |\n", name, iseam_last_error());
            return;
        }
        iseam_free(report);
        report = iseam_atlas_report_json(atlas);
        const char* secs = strstr(report, "\"seconds\"");
        for (int s = 0; s < NSTAGES; ++s) times[s][r] = json_number(secs, stages[s]);
        iseam_atlas_destroy(atlas);
    }
    printf("| %-26s | %7zu | %5.0f |", name, desc->facet_count, json_number(report, "scale"));
    for (int s = 0; s < NSTAGES; ++s) {
        qsort(times[s], (size_t)repeat, sizeof(double), cmp_double);
        printf(" %7.3f |", times[s][repeat / 2]);
    }
    printf(" %6.3f | %5.0fx%-5.0f | %6.0f | %5.3f | %5.3f |\n", io_seconds, json_number(report, "width"),
           json_number(report, "height"), json_number(report, "charts"), json_number(report, "fill_ratio"),
           json_number(report, "texel_utilisation"));
    fflush(stdout);
    iseam_free(report);
}

static int by_name(const void* a, const void* b) { return strcmp(*(char* const*)a, *(char* const*)b); }

int main(int argc, char** argv) {
    iseam_build_options o;
    iseam_build_options_init(&o);
    int repeat = 3;
    const char* gpp = "../shared/gpp";
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--filter") && i + 1 < argc) {
            if (iseam_filter_parse(argv[++i], &o.filter) != ISEAM_STATUS_OK) return fprintf(stderr, "%s\n", iseam_last_error()), 2;
        } else if (!strcmp(argv[i], "--repeat") && i + 1 < argc) {
            repeat = atoi(argv[++i]);
            if (repeat < 1 || repeat > MAX_REPEAT) return fprintf(stderr, "--repeat in 1..%d\n", MAX_REPEAT), 2;
        } else if (!strcmp(argv[i], "--gpp") && i + 1 < argc) {
            gpp = argv[++i];
        } else if (!strcmp(argv[i], "--no-coalesce")) {
            o.coalesce = 0;
        } else {
            printf("usage: bench_build [--filter F] [--repeat N] [--gpp DIR] [--no-coalesce]\n");
            return strcmp(argv[i], "--help") ? 2 : 0;
        }
    }
    printf("iseam %s build benchmark: filter %s, automatic scale, median of %d builds, seconds\n\n",
           iseam_version_string(), iseam_filter_name(o.filter), repeat);
    printf("| %-26s | facets  | scale |", "mesh");
    for (int s = 0; s < NSTAGES; ++s) printf(" %7.7s |", stages[s]);
    printf("  read  | atlas       | charts | fill  | texel |\n|");
    for (int s = 0; s < NSTAGES + 9; ++s) printf("---|");
    printf("\n");

    struct {
        const char* name;
        model_mesh mesh;
    } gen[6];
    model_mesh tmp, tmp2;
    model_cube_sphere(16, &gen[0].mesh), gen[0].name = "gen: cube-sphere 16";
    model_cube_sphere(64, &gen[1].mesh), gen[1].name = "gen: cube-sphere 64";
    model_torus(96, 48, &gen[2].mesh), gen[2].name = "gen: torus 96x48";
    model_octahedron(&tmp), model_catmull_clark(&tmp, 0, &tmp2), model_catmull_clark(&tmp2, 0, &gen[3].mesh);
    gen[3].name = "gen: CC quads (octahedron)";
    model_free(&tmp), model_free(&tmp2);
    model_rerandomize(&gen[1].mesh, 1, 100, &gen[4].mesh), gen[4].name = "gen: cube-sphere 64, rerand";
    model_cube_sphere(32, &tmp), model_triangulate(&tmp, &gen[5].mesh), gen[5].name = "gen: cube-sphere 32, tris";
    model_free(&tmp);
    for (int i = 0; i < 6; ++i) {
        iseam_mesh_desc d = model_desc(&gen[i].mesh);
        row(gen[i].name, &d, 0, &o, repeat);
        model_free(&gen[i].mesh);
    }

    DIR* dir = opendir(gpp);
    if (!dir) {
        printf("\n(%s not found: shared meshes skipped)\n", gpp);
        return 0;
    }
    char* names[256];
    int n = 0;
    for (struct dirent* e; (e = readdir(dir)) && n < 256;) {
        size_t len = strlen(e->d_name);
        if (len > 4 && (!strcmp(e->d_name + len - 4, ".obj") || (len > 7 && !strcmp(e->d_name + len - 7, ".obj.gz"))))
            names[n++] = strdup(e->d_name);
    }
    closedir(dir);
    qsort(names, (size_t)n, sizeof(char*), by_name);
    for (int i = 0; i < n; ++i) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", gpp, names[i]);
        double t0 = now();
        iseam_mesh* mesh = NULL;
        if (iseam_mesh_read(path, &mesh) != ISEAM_STATUS_OK) {
            printf("| %-26s | read failed: %s |\n", names[i], iseam_last_error());
            continue;
        }
        double io = now() - t0;
        iseam_mesh_desc d;
        iseam_mesh_get_desc(mesh, &d);
        char label[64];
        snprintf(label, sizeof label, "%.26s", names[i]);
        row(label, &d, io, &o, strstr(names[i], "600") || d.facet_count > 200000 ? 1 : repeat);
        iseam_mesh_destroy(mesh);
        free(names[i]);
    }
    return 0;
}
