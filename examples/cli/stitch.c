/* iseam stitch MAP IN -o OUT: apply a stitch map to a painted atlas image. */
#include "cli.h"

#include <stdlib.h>
#include <string.h>

static const char* g_out;
static iseam_stitch_options g_options;
static const char* g_device = "auto";
static iseam_rect g_rect_items[64];
static cli_rects g_rects = {g_rect_items, 0, sizeof g_rect_items / sizeof g_rect_items[0]};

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
     "output image (required; may be IN itself)", NULL, NULL},
    {"--srgb", NULL, NULL, CLI_FLAG, &g_options.srgb, 0, 0, 1, NULL, NULL, NULL,
     "the image is sRGB-encoded: weighted rows are computed in linear\nspace (copies move bits unchanged either way)",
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
};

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

/* The reference path, whole image or regions. */
static iseam_status stitch_cpu(const iseam_stitch_map* map, const iseam_image* image,
                               const iseam_stitch_options* options, const iseam_rect* rects, size_t rect_count) {
    return rects ? iseam_stitch_map_apply_region(map, 0, image, rects, rect_count, options)
                 : iseam_stitch_map_apply(map, 0, image, options);
}

static int run(int argc, char** argv) {
    const char* paths[2] = {NULL, NULL}; /* MAP, IN */
    size_t positionals = 0;
    int rc = EXIT_SUCCESS;
    iseam_stitch_map* map = NULL;
    iseam_image image;
    iseam_status s;
    const iseam_rect* region;

    iseam_stitch_options_init(&g_options);
    if (!cli_parse(&kStitch, argc, argv, paths, 2, &positionals, NULL)) return EXIT_USAGE;
    if (positionals < 2) {
        usage_error("expected MAP and IN");
        return EXIT_USAGE;
    }
    if (!g_out) {
        usage_error("missing -o OUT");
        return EXIT_USAGE;
    }

    if (iseam_stitch_map_load(paths[0], &map) != ISEAM_STATUS_OK) return library_error();
    memset(&image, 0, sizeof image);
    if (iseam_image_read(paths[1], &image) != ISEAM_STATUS_OK) {
        iseam_stitch_map_destroy(map);
        return library_error();
    }
    region = g_rects.count ? g_rects.items : NULL;
    if (strcmp(g_device, "cpu") == 0) {
        s = stitch_cpu(map, &image, &g_options, region, g_rects.count);
    } else {
        s = stitch_opencl(map, &image, &g_options, strncmp(g_device, "opencl:", 7) == 0 ? g_device + 7 : NULL, region,
                          g_rects.count);
        if (s == ISEAM_STATUS_NO_DEVICE && strcmp(g_device, "auto") == 0) {
            fprintf(stderr, "iseam: %s; stitching with the reference path instead\n", iseam_last_error());
            s = stitch_cpu(map, &image, &g_options, region, g_rects.count);
        }
    }
    if (s != ISEAM_STATUS_OK || iseam_image_write(g_out, &image) != ISEAM_STATUS_OK) rc = library_error();
    iseam_free(image.data);
    iseam_stitch_map_destroy(map);
    return rc;
}

const cli_command kStitch = {
    "stitch", run, "apply a stitch map to a painted atlas image",
    "usage: iseam stitch MAP IN -o OUT [--srgb] [--device auto|cpu|opencl[:SPEC]]\n"
    "                    [--region X,Y,W,H ...]",
    "Applies the stitch map MAP (an atlas.ism from 'iseam build') to the painted atlas image\n"
    "IN and writes the seamless image OUT. IN must have the atlas size; its channels (1-4)\n"
    "and pixel type (uint8, uint16, half, float) are kept. The format of OUT comes from its\n"
    "extension and must hold the pixels exactly (.png: uint8/uint16, .exr: half/float,\n"
    ".tif: all). On failure nothing is written.\n",
    kOptions, sizeof kOptions / sizeof kOptions[0]};
