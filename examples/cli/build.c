/* iseam build MESH -o DIR: the atlas, its stitch map and the build report. */
#if !defined(_WIN32)
#define _POSIX_C_SOURCE 200809L
#endif

#include "cli.h"

#include <errno.h>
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
static const char* g_levels_path;
static int g_have_levels, g_have_density;

/* --texel-density D: a finite number > 0, or 'auto'. */
static int parse_density(const char* v, void* target) {
    char* end = NULL;
    double x;
    if (strcmp(v, "auto") == 0) {
        *(double*)target = ISEAM_TEXEL_DENSITY_AUTO;
        return 1;
    }
    x = strtod(v, &end);
    if (end == v || *end != '\0' || !(x > 0) || !(x <= 1e300)) {
        usage_error("--texel-density expects a number > 0 (texels per world unit) or 'auto', got '%s'", v);
        return 0;
    }
    *(double*)target = x;
    return 1;
}

/* The levels file (--levels): whitespace-separated decimal integers in
 * [0, max_level], one per input facet. Returns a malloc'ed array and its
 * entry count and the line of each entry's end (for the count message), or
 * NULL after a message naming the file, line and entry. */
typedef struct levels_file {
    uint8_t* levels;
    size_t count;
    size_t last_line; /* line of the last entry (1 when empty) */
} levels_file;

