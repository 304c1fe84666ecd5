/*
 * Seamless MIP levels benchmark (not a test; DESIGN §4.9, issue 13). For a
 * generated model and every mesh in ../shared/gpp, builds the atlas with
 * L = 1, 2, 3, 4 seamless levels at one scale (L = 1's automatic scale rounded
 * to a multiple of 8, so that every L can use it; median of REPEAT builds)
 * and prints the build time, the scale, the atlas, its fill ratio and texel
 * utilisation (both fall as the alignment to 2^(L-1) grows) and the stitch
 * rows per level. Then, for each mesh at L = LSTITCH, the time of the whole
 * stitched MIP chain of a random RGBA8 texture (iseam_*_apply_mip_chain, the
 * full chain down to 1x1) on the reference path and on the OpenCL runtime
 * (host images: upload, downsample and stitch on the device, read back),
 * median of 5, and whether both give the same bytes.
 *
 *   bench_mip [--filter F] [--repeat N] [--gpp DIR] [--stitch-levels L] [--only SUBSTRING]
 */
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "common/models.h"
#include "iseam/iseam.h"

#define MAX_REPEAT 15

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

static iseam_runtime* g_runtime;

/* The chain of a W x H RGBA8 texture: level l max(1, W >> l) x max(1, H >> l). */
static void alloc_chain(uint32_t W, uint32_t H, uint32_t count, iseam_image* levels) {
    for (uint32_t l = 0; l < count; ++l) {
        const uint32_t w = W >> l ? W >> l : 1, h = H >> l ? H >> l : 1;
        iseam_image im = {malloc((size_t)w * h * 4), w, h, 4, ISEAM_FORMAT_UINT8, 0};
        levels[l] = im;
    }
}

static void stitch_row(const char* name, const iseam_atlas* atlas) {
    const iseam_stitch_map* map = iseam_atlas_stitch_map(atlas);
    const uint32_t W = iseam_atlas_width(atlas), H = iseam_atlas_height(atlas);
    const uint32_t count = iseam_mip_level_count(W, H);
    iseam_image ref[32], dev[32];
    alloc_chain(W, H, count, ref);
    alloc_chain(W, H, count, dev);
    uint8_t* painted = malloc((size_t)W * H * 4);
    uint64_t s = 0x9e3779b97f4a7c15ull;
    for (size_t k = 0; k < (size_t)W * H * 4; ++k) {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        painted[k] = (uint8_t)(s >> 56);
    }
    double t_ref[5], t_dev[5];
    int same = -1;
    for (int r = 0; r < 5; ++r) {
        memcpy(ref[0].data, painted, (size_t)W * H * 4);
        double t0 = now();
        iseam_stitch_map_apply_mip_chain(map, ref, count, NULL);
        t_ref[r] = now() - t0;
    }
    iseam_device_map* dmap = NULL;
    double upload = 0;
    if (g_runtime) {
        double t0 = now();
        if (iseam_runtime_upload(g_runtime, map, &dmap) != ISEAM_STATUS_OK) dmap = NULL;
        upload = now() - t0;
    }
    for (int r = 0; dmap && r < 5; ++r) {
        memcpy(dev[0].data, painted, (size_t)W * H * 4);
        double t0 = now();
        iseam_runtime_apply_mip_chain(g_runtime, dmap, dev, count, NULL);
        t_dev[r] = now() - t0;
    }
    if (dmap) {
        same = 1;
        for (uint32_t l = 0; l < count; ++l)
            same &= memcmp(ref[l].data, dev[l].data, (size_t)ref[l].width * ref[l].height * 4) == 0;
    }
    uint64_t texels = 0;
    for (uint32_t l = 0; l < count; ++l) texels += (uint64_t)ref[l].width * ref[l].height;
    iseam_stitch_map_info info;
    info.struct_size = sizeof info;
    iseam_stitch_map_get_info(map, &info);
    const double mr = median(t_ref, 5);
    printf("| %-28s | %5ux%-5u | %2u | %2u | %8llu | %10llu | %8.2f | %8.1f |", name, W, H, info.levels, count,
           (unsigned long long)info.rows, (unsigned long long)texels, 1e3 * mr, 1e-6 * (double)texels / mr);
    if (dmap) {
        const double md = median(t_dev, 5);
        printf(" %8.2f | %8.1f | %5.2f | %6.1f | %s |\n", 1e3 * md, 1e-6 * (double)texels / md, mr / md, 1e3 * upload,
               same ? "yes" : "NO");
    } else {
        printf(" - | - | - | - | (no OpenCL device) |\n");
    }
    fflush(stdout);
    if (dmap) iseam_device_map_destroy(dmap);
    for (uint32_t l = 0; l < count; ++l) free(ref[l].data), free(dev[l].data);
    free(painted);
}

