/* iseam bake ATLAS_MESH -o IMAGE: fill an atlas image from a source. */
#include "cli.h"

#include <stdlib.h>
#include <string.h>

static const char* g_out;
static const char* g_pattern;
static const char* g_source;
static const char* g_texture;
static const char* g_map;
static int g_vertex_colors, g_have_filter, g_have_size;
static iseam_filter g_filter = ISEAM_FILTER_BILINEAR;
static uint32_t g_size[2];
static iseam_bake_options g_options;

static const cli_option kOptions[] = {
    {"--procedural", NULL, "NAME", CLI_STRING, &g_pattern, 0, 0, 0, NULL, NULL, NULL,
     "a built-in 3D pattern: checker, noise (smooth value noise) or stripes", NULL, "sources"},
    {"--from", NULL, "SOURCE", CLI_STRING, &g_source, 0, 0, 0, NULL, NULL, NULL,
     "an existing textured mesh of the same surface (the same mesh with\nother UVs, or a remeshed copy): the closest "
     "point of SOURCE, its UV,\nand a bilinear lookup in TEX",
     "--from SOURCE --texture TEX", "sources"},
    {"--texture", NULL, "TEX", CLI_STRING, &g_texture, 0, 0, 0, NULL, NULL, NULL, NULL, NULL, "sources"},
    {"--vertex-colors", NULL, NULL, CLI_FLAG, &g_vertex_colors, 0, 0, 1, NULL, NULL, NULL,
     "per-vertex colours (OBJ 'v x y z r g b') of SOURCE when --from is given,\nelse of ATLAS_MESH, interpolated at "
     "the closest point",
     NULL, "sources"},
    {"--output", "-o", "IMAGE", CLI_STRING, &g_out, 0, 0, 0, NULL, NULL, NULL, "output image (required)", NULL, NULL},
    {"--map", NULL, "MAP", CLI_STRING, &g_map, 0, 0, 0, NULL, NULL, NULL,
     "the atlas's stitch map (default: atlas.ism beside ATLAS_MESH)", NULL, NULL},
    {"--size", NULL, "WxH", CLI_SIZE, g_size, 1, 16384, 0, NULL, NULL, &g_have_size, "atlas size, instead of the map's",
     NULL, NULL},
    {"--filter", NULL, "F", CLI_FILTER, &g_filter, 0, 0, 0, NULL, NULL, &g_have_filter,
     "the atlas's filter, instead of the map's", NULL, NULL},
    {"--frequency", NULL, "F", CLI_DOUBLE, &g_options.frequency, 0, 0, 0, NULL, NULL, NULL,
     "pattern cells or stripe periods across the model's longest\nbounding-box side, whatever its size (default 8)",
     NULL, NULL},
    {"--max-distance", NULL, "D", CLI_DOUBLE, &g_options.max_distance, 0, 0, 0, NULL, NULL, NULL,
     "largest accepted distance to SOURCE, world units (default: 2% of\nthe atlas mesh's bounding-box diagonal)", NULL,
     NULL},
};

/* Whether path names a format that holds floats (EXR, TIFF, HDR). */
static int is_float_format(const char* path) {
    const char* dot = strrchr(path, '.');
    if (!dot) return 0;
    return strcmp(dot, ".exr") == 0 || strcmp(dot, ".tif") == 0 || strcmp(dot, ".tiff") == 0 || strcmp(dot, ".hdr") == 0;
}

