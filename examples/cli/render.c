/* iseam render ATLAS_MESH IMAGE -o PICTURE: the textured mesh in software. */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char* g_out;
static iseam_render_options g_options;
static int g_have_filter;
static uint32_t g_size[2] = {640, 480};

static int parse_view(const char* v, void* target) {
    iseam_render_options* o = (iseam_render_options*)target;
    char tail = 0;
    double az, el;
    if (sscanf(v, "%lf,%lf%c", &az, &el, &tail) != 2 || !(fabs(az) <= 1e6) || !(fabs(el) <= 90)) {
        usage_error("--view expects AZIMUTH,ELEVATION in degrees, elevation in [-90, 90] (got '%s')", v);
        return 0;
    }
    o->azimuth = az;
    o->elevation = el;
    return 1;
}

static const cli_option kOptions[] = {
    {"--output", "-o", "PICTURE", CLI_STRING, &g_out, 0, 0, 0, NULL, NULL, NULL, "output picture (required)", NULL,
     NULL},
    {"--filter", NULL, "F", CLI_FILTER, &g_options.filter, 0, 0, 0, NULL, NULL, &g_have_filter,
     "nearest, bilinear, biquadratic or bicubic (default: the filter\nof the atlas.ism beside ATLAS_MESH, else "
     "bilinear)",
     NULL, NULL},
    {"--view", NULL, "AZ,EL", CLI_CUSTOM, &g_options, 0, 0, 0, NULL, parse_view, NULL,
     "camera azimuth and elevation in degrees (default 30,20)", NULL, NULL},
    {"--size", NULL, "WxH", CLI_SIZE, g_size, 1, 16384, 0, NULL, NULL, NULL, "picture size (default 640x480)", NULL,
     NULL},
    {"--zoom-on-seams", NULL, NULL, CLI_FLAG, &g_options.zoom_on_seams, 0, 0, 1, NULL, NULL, NULL,
     "look closely at the longest seam edge instead", NULL, NULL},
    {"--diff-procedural", NULL, "NAME", CLI_STRING, &g_options.diff_pattern, 0, 0, 0, NULL, NULL, NULL,
     "colour |IMAGE - pattern NAME at the 3D point| x gain per channel,\nso that seams (and any baking error) stand "
     "out",
     NULL, NULL},
    {"--frequency", NULL, "F", CLI_DOUBLE, &g_options.frequency, 0, 0, 0, NULL, NULL, NULL,
     "of the pattern, as in 'iseam bake' (default 8)", NULL, NULL},
    {"--gain", NULL, "G", CLI_DOUBLE, &g_options.diff_gain, 0, 0, 0, NULL, NULL, NULL,
     "amplification of the difference (default 8)", NULL, NULL},
    {"--no-shading", NULL, NULL, CLI_FLAG, &g_options.shading, 0, 0, 0, NULL, NULL, NULL,
     "no Lambert shading (never shaded in diff mode)", NULL, NULL},
};

static int run(int argc, char** argv) {
    const char* paths[2] = {NULL, NULL}; /* ATLAS_MESH, IMAGE */
    size_t positionals = 0;
    int rc = EXIT_SUCCESS;
    iseam_mesh* mesh = NULL;
    iseam_mesh_desc desc;
    iseam_image texture, picture;
    const uint32_t* size = g_size;

    iseam_render_options_init(&g_options);
    if (!cli_parse(&kRender, argc, argv, paths, 2, &positionals, NULL)) return EXIT_USAGE;
    if (positionals < 2) {
        usage_error("expected ATLAS_MESH and IMAGE");
        return EXIT_USAGE;
    }
    if (!g_out) {
        usage_error("missing -o PICTURE");
        return EXIT_USAGE;
    }
    if (!g_have_filter) {
        iseam_stitch_map_info info;
        if (atlas_map_info(paths[0], NULL, 1, &info)) g_options.filter = info.filter;
    }

    if (iseam_mesh_read(paths[0], &mesh) != ISEAM_STATUS_OK) return library_error();
    iseam_mesh_desc_init(&desc);
    iseam_mesh_get_desc(mesh, &desc);
    memset(&texture, 0, sizeof texture);
    if (iseam_image_read(paths[1], &texture) != ISEAM_STATUS_OK) {
        iseam_mesh_destroy(mesh);
        return library_error();
    }
    memset(&picture, 0, sizeof picture);
    picture.width = size[0];
    picture.height = size[1];
    picture.channels = 3;
    picture.format = ISEAM_FORMAT_UINT8;
    picture.data = malloc((size_t)size[0] * size[1] * 3);
    if (!picture.data) {
        rc = error("out of memory for a %ux%u picture", size[0], size[1]);
    } else if (iseam_render(&desc, &texture, &g_options, &picture) != ISEAM_STATUS_OK ||
               iseam_image_write(g_out, &picture) != ISEAM_STATUS_OK) {
        rc = library_error();
    } else {
        printf("rendered %ux%u (%s%s) into %s\n", size[0], size[1], iseam_filter_name(g_options.filter),
               g_options.diff_pattern ? ", difference" : "", g_out);
    }
    free(picture.data);
    iseam_free(texture.data);
    iseam_mesh_destroy(mesh);
    return rc;
}

const cli_command kRender = {
    "render", run, "draw a textured mesh in software with the library's samplers",
    "usage: iseam render ATLAS_MESH IMAGE -o PICTURE [options]",
    "Draws ATLAS_MESH textured with IMAGE in software (z-buffer, perspective camera framing\n"
    "the mesh), sampling IMAGE with the library's sampler for the filter, i.e. exactly what\n"
    "hardware filtering shows; no GPU needed. PICTURE is 8-bit RGB (PNG, ...). On failure\n"
    "nothing is written.\n",
    kOptions, sizeof kOptions / sizeof kOptions[0]};