static int read_levels_file(const char* path, uint32_t max_level, levels_file* out) {
    FILE* f = fopen(path, "rb");
    size_t capacity = 0, line = 1;
    int c;
    memset(out, 0, sizeof *out);
    out->last_line = 1;
    if (!f) return error("%s: cannot open the levels file: %s", path, strerror(errno)), 0;
    c = fgetc(f);
    for (;;) {
        char token[32];
        size_t n = 0, k;
        int digits = 1, too_long = 0;
        unsigned long value = 0;
        while (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v') {
            if (c == '\n') ++line;
            c = fgetc(f);
        }
        if (c == EOF) break;
        while (c != EOF && !(c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v')) {
            if (n + 1 < sizeof token) token[n++] = (char)c;
            else too_long = 1;
            c = fgetc(f);
        }
        token[n] = '\0';
        for (k = (token[0] == '-' || token[0] == '+') ? 1 : 0; k < n; ++k)
            if (token[k] < '0' || token[k] > '9') digits = 0;
        if (n == 0 || (n == 1 && (token[0] == '-' || token[0] == '+'))) digits = 0;
        for (k = 0; k < n; ++k) {
            if (token[k] < 0x20 || token[k] > 0x7e) token[k] = '?'; /* printable in the message */
        }
        if (!digits) {
            error("%s:%zu: entry %zu (facet %zu): '%s%s' is not an integer (expected one facet level, 0 to %u, per "
                  "facet)",
                  path, line, out->count + 1, out->count, token, too_long ? "..." : "", max_level);
            break;
        }
        if (token[0] == '-') {
            int zero = 1;
            for (k = 1; k < n; ++k) zero &= token[k] == '0';
            if (!zero) {
                error("%s:%zu: entry %zu (facet %zu): level %s is negative (levels are 0 to %u)", path, line,
                      out->count + 1, out->count, token, max_level);
                break;
            }
        }
        for (k = (token[0] == '-' || token[0] == '+') ? 1 : 0; k < n && value <= max_level; ++k)
            value = value * 10 + (unsigned long)(token[k] - '0');
        if (too_long || value > max_level) {
            error("%s:%zu: entry %zu (facet %zu): level %s%s is above --max-level %u", path, line, out->count + 1,
                  out->count, token, too_long ? "..." : "", max_level);
            break;
        }
        if (out->count == capacity) {
            size_t grown = capacity ? capacity * 2 : 4096;
            uint8_t* p = (uint8_t*)realloc(out->levels, grown);
            if (!p) {
                error("out of memory");
                break;
            }
            out->levels = p;
            capacity = grown;
        }
        out->levels[out->count++] = (uint8_t)value;
        out->last_line = line;
    }
    if (c == EOF && ferror(f)) error("%s: read failed: %s", path, strerror(errno));
    else if (c == EOF) {
        fclose(f);
        return 1;
    }
    fclose(f);
    free(out->levels);
    out->levels = NULL;
    return 0;
}

/* Checks the levels against the mesh (one per input facet). A UV-less mesh
 * that the build splits into quads (one quad per corner) also takes one
 * level per quad, as the facet_levels.txt of such a build lists them, if
 * the quads of each input facet agree. Returns 0 after a message. */
static int match_levels(const char* path, levels_file* lf, const iseam_mesh_desc* d) {
    size_t f, split = 0, corners = 0;
    int all_quads = 1;
    for (f = 0; f < d->facet_count; ++f) {
        corners += d->facet_sizes[f];
        all_quads &= d->facet_sizes[f] == 4;
    }
    if (!d->uvs && !all_quads) split = corners;
    if (lf->count == d->facet_count) return 1;
    if (split && lf->count == split) {
        size_t q = 0;
        for (f = 0; f < d->facet_count; ++f) {
            uint32_t j;
            for (j = 1; j < d->facet_sizes[f]; ++j)
                if (lf->levels[q + j] != lf->levels[q]) {
                    error("%s: entries %zu to %zu (the quads of facet %zu, which the build splits into quads) "
                          "differ: entry %zu is %u, entry %zu is %u; give one level per input facet",
                          path, q + 1, q + d->facet_sizes[f], f, q + 1, lf->levels[q], q + j + 1, lf->levels[q + j]);
                    return 0;
                }
            lf->levels[f] = lf->levels[q];
            q += d->facet_sizes[f];
        }
        lf->count = d->facet_count;
        return 1;
    }
    if (lf->count > d->facet_count) {
        error("%s:%zu: %zu entries, one too many from entry %zu on: the mesh has %zu facets (one level per facet, "
              "in input order)",
              path, lf->last_line, lf->count, d->facet_count + 1, d->facet_count);
    } else if (lf->count == 0) {
        error("%s: too few entries: 0 (no level in the file), the mesh has %zu facets (one level per facet, in "
              "input order)",
              path, d->facet_count);
    } else {
        error("%s: too few entries: %zu (the last on line %zu), the mesh has %zu facets (one level per facet, in "
              "input order)",
              path, lf->count, lf->last_line, d->facet_count);
    }
    return 0;
}

/* facet_levels.txt: one level per facet of the built mesh, a line each. */
static char* levels_text(const iseam_atlas* atlas, size_t facets) {
    const uint8_t* levels = iseam_atlas_facet_levels(atlas);
    char* text = (char*)malloc((size_t)facets * 2 + 1);
    size_t n = 0, f;
    if (!text || !levels) return free(text), NULL;
    for (f = 0; f < facets; ++f) {
        text[n++] = (char)('0' + levels[f] % 10);
        if (f + 1 < facets) text[n++] = '\n';
    }
    text[n] = '\0';
    return text;
}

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
    {"--levels", NULL, "FILE", CLI_STRING, &g_levels_path, 0, 0, 0, NULL, NULL, &g_have_levels,
     "adaptive resolution: a facet level per input facet, in input\n"
     "order (whitespace-separated integers, 0 to --max-level): facet f\n"
     "gets K * 2^level texels per grid unit. DIR/facet_levels.txt of\n"
     "an earlier build is such a file (for a mesh without UVs that the\n"
     "build splits into quads, its entries are the quads; those of one\n"
     "facet must agree)",
     NULL, NULL},
    {"--texel-density", NULL, "D", CLI_CUSTOM, &g_options.texel_density, 0, 0, 0, NULL, parse_density, &g_have_density,
     "adaptive resolution from a target density instead of --levels: D\n"
     "texels per world unit (a number > 0), each facet at the lowest\n"
     "level whose texels are that fine on the surface; 'auto': the\n"
     "area-weighted median facet keeps level 0 and the atlas aims at\n"
     "the automatic scale's size",
     NULL, NULL},
    {"--max-level", NULL, "N", CLI_U32, &g_options.max_level, 0, ISEAM_MAX_FACET_LEVEL, 0, NULL, NULL, NULL,
     "highest facet level, 0 to 8 (default 8): caps --texel-density,\n"
     "and --levels entries above it are errors",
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
    char* paths[4] = {NULL, NULL, NULL, NULL};
    int path_count = 3, written = 0;
    char* levels_txt = NULL;
    levels_file lf;
    iseam_mesh* mesh = NULL;
    created_dirs created;
    void (*old_handler)(int);

    iseam_build_options_init(&g_options);
    memset(&lf, 0, sizeof lf);
    if (!cli_parse(&kBuild, argc, argv, &mesh_path, 1, &positionals, "(one MESH only)")) return EXIT_USAGE;
    if (!mesh_path) {
        usage_error("missing MESH");
        return EXIT_USAGE;
    }
    if (!g_dir) {
        usage_error("missing -o DIR");
        return EXIT_USAGE;
    }
    if (g_have_levels && g_have_density) {
        usage_error("--levels and --texel-density are alternatives: give one");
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

    /* --levels: the file first (its own errors), then the mesh, whose facet
     * count it must match, built from its arrays. */
    if (g_have_levels) {
        iseam_mesh_desc desc;
        if (!read_levels_file(g_levels_path, g_options.max_level, &lf)) return EXIT_FAILURE;
        iseam_mesh_desc_init(&desc);
        if (iseam_mesh_read(mesh_path, &mesh) != ISEAM_STATUS_OK ||
            iseam_mesh_get_desc(mesh, &desc) != ISEAM_STATUS_OK) {
            free(lf.levels);
            iseam_mesh_destroy(mesh);
            return library_error();
        }
        if (!match_levels(g_levels_path, &lf, &desc)) {
            free(lf.levels);
            iseam_mesh_destroy(mesh);
            return EXIT_FAILURE;
        }
        g_options.facet_levels = lf.levels;
        g_options.facet_level_count = lf.count;
        old_handler = signal(SIGINT, on_sigint);
        status = iseam_atlas_build(&desc, &g_options, &atlas);
        iseam_mesh_destroy(mesh);
        free(lf.levels);
        g_options.facet_levels = NULL;
    } else {
        old_handler = signal(SIGINT, on_sigint);
        status = iseam_atlas_build_from_file(mesh_path, &g_options, &atlas);
    }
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
    /* facet_levels.txt whenever levels are used (given, or from a density). */
    {
        iseam_report r;
        int any = 0, l;
        memset(&r, 0, sizeof r);
        r.struct_size = sizeof r;
        if (iseam_atlas_get_report(atlas, &r) == ISEAM_STATUS_OK)
            for (l = 1; l <= (int)ISEAM_MAX_FACET_LEVEL; ++l) any |= r.facets_per_level[l] != 0;
        if (g_have_levels || g_have_density || any) {
            iseam_mesh_desc built;
            iseam_mesh_desc_init(&built);
            levels_txt = iseam_atlas_get_mesh(atlas, &built) == ISEAM_STATUS_OK
                             ? levels_text(atlas, built.facet_count)
                             : NULL;
            if (!levels_txt) {
                signal(SIGINT, old_handler);
                iseam_free(report);
                iseam_atlas_destroy(atlas);
                return error("out of memory");
            }
            path_count = 4;
        }
    }

    /* Everything is built: now write, and undo all of it if any write fails. */
    created.count = 0;
    paths[0] = join_path(g_dir, "atlas.obj");
    paths[1] = join_path(g_dir, "atlas.ism");
    paths[2] = join_path(g_dir, "report.json");
    if (path_count == 4) paths[3] = join_path(g_dir, "facet_levels.txt");
    if (!paths[0] || !paths[1] || !paths[2] || (path_count == 4 && !paths[3])) ok = (error("out of memory"), 0);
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
    if (ok && path_count == 4) {
        if (!write_text_file(paths[3], levels_txt)) ok = 0;
        else written = 4;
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
            if (r.facets_per_level[0] != r.facets) {
                int l, top = 0;
                for (l = 1; l <= (int)ISEAM_MAX_FACET_LEVEL; ++l)
                    if (r.facets_per_level[l]) top = l;
                printf("facet levels (facets per level):");
                for (l = 0; l <= top; ++l)
                    printf("%s %d: %llu", l ? "," : "", l, (unsigned long long)r.facets_per_level[l]);
                printf("\n%llu required texels, %llu stitch rows (%llu weighted, %llu terms), %u wave%s\n",
                       (unsigned long long)r.required_texels, (unsigned long long)r.constrained_texels,
                       (unsigned long long)r.weighted_rows, (unsigned long long)r.weighted_terms, r.stitch_waves,
                       r.stitch_waves == 1 ? "" : "s");
            }
        } else {
            library_error();
        }
        if (path_count == 4)
            printf("wrote %s, %s, %s, %s\n", paths[0], paths[1], paths[2], paths[3]);
        else
            printf("wrote %s, %s, %s\n", paths[0], paths[1], paths[2]);
        free_created_dirs(&created);
    }
    for (i = 0; i < 4; ++i) free(paths[i]);
    free(levels_txt);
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
    "  DIR/report.json  the build report\n"
    "  DIR/facet_levels.txt  with --levels or --texel-density (or any facet above level 0):\n"
    "                   each facet's level, a line per facet of the built mesh, the format\n"
    "                   --levels reads (so --levels DIR/facet_levels.txt rebuilds the same atlas)\n",
    kOptions, sizeof kOptions / sizeof kOptions[0]};
