/* iseam info [--devices]: the version and the OpenCL devices. */
#include "cli.h"

static int g_devices;

static const cli_option kOptions[] = {
    {"--devices", NULL, NULL, CLI_FLAG, &g_devices, 0, 0, 1, NULL, NULL, NULL, "list the OpenCL devices", NULL, NULL},
};

static int run(int argc, char** argv) {
    size_t count = 0, d, positionals = 0;
    static const char* const types[] = {"default", "gpu", "cpu", "accelerator", "other"};
    if (!cli_parse(&kInfo, argc, argv, NULL, 0, &positionals, NULL)) return EXIT_USAGE;
    printf("iseam %s\n", iseam_version_string());
    if (!g_devices) return EXIT_SUCCESS;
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

const cli_command kInfo = {
    "info", run, "print the version and, with --devices, the OpenCL devices",
    "usage: iseam info [--devices]",
    "Prints the library version and, with --devices, the OpenCL devices 'iseam stitch\n"
    "--device opencl:INDEX' can use (index, type, name, platform, version, compute units,\n"
    "memory). No OpenCL platform is not an error: the list is then empty.\n",
    kOptions, sizeof kOptions / sizeof kOptions[0]};
