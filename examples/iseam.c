/*
 * iseam — command-line tool over the public C API (include/iseam/iseam.h) and
 * libc only, so it doubles as an example of that API.
 *
 *   iseam build MESH -o DIR     atlas.obj + atlas.ism + report.json
 *   iseam stitch MAP IN -o OUT  apply a stitch map to a painted atlas image
 *   iseam check MESH IMAGE      measure the seam error of a textured mesh
 *   iseam bake ATLAS -o IMAGE   fill an atlas image (pattern, textured mesh, vertex colours)
 *   iseam render ATLAS IMAGE -o PNG   draw the textured mesh in software
 *   iseam info --devices        list the OpenCL devices `stitch --device` can use
 *
 * Exit status: 0 success, 1 error (message "iseam: ..." on stderr, from
 * iseam_last_error()), 2 usage error. `iseam check --max-error` exits 1 when
 * the error is larger.
 */
#if !defined(_WIN32)
#define _POSIX_C_SOURCE 200809L
#endif

#include "iseam/iseam.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#if defined(_WIN32)
#include <direct.h>
#include <io.h>
#define ISEAM_MKDIR(p) _mkdir(p)
#define ISEAM_RMDIR(p) _rmdir(p)
#define ISEAM_ISATTY(f) _isatty(_fileno(f))
#else
#include <unistd.h>
#define ISEAM_MKDIR(p) mkdir((p), 0777)
#define ISEAM_RMDIR(p) rmdir(p)
#define ISEAM_ISATTY(f) isatty(fileno(f))
#endif

#define EXIT_USAGE 2

/* ------------------------------------------------------------ utilities */

/* Name of the running subcommand, for usage messages. */
static const char* g_command = "";

static void usage_error(const char* fmt, ...) {
    va_list args;
    va_start(args, fmt);
    fprintf(stderr, "iseam %s: ", g_command);
    vfprintf(stderr, fmt, args);
    fprintf(stderr, "\nTry 'iseam %s --help'.\n", g_command);
    va_end(args);
}

/* The library's message for the last failed call. */
static int library_error(void) {
    fprintf(stderr, "iseam: %s\n", iseam_last_error());
    return EXIT_FAILURE;
}

static int error(const char* fmt, ...) {
    va_list args;
    va_start(args, fmt);
    fprintf(stderr, "iseam: ");
    vfprintf(stderr, fmt, args);
    fprintf(stderr, "\n");
    va_end(args);
    return EXIT_FAILURE;
}

/* Matches "--name" (value in the next argument) or "--name=value". */
static int is_option(const char* arg, const char* name, const char** inline_value) {
    size_t n = strlen(name);
    *inline_value = NULL;
    if (strncmp(arg, name, n) != 0) return 0;
    if (arg[n] == '\0') return 1;
    if (arg[n] == '=') {
        *inline_value = arg + n + 1;
        return 1;
    }
    return 0;
}

/* The value of option argv[*i] (inline or the next argument); NULL after a
 * usage message if it is missing. */
static const char* option_value(int argc, char** argv, int* i, const char* name, const char* inline_value) {
    if (inline_value) return inline_value;
    if (*i + 1 >= argc) {
        usage_error("%s needs a value", name);
        return NULL;
    }
    return argv[++*i];
}

/* Unsigned decimal integer, whole string, no sign. */
static int parse_u64(const char* s, unsigned long long max, unsigned long long* out) {
    char* end = NULL;
    unsigned long long v;
    if (!s || *s < '0' || *s > '9') return 0;
    errno = 0;
    v = strtoull(s, &end, 10);
    if (errno != 0 || *end != '\0' || v > max) return 0;
    *out = v;
    return 1;
}

static int parse_u32_option(const char* name, const char* s, uint32_t* out) {
    unsigned long long v;
    if (!parse_u64(s, UINT32_MAX, &v)) {
        usage_error("%s expects a non-negative integer, got '%s'", name, s);
        return 0;
    }
    *out = (uint32_t)v;
    return 1;
}

/* "X,Y,W,H": four unsigned integers (a rectangle of texels). */
static int parse_rect_option(const char* name, const char* s, iseam_rect* out) {
    unsigned long long v[4];
    char buf[96];
    char* p = buf;
    int k;
    if (strlen(s) >= sizeof buf) goto bad;
    strcpy(buf, s);
    for (k = 0; k < 4; ++k) {
        char* comma = k < 3 ? strchr(p, ',') : NULL;
        if (k < 3 && !comma) goto bad;
        if (comma) *comma = '\0';
        if (!parse_u64(p, UINT32_MAX, &v[k])) goto bad;
        p = comma ? comma + 1 : p;
    }
    out->x = (uint32_t)v[0];
    out->y = (uint32_t)v[1];
    out->width = (uint32_t)v[2];
    out->height = (uint32_t)v[3];
    return 1;
bad:
    usage_error("%s expects X,Y,W,H (four non-negative integers), got '%s'", name, s);
    return 0;
}

/* A byte count: an integer with an optional K, M, G or T (powers of 1024), or
 * "none" for no limit (UINT64_MAX). */
static int parse_bytes_option(const char* name, const char* s, uint64_t* out) {
    static const char units[] = "KMGT";
    char* end = NULL;
    unsigned long long v;
    const char* unit;
    if (strcmp(s, "none") == 0) {
        *out = UINT64_MAX;
        return 1;
    }
    errno = 0;
    v = (*s >= '0' && *s <= '9') ? strtoull(s, &end, 10) : 0;
    if (!end || errno != 0 || v == 0 || (*end && (end[1] || !(unit = strchr(units, *end))))) {
        usage_error("%s expects a size such as 2G, 512M or 1048576 (bytes), or 'none'; got '%s'", name, s);
        return 0;
    }
    if (*end) {
        int shift = 10 * (int)(unit - units + 1);
        if (v > (UINT64_MAX >> shift)) {
            usage_error("%s: %s is too large", name, s);
            return 0;
        }
        v <<= shift;
    }
    *out = v;
    return 1;
}

static int parse_filter_option(const char* s, iseam_filter* out) {
    if (iseam_filter_parse(s, out) != ISEAM_STATUS_OK) {
        usage_error("--filter: %s", iseam_last_error());
        return 0;
    }
    return 1;
}

static int wants_help(int argc, char** argv) {
    int i;
    for (i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--") == 0) return 0;
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) return 1;
    }
    return 0;
}

static char* join_path(const char* dir, const char* name) {
    size_t n = strlen(dir);
    int slash = n > 0 && dir[n - 1] != '/';
    char* p = (char*)malloc(n + (size_t)slash + strlen(name) + 1);
    if (!p) return NULL;
    memcpy(p, dir, n);
    if (slash) p[n++] = '/';
    strcpy(p + n, name);
    return p;
}

