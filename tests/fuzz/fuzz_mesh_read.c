/* The mesh readers of our own (OBJ, and PLY with per-face texcoord lists):
 * the input's first byte picks the format, the rest is the file. A file that
 * reads is then built at a small scale, so that whatever a reader lets
 * through also meets the build's own checks. */
#include "fuzz_common.h"

#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static char path[2][64];
    static int ready = 0;
    iseam_mesh* mesh = NULL;
    iseam_atlas* atlas = NULL;
    iseam_status s;
    FILE* f;
    int ply;
    if (!ready) {
        const char* dir = getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp";
        snprintf(path[0], sizeof path[0], "%.40s/iseam-fuzz-%d.obj", dir, (int)getpid());
        snprintf(path[1], sizeof path[1], "%.40s/iseam-fuzz-%d.ply", dir, (int)getpid());
        ready = 1;
    }
    if (size < 1) return 0;
    ply = data[0] & 1;
    f = fopen(path[ply], "wb");
    if (!f) abort();
    fwrite(data + 1, 1, size - 1, f);
    fclose(f);
    s = iseam_mesh_read(path[ply], &mesh);
    fuzz_check_status(s, "iseam_mesh_read");
    if (s == ISEAM_STATUS_OK) {
        iseam_mesh_desc d;
        iseam_build_options o;
        if (iseam_mesh_get_desc(mesh, &d) != ISEAM_STATUS_OK) abort();
        iseam_build_options_init(&o);
        o.scale = 2;
        o.max_size = 1024;
        o.max_memory = 64u << 20;
        o.threads = 1;
        s = iseam_atlas_build(&d, &o, &atlas);
        fuzz_check_status(s, "iseam_atlas_build");
        iseam_atlas_destroy(atlas);
    }
    iseam_mesh_destroy(mesh);
    unlink(path[ply]);
    return 0;
}
