/* iseam check MESH IMAGE: the seam error of a textured mesh. */
#include "cli.h"

#include <string.h>

static iseam_filter g_filter = ISEAM_FILTER_BILINEAR;
static iseam_seam_error_options g_options;
static double g_max_error = -1;

static const cli_option kOptions[] = {
    {"--filter", NULL, "F", CLI_FILTER, &g_filter, 0, 0, 0, NULL, NULL, NULL,
     "nearest, bilinear (default), biquadratic or bicubic", NULL, NULL},
    {"--samples", NULL, "N", CLI_U32, &g_options.samples_per_edge, 1, UINT32_MAX, 0, NULL, NULL, NULL,
     "random points per seam edge (default 16)", NULL, NULL},
    {"--seed", NULL, "S", CLI_U64, &g_options.seed, 0, 0, 0, NULL, NULL, NULL, "random seed (default 1)", NULL, NULL},
    {"--max-error", NULL, "E", CLI_DOUBLE, &g_max_error, 0, 0, 1, NULL, NULL, NULL,
     "exit with status 1 if the largest error exceeds E (normalised\nunits, e.g. 0 or 0.5/255)", NULL, NULL},
};

static int run(int argc, char** argv) {
    const char* paths[2] = {NULL, NULL}; /* MESH, IMAGE */
    size_t positionals = 0;
    int rc = EXIT_SUCCESS;
    iseam_seam_error_result result;
    iseam_mesh* mesh = NULL;
    iseam_mesh_desc desc;
    iseam_image image;

    iseam_seam_error_options_init(&g_options);
    if (!cli_parse(&kCheck, argc, argv, paths, 2, &positionals, NULL)) return EXIT_USAGE;
    if (positionals < 2) {
        usage_error("expected MESH and IMAGE");
        return EXIT_USAGE;
    }
    if (iseam_mesh_read(paths[0], &mesh) != ISEAM_STATUS_OK) return library_error();
    iseam_mesh_desc_init(&desc);
    memset(&image, 0, sizeof image);
    if (iseam_mesh_get_desc(mesh, &desc) != ISEAM_STATUS_OK || iseam_image_read(paths[1], &image) != ISEAM_STATUS_OK) {
        iseam_mesh_destroy(mesh);
        return library_error();
    }
    if (iseam_seam_error(&desc, &image, g_filter, &g_options, &result) != ISEAM_STATUS_OK) {
        rc = library_error();
    } else {
        printf("filter      %s\n", iseam_filter_name(g_filter));
        printf("seam edges  %zu\n", result.seam_edges);
        printf("samples     %zu\n", result.samples);
        printf("max error   %.9g (%.4g 8-bit steps)\n", result.max_error, result.max_error * 255.0);
        printf("rms error   %.9g (%.4g 8-bit steps)\n", result.rms_error, result.rms_error * 255.0);
        if (g_max_error >= 0 && result.max_error > g_max_error) {
            fprintf(stderr, "iseam: max error %.9g exceeds --max-error %.9g\n", result.max_error, g_max_error);
            rc = EXIT_FAILURE;
        }
    }
    iseam_free(image.data);
    iseam_mesh_destroy(mesh);
    return rc;
}

const cli_command kCheck = {
    "check", run, "measure the seam error of a textured mesh and image",
    "usage: iseam check MESH IMAGE [options]",
    "Measures how visible the seams of a textured mesh are: on every seam edge (an interior\n"
    "edge whose two facets have different UVs) random points are located on each side by\n"
    "that side's UVs, IMAGE is sampled there with the filter, and the two values compared.\n"
    "Errors are in the image's normalised units (uint8 and uint16 mapped to [0,1]), and also\n"
    "given in 8-bit steps (x 255). A stitched atlas gives 0 where its seams are copies (the\n"
    "interpolating filters now and then one float32 rounding, about 1e-7, off); where facet\n"
    "levels differ, uint8 images may show up to (n - 1)/2 steps where n levels meet.\n",
    kOptions, sizeof kOptions / sizeof kOptions[0]};
