/* iseam export DIR IMAGE -o OUT.glb: an atlas and its texture as glTF. */
#include "cli.h"

#include <stdlib.h>
#include <string.h>

static const char* g_out;

static const cli_option kOptions[] = {
    {"--output", "-o", "OUT", CLI_STRING, &g_out, 0, 0, 0, NULL, NULL, NULL, "the glTF file to write (required)",
     NULL, NULL},
};

static int run(int argc, char** argv) {
    const char* paths[2] = {NULL, NULL}; /* DIR, IMAGE */
    size_t positionals = 0;
    char* mesh_path = NULL;
    char* map_path = NULL;
    iseam_mesh* mesh = NULL;
    iseam_mesh_desc desc;
    iseam_stitch_map_info info;
    int ok = 0;
    if (!cli_parse(&kExport, argc, argv, paths, 2, &positionals, NULL)) return EXIT_USAGE;
    if (positionals < 2 || !g_out) {
        usage_error("needs DIR, IMAGE and -o OUT");
        return EXIT_USAGE;
    }
    mesh_path = join_path(paths[0], "atlas.obj");
    map_path = join_path(paths[0], "atlas.ism");
    if (!mesh_path || !map_path) {
        free(mesh_path), free(map_path);
        return error("out of memory");
    }
    if (atlas_map_info(mesh_path, map_path, 0, &info)) {
        if (iseam_mesh_read(mesh_path, &mesh) != ISEAM_STATUS_OK || iseam_mesh_get_desc(mesh, &desc) != ISEAM_STATUS_OK ||
            iseam_mesh_write_gltf(g_out, &desc, info.filter, paths[1]) != ISEAM_STATUS_OK)
            library_error();
        else
            ok = 1;
    }
    if (ok) printf("wrote %s (filter %s)\n", g_out, iseam_filter_name(info.filter));
    iseam_mesh_destroy(mesh);
    free(mesh_path), free(map_path);
    return ok ? EXIT_SUCCESS : EXIT_FAILURE;
}

const cli_command kExport = {
    "export", run, "write an atlas and its stitched texture as glTF (.glb)",
    "usage: iseam export DIR IMAGE -o OUT.glb",
    "Writes the atlas of 'iseam build' (DIR/atlas.obj, with the filter of DIR/atlas.ism) as\n"
    "glTF 2.0 with IMAGE, the stitched atlas texture (PNG or JPEG), embedded as its base\n"
    "colour texture. The sampler matches the filter: NEAREST for nearest, LINEAR for\n"
    "bilinear; biquadratic and bicubic need the B-spline shaders of examples/glsl (the\n"
    "sampler's extras say so). OUT ends in .glb (one binary file) or .gltf (JSON with the\n"
    "buffers embedded). On failure nothing is written.\n",
    kOptions, sizeof kOptions / sizeof kOptions[0]};
