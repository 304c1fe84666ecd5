/* iseam transfer OLD_DIR OLD_IMAGE NEW_DIR -o NEW_IMAGE: resample a painted atlas
 * into another atlas of the same mesh (iseam_transfer()). */
#include "cli.h"

#include <stdlib.h>
#include <string.h>

static const char* g_out;
static iseam_stitch_options g_options;
static int g_no_stitch;

static const cli_option kOptions[] = {
    {"--output", "-o", "NEW_IMAGE", CLI_STRING, &g_out, 0, 0, 0, NULL, NULL, NULL,
     "the new atlas's image to write (required; the format follows the\nextension, the channels and pixel format "
     "those of OLD_IMAGE)",
     NULL, NULL},
    {"--srgb", NULL, NULL, CLI_FLAG, &g_options.srgb, 0, 0, 1, NULL, NULL, NULL,
     "the images are sRGB-encoded: refined and averaged texels (and the\nstitch's weighted rows) are computed in "
     "linear space; copied\ntexels move bits unchanged either way",
     NULL, NULL},
    {"--no-stitch", NULL, NULL, CLI_FLAG, &g_no_stitch, 0, 0, 1, NULL, NULL, NULL,
     "leave the result unstitched (default: apply NEW_DIR/atlas.ism, so\nthe result is seamless)", NULL, NULL},
};

/* DIR/name, or NULL after a message. */
static char* in_dir(const char* dir, const char* name) {
    char* p = join_path(dir, name);
    if (!p) error("out of memory");
    return p;
}

