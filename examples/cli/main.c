/*
 * iseam — command-line tool over the public C API (include/iseam/iseam.h) and
 * libc only, so it doubles as an example of that API. One file per command
 * (examples/cli/), each with its option table (cli.h): the parsing and the
 * --help text come from it.
 *
 *   iseam build MESH -o DIR     atlas.obj + atlas.ism + report.json
 *   iseam stitch MAP IN -o OUT  apply a stitch map to a painted atlas image
 *   iseam check MESH IMAGE      measure the seam error of a textured mesh
 *   iseam bake ATLAS -o IMAGE   fill an atlas image (pattern, textured mesh, vertex colours)
 *   iseam render ATLAS IMAGE -o PNG   draw the textured mesh in software
 *   iseam export DIR IMAGE -o OUT.glb   the atlas and its texture as glTF
 *   iseam transfer OLD_DIR OLD_IMAGE NEW_DIR -o NEW_IMAGE   a painted atlas into another atlas
 *   iseam info --devices        list the OpenCL devices `stitch --device` can use
 *
 * Exit status: 0 success, 1 error (message "iseam: ..." on stderr, from
 * iseam_last_error()), 2 usage error. `iseam check --max-error` exits 1 when
 * the error is larger.
 */
#include "cli.h"

#include <stdlib.h>
#include <string.h>

/* `iseam --help` lists them in this order. */
static const cli_command* const kCommands[] = {&kBuild, &kStitch, &kBake, &kRender, &kCheck,
                                               &kExport, &kTransfer, &kInfo};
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
    for (i = 0; i < COMMAND_COUNT; ++i) fprintf(out, "  %-8s %s\n", kCommands[i]->name, kCommands[i]->summary);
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
                if (strcmp(argv[2], kCommands[i]->name) == 0) {
                    cli_print_help(kCommands[i], stdout);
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
        if (strcmp(argv[1], kCommands[i]->name) == 0) {
            g_command = kCommands[i]->name;
            if (cli_wants_help(argc - 1, argv + 1)) {
                cli_print_help(kCommands[i], stdout);
                return EXIT_SUCCESS;
            }
            return kCommands[i]->run(argc - 1, argv + 1);
        }
    fprintf(stderr, "iseam: unknown command '%s'\nTry 'iseam --help'.\n", argv[1]);
    return EXIT_USAGE;
}
