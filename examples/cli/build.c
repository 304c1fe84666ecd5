/* iseam build MESH -o DIR: the atlas, its stitch map and the build report. */
#if !defined(_WIN32)
#define _POSIX_C_SOURCE 200809L
#endif

#include "cli.h"

#include <signal.h>
#include <stdlib.h>
#include <string.h>

#if defined(_WIN32)
#include <io.h>
#define ISEAM_ISATTY(f) _isatty(_fileno(f))
#else
#include <unistd.h>
#define ISEAM_ISATTY(f) isatty(fileno(f))
#endif

/* Ctrl-C during a build cancels it through the progress callback. */
static volatile sig_atomic_t g_interrupted = 0;
static void on_sigint(int sig) {
    (void)sig;
    g_interrupted = 1;
}

typedef struct progress_state {
    int quiet;
    int tty;       /* one line, redrawn with the stage and its percentage; else a line per stage */
    int line_open; /* the tty line is on screen */
    char stage[64];
    int percent;
} progress_state;

/* Clears the tty line (the summary or the error comes next). */
static void progress_done(progress_state* p) {
    if (!p->line_open) return;
    fprintf(stderr, "\r%-40s\r", "");
    fflush(stderr);
    p->line_open = 0;
}

static int on_progress(void* user, const char* stage, double fraction) {
    progress_state* p = (progress_state*)user;
    int percent;
    if (g_interrupted) return 1;
    if (p->quiet || !stage) return 0;
    if (!(fraction >= 0)) fraction = 0;
    if (fraction > 1) fraction = 1;
    percent = (int)(fraction * 100.0 + 0.5);
    if (strncmp(p->stage, stage, sizeof p->stage - 1) != 0) {
        strncpy(p->stage, stage, sizeof p->stage - 1);
        p->stage[sizeof p->stage - 1] = '\0';
        p->percent = -1;
        if (!p->tty) fprintf(stderr, "iseam: %s\n", p->stage);
    }
    if (p->tty && percent != p->percent) {
        fprintf(stderr, "\r  building: %-12s %3d%%", p->stage, percent);
        fflush(stderr);
        p->line_open = 1;
        p->percent = percent;
    }
    return 0;
}

static iseam_build_options g_options;
static const char* g_dir;
static int g_quiet;
static uint32_t g_size[2];
static int g_have_size;