static int run(int argc, char** argv) {
    const char* paths[3] = {NULL, NULL, NULL}; /* OLD_DIR, OLD_IMAGE, NEW_DIR */
    size_t positionals = 0;
    int rc = EXIT_FAILURE;
    char *old_obj = NULL, *old_ism = NULL, *new_obj = NULL, *new_ism = NULL;
    iseam_stitch_map_info old_info, new_info;
    iseam_stitch_map* new_map = NULL;
    iseam_mesh *old_mesh = NULL, *new_mesh = NULL;
    iseam_mesh_desc old_desc, new_desc;
    iseam_image old_image, new_image;

    iseam_stitch_options_init(&g_options);
    memset(&old_image, 0, sizeof old_image);
    memset(&new_image, 0, sizeof new_image);
    if (!cli_parse(&kTransfer, argc, argv, paths, 3, &positionals, "(OLD_DIR OLD_IMAGE NEW_DIR only)"))
        return EXIT_USAGE;
    if (positionals < 3) {
        usage_error("needs OLD_DIR, OLD_IMAGE and NEW_DIR");
        return EXIT_USAGE;
    }
    if (!g_out) {
        usage_error("missing -o NEW_IMAGE");
        return EXIT_USAGE;
    }
    if (strcmp(g_out, paths[1]) == 0) {
        usage_error("NEW_IMAGE must not be OLD_IMAGE (the new atlas has other texels)");
        return EXIT_USAGE;
    }
    if (!is_directory(paths[0]) || !is_directory(paths[2])) {
        error("%s: not a directory (expected what 'iseam build -o DIR' wrote)",
              is_directory(paths[0]) ? paths[2] : paths[0]);
        return EXIT_FAILURE;
    }
    if (!(old_obj = in_dir(paths[0], "atlas.obj")) || !(old_ism = in_dir(paths[0], "atlas.ism")) ||
        !(new_obj = in_dir(paths[2], "atlas.obj")) || !(new_ism = in_dir(paths[2], "atlas.ism")))
        goto done;
    if (!exists(old_obj) || !exists(new_obj) || !exists(old_ism) || !exists(new_ism)) {
        error("%s: missing (OLD_DIR and NEW_DIR are what 'iseam build -o DIR' wrote: atlas.obj, atlas.ism)",
              !exists(old_obj) ? old_obj : !exists(old_ism) ? old_ism : !exists(new_obj) ? new_obj : new_ism);
        goto done;
    }
    if (!atlas_map_info(old_obj, old_ism, 0, &old_info)) goto done;
    if (iseam_stitch_map_load(new_ism, &new_map) != ISEAM_STATUS_OK) {
        library_error();
        goto done;
    }
    new_info.struct_size = sizeof new_info;
    if (iseam_stitch_map_get_info(new_map, &new_info) != ISEAM_STATUS_OK) {
        library_error();
        goto done;
    }
    if (old_info.filter != new_info.filter) {
        error("the atlas of %s is for the %s filter and that of %s for %s: a transfer needs the same filter",
              paths[0], iseam_filter_name(old_info.filter), paths[2], iseam_filter_name(new_info.filter));
        goto done;
    }
    if (iseam_image_read(paths[1], &old_image) != ISEAM_STATUS_OK) {
        library_error();
        goto done;
    }
    if (old_image.width != old_info.width || old_image.height != old_info.height) {
        error("%s is %ux%u but the atlas of %s is %ux%u", paths[1], old_image.width, old_image.height, paths[0],
              old_info.width, old_info.height);
        goto done;
    }
    if (iseam_mesh_read(old_obj, &old_mesh) != ISEAM_STATUS_OK || iseam_mesh_read(new_obj, &new_mesh) != ISEAM_STATUS_OK) {
        library_error();
        goto done;
    }
    iseam_mesh_desc_init(&old_desc);
    iseam_mesh_desc_init(&new_desc);
    iseam_mesh_get_desc(old_mesh, &old_desc);
    iseam_mesh_get_desc(new_mesh, &new_desc);
    new_image.width = new_info.width;
    new_image.height = new_info.height;
    new_image.channels = old_image.channels;
    new_image.format = old_image.format;
    new_image.data = calloc((size_t)new_image.width * new_image.height * new_image.channels,
                            iseam_format_size(new_image.format));
    if (!new_image.data) {
        error("out of memory for a %ux%u image", new_image.width, new_image.height);
        goto done;
    }
    if (iseam_transfer(&old_desc, &old_image, &new_desc, old_info.filter, g_no_stitch ? NULL : new_map, &new_image,
                       &g_options) != ISEAM_STATUS_OK) {
        library_error();
        goto done;
    }
    if (iseam_image_write(g_out, &new_image) != ISEAM_STATUS_OK) {
        library_error();
        goto done;
    }
    printf("transferred %ux%u (%s) into the %ux%u atlas of %s%s: %s\n", old_image.width, old_image.height,
           iseam_filter_name(old_info.filter), new_image.width, new_image.height, paths[2],
           g_no_stitch ? " (not stitched)" : ", stitched", g_out);
    rc = EXIT_SUCCESS;
done:
    free(new_image.data);
    iseam_free(old_image.data);
    iseam_mesh_destroy(old_mesh);
    iseam_mesh_destroy(new_mesh);
    iseam_stitch_map_destroy(new_map);
    free(old_obj), free(old_ism), free(new_obj), free(new_ism);
    return rc;
}

const cli_command kTransfer = {
    "transfer", run, "move a painted atlas into another atlas of the same mesh",
    "usage: iseam transfer OLD_DIR OLD_IMAGE NEW_DIR -o NEW_IMAGE [--srgb] [--no-stitch]",
    "Resamples OLD_IMAGE, painted for the atlas in OLD_DIR, into the atlas in NEW_DIR: two\n"
    "builds ('iseam build -o DIR': atlas.obj, atlas.ism) of the same mesh with the same\n"
    "filter, at other scales or facet levels, or packed otherwise. Each facet's texels move\n"
    "through the map between its two UV layouts, which must be a quarter turn, a scale 2^d\n"
    "(|d| <= 8) and a whole-texel shift: copied where the facet keeps its texel size, refined\n"
    "with the filter's subdivision masks where it gets finer (the filtered texture is kept\n"
    "exactly), averaged under the new texel where it gets coarser. Texels no facet needs\n"
    "are 0. Then NEW_DIR/atlas.ism is applied, so the result is seamless. The two builds'\n"
    "base scales (--scale) must differ by a power of two: give the new build the old one's\n"
    "(two automatic scales seldom do). A mesh pair that is not the same facets, or a facet\n"
    "whose UVs do not map that way, is an error naming the facet. On failure nothing is\n"
    "written.\n",
    kOptions, sizeof kOptions / sizeof kOptions[0]};