static int run(int argc, char** argv) {
    const char* mesh_path = NULL;
    size_t positionals = 0;
    int rc = EXIT_SUCCESS;
    uint32_t w, h;
    iseam_mesh* mesh = NULL;
    iseam_mesh* source = NULL;
    iseam_mesh_desc desc, source_desc;
    iseam_image texture, image;
    iseam_status s;

    iseam_bake_options_init(&g_options);
    if (!cli_parse(&kBake, argc, argv, &mesh_path, 1, &positionals, "(one ATLAS_MESH only)")) return EXIT_USAGE;
    if (!mesh_path) {
        usage_error("missing ATLAS_MESH");
        return EXIT_USAGE;
    }
    if (!g_out) {
        usage_error("missing -o IMAGE");
        return EXIT_USAGE;
    }
    if ((g_pattern != NULL) + (g_texture != NULL) + g_vertex_colors != 1) {
        usage_error("give exactly one source: --procedural NAME, --from SOURCE --texture TEX, or --vertex-colors");
        return EXIT_USAGE;
    }
    if (g_texture && !g_source) {
        usage_error("--texture needs --from SOURCE (the mesh whose UVs the texture belongs to)");
        return EXIT_USAGE;
    }
    if (g_pattern && g_source) {
        usage_error("--from is for --texture and --vertex-colors, not --procedural");
        return EXIT_USAGE;
    }
    w = g_size[0], h = g_size[1];
    if (!g_have_size || !g_have_filter) {
        iseam_stitch_map_info info;
        if (!atlas_map_info(mesh_path, g_map, 0, &info)) return EXIT_FAILURE;
        if (!g_have_size) w = info.width, h = info.height;
        if (!g_have_filter) g_filter = info.filter;
    }

    if (iseam_mesh_read(mesh_path, &mesh) != ISEAM_STATUS_OK) return library_error();
    iseam_mesh_desc_init(&desc);
    iseam_mesh_get_desc(mesh, &desc);
    memset(&texture, 0, sizeof texture);
    memset(&image, 0, sizeof image);
    image.width = w;
    image.height = h;
    image.channels = 4;
    image.format = is_float_format(g_out) ? ISEAM_FORMAT_FLOAT32 : ISEAM_FORMAT_UINT8;
    image.data = malloc((size_t)w * h * 4 * iseam_format_size(image.format));
    if (!image.data) {
        iseam_mesh_destroy(mesh);
        return error("out of memory for a %ux%u image", w, h);
    }
    if (g_pattern) {
        s = iseam_bake_procedural(&desc, g_filter, g_pattern, &g_options, &image);
    } else {
        iseam_bake_source src;
        iseam_bake_source_init(&src);
        src.mesh = &desc;
        s = ISEAM_STATUS_OK;
        if (g_source) {
            s = iseam_mesh_read(g_source, &source);
            if (s == ISEAM_STATUS_OK) {
                iseam_mesh_desc_init(&source_desc);
                iseam_mesh_get_desc(source, &source_desc);
                src.mesh = &source_desc;
            }
        }
        if (s == ISEAM_STATUS_OK && g_texture) {
            s = iseam_image_read(g_texture, &texture);
            src.texture = &texture;
        }
        if (s == ISEAM_STATUS_OK && g_vertex_colors) {
            src.vertex_colors = iseam_mesh_vertex_colors(source ? source : mesh);
            if (!src.vertex_colors) {
                rc = error("%s: no per-vertex colours (expected OBJ 'v x y z r g b' lines)",
                           g_source ? g_source : mesh_path);
                s = ISEAM_STATUS_INVALID_MESH;
            }
        }
        if (s == ISEAM_STATUS_OK) s = iseam_bake_from_source(&desc, g_filter, &src, &g_options, &image);
        else if (rc == EXIT_SUCCESS) rc = library_error();
    }
    if (s == ISEAM_STATUS_OK) {
        if (iseam_image_write(g_out, &image) != ISEAM_STATUS_OK) rc = library_error();
        else printf("baked %ux%u atlas (%s) into %s\n", w, h, iseam_filter_name(g_filter), g_out);
    } else if (rc == EXIT_SUCCESS) {
        rc = library_error();
    }
    free(image.data);
    iseam_free(texture.data);
    iseam_mesh_destroy(source);
    iseam_mesh_destroy(mesh);
    return rc;
}

const cli_command kBake = {
    "bake", run, "fill an atlas image from a pattern, a textured mesh or vertex colours",
    "usage: iseam bake ATLAS_MESH -o IMAGE (--procedural NAME | --from SOURCE --texture TEX |\n"
    "                  --vertex-colors [--from SOURCE]) [options]",
    "Fills an atlas image for ATLAS_MESH (the atlas.obj of 'iseam build'): every texel a facet\n"
    "needs under the atlas's filter gets the value of the source at the texel's 3D surface point\n"
    "(border texels outside a facet get extrapolated values, which 'iseam stitch' then makes\n"
    "seamless). Texels no facet needs are 0. The atlas size and filter come from the atlas.ism\n"
    "beside ATLAS_MESH (or --map, or --size and --filter). IMAGE is RGBA, 8-bit for .png and\n"
    "other formats, float for .exr and .tif. On failure nothing is written.\n",
    kOptions, sizeof kOptions / sizeof kOptions[0]};
