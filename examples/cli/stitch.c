/* iseam stitch MAP IN -o OUT: apply a stitch map to a painted atlas image, one
 * level of it (--level) or its whole MIP chain (--mip, --mip-dir). */
#include "cli.h"

#include <stdlib.h>
#include <string.h>

static const char* g_out;
static iseam_stitch_options g_options;
static const char* g_device = "auto";
static iseam_rect g_rect_items[64];
static cli_rects g_rects = {g_rect_items, 0, sizeof g_rect_items / sizeof g_rect_items[0]};
static uint32_t g_level;
static int g_have_level;
static int g_mip;
static const char* g_mip_dir;
static uint32_t g_mip_count;
static int g_have_mip_count;

static int parse_device(const char* v, void* target) {
    if (strcmp(v, "auto") != 0 && strcmp(v, "cpu") != 0 && strcmp(v, "opencl") != 0 && strncmp(v, "opencl:", 7) != 0) {
        usage_error("--device must be auto, cpu, opencl or opencl:SPEC, not '%s'", v);
        return 0;
    }
    *(const char**)target = v;
    return 1;
}

static const cli_option kOptions[] = {
    {"--output", "-o", "OUT", CLI_STRING, &g_out, 0, 0, 0, NULL, NULL, NULL,
     "output image (required unless --mip-dir is given; may be IN itself);\n"
     "with --mip a MIP-mapped .tx, .tif or .exr holding every level",
     NULL, NULL},
    {"--srgb", NULL, NULL, CLI_FLAG, &g_options.srgb, 0, 0, 1, NULL, NULL, NULL,
     "the image is sRGB-encoded: weighted rows (and, with --mip, the\n"
     "averages of the MIP levels) are computed in linear space (copies\n"
     "move bits unchanged either way)",
     NULL, NULL},
    {"--device", NULL, "D", CLI_CUSTOM, &g_device, 0, 0, 0, NULL, parse_device, NULL,
     "where to stitch (the results are bit-identical):\n"
     "  cpu      the C++ reference path\n"
     "  opencl   an OpenCL device (GPU if any, else CPU); fails without one\n"
     "  opencl:SPEC  the device of 'iseam info --devices' with that index,\n"
     "           or whose name contains SPEC (e.g. opencl:1, opencl:nvidia)\n"
     "  auto     OpenCL if a device is there, else the reference path,\n"
     "           saying so on stderr (default)",
     NULL, NULL},
    {"--region", NULL, "X,Y,W,H", CLI_RECTS, &g_rects, 0, 0, 0, NULL, NULL, NULL,
     "partial re-stitch: IN was stitched with MAP before and changed only\n"
     "inside this rectangle (columns X..X+W-1, rows Y..Y+H-1, row 0 the\n"
     "top of the image); only the rows the change makes stale are applied,\n"
     "and OUT equals a full stitch. Repeat for several rectangles (up to 64)",
     NULL, NULL},
    {"--level", NULL, "L", CLI_U32, &g_level, 0, ISEAM_MAX_STITCH_LEVELS - 1, 0, NULL, NULL, &g_have_level,
     "stitch IN as seamless MIP level L of MAP (default 0): IN must be\n"
     "level L's size, the atlas halved L times (max(1, side >> L)); MAP\n"
     "has the levels 'iseam build --mip-levels' gave it",
     NULL, "MIP levels"},
    {"--mip", NULL, NULL, CLI_FLAG, &g_mip, 0, 0, 1, NULL, NULL, NULL,
     "IN is level 0: compute the whole stitched MIP chain, each level the\n"
     "2x2 box average of the one above, then stitched with that level of\n"
     "MAP while MAP has one (coarser levels are ordinary MIP levels), and\n"
     "write it to OUT as one MIP-mapped file: .tx or .tif (tiled TIFF, as\n"
     "renderers' texture systems read) or .exr (OpenEXR, half or float\n"
     "pixels, every level down to 1x1)",
     NULL, "MIP levels"},
    {"--mip-dir", NULL, "DIR", CLI_STRING, &g_mip_dir, 0, 0, 0, NULL, NULL, NULL,
     "write the chain of --mip (implied) as one image per level,\n"
     "DIR/level0.EXT, DIR/level1.EXT, ... in IN's format (EXT: IN's\n"
     "extension; .tx becomes .tif); DIR is created if missing. With -o\n"
     "the MIP-mapped file is written too",
     NULL, "MIP levels"},
    {"--mip-count", NULL, "N", CLI_U32, &g_mip_count, 1, 32, 0, NULL, NULL, &g_have_mip_count,
     "levels of the chain of --mip or --mip-dir, 1 to the whole chain\n"
     "(the default: down to 1x1, floor(log2(max(W, H))) + 1 levels)",
     NULL, "MIP levels"},
};

/* What to stitch: one level of an image (rects: a partial re-stitch), or,
 * with chain, a whole MIP chain whose chain[0] is the painted level 0. */
typedef struct stitch_job {
    const iseam_image* image;
    uint32_t level;
    const iseam_rect* rects;
    size_t rect_count;
    const iseam_image* chain;
    uint32_t chain_count;
} stitch_job;