static const cli_option kOptions[] = {
    {"--output", "-o", "DIR", CLI_STRING, &g_dir, 0, 0, 0, NULL, NULL, NULL,
     "output directory, created if missing (required)", NULL, NULL},
    {"--filter", NULL, "F", CLI_FILTER, &g_options.filter, 0, 0, 0, NULL, NULL, NULL,
     "the texture filter the atlas will be sampled with: nearest,\nbilinear (default), biquadratic or bicubic", NULL,
     NULL},
    {"--scale", NULL, "K", CLI_U32, &g_options.scale, 1, ISEAM_MAX_SCALE, 0, "omit it for the automatic scale", NULL,
     NULL,
     "base scale, texels per grid unit (integer >= 1); omit it for the\nautomatic scale (the even K that brings the "
     "atlas near 1024)",
     NULL, NULL},
    {"--max-size", NULL, "N", CLI_U32, &g_options.max_size, 1, ISEAM_MAX_ATLAS_SIDE, 0, NULL, NULL, NULL,
     "fail if the atlas would be wider or taller than N texels\n(default 16384)", NULL, NULL},
    {"--no-coalesce", NULL, NULL, CLI_FLAG, &g_options.coalesce, 0, 0, 0, NULL, NULL, NULL,
     "keep every facet its own chart (no merging)", NULL, NULL},
    {"--no-firewalls", NULL, NULL, CLI_FLAG, &g_options.firewalls, 0, 0, 0, NULL, NULL, NULL,
     "let charts grow across the whole surface (no segmentation into\ncompact disk-like regions first)", NULL, NULL},
    {"--region-facets", NULL, "N", CLI_U32, &g_options.region_facets, 0, UINT32_MAX, 0, NULL, NULL, NULL,
     "target facets per firewall region (default: automatic)", NULL, NULL},
    {"--no-rotate", NULL, NULL, CLI_FLAG, &g_options.rotate_charts, 0, 0, 0, NULL, NULL, NULL,
     "pack charts without quarter turns", NULL, NULL},
    {"--power-of-two", NULL, NULL, CLI_FLAG, &g_options.power_of_two, 0, 0, 1, NULL, NULL, NULL,
     "round both atlas sides up to powers of two", NULL, NULL},
    {"--square", NULL, NULL, CLI_FLAG, &g_options.square, 0, 0, 1, NULL, NULL, NULL, "make the atlas square", NULL,
     NULL},
    {"--size", NULL, "WxH", CLI_SIZE, g_size, 1, ISEAM_MAX_ATLAS_SIDE, 0, NULL, NULL, &g_have_size,
     "exactly this atlas size; fails if the charts do not fit", NULL, NULL},
    {"--threads", NULL, "N", CLI_U32, &g_options.threads, 1, 1024, 0, "omit it for all cores", NULL, NULL,
     "build threads, 1 to 1024 (default: all cores); the outputs are\nthe same bytes for any N", NULL, NULL},
    {"--max-memory", NULL, "SIZE", CLI_BYTES, &g_options.max_memory, 0, 0, 0, NULL, NULL, NULL,
     "fail at once if the build's estimate of its memory exceeds SIZE\n(bytes, or with K, M, G, T: 512M, 4G; 'none': "
     "no limit); default\nhalf of this machine's memory",
     NULL, NULL},
    {"--mip-levels", NULL, "L", CLI_U32, &g_options.mip_levels, 1, ISEAM_MAX_STITCH_LEVELS, 0, NULL, NULL, NULL,
     "keep L MIP levels seamless (default 1: level 0 only): charts are\n"
     "packed for the coarsest, the stitch map gets one level per MIP\n"
     "level, for 'iseam stitch --mip'; the scale, --max-size and --size\n"
     "must then be multiples of 2^(L-1) (the automatic scale is one)",
     NULL, NULL},
    {"--quiet", "-q", NULL, CLI_FLAG, &g_quiet, 0, 0, 1, NULL, NULL, NULL,
     "print nothing but errors (no progress, no summary)", NULL, NULL},
};

