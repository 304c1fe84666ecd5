/* What an engine does with an embedded iseam, in either build
 * (argv[1]: "io" or "core"): build an atlas from arrays, stitch random
 * texels, measure the seams (0), round-trip the stitch map through memory and
 * a file, and see the file formats answer as the build promises:
 * ISEAM_STATUS_UNSUPPORTED without them, an ordinary I/O error with them.
 * All of it through the engine's own allocator (iseam_set_allocator), which
 * must get every block back. */
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "iseam/iseam.h"
#include "models.h"

#define CHECK(cond, ...)                                                                     \
    do {                                                                                     \
        if (!(cond)) {                                                                       \
            fprintf(stderr, "FAIL: " __VA_ARGS__);                                           \
            fprintf(stderr, " (%s)\n", iseam_last_error());                                  \
            return 1;                                                                        \
        }                                                                                    \
    } while (0)

/* The engine's allocator: malloc with a count of live blocks. The build's
 * worker threads call it at once, so the count is atomic. */
static atomic_long g_live;
static void* engine_alloc(size_t size) {
    void* p = malloc(size);
    if (p) atomic_fetch_add(&g_live, 1);
    return p;
}
static void engine_free(void* p) {
    if (p) atomic_fetch_sub(&g_live, 1);
    free(p);
}

int main(int argc, char** argv) {
    const int core = argc > 1 && strcmp(argv[1], "core") == 0;
    model_mesh m;
    iseam_mesh_desc d, am;
    iseam_atlas* atlas = NULL;
    iseam_stitch_map *loaded = NULL, *from_file = NULL;
    iseam_mesh* mesh = NULL;
    iseam_seam_error_result err;
    iseam_image image;
    void *bytes = NULL, *again = NULL;
    size_t n = 0, n2 = 0, i;
    uint64_t seed = 1;
    float* px;
    iseam_status s;

    CHECK(iseam_set_allocator(engine_alloc, engine_free) == ISEAM_STATUS_OK, "set_allocator");
    CHECK(model_cube_sphere(4, &m) == 0, "model");
    d = model_desc(&m);
    CHECK(iseam_atlas_build(&d, NULL, &atlas) == ISEAM_STATUS_OK, "build");
    px = malloc(sizeof(float) * iseam_atlas_width(atlas) * iseam_atlas_height(atlas));
    CHECK(px != NULL, "malloc");
    for (i = 0; i < (size_t)iseam_atlas_width(atlas) * iseam_atlas_height(atlas); ++i) {
        seed = seed * 6364136223846793005ull + 1442695040888963407ull;
        px[i] = (float)(seed >> 40) / 16777216.0f;
    }
    image.data = px, image.width = iseam_atlas_width(atlas), image.height = iseam_atlas_height(atlas);
    image.channels = 1, image.format = ISEAM_FORMAT_FLOAT32, image.row_pitch = 0;
    CHECK(iseam_stitch_map_apply(iseam_atlas_stitch_map(atlas), 0, &image, NULL) == ISEAM_STATUS_OK, "stitch");
    CHECK(iseam_atlas_get_mesh(atlas, &am) == ISEAM_STATUS_OK, "mesh");
    CHECK(iseam_seam_error(&am, &image, iseam_atlas_filter(atlas), NULL, &err) == ISEAM_STATUS_OK, "seam error");
    CHECK(err.max_error < 1e-6 && err.seam_edges > 0, "seam error %g after stitching", err.max_error);

    CHECK(iseam_stitch_map_save_memory(iseam_atlas_stitch_map(atlas), &bytes, &n) == ISEAM_STATUS_OK, "save");
    CHECK(iseam_stitch_map_load_memory(bytes, n, &loaded) == ISEAM_STATUS_OK, "load");
    CHECK(iseam_stitch_map_save(loaded, "embedder.ism") == ISEAM_STATUS_OK, "save file");
    CHECK(iseam_stitch_map_save(loaded, "embedder.ism") == ISEAM_STATUS_OK, "save over an existing file");
    CHECK(iseam_stitch_map_load("embedder.ism", &from_file) == ISEAM_STATUS_OK, "load file");
    CHECK(iseam_stitch_map_save_memory(from_file, &again, &n2) == ISEAM_STATUS_OK && n2 == n &&
              memcmp(bytes, again, n) == 0,
          "the .ism round trip changed bytes");
    remove("embedder.ism");

    s = iseam_mesh_read("no-such-mesh.obj", &mesh);
    if (core) {
        CHECK(s == ISEAM_STATUS_UNSUPPORTED && strstr(iseam_last_error(), "ISEAM_WITH_IO=OFF"),
              "iseam_mesh_read in a core build: %s", iseam_status_name(s));
        CHECK(iseam_atlas_write_obj(atlas, "x.obj") == ISEAM_STATUS_UNSUPPORTED, "write_obj in a core build");
        CHECK(iseam_image_write("x.png", &image) == ISEAM_STATUS_UNSUPPORTED, "image_write in a core build");
    } else {
        CHECK(s == ISEAM_STATUS_IO_ERROR, "iseam_mesh_read of a missing file: %s", iseam_status_name(s));
    }
    {   /* FNV-1a of the map's bytes: the same on every platform (scripts/test-windows compares) */
        uint64_t h = 1469598103934665603ull;
        for (i = 0; i < n; ++i) h = (h ^ ((const unsigned char*)bytes)[i]) * 1099511628211ull;
        printf("embedder (%s): %ux%u atlas, %zu seam edges exact, %zu-byte stitch map %016llx round-trips, files %s\n",
               core ? "core" : "io", iseam_atlas_width(atlas), iseam_atlas_height(atlas), err.seam_edges, n,
               (unsigned long long)h, core ? "unsupported as documented" : "supported");
    }
    iseam_free(bytes);
    iseam_free(again);
    iseam_stitch_map_destroy(loaded);
    iseam_stitch_map_destroy(from_file);
    iseam_atlas_destroy(atlas);
    model_free(&m);
    free(px);
    CHECK(atomic_load(&g_live) == 0, "%ld blocks of the engine's allocator not freed", (long)atomic_load(&g_live));
    printf("embedder (%s): every block of the engine's allocator came back\n", core ? "core" : "io");
    return 0;
}