static int is_directory(const char* path) {
    struct stat st;
    return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

static int exists(const char* path) {
    struct stat st;
    return stat(path, &st) == 0;
}

/* Directories made by make_directories(), removed again on failure. */
#define MAX_CREATED_DIRS 64
typedef struct created_dirs {
    char* paths[MAX_CREATED_DIRS];
    int count;
} created_dirs;

/* mkdir -p, remembering what it created. Returns 0 and prints on failure. */
static int make_directories(const char* path, created_dirs* created) {
    size_t n = strlen(path), i;
    char* p = (char*)malloc(n + 1);
    if (!p) return error("out of memory"), 0;
    memcpy(p, path, n + 1);
    for (i = 1; i <= n; ++i) {
        if (p[i] != '/' && p[i] != '\0') continue;
        {
            char c = p[i];
            p[i] = '\0';
            if (!is_directory(p)) {
                if (exists(p)) {
                    error("%s: exists and is not a directory", p);
                    free(p);
                    return 0;
                }
                if (ISEAM_MKDIR(p) != 0 && !is_directory(p)) {
                    error("%s: cannot create directory: %s", p, strerror(errno));
                    free(p);
                    return 0;
                }
                if (created->count < MAX_CREATED_DIRS) {
                    created->paths[created->count] = (char*)malloc(i + 1);
                    if (created->paths[created->count]) memcpy(created->paths[created->count++], p, i + 1);
                }
            }
            p[i] = c;
        }
    }
    free(p);
    return 1;
}

static void remove_created_dirs(created_dirs* created) {
    while (created->count > 0) {
        --created->count;
        ISEAM_RMDIR(created->paths[created->count]);
        free(created->paths[created->count]);
    }
}

static void free_created_dirs(created_dirs* created) {
    int i;
    for (i = 0; i < created->count; ++i) free(created->paths[i]);
    created->count = 0;
}

/* Writes text plus a newline to path through a temporary file and a rename,
 * as the library does for its own files. Returns 0 and prints on failure. */
static int write_text_file(const char* path, const char* text) {
    size_t n = strlen(path);
    char* tmp = (char*)malloc(n + sizeof ".tmp-iseam");
    FILE* f;
    int ok;
    if (!tmp) return error("out of memory"), 0;
    memcpy(tmp, path, n);
    memcpy(tmp + n, ".tmp-iseam", sizeof ".tmp-iseam");
    f = fopen(tmp, "wb");
    if (!f) {
        error("%s: cannot open for writing: %s", path, strerror(errno));
        free(tmp);
        return 0;
    }
    ok = fputs(text, f) >= 0 && fputc('\n', f) != EOF;
    ok = (fclose(f) == 0) && ok;
    if (!ok) {
        error("%s: write failed: %s", path, strerror(errno));
        remove(tmp);
        free(tmp);
        return 0;
    }
    if (rename(tmp, path) != 0) {
        error("%s: cannot rename into place: %s", path, strerror(errno));
        remove(tmp);
        free(tmp);
        return 0;
    }
    free(tmp);
    return 1;
}

/* Ctrl-C during a build cancels it through the progress callback. */
static volatile sig_atomic_t g_interrupted = 0;
static void on_sigint(int sig) {
    (void)sig;
    g_interrupted = 1;
}

/* ---------------------------------------------------------------- build */

typedef struct progress_state {
    int quiet;
    int tty;          /* one line, redrawn with the stage and its percentage; else a line per stage */
    int line_open;    /* the tty line is on screen */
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

static void help_build(FILE* out) {
    fprintf(out,
            "usage: iseam build MESH -o DIR [options]\n"
            "\n"
            "Builds a texture atlas and its stitch map from MESH, a mesh with a grid-preserving\n"
            "parameterization: OBJ with per-corner vt (.obj.gz too), PLY, OFF, OM, or glTF\n"
            "(.gltf, .glb) with TEXCOORD_0. A polygon mesh without UVs is accepted too: each quad\n"
            "is one grid cell, after splitting every facet into quads unless all are quads\n"
            "already. The build completes before anything is written; on failure no file is\n"
            "left in DIR. Writes:\n"
            "  DIR/atlas.obj    the mesh with its atlas UVs\n"
            "  DIR/atlas.ism    the stitch map, for 'iseam stitch'\n"
            "  DIR/report.json  the build report\n"
            "\n"
            "options:\n"
            "  -o, --output DIR   output directory, created if missing (required)\n"
            "  --filter F         the texture filter the atlas will be sampled with: nearest,\n"
            "                     bilinear (default), biquadratic or bicubic\n"
            "  --scale K          base scale, texels per grid unit (integer >= 1); omit it for the\n"
            "                     automatic scale (the even K that brings the atlas near 1024)\n"
            "  --max-size N       fail if the atlas would be wider or taller than N texels\n"
            "                     (default 16384)\n"
            "  --no-coalesce      keep every facet its own chart (no merging)\n"
            "  --no-firewalls     let charts grow across the whole surface (no segmentation into\n"
            "                     compact disk-like regions first)\n"
            "  --region-facets N  target facets per firewall region (default: automatic)\n"
            "  --no-rotate        pack charts without quarter turns\n"
            "  --power-of-two     round both atlas sides up to powers of two\n"
            "  --square           make the atlas square\n"
            "  --size WxH         exactly this atlas size; fails if the charts do not fit\n"
            "  --threads N        build threads, 1 to 1024 (default: all cores); the outputs are\n"
            "                     the same bytes for any N\n"
            "  --max-memory SIZE  fail at once if the build's estimate of its memory exceeds SIZE\n"
            "                     (bytes, or with K, M, G, T: 512M, 4G; 'none': no limit); default\n"
            "                     half of this machine's memory\n"
            "  --quiet            print nothing but errors (no progress, no summary)\n"
            "  -h, --help         this help\n");
}

static int cmd_build(int argc, char** argv) {
    iseam_build_options options;
    const char* mesh_path = NULL;
    const char* dir = NULL;
    int quiet = 0, i, positional_only = 0, ok = 1;
    iseam_atlas* atlas = NULL;
    iseam_status status;
    progress_state progress;
    char* report = NULL;
    char* paths[3] = {NULL, NULL, NULL};
    int written = 0;
    created_dirs created;
    void (*old_handler)(int);

    if (wants_help(argc, argv)) {
        help_build(stdout);
        return EXIT_SUCCESS;
    }
    iseam_build_options_init(&options);
    for (i = 1; i < argc; ++i) {
        const char* a = argv[i];
        const char* v = NULL;
        if (!positional_only && a[0] == '-' && a[1] != '\0') {
            if (strcmp(a, "--") == 0) {
                positional_only = 1;
            } else if (strcmp(a, "-o") == 0 || is_option(a, "--output", &v)) {
                if (!(dir = option_value(argc, argv, &i, "-o", v))) return EXIT_USAGE;
            } else if (is_option(a, "--filter", &v)) {
                if (!(v = option_value(argc, argv, &i, "--filter", v)) || !parse_filter_option(v, &options.filter))
                    return EXIT_USAGE;
            } else if (is_option(a, "--scale", &v)) {
                if (!(v = option_value(argc, argv, &i, "--scale", v)) ||
                    !parse_u32_option("--scale", v, &options.scale))
                    return EXIT_USAGE;
                if (options.scale == 0 || options.scale > ISEAM_MAX_SCALE) {
                    usage_error("--scale must be in [1, %u]; omit it for the automatic scale", ISEAM_MAX_SCALE);
                    return EXIT_USAGE;
                }
            } else if (is_option(a, "--max-size", &v)) {
                if (!(v = option_value(argc, argv, &i, "--max-size", v)) ||
                    !parse_u32_option("--max-size", v, &options.max_size))
                    return EXIT_USAGE;
                if (options.max_size == 0 || options.max_size > ISEAM_MAX_ATLAS_SIDE) {
                    usage_error("--max-size must be in [1, %u]", ISEAM_MAX_ATLAS_SIDE);
                    return EXIT_USAGE;
                }
            } else if (strcmp(a, "--no-coalesce") == 0) {
                options.coalesce = 0;
            } else if (strcmp(a, "--no-firewalls") == 0) {
                options.firewalls = 0;
            } else if (is_option(a, "--region-facets", &v)) {
                if (!(v = option_value(argc, argv, &i, "--region-facets", v)) ||
                    !parse_u32_option("--region-facets", v, &options.region_facets))
                    return EXIT_USAGE;
            } else if (strcmp(a, "--no-rotate") == 0) {
                options.rotate_charts = 0;
            } else if (is_option(a, "--threads", &v)) {
                if (!(v = option_value(argc, argv, &i, "--threads", v)) ||
                    !parse_u32_option("--threads", v, &options.threads))
                    return EXIT_USAGE;
                if (options.threads == 0 || options.threads > 1024) {
                    usage_error("--threads must be in [1, 1024]; omit it for all cores");
                    return EXIT_USAGE;
                }
            } else if (is_option(a, "--max-memory", &v)) {
                if (!(v = option_value(argc, argv, &i, "--max-memory", v)) ||
                    !parse_bytes_option("--max-memory", v, &options.max_memory))
                    return EXIT_USAGE;
            } else if (strcmp(a, "--power-of-two") == 0) {
                options.power_of_two = 1;
            } else if (strcmp(a, "--square") == 0) {
                options.square = 1;
            } else if (is_option(a, "--size", &v)) {
                char tail = 0;
                unsigned w = 0, h = 0;
                if (!(v = option_value(argc, argv, &i, "--size", v))) return EXIT_USAGE;
                if (sscanf(v, "%ux%u%c", &w, &h, &tail) != 2 || w == 0 || h == 0 || w > ISEAM_MAX_ATLAS_SIDE ||
                    h > ISEAM_MAX_ATLAS_SIDE) {
                    usage_error("--size expects WxH with W, H in [1, %u] (got '%s')", ISEAM_MAX_ATLAS_SIDE, v);
                    return EXIT_USAGE;
                }
                options.fixed_width = w;
                options.fixed_height = h;
                if (options.max_size < w || options.max_size < h) options.max_size = w > h ? w : h;
            } else if (strcmp(a, "--quiet") == 0 || strcmp(a, "-q") == 0) {
                quiet = 1;
            } else {
                usage_error("unknown option '%s'", a);
                return EXIT_USAGE;
            }
        } else if (!mesh_path) {
            mesh_path = a;
        } else {
            usage_error("unexpected argument '%s' (one MESH only)", a);
            return EXIT_USAGE;
        }
    }
    if (!mesh_path) {
        usage_error("missing MESH");
        return EXIT_USAGE;
    }
    if (!dir) {
        usage_error("missing -o DIR");
        return EXIT_USAGE;
    }

    memset(&progress, 0, sizeof progress);
    progress.quiet = quiet;
    progress.tty = ISEAM_ISATTY(stderr);
    options.progress = on_progress;
    options.progress_user_data = &progress;

    old_handler = signal(SIGINT, on_sigint);
    status = iseam_atlas_build_from_file(mesh_path, &options, &atlas);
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
    paths[0] = join_path(dir, "atlas.obj");
    paths[1] = join_path(dir, "atlas.ism");
    paths[2] = join_path(dir, "report.json");
    if (!paths[0] || !paths[1] || !paths[2]) ok = (error("out of memory"), 0);
    if (ok) ok = make_directories(dir, &created);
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
    } else if (quiet) {
        free_created_dirs(&created);
    } else {
        /* Summary, from the build report. */
        iseam_report r;
        r.struct_size = sizeof r;
        if (iseam_atlas_get_report(atlas, &r) == ISEAM_STATUS_OK) {
            printf("atlas %u x %u texels, filter %s, scale %u\n", r.width, r.height, iseam_filter_name(r.filter),
                   r.scale);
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

/* --------------------------------------------------------------- stitch */

static void help_stitch(FILE* out) {
    fprintf(out,
            "usage: iseam stitch MAP IN -o OUT [--srgb] [--device auto|cpu|opencl[:SPEC]]\n"
            "                    [--region X,Y,W,H ...]\n"
            "\n"
            "Applies the stitch map MAP (an atlas.ism from 'iseam build') to the painted atlas image\n"
            "IN and writes the seamless image OUT. IN must have the atlas size; its channels (1-4)\n"
            "and pixel type (uint8, uint16, half, float) are kept. The format of OUT comes from its\n"
            "extension and must hold the pixels exactly (.png: uint8/uint16, .exr: half/float,\n"
            ".tif: all). On failure nothing is written.\n"
            "\n"
            "options:\n"
            "  -o, --output OUT   output image (required; may be IN itself)\n"
            "  --srgb             the image is sRGB-encoded: weighted rows are computed in linear\n"
            "                     space (copies move bits unchanged either way)\n"
            "  --device D         where to stitch (the results are bit-identical):\n"
            "                       cpu      the C++ reference path\n"
            "                       opencl   an OpenCL device (GPU if any, else CPU); fails without one\n"
            "                       opencl:SPEC  the device of 'iseam info --devices' with that index,\n"
            "                                or whose name contains SPEC (e.g. opencl:1, opencl:nvidia)\n"
            "                       auto     OpenCL if a device is there, else the reference path,\n"
            "                                saying so on stderr (default)\n"
            "  --region X,Y,W,H   partial re-stitch: IN was stitched with MAP before and changed only\n"
            "                     inside this rectangle (columns X..X+W-1, rows Y..Y+H-1, row 0 the\n"
            "                     top of the image); only the rows the change makes stale are applied,\n"
            "                     and OUT equals a full stitch. Repeat for several rectangles (up to 64)\n"
            "  -h, --help         this help\n");
}

/* Stitches level 0 of map into image on an OpenCL device. spec: NULL for the
 * default device, digits for a device index, else a name substring. Returns
 * the status; on ISEAM_STATUS_NO_DEVICE nothing was touched. */
static iseam_status stitch_opencl(const iseam_stitch_map* map, const iseam_image* image,
                                  const iseam_stitch_options* options, const char* spec, const iseam_rect* rects,
                                  size_t rect_count) {
    iseam_runtime_options ro;
    iseam_runtime* rt = NULL;
    iseam_device_map* dmap = NULL;
    iseam_status s;
    iseam_runtime_options_init(&ro);
    if (spec && spec[0]) {
        if (strspn(spec, "0123456789") == strlen(spec)) ro.device_index = (int32_t)atoi(spec);
        else ro.device_name = spec;
    }
    if ((s = iseam_runtime_create(&ro, &rt)) != ISEAM_STATUS_OK) return s;
    s = iseam_runtime_upload(rt, map, &dmap);
    if (s == ISEAM_STATUS_OK)
        s = rects ? iseam_runtime_apply_region(rt, dmap, 0, image, rects, rect_count, options)
                  : iseam_runtime_apply(rt, dmap, 0, image, options);
    iseam_device_map_destroy(dmap);
    iseam_runtime_destroy(rt);
    return s;
}

static int cmd_stitch(int argc, char** argv) {
    const char* map_path = NULL;
    const char* in_path = NULL;
    const char* out_path = NULL;
    int i, positional_only = 0, rc = EXIT_SUCCESS;
    iseam_stitch_options options;
    iseam_stitch_map* map = NULL;
    iseam_image image;
    const char* device = "auto";
    iseam_rect rects[64];
    size_t rect_count = 0;

    if (wants_help(argc, argv)) {
        help_stitch(stdout);
        return EXIT_SUCCESS;
    }
    iseam_stitch_options_init(&options);
    for (i = 1; i < argc; ++i) {
        const char* a = argv[i];
        const char* v = NULL;
        if (!positional_only && a[0] == '-' && a[1] != '\0') {
            if (strcmp(a, "--") == 0) {
                positional_only = 1;
            } else if (strcmp(a, "-o") == 0 || is_option(a, "--output", &v)) {
                if (!(out_path = option_value(argc, argv, &i, "-o", v))) return EXIT_USAGE;
            } else if (strcmp(a, "--srgb") == 0) {
                options.srgb = 1;
            } else if (is_option(a, "--region", &v)) {
                const char* r = option_value(argc, argv, &i, "--region", v);
                if (!r) return EXIT_USAGE;
                if (rect_count == sizeof rects / sizeof rects[0]) {
                    usage_error("at most %zu --region options", sizeof rects / sizeof rects[0]);
                    return EXIT_USAGE;
                }
                if (!parse_rect_option("--region", r, &rects[rect_count])) return EXIT_USAGE;
                ++rect_count;
            } else if (is_option(a, "--device", &v)) {
                if (!(device = option_value(argc, argv, &i, "--device", v))) return EXIT_USAGE;
                if (strcmp(device, "auto") != 0 && strcmp(device, "cpu") != 0 && strcmp(device, "opencl") != 0 &&
                    strncmp(device, "opencl:", 7) != 0) {
                    usage_error("--device must be auto, cpu, opencl or opencl:SPEC, not '%s'", device);
                    return EXIT_USAGE;
                }
            } else {
                usage_error("unknown option '%s'", a);
                return EXIT_USAGE;
            }
        } else if (!map_path) {
            map_path = a;
        } else if (!in_path) {
            in_path = a;
        } else {
            usage_error("unexpected argument '%s'", a);
            return EXIT_USAGE;
        }
    }
    if (!map_path || !in_path) {
        usage_error("expected MAP and IN");
        return EXIT_USAGE;
    }
    if (!out_path) {
        usage_error("missing -o OUT");
        return EXIT_USAGE;
    }

    if (iseam_stitch_map_load(map_path, &map) != ISEAM_STATUS_OK) return library_error();
    memset(&image, 0, sizeof image);
    if (iseam_image_read(in_path, &image) != ISEAM_STATUS_OK) {
        iseam_stitch_map_destroy(map);
        return library_error();
    }
    {
        iseam_status s = ISEAM_STATUS_OK;
        const iseam_rect* region = rect_count ? rects : NULL;
        if (strcmp(device, "cpu") == 0) {
            s = region ? iseam_stitch_map_apply_region(map, 0, &image, region, rect_count, &options)
                       : iseam_stitch_map_apply(map, 0, &image, &options);
        } else {
            s = stitch_opencl(map, &image, &options, strncmp(device, "opencl:", 7) == 0 ? device + 7 : NULL, region,
                              rect_count);
            if (s == ISEAM_STATUS_NO_DEVICE && strcmp(device, "auto") == 0) {
                fprintf(stderr, "iseam: %s; stitching with the reference path instead\n", iseam_last_error());
                s = region ? iseam_stitch_map_apply_region(map, 0, &image, region, rect_count, &options)
                           : iseam_stitch_map_apply(map, 0, &image, &options);
            }
        }
        if (s != ISEAM_STATUS_OK || iseam_image_write(out_path, &image) != ISEAM_STATUS_OK) rc = library_error();
    }
    iseam_free(image.data);
    iseam_stitch_map_destroy(map);
    return rc;
}

/* ---------------------------------------------------------------- check */

static void help_check(FILE* out) {
    fprintf(out,
            "usage: iseam check MESH IMAGE [options]\n"
            "\n"
            "Measures how visible the seams of a textured mesh are: on every seam edge (an interior\n"
            "edge whose two facets have different UVs) random points are located on each side by\n"
            "that side's UVs, IMAGE is sampled there with the filter, and the two values compared.\n"
            "Errors are in the image's normalised units (uint8 and uint16 mapped to [0,1]), and also\n"
            "given in 8-bit steps (x 255). A stitched atlas gives 0 for copies.\n"
            "\n"
            "options:\n"
            "  --filter F         nearest, bilinear (default), biquadratic or bicubic\n"
            "  --samples N        random points per seam edge (default 16)\n"
            "  --seed S           random seed (default 1)\n"
            "  --max-error E      exit with status 1 if the largest error exceeds E (normalised\n"
            "                     units, e.g. 0 or 0.5/255)\n"
            "  -h, --help         this help\n");
}

static int cmd_check(int argc, char** argv) {
    const char* mesh_path = NULL;
    const char* image_path = NULL;
    iseam_filter filter = ISEAM_FILTER_BILINEAR;
    iseam_seam_error_options options;
    iseam_seam_error_result result;
    double max_error = -1;
    int i, positional_only = 0, rc = EXIT_SUCCESS;
    iseam_mesh* mesh = NULL;
    iseam_mesh_desc desc;
    iseam_image image;

    if (wants_help(argc, argv)) {
        help_check(stdout);
        return EXIT_SUCCESS;
    }
    iseam_seam_error_options_init(&options);
    for (i = 1; i < argc; ++i) {
        const char* a = argv[i];
        const char* v = NULL;
        if (!positional_only && a[0] == '-' && a[1] != '\0') {
            if (strcmp(a, "--") == 0) {
                positional_only = 1;
            } else if (is_option(a, "--filter", &v)) {
                if (!(v = option_value(argc, argv, &i, "--filter", v)) || !parse_filter_option(v, &filter))
                    return EXIT_USAGE;
            } else if (is_option(a, "--samples", &v)) {
                if (!(v = option_value(argc, argv, &i, "--samples", v)) ||
                    !parse_u32_option("--samples", v, &options.samples_per_edge))
                    return EXIT_USAGE;
                if (options.samples_per_edge == 0) {
                    usage_error("--samples must be >= 1");
                    return EXIT_USAGE;
                }
            } else if (is_option(a, "--seed", &v)) {
                unsigned long long s;
                if (!(v = option_value(argc, argv, &i, "--seed", v))) return EXIT_USAGE;
                if (!parse_u64(v, ULLONG_MAX, &s)) {
                    usage_error("--seed expects a non-negative integer, got '%s'", v);
                    return EXIT_USAGE;
                }
                options.seed = (uint64_t)s;
            } else if (is_option(a, "--max-error", &v)) {
                char* end = NULL;
                if (!(v = option_value(argc, argv, &i, "--max-error", v))) return EXIT_USAGE;
                max_error = strtod(v, &end);
                if (end == v || *end != '\0' || !(max_error >= 0) || max_error > 1e300) {
                    usage_error("--max-error expects a number >= 0, got '%s'", v);
                    return EXIT_USAGE;
                }
            } else {
                usage_error("unknown option '%s'", a);
                return EXIT_USAGE;
            }
        } else if (!mesh_path) {
            mesh_path = a;
        } else if (!image_path) {
            image_path = a;
        } else {
            usage_error("unexpected argument '%s'", a);
            return EXIT_USAGE;
        }
    }
    if (!mesh_path || !image_path) {
        usage_error("expected MESH and IMAGE");
        return EXIT_USAGE;
    }

    if (iseam_mesh_read(mesh_path, &mesh) != ISEAM_STATUS_OK) return library_error();
    iseam_mesh_desc_init(&desc);
    memset(&image, 0, sizeof image);
    if (iseam_mesh_get_desc(mesh, &desc) != ISEAM_STATUS_OK || iseam_image_read(image_path, &image) != ISEAM_STATUS_OK) {
        iseam_mesh_destroy(mesh);
        return library_error();
    }
    if (iseam_seam_error(&desc, &image, filter, &options, &result) != ISEAM_STATUS_OK) {
        rc = library_error();
    } else {
        printf("filter      %s\n", iseam_filter_name(filter));
        printf("seam edges  %zu\n", result.seam_edges);
        printf("samples     %zu\n", result.samples);
        printf("max error   %.9g (%.4g 8-bit steps)\n", result.max_error, result.max_error * 255.0);
        printf("rms error   %.9g (%.4g 8-bit steps)\n", result.rms_error, result.rms_error * 255.0);
        if (max_error >= 0 && result.max_error > max_error) {
            fprintf(stderr, "iseam: max error %.9g exceeds --max-error %.9g\n", result.max_error, max_error);
            rc = EXIT_FAILURE;
        }
    }
    iseam_free(image.data);
    iseam_mesh_destroy(mesh);
    return rc;
}

/* ----------------------------------------------------------------- bake */

/* The stitch map beside an atlas mesh: map_path if given, else atlas.ism in
 * the mesh's directory. Fills *info; returns 0 after a message on failure
 * (quiet = 0) or when there is none (quiet = 1, then nothing is printed). */
static int atlas_map_info(const char* mesh_path, const char* map_path, int quiet, iseam_stitch_map_info* info) {
    iseam_stitch_map* map = NULL;
    char* guess = NULL;
    iseam_status s;
    if (!map_path) {
        const char* slash = strrchr(mesh_path, '/');
        size_t n = slash ? (size_t)(slash - mesh_path) + 1 : 0;
        guess = (char*)malloc(n + sizeof "atlas.ism");
        if (!guess) return error("out of memory"), 0;
        memcpy(guess, mesh_path, n);
        memcpy(guess + n, "atlas.ism", sizeof "atlas.ism");
        if (!exists(guess)) {
            free(guess);
            if (!quiet) error("%s: no atlas.ism beside the mesh: give --map MAP or --size WxH and --filter F", mesh_path);
            return 0;
        }
        map_path = guess;
    }
    s = iseam_stitch_map_load(map_path, &map);
    free(guess);
    if (s != ISEAM_STATUS_OK) return library_error(), 0;
    info->struct_size = sizeof *info;
    s = iseam_stitch_map_get_info(map, info);
    iseam_stitch_map_destroy(map);
    if (s != ISEAM_STATUS_OK) return library_error(), 0;
    return 1;
}

/* Whether path names a format that holds floats (EXR, TIFF, HDR). */
static int is_float_format(const char* path) {
    const char* dot = strrchr(path, '.');
    if (!dot) return 0;
    return strcmp(dot, ".exr") == 0 || strcmp(dot, ".tif") == 0 || strcmp(dot, ".tiff") == 0 || strcmp(dot, ".hdr") == 0;
}

static int parse_size_option(const char* v, uint32_t* w, uint32_t* h) {
    char tail = 0;
    unsigned a = 0, b = 0;
    if (sscanf(v, "%ux%u%c", &a, &b, &tail) != 2 || a == 0 || b == 0 || a > 16384 || b > 16384) {
        usage_error("--size expects WxH with 1 <= W, H <= 16384 (got '%s')", v);
        return 0;
    }
    *w = a;
    *h = b;
    return 1;
}

static int parse_double_option(const char* name, const char* v, double lo, double* out) {
    char* end = NULL;
    double x = strtod(v, &end);
    if (end == v || *end != '\0' || !(x > lo) || x > 1e300) {
        usage_error("%s expects a number > %g, got '%s'", name, lo, v);
        return 0;
    }
    *out = x;
    return 1;
}

static void help_bake(FILE* out) {
    fprintf(out,
            "usage: iseam bake ATLAS_MESH -o IMAGE (--procedural NAME | --from SOURCE --texture TEX |\n"
            "                  --vertex-colors [--from SOURCE]) [options]\n"
            "\n"
            "Fills an atlas image for ATLAS_MESH (the atlas.obj of 'iseam build'): every texel a facet\n"
            "needs under the atlas's filter gets the value of the source at the texel's 3D surface point\n"
            "(border texels outside a facet get extrapolated values, which 'iseam stitch' then makes\n"
            "seamless). Texels no facet needs are 0. The atlas size and filter come from the atlas.ism\n"
            "beside ATLAS_MESH (or --map, or --size and --filter). IMAGE is RGBA, 8-bit for .png and\n"
            "other formats, float for .exr and .tif. On failure nothing is written.\n"
            "\n"
            "sources:\n"
            "  --procedural NAME  a built-in 3D pattern: checker, noise (smooth value noise) or stripes\n"
            "  --from SOURCE --texture TEX\n"
            "                     an existing textured mesh of the same surface (the same mesh with\n"
            "                     other UVs, or a remeshed copy): the closest point of SOURCE, its UV,\n"
            "                     and a bilinear lookup in TEX\n"
            "  --vertex-colors    per-vertex colours (OBJ 'v x y z r g b') of SOURCE when --from is given,\n"
            "                     else of ATLAS_MESH, interpolated at the closest point\n"
            "\n"
            "options:\n"
            "  -o, --output IMAGE   output image (required)\n"
            "  --map MAP            the atlas's stitch map (default: atlas.ism beside ATLAS_MESH)\n"
            "  --size WxH           atlas size, instead of the map's\n"
            "  --filter F           the atlas's filter, instead of the map's\n"
            "  --frequency F        pattern cells or stripe periods across the model's longest\n"
            "                       bounding-box side, whatever its size (default 8)\n"
            "  --max-distance D     largest accepted distance to SOURCE, world units (default: 2%% of\n"
            "                       the atlas mesh's bounding-box diagonal)\n"
            "  -h, --help           this help\n");
}

static int cmd_bake(int argc, char** argv) {
    const char* mesh_path = NULL;
    const char* out_path = NULL;
    const char* pattern = NULL;
    const char* source_path = NULL;
    const char* texture_path = NULL;
    const char* map_path = NULL;
    int vertex_colors = 0, have_filter = 0, have_size = 0, i, positional_only = 0, rc = EXIT_SUCCESS;
    iseam_filter filter = ISEAM_FILTER_BILINEAR;
    uint32_t w = 0, h = 0;
    iseam_bake_options options;
    iseam_mesh* mesh = NULL;
    iseam_mesh* source = NULL;
    iseam_mesh_desc desc, source_desc;
    iseam_image texture, image;
    iseam_status s;

    if (wants_help(argc, argv)) {
        help_bake(stdout);
        return EXIT_SUCCESS;
    }
    iseam_bake_options_init(&options);
    for (i = 1; i < argc; ++i) {
        const char* a = argv[i];
        const char* v = NULL;
        if (!positional_only && a[0] == '-' && a[1] != '\0') {
            if (strcmp(a, "--") == 0) {
                positional_only = 1;
            } else if (strcmp(a, "-o") == 0 || is_option(a, "--output", &v)) {
                if (!(out_path = option_value(argc, argv, &i, "-o", v))) return EXIT_USAGE;
            } else if (is_option(a, "--procedural", &v)) {
                if (!(pattern = option_value(argc, argv, &i, "--procedural", v))) return EXIT_USAGE;
            } else if (is_option(a, "--from", &v)) {
                if (!(source_path = option_value(argc, argv, &i, "--from", v))) return EXIT_USAGE;
            } else if (is_option(a, "--texture", &v)) {
                if (!(texture_path = option_value(argc, argv, &i, "--texture", v))) return EXIT_USAGE;
            } else if (strcmp(a, "--vertex-colors") == 0) {
                vertex_colors = 1;
            } else if (is_option(a, "--map", &v)) {
                if (!(map_path = option_value(argc, argv, &i, "--map", v))) return EXIT_USAGE;
            } else if (is_option(a, "--size", &v)) {
                if (!(v = option_value(argc, argv, &i, "--size", v)) || !parse_size_option(v, &w, &h))
                    return EXIT_USAGE;
                have_size = 1;
            } else if (is_option(a, "--filter", &v)) {
                if (!(v = option_value(argc, argv, &i, "--filter", v)) || !parse_filter_option(v, &filter))
                    return EXIT_USAGE;
                have_filter = 1;
            } else if (is_option(a, "--frequency", &v)) {
                if (!(v = option_value(argc, argv, &i, "--frequency", v)) ||
                    !parse_double_option("--frequency", v, 0.0, &options.frequency))
                    return EXIT_USAGE;
            } else if (is_option(a, "--max-distance", &v)) {
                if (!(v = option_value(argc, argv, &i, "--max-distance", v)) ||
                    !parse_double_option("--max-distance", v, 0.0, &options.max_distance))
                    return EXIT_USAGE;
            } else {
                usage_error("unknown option '%s'", a);
                return EXIT_USAGE;
            }
        } else if (!mesh_path) {
            mesh_path = a;
        } else {
            usage_error("unexpected argument '%s' (one ATLAS_MESH only)", a);
            return EXIT_USAGE;
        }
    }
    if (!mesh_path) {
        usage_error("missing ATLAS_MESH");
        return EXIT_USAGE;
    }
    if (!out_path) {
        usage_error("missing -o IMAGE");
        return EXIT_USAGE;
    }
    if ((pattern != NULL) + (texture_path != NULL) + vertex_colors != 1) {
        usage_error("give exactly one source: --procedural NAME, --from SOURCE --texture TEX, or --vertex-colors");
        return EXIT_USAGE;
    }
    if (texture_path && !source_path) {
        usage_error("--texture needs --from SOURCE (the mesh whose UVs the texture belongs to)");
        return EXIT_USAGE;
    }
    if (pattern && source_path) {
        usage_error("--from is for --texture and --vertex-colors, not --procedural");
        return EXIT_USAGE;
    }
    if (!have_size || !have_filter) {
        iseam_stitch_map_info info;
        if (!atlas_map_info(mesh_path, map_path, 0, &info)) return EXIT_FAILURE;
        if (!have_size) w = info.width, h = info.height;
        if (!have_filter) filter = info.filter;
    }

    if (iseam_mesh_read(mesh_path, &mesh) != ISEAM_STATUS_OK) return library_error();
    iseam_mesh_desc_init(&desc);
    iseam_mesh_get_desc(mesh, &desc);
    memset(&texture, 0, sizeof texture);
    memset(&image, 0, sizeof image);
    image.width = w;
    image.height = h;
    image.channels = 4;
    image.format = is_float_format(out_path) ? ISEAM_FORMAT_FLOAT32 : ISEAM_FORMAT_UINT8;
    image.data = malloc((size_t)w * h * 4 * iseam_format_size(image.format));
    if (!image.data) {
        iseam_mesh_destroy(mesh);
        return error("out of memory for a %ux%u image", w, h);
    }
    if (pattern) {
        s = iseam_bake_procedural(&desc, filter, pattern, &options, &image);
    } else {
        iseam_bake_source src;
        iseam_bake_source_init(&src);
        src.mesh = &desc;
        s = ISEAM_STATUS_OK;
        if (source_path) {
            s = iseam_mesh_read(source_path, &source);
            if (s == ISEAM_STATUS_OK) {
                iseam_mesh_desc_init(&source_desc);
                iseam_mesh_get_desc(source, &source_desc);
                src.mesh = &source_desc;
            }
        }
        if (s == ISEAM_STATUS_OK && texture_path) {
            s = iseam_image_read(texture_path, &texture);
            src.texture = &texture;
        }
        if (s == ISEAM_STATUS_OK && vertex_colors) {
            src.vertex_colors = iseam_mesh_vertex_colors(source ? source : mesh);
            if (!src.vertex_colors) {
                rc = error("%s: no per-vertex colours (expected OBJ 'v x y z r g b' lines)",
                           source_path ? source_path : mesh_path);
                s = ISEAM_STATUS_INVALID_MESH;
            }
        }
        if (s == ISEAM_STATUS_OK) s = iseam_bake_from_source(&desc, filter, &src, &options, &image);
        else if (rc == EXIT_SUCCESS) rc = library_error();
    }
    if (s == ISEAM_STATUS_OK) {
        if (iseam_image_write(out_path, &image) != ISEAM_STATUS_OK) rc = library_error();
        else printf("baked %ux%u atlas (%s) into %s\n", w, h, iseam_filter_name(filter), out_path);
    } else if (rc == EXIT_SUCCESS) {
        rc = library_error();
    }
    free(image.data);
    iseam_free(texture.data);
    iseam_mesh_destroy(source);
    iseam_mesh_destroy(mesh);
    return rc;
}

/* --------------------------------------------------------------- render */

static void help_render(FILE* out) {
    fprintf(out,
            "usage: iseam render ATLAS_MESH IMAGE -o PICTURE [options]\n"
            "\n"
            "Draws ATLAS_MESH textured with IMAGE in software (z-buffer, perspective camera framing\n"
            "the mesh), sampling IMAGE with the library's sampler for the filter, i.e. exactly what\n"
            "hardware filtering shows; no GPU needed. PICTURE is 8-bit RGB (PNG, ...). On failure\n"
            "nothing is written.\n"
            "\n"
            "options:\n"
            "  -o, --output PICTURE   output picture (required)\n"
            "  --filter F             nearest, bilinear, biquadratic or bicubic (default: the filter\n"
            "                         of the atlas.ism beside ATLAS_MESH, else bilinear)\n"
            "  --view AZ,EL           camera azimuth and elevation in degrees (default 30,20)\n"
            "  --size WxH             picture size (default 640x480)\n"
            "  --zoom-on-seams        look closely at the longest seam edge instead\n"
            "  --diff-procedural NAME colour |IMAGE - pattern NAME at the 3D point| x gain per channel,\n"
            "                         so that seams (and any baking error) stand out\n"
            "  --frequency F          of the pattern, as in 'iseam bake' (default 8)\n"
            "  --gain G               amplification of the difference (default 8)\n"
            "  --no-shading           no Lambert shading (never shaded in diff mode)\n"
            "  -h, --help             this help\n");
}

static int cmd_render(int argc, char** argv) {
    const char* mesh_path = NULL;
    const char* image_path = NULL;
    const char* out_path = NULL;
    int have_filter = 0, i, positional_only = 0, rc = EXIT_SUCCESS;
    uint32_t w = 640, h = 480;
    iseam_render_options options;
    iseam_mesh* mesh = NULL;
    iseam_mesh_desc desc;
    iseam_image texture, picture;

    if (wants_help(argc, argv)) {
        help_render(stdout);
        return EXIT_SUCCESS;
    }
    iseam_render_options_init(&options);
    for (i = 1; i < argc; ++i) {
        const char* a = argv[i];
        const char* v = NULL;
        if (!positional_only && a[0] == '-' && a[1] != '\0') {
            if (strcmp(a, "--") == 0) {
                positional_only = 1;
            } else if (strcmp(a, "-o") == 0 || is_option(a, "--output", &v)) {
                if (!(out_path = option_value(argc, argv, &i, "-o", v))) return EXIT_USAGE;
            } else if (is_option(a, "--filter", &v)) {
                if (!(v = option_value(argc, argv, &i, "--filter", v)) || !parse_filter_option(v, &options.filter))
                    return EXIT_USAGE;
                have_filter = 1;
            } else if (is_option(a, "--view", &v)) {
                char tail = 0;
                if (!(v = option_value(argc, argv, &i, "--view", v))) return EXIT_USAGE;
                if (sscanf(v, "%lf,%lf%c", &options.azimuth, &options.elevation, &tail) != 2 ||
                    !(fabs(options.azimuth) <= 1e6) || !(fabs(options.elevation) <= 90)) {
                    usage_error("--view expects AZIMUTH,ELEVATION in degrees, elevation in [-90, 90] (got '%s')", v);
                    return EXIT_USAGE;
                }
            } else if (is_option(a, "--size", &v)) {
                if (!(v = option_value(argc, argv, &i, "--size", v)) || !parse_size_option(v, &w, &h))
                    return EXIT_USAGE;
            } else if (strcmp(a, "--zoom-on-seams") == 0) {
                options.zoom_on_seams = 1;
            } else if (is_option(a, "--diff-procedural", &v)) {
                if (!(options.diff_pattern = option_value(argc, argv, &i, "--diff-procedural", v))) return EXIT_USAGE;
            } else if (is_option(a, "--frequency", &v)) {
                if (!(v = option_value(argc, argv, &i, "--frequency", v)) ||
                    !parse_double_option("--frequency", v, 0.0, &options.frequency))
                    return EXIT_USAGE;
            } else if (is_option(a, "--gain", &v)) {
                if (!(v = option_value(argc, argv, &i, "--gain", v)) ||
                    !parse_double_option("--gain", v, 0.0, &options.diff_gain))
                    return EXIT_USAGE;
            } else if (strcmp(a, "--no-shading") == 0) {
                options.shading = 0;
            } else {
                usage_error("unknown option '%s'", a);
                return EXIT_USAGE;
            }
        } else if (!mesh_path) {
            mesh_path = a;
        } else if (!image_path) {
            image_path = a;
        } else {
            usage_error("unexpected argument '%s'", a);
            return EXIT_USAGE;
        }
    }
    if (!mesh_path || !image_path) {
        usage_error("expected ATLAS_MESH and IMAGE");
        return EXIT_USAGE;
    }
    if (!out_path) {
        usage_error("missing -o PICTURE");
        return EXIT_USAGE;
    }
    if (!have_filter) {
        iseam_stitch_map_info info;
        if (atlas_map_info(mesh_path, NULL, 1, &info)) options.filter = info.filter;
    }

    if (iseam_mesh_read(mesh_path, &mesh) != ISEAM_STATUS_OK) return library_error();
    iseam_mesh_desc_init(&desc);
    iseam_mesh_get_desc(mesh, &desc);
    memset(&texture, 0, sizeof texture);
    if (iseam_image_read(image_path, &texture) != ISEAM_STATUS_OK) {
        iseam_mesh_destroy(mesh);
        return library_error();
    }
    memset(&picture, 0, sizeof picture);
    picture.width = w;
    picture.height = h;
    picture.channels = 3;
    picture.format = ISEAM_FORMAT_UINT8;
    picture.data = malloc((size_t)w * h * 3);
    if (!picture.data) {
        rc = error("out of memory for a %ux%u picture", w, h);
    } else if (iseam_render(&desc, &texture, &options, &picture) != ISEAM_STATUS_OK ||
               iseam_image_write(out_path, &picture) != ISEAM_STATUS_OK) {
        rc = library_error();
    } else {
        printf("rendered %ux%u (%s%s) into %s\n", w, h, iseam_filter_name(options.filter),
               options.diff_pattern ? ", difference" : "", out_path);
    }
    free(picture.data);
    iseam_free(texture.data);
    iseam_mesh_destroy(mesh);
    return rc;
}

/* ----------------------------------------------------------------- info */

static void help_info(FILE* out) {
    fprintf(out,
            "usage: iseam info [--devices]\n"
            "\n"
            "Prints the library version and, with --devices, the OpenCL devices 'iseam stitch\n"
            "--device opencl:INDEX' can use (index, type, name, platform, version, compute units,\n"
            "memory). No OpenCL platform is not an error: the list is then empty.\n"
            "\n"
            "options:\n"
            "  --devices    list the OpenCL devices\n"
            "  -h, --help   this help\n");
}

static int cmd_info(int argc, char** argv) {
    int i, devices = 0;
    size_t count = 0, d;
    static const char* const types[] = {"default", "gpu", "cpu", "accelerator", "other"};
    if (wants_help(argc, argv)) {
        help_info(stdout);
        return EXIT_SUCCESS;
    }
    for (i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--devices") == 0) {
            devices = 1;
        } else {
            usage_error("unknown argument '%s'", argv[i]);
            return EXIT_USAGE;
        }
    }
    printf("iseam %s\n", iseam_version_string());
    if (!devices) return EXIT_SUCCESS;
    if (iseam_device_count(&count) != ISEAM_STATUS_OK) return library_error();
    if (count == 0) {
        printf("no OpenCL device ('iseam stitch' uses the reference path)\n");
        return EXIT_SUCCESS;
    }
    for (d = 0; d < count; ++d) {
        iseam_device_info info;
        info.struct_size = sizeof info;
        if (iseam_device_get_info(d, &info) != ISEAM_STATUS_OK) return library_error();
        printf("[%u] %-11s %s\n      platform %s; %s; %u compute units, %.1f GiB\n", info.index,
               (unsigned)info.type <= 4 ? types[info.type] : "other", info.name, info.platform, info.version,
               info.compute_units, (double)info.global_memory / (1024.0 * 1024.0 * 1024.0));
    }
    return EXIT_SUCCESS;
}

/* --------------------------------------------------------------- export */

static void help_export(FILE* out) {
    fprintf(out,
            "usage: iseam export DIR IMAGE -o OUT.glb\n"
            "\n"
            "Writes the atlas of 'iseam build' (DIR/atlas.obj, with the filter of DIR/atlas.ism) as\n"
            "glTF 2.0 with IMAGE, the stitched atlas texture (PNG or JPEG), embedded as its base\n"
            "colour texture. The sampler matches the filter: NEAREST for nearest, LINEAR for\n"
            "bilinear; biquadratic and bicubic need the B-spline shaders of examples/glsl (the\n"
            "sampler's extras say so). OUT ends in .glb (one binary file) or .gltf (JSON with the\n"
            "buffers embedded). On failure nothing is written.\n"
            "\n"
            "options:\n"
            "  -o, --output OUT   the glTF file to write (required)\n"
            "  -h, --help         this help\n");
}

static int cmd_export(int argc, char** argv) {
    const char *dir = NULL, *image = NULL, *out = NULL, *v;
    char *mesh_path = NULL, *map_path = NULL;
    iseam_mesh* mesh = NULL;
    iseam_mesh_desc desc;
    iseam_stitch_map_info info;
    int i, ok = 0;
    if (wants_help(argc, argv)) {
        help_export(stdout);
        return EXIT_SUCCESS;
    }
    for (i = 1; i < argc; ++i) {
        const char* a = argv[i];
        if (is_option(a, "-o", &v) || is_option(a, "--output", &v)) {
            if (!(out = option_value(argc, argv, &i, "-o", v))) return EXIT_USAGE;
        } else if (a[0] == '-' && a[1]) {
            usage_error("unknown option '%s'", a);
            return EXIT_USAGE;
        } else if (!dir) {
            dir = a;
        } else if (!image) {
            image = a;
        } else {
            usage_error("unexpected argument '%s'", a);
            return EXIT_USAGE;
        }
    }
    if (!dir || !image || !out) {
        usage_error("needs DIR, IMAGE and -o OUT");
        return EXIT_USAGE;
    }
    mesh_path = (char*)malloc(strlen(dir) + sizeof "/atlas.obj");
    map_path = (char*)malloc(strlen(dir) + sizeof "/atlas.ism");
    if (!mesh_path || !map_path) {
        free(mesh_path), free(map_path);
        return error("out of memory");
    }
    sprintf(mesh_path, "%s/atlas.obj", dir);
    sprintf(map_path, "%s/atlas.ism", dir);
    if (atlas_map_info(mesh_path, map_path, 0, &info)) {
        if (iseam_mesh_read(mesh_path, &mesh) != ISEAM_STATUS_OK || iseam_mesh_get_desc(mesh, &desc) != ISEAM_STATUS_OK ||
            iseam_mesh_write_gltf(out, &desc, info.filter, image) != ISEAM_STATUS_OK)
            library_error();
        else
            ok = 1;
    }
    if (ok) printf("wrote %s (filter %s)\n", out, iseam_filter_name(info.filter));
    iseam_mesh_destroy(mesh);
    free(mesh_path), free(map_path);
    return ok ? EXIT_SUCCESS : EXIT_FAILURE;
}

/* ------------------------------------------------------------- dispatch */

typedef struct command {
    const char* name;
    int (*run)(int argc, char** argv); /* argv[0] is the command name */
    void (*help)(FILE* out);
    const char* summary;
} command;

/* One row per subcommand; `iseam --help` lists them in this order. */
static const command kCommands[] = {
    {"build", cmd_build, help_build, "build an atlas and its stitch map from a mesh with a GPP"},
    {"stitch", cmd_stitch, help_stitch, "apply a stitch map to a painted atlas image"},
    {"bake", cmd_bake, help_bake, "fill an atlas image from a pattern, a textured mesh or vertex colours"},
    {"render", cmd_render, help_render, "draw a textured mesh in software with the library's samplers"},
    {"check", cmd_check, help_check, "measure the seam error of a textured mesh and image"},
    {"export", cmd_export, help_export, "write an atlas and its stitched texture as glTF (.glb)"},
    {"info", cmd_info, help_info, "print the version and, with --devices, the OpenCL devices"},
};
#define COMMAND_COUNT (sizeof kCommands / sizeof kCommands[0])

static void help_main(FILE* out) {
    size_t i;
    fprintf(out,
            "usage: iseam COMMAND [arguments]\n"
            "\n"
            "Invisible texture seams (Ray et al., \"Invisible Seams\", EGSR 2010): build an atlas\n"
            "whose seams a stitch map makes exactly continuous under hardware filtering.\n"
            "\n"
            "commands:\n");
    for (i = 0; i < COMMAND_COUNT; ++i) fprintf(out, "  %-8s %s\n", kCommands[i].name, kCommands[i].summary);
    fprintf(out,
            "\n"
            "  iseam COMMAND --help   the command's arguments and options\n"
            "  iseam --version        the library version\n"
            "\n"
            "A typical session:\n"
            "  iseam build model.obj -o out          # out/atlas.obj, out/atlas.ism, out/report.json\n"
            "  ... paint or bake an image of the atlas size into painted.png ...\n"
            "  iseam stitch out/atlas.ism painted.png -o stitched.png\n"
            "  iseam check out/atlas.obj stitched.png\n");
}

int main(int argc, char** argv) {
    size_t i;
    if (argc < 2) {
        help_main(stderr);
        return EXIT_USAGE;
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "help") == 0) {
        if (argc > 2)
            for (i = 0; i < COMMAND_COUNT; ++i)
                if (strcmp(argv[2], kCommands[i].name) == 0) {
                    kCommands[i].help(stdout);
                    return EXIT_SUCCESS;
                }
        help_main(stdout);
        return EXIT_SUCCESS;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("iseam %s\n", iseam_version_string());
        return EXIT_SUCCESS;
    }
    for (i = 0; i < COMMAND_COUNT; ++i)
        if (strcmp(argv[1], kCommands[i].name) == 0) {
            g_command = kCommands[i].name;
            return kCommands[i].run(argc - 1, argv + 1);
        }
    fprintf(stderr, "iseam: unknown command '%s'\nTry 'iseam --help'.\n", argv[1]);
    return EXIT_USAGE;
}
