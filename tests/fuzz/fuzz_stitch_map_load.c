/* The .ism loader and validator (iseam_stitch_map_load_memory). The input's
 * first byte: bit 0 set = rewrite the trailing FNV-1a checksum to match, so
 * that mutations reach the validator behind it instead of all failing the
 * checksum. A map that loads is applied to an image of its size, level by
 * level, and saved again: the bytes must round-trip. */
#include "fuzz_common.h"

static uint64_t fnv1a64(const uint8_t* p, size_t n) {
    uint64_t h = 1469598103934665603ull;
    size_t i;
    for (i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
    return h;
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    iseam_stitch_map* map = NULL;
    iseam_stitch_map_info info;
    uint8_t* bytes;
    size_t n;
    iseam_status s;
    if (size < 1) return 0;
    n = size - 1;
    bytes = malloc(n ? n : 1);
    if (!bytes) abort();
    memcpy(bytes, data + 1, n);
    if ((data[0] & 1) && n >= 8) {
        uint64_t h = fnv1a64(bytes, n - 8);
        int i;
        for (i = 0; i < 8; ++i) bytes[n - 8 + i] = (uint8_t)(h >> (8 * i));
    }
    s = iseam_stitch_map_load_memory(bytes, n, &map);
    fuzz_check_status(s, "iseam_stitch_map_load_memory");
    if (s == ISEAM_STATUS_OK) {
        void* saved = NULL;
        size_t saved_size = 0;
        uint32_t level;
        info.struct_size = sizeof info;
        if (iseam_stitch_map_get_info(map, &info) != ISEAM_STATUS_OK) abort();
        if (iseam_stitch_map_save_memory(map, &saved, &saved_size) != ISEAM_STATUS_OK) abort();
        if (saved_size != n || memcmp(saved, bytes, n) != 0) {
            fprintf(stderr, "a loaded map does not save to the same bytes\n");
            abort();
        }
        iseam_free(saved);
        /* Apply each level to a small image (large ones would only be slow). */
        for (level = 0; level < info.levels; ++level) {
            uint32_t w = info.width >> level, h = info.height >> level;
            iseam_image image;
            w = w ? w : 1, h = h ? h : 1;
            if ((uint64_t)w * h > (1u << 20)) continue;
            image.data = calloc((size_t)w * h, 4);
            if (!image.data) abort();
            image.width = w, image.height = h, image.channels = 1, image.format = ISEAM_FORMAT_FLOAT32;
            image.row_pitch = 0;
            if (iseam_stitch_map_apply(map, level, &image, NULL) != ISEAM_STATUS_OK) abort();
            free(image.data);
        }
    }
    iseam_stitch_map_destroy(map);
    free(bytes);
    return 0;
}