static int run(int argc, char** argv) {
    const char* mesh_path = NULL;
    size_t positionals = 0;
    int i, ok = 1;
    iseam_atlas* atlas = NULL;
    iseam_status status;
    progress_state progress;
    char* report = NULL;
    char* paths[3] = {NULL, NULL, NULL};
    int written = 0;
    created_dirs created;
    void (*old_handler)(int);

    iseam_build_options_init(&g_options);
    if (!cli_parse(&kBuild, argc, argv, &mesh_path, 1, &positionals, "(one MESH only)")) return EXIT_USAGE;
    if (!mesh_path) {
        usage_error("missing MESH");
        return EXIT_USAGE;
    }
    if (!g_dir) {
        usage_error("missing -o DIR");
        return EXIT_USAGE;
    }
    if (g_have_size) {
        g_options.fixed_width = g_size[0];
        g_options.fixed_height = g_size[1];
        if (g_options.max_size < g_size[0] || g_options.max_size < g_size[1])
            g_options.max_size = g_size[0] > g_size[1] ? g_size[0] : g_size[1];
    }

    memset(&progress, 0, sizeof progress);
    progress.quiet = g_quiet;
    progress.tty = ISEAM_ISATTY(stderr);
    g_options.progress = on_progress;
    g_options.progress_user_data = &progress;

    old_handler = signal(SIGINT, on_sigint);
    status = iseam_atlas_build_from_file(mesh_path, &g_options, &atlas);
    progress_done(&progress);
    if (status != ISEAM_STATUS_OK) {
        signal(SIGINT, old_handler);
        return library_error();
    }
    report = iseam_atlas_report_json(atlas);
    if (!report) {
        signal(SIGINT, old_handler);
        iseam_atlas_destroy(atlas);
        return library_error();
    }

    /* Everything is built: now write, and undo all of it if any write fails. */
    created.count = 0;
    paths[0] = join_path(g_dir, "atlas.obj");
    paths[1] = join_path(g_dir, "atlas.ism");
    paths[2] = join_path(g_dir, "report.json");
    if (!paths[0] || !paths[1] || !paths[2]) ok = (error("out of memory"), 0);
    if (ok) ok = make_directories(g_dir, &created);
    if (ok) {
        if (iseam_atlas_write_obj(atlas, paths[0]) != ISEAM_STATUS_OK) ok = (library_error(), 0);
        else written = 1;
    }
    if (ok) {
        if (iseam_stitch_map_save(iseam_atlas_stitch_map(atlas), paths[1]) != ISEAM_STATUS_OK)
            ok = (library_error(), 0);
        else written = 2;
    }
    if (ok) {
        if (!write_text_file(paths[2], report)) ok = 0;
        else written = 3;
    }
    if (ok && g_interrupted) ok = (error("interrupted"), 0);
    signal(SIGINT, old_handler);
    if (!ok) {
        for (i = 0; i < written; ++i) remove(paths[i]);
        remove_created_dirs(&created);
    } else if (g_quiet) {
        free_created_dirs(&created);
    } else {
        /* Summary, from the build report. */
        iseam_report r;
        memset(&r, 0, sizeof r);
        r.struct_size = sizeof r;
        if (iseam_atlas_get_report(atlas, &r) == ISEAM_STATUS_OK) {
            printf("atlas %u x %u texels, filter %s, scale %u\n", r.width, r.height, iseam_filter_name(r.filter),
                   r.scale);
            if (r.mip_levels > 1 && r.mip_levels <= ISEAM_MAX_STITCH_LEVELS)
                printf("%u seamless MIP levels, down to %u x %u\n", r.mip_levels, r.level_width[r.mip_levels - 1],
                       r.level_height[r.mip_levels - 1]);
            printf("%llu facets%s, %llu chart%s, fill ratio %.3f\n", (unsigned long long)r.facets,
                   r.quad_split ? " (the input split into quads: it has no UVs and is not all quads)" : "",
                   (unsigned long long)r.charts, r.charts == 1 ? "" : "s", r.fill_ratio);
        } else {
            library_error();
        }
        printf("wrote %s, %s, %s\n", paths[0], paths[1], paths[2]);
        free_created_dirs(&created);
    }
    for (i = 0; i < 3; ++i) free(paths[i]);
    iseam_free(report);
    iseam_atlas_destroy(atlas);
    return ok ? EXIT_SUCCESS : EXIT_FAILURE;
}

const cli_command kBuild = {
    "build", run, "build an atlas and its stitch map from a mesh with a GPP",
    "usage: iseam build MESH -o DIR [options]",
    "Builds a texture atlas and its stitch map from MESH, a mesh with a grid-preserving\n"
    "parameterization: OBJ with per-corner vt (.obj.gz too), PLY, OFF, OM, or glTF\n"
    "(.gltf, .glb) with TEXCOORD_0. A polygon mesh without UVs is accepted too: each quad\n"
    "is one grid cell, after splitting every facet into quads unless all are quads\n"
    "already. The build completes before anything is written; on failure no file is\n"
    "left in DIR. Writes:\n"
    "  DIR/atlas.obj    the mesh with its atlas UVs\n"
    "  DIR/atlas.ism    the stitch map, for 'iseam stitch'\n"
    "  DIR/report.json  the build report\n",
    kOptions, sizeof kOptions / sizeof kOptions[0]};