/* The job on an OpenCL device. spec: NULL for the default device, digits for
 * a device index, else a name substring. Returns the status; on
 * ISEAM_STATUS_NO_DEVICE nothing was touched. */
static iseam_status stitch_opencl(const iseam_stitch_map* map, const stitch_job* job,
                                  const iseam_stitch_options* options, const char* spec) {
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
    if (s == ISEAM_STATUS_OK) {
        if (job->chain) s = iseam_runtime_apply_mip_chain(rt, dmap, job->chain, job->chain_count, options);
        else if (job->rects)
            s = iseam_runtime_apply_region(rt, dmap, job->level, job->image, job->rects, job->rect_count, options);
        else s = iseam_runtime_apply(rt, dmap, job->level, job->image, options);
    }
    iseam_device_map_destroy(dmap);
    iseam_runtime_destroy(rt);
    return s;
}

/* The job on the reference path. */
static iseam_status stitch_cpu(const iseam_stitch_map* map, const stitch_job* job,
                               const iseam_stitch_options* options) {
    if (job->chain) return iseam_stitch_map_apply_mip_chain(map, job->chain, job->chain_count, options);
    return job->rects ? iseam_stitch_map_apply_region(map, job->level, job->image, job->rects, job->rect_count, options)
                      : iseam_stitch_map_apply(map, job->level, job->image, options);
}

/* The extension of path, lowercase, with its dot (".png"), into out; "" if none. */
static void extension_of(const char* path, char* out, size_t size) {
    const char* slash = strrchr(path, '/');
    const char* dot = strrchr(path, '.');
    size_t i;
    out[0] = '\0';
    if (!dot || (slash && dot < slash) || dot[1] == '\0' || strlen(dot) >= size) return;
    for (i = 0; dot[i]; ++i) out[i] = (char)(dot[i] >= 'A' && dot[i] <= 'Z' ? dot[i] - 'A' + 'a' : dot[i]);
    out[i] = '\0';
}

/* The levels 1 .. count-1 of a chain whose level 0 is chain[0]: buffers of
 * max(1, side >> l), packed. Returns 0 after a message when out of memory. */
static int allocate_levels(iseam_image* chain, uint32_t count) {
    uint32_t l;
    size_t texel = chain[0].channels * iseam_format_size(chain[0].format);
    for (l = 1; l < count; ++l) {
        iseam_image* v = &chain[l];
        *v = chain[0];
        v->width = chain[0].width >> l ? chain[0].width >> l : 1;
        v->height = chain[0].height >> l ? chain[0].height >> l : 1;
        v->row_pitch = 0;
        v->data = malloc((size_t)v->width * v->height * texel);
        if (!v->data) return error("out of memory for MIP level %u (%ux%u)", l, v->width, v->height), 0;
    }
    return 1;
}

/* DIR/levelL.EXT for every level, then (if out) the chain as one file. On a
 * failure, removes what it wrote and the directories it made; returns 0. */
static int write_chain(const iseam_image* chain, uint32_t count, const char* dir, const char* ext, const char* out) {
    created_dirs created;
    char** paths = NULL;
    uint32_t l, written = 0;
    int ok = 1;
    created.count = 0;
    if (dir) {
        paths = (char**)calloc(count, sizeof *paths);
        if (!paths) return error("out of memory"), 0;
        ok = make_directories(dir, &created);
        for (l = 0; ok && l < count; ++l) {
            char name[32];
            snprintf(name, sizeof name, "level%u%s", l, ext);
            paths[l] = join_path(dir, name);
            if (!paths[l]) ok = (error("out of memory"), 0);
            else if (iseam_image_write(paths[l], &chain[l]) != ISEAM_STATUS_OK) ok = (library_error(), 0);
            else written = l + 1;
        }
    }
    if (ok && out && iseam_image_write_mip_chain(out, chain, count) != ISEAM_STATUS_OK) ok = (library_error(), 0);
    if (!ok) {
        for (l = 0; l < written; ++l) remove(paths[l]);
        remove_created_dirs(&created);
    } else {
        free_created_dirs(&created);
    }
    if (paths)
        for (l = 0; l < count; ++l) free(paths[l]);
    free(paths);
    return ok;
}

/* The options that go together, before anything is read. */
static int check_options(void) {
    if (g_mip_dir) g_mip = 1;
    if (g_mip && g_have_level) {
        usage_error("--level stitches one level and --mip the chain from level 0: give one of them");
        return 0;
    }
    if (g_mip && g_rects.count) {
        usage_error("--region re-stitches one level: it does not go with --mip or --mip-dir");
        return 0;
    }
    if (g_have_mip_count && !g_mip) {
        usage_error("--mip-count sets the levels of --mip or --mip-dir: give one of them too");
        return 0;
    }
    if (!g_out && !g_mip_dir) {
        usage_error(g_mip ? "missing -o OUT (a .tx, .tif or .exr) or --mip-dir DIR" : "missing -o OUT");
        return 0;
    }
    return 1;
}