typedef struct input {
    char name[128];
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
    uint32_t stitch_levels = 4;
    const char* gpp = "../shared/gpp";
    const char* only = NULL;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--filter") && i + 1 < argc) {
            if (iseam_filter_parse(argv[++i], &o.filter) != ISEAM_STATUS_OK) return fprintf(stderr, "%s\n", iseam_last_error()), 2;
        } else if (!strcmp(argv[i], "--repeat") && i + 1 < argc) {
            repeat = atoi(argv[++i]);
            if (repeat < 1 || repeat > MAX_REPEAT) return fprintf(stderr, "--repeat in 1..%d\n", MAX_REPEAT), 2;
        } else if (!strcmp(argv[i], "--gpp") && i + 1 < argc) {
            gpp = argv[++i];
        } else if (!strcmp(argv[i], "--stitch-levels") && i + 1 < argc) {
            /* the chain table builds at the automatic scale with this L */
            stitch_levels = (uint32_t)atoi(argv[++i]);
            if (stitch_levels < 1 || stitch_levels > 4) return fprintf(stderr, "--stitch-levels in 1..4\n"), 2;
        } else if (!strcmp(argv[i], "--only") && i + 1 < argc) {
            only = argv[++i];
        } else {
            printf("usage: bench_mip [--filter F] [--repeat N] [--gpp DIR] [--stitch-levels L] [--only SUBSTRING]\n");
            return strcmp(argv[i], "--help") ? 2 : 0;
        }
    }

    input inputs[64];
    int n = 0;
    model_cube_sphere(32, &inputs[n].model), inputs[n].mesh = NULL;
    snprintf(inputs[n++].name, sizeof inputs[0].name, "gen: cube-sphere 32");
    DIR* dir = opendir(gpp);
    if (dir) {
        char* names[64];
        int m = 0;
        for (struct dirent* e; (e = readdir(dir)) && m < 64;) {
            size_t len = strlen(e->d_name);
            if (len > 4 && !strcmp(e->d_name + len - 4, ".obj")) names[m++] = strdup(e->d_name);
        }
        closedir(dir);
        qsort(names, (size_t)m, sizeof(char*), (int (*)(const void*, const void*))strcmp);
        for (int i = 0; i < m && n < 64; ++i) {
            char path[4096];
            snprintf(path, sizeof path, "%s/%s", gpp, names[i]);
            memset(&inputs[n], 0, sizeof inputs[n]);
            if (iseam_mesh_read(path, &inputs[n].mesh) == ISEAM_STATUS_OK) {
                snprintf(inputs[n].name, sizeof inputs[n].name, "%.*s", (int)(strlen(names[i]) - 4), names[i]);
                ++n;
            }
            free(names[i]);
        }
    } else {
        printf("(%s not found: shared meshes skipped)\n\n", gpp);
    }

    printf("iseam %s seamless MIP levels: filter %s, one scale per mesh for every L, median of %d builds\n\n", iseam_version_string(),
           iseam_filter_name(o.filter), repeat);
    printf("| %-28s | L | build s | vs L=1 | scale | atlas       | fill  | texel | rows (level 0, 1, ...) |\n", "mesh");
    printf("|---|---|---|---|---|---|---|---|---|\n");
    for (int i = 0; i < n; ++i) {
        if (only && !strstr(inputs[i].name, only)) continue;
        const iseam_mesh_desc d = desc_of(&inputs[i]);
        double base = 0;
        /* One scale for every L, so that fill and time compare: the automatic
         * scale of L = 1 rounded to a multiple of 8 (what L = 4 needs). */
        {
            iseam_atlas* atlas = NULL;
            o.mip_levels = 1;
            o.scale = 0;
            if (iseam_atlas_build(&d, &o, &atlas) != ISEAM_STATUS_OK) {
                printf("| %-28s | build failed: %s |\n", inputs[i].name, iseam_last_error());
                continue;
            }
            const uint32_t k = iseam_atlas_scale(atlas);
            o.scale = k < 12 ? 8 : (k + 4) / 8 * 8;
            iseam_atlas_destroy(atlas);
        }
        for (uint32_t L = 1; L <= 4; ++L) {
            double t[MAX_REPEAT];
            iseam_report rep;
            rep.struct_size = sizeof rep;
            o.mip_levels = L;
            int ok = 1;
            for (int r = 0; r < repeat && ok; ++r) {
                iseam_atlas* atlas = NULL;
                double t0 = now();
                ok = iseam_atlas_build(&d, &o, &atlas) == ISEAM_STATUS_OK;
                t[r] = now() - t0;
                if (ok && r == 0) iseam_atlas_get_report(atlas, &rep);
                iseam_atlas_destroy(atlas);
            }
            if (!ok) {
                printf("| %-28s | %u | build failed: %s |\n", inputs[i].name, L, iseam_last_error());
                continue;
            }
            const double m = median(t, repeat);
            if (L == 1) base = m;
            printf("| %-28s | %u | %7.3f | %6.2f | %5u | %5ux%-5u | %5.3f | %5.3f | ", inputs[i].name, L, m, m / base,
                   rep.scale, rep.width, rep.height, rep.fill_ratio, rep.texel_utilisation);
            for (uint32_t l = 0; l < rep.mip_levels; ++l)
                printf("%s%llu", l ? ", " : "", (unsigned long long)rep.level_rows[l]);
            printf(" |\n");
            fflush(stdout);
        }
    }

    iseam_runtime_options ro;
    iseam_runtime_options_init(&ro);
    if (iseam_runtime_create(&ro, &g_runtime) != ISEAM_STATUS_OK) g_runtime = NULL;
    iseam_runtime_info ri;
    ri.struct_size = sizeof ri;
    printf("\nWhole stitched MIP chain (RGBA8, random texels, full chain to 1x1), L = %u, median of 5; "
           "OpenCL: %s\n\n",
           stitch_levels, g_runtime && iseam_runtime_get_info(g_runtime, &ri) == ISEAM_STATUS_OK ? ri.device.name : "none");
    printf("| %-28s | atlas       | L  | levels | rows | texels | reference ms | Mtex/s | OpenCL ms | Mtex/s | ref/CL | "
           "upload ms | same bytes |\n", "mesh");
    printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    o.mip_levels = stitch_levels;
    o.scale = 0;
    for (int i = 0; i < n; ++i) {
        if (only && !strstr(inputs[i].name, only)) continue;
        const iseam_mesh_desc d = desc_of(&inputs[i]);
        iseam_atlas* atlas = NULL;
        if (iseam_atlas_build(&d, &o, &atlas) == ISEAM_STATUS_OK) stitch_row(inputs[i].name, atlas);
        iseam_atlas_destroy(atlas);
    }
    if (g_runtime) iseam_runtime_destroy(g_runtime);
    for (int i = 0; i < n; ++i) {
        if (inputs[i].mesh) iseam_mesh_destroy(inputs[i].mesh);
        else model_free(&inputs[i].model);
    }
    return 0;
}