static int run(int argc, char** argv) {
    const char* paths[2] = {NULL, NULL}; /* MAP, IN */
    size_t positionals = 0;
    int rc = EXIT_SUCCESS;
    iseam_stitch_map* map = NULL;
    iseam_stitch_map_info info;
    iseam_image image;
    iseam_image* chain = NULL;
    uint32_t count = 0, l;
    iseam_status s;
    stitch_job job;
    char ext[16];

    iseam_stitch_options_init(&g_options);
    if (!cli_parse(&kStitch, argc, argv, paths, 2, &positionals, NULL)) return EXIT_USAGE;
    if (positionals < 2) {
        usage_error("expected MAP and IN");
        return EXIT_USAGE;
    }
    if (!check_options()) return EXIT_USAGE;
    if (g_mip_dir) {
        extension_of(paths[1], ext, sizeof ext);
        if (!ext[0]) return error("%s: no file extension, so --mip-dir has no format to write the levels in", paths[1]);
        if (strcmp(ext, ".tx") == 0) strcpy(ext, ".tif");
    }

    if (iseam_stitch_map_load(paths[0], &map) != ISEAM_STATUS_OK) return library_error();
    info.struct_size = sizeof info;
    if (iseam_stitch_map_get_info(map, &info) != ISEAM_STATUS_OK) {
        iseam_stitch_map_destroy(map);
        return library_error();
    }
    if (g_level >= info.levels) {
        iseam_stitch_map_destroy(map);
        return error("--level %u: %s has %u seamless level%s (0 to %u); build the atlas with --mip-levels %u or more "
                     "to stitch level %u, or use --mip, whose levels past the map's are ordinary MIP levels",
                     g_level, paths[0], info.levels, info.levels == 1 ? "" : "s", info.levels - 1, g_level + 1,
                     g_level);
    }
    memset(&image, 0, sizeof image);
    if (iseam_image_read(paths[1], &image) != ISEAM_STATUS_OK) {
        iseam_stitch_map_destroy(map);
        return library_error();
    }

    memset(&job, 0, sizeof job);
    job.image = &image;
    job.level = g_level;
    job.rects = g_rects.count ? g_rects.items : NULL;
    job.rect_count = g_rects.count;
    if (g_mip) {
        uint32_t full = iseam_mip_level_count(image.width, image.height);
        count = g_have_mip_count ? g_mip_count : full;
        if (count > full) {
            rc = error("--mip-count %u: a %ux%u image has %u MIP levels (down to 1x1); give at most %u", count,
                       image.width, image.height, full, full);
            count = 0;
        } else if ((chain = (iseam_image*)calloc(count, sizeof *chain)) == NULL) {
            rc = error("out of memory");
            count = 0;
        } else {
            chain[0] = image;
            if (!allocate_levels(chain, count)) rc = EXIT_FAILURE;
            job.chain = chain;
            job.chain_count = count;
        }
    }

    if (rc == EXIT_SUCCESS) {
        if (strcmp(g_device, "cpu") == 0) {
            s = stitch_cpu(map, &job, &g_options);
        } else {
            s = stitch_opencl(map, &job, &g_options, strncmp(g_device, "opencl:", 7) == 0 ? g_device + 7 : NULL);
            if (s == ISEAM_STATUS_NO_DEVICE && strcmp(g_device, "auto") == 0) {
                fprintf(stderr, "iseam: %s; stitching with the reference path instead\n", iseam_last_error());
                s = stitch_cpu(map, &job, &g_options);
            }
        }
        if (s != ISEAM_STATUS_OK) rc = library_error();
        else if (g_mip) rc = write_chain(chain, count, g_mip_dir, ext, g_out) ? EXIT_SUCCESS : EXIT_FAILURE;
        else if (iseam_image_write(g_out, &image) != ISEAM_STATUS_OK) rc = library_error();
    }
    for (l = 1; l < count; ++l) free(chain[l].data);
    free(chain);
    iseam_free(image.data);
    iseam_stitch_map_destroy(map);
    return rc;
}

const cli_command kStitch = {
    "stitch", run, "apply a stitch map to a painted atlas image or its MIP chain",
    "usage: iseam stitch MAP IN -o OUT [--srgb] [--device auto|cpu|opencl[:SPEC]]\n"
    "                    [--region X,Y,W,H ...] [--level L]\n"
    "       iseam stitch MAP IN (-o OUT.tx|.tif|.exr | --mip-dir DIR) --mip [--mip-count N]",
    "Applies the stitch map MAP (an atlas.ism from 'iseam build') to the painted atlas image\n"
    "IN and writes the seamless image OUT. IN must have the atlas size (with --level L, the\n"
    "size of level L); its channels (1-4) and pixel type (uint8, uint16, half, float) are\n"
    "kept. The format of OUT comes from its extension and must hold the pixels exactly\n"
    "(.png: uint8/uint16, .exr: half/float, .tif: all). On failure nothing is written.\n"
    "\n"
    "A map built with 'iseam build --mip-levels L' keeps L MIP levels seamless: --mip\n"
    "makes the whole chain from IN and stitches each of those levels, so that trilinear\n"
    "filtering stays seamless down to level L-1 (examples/glsl/README.md: sampling it).\n",
    kOptions, sizeof kOptions / sizeof kOptions[0]};
