/* Applying a stitch map to an image that may not match it: a valid map made
 * from the input (iseam_stitch_map_create: random destinations, sources and
 * weights; the validator refuses what is inconsistent) and an image whose
 * size, channel count, format, row pitch and level are drawn independently.
 * The call must answer OK, SIZE_MISMATCH or INVALID_ARGUMENT, never touch
 * memory outside the image (ASan), and leave the image untouched on failure.
 * Then, on a stitched image, a partial re-stitch of a rectangle drawn from
 * the input (in the image or not) after its texels changed must equal a full
 * stitch of the changed image, or fail with the image untouched. */
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    fuzz_bytes b = {data, size, 0};
    const uint32_t width = 1 + (uint32_t)(fuzz_take(&b, 1) % 48), height = 1 + (uint32_t)(fuzz_take(&b, 1) % 48);
    const uint32_t levels = 1 + (uint32_t)(fuzz_take(&b, 1) % 3);
    const iseam_filter filter = (iseam_filter)(fuzz_take(&b, 1) % 5);
    uint32_t waves_per_level[3], dst[3][3][16], offsets[3][3][17], src[3][3][64];
    float weights[3][3][64];
    iseam_wave_view waves[9];
    uint32_t l, k, r, t, nw = 0;
    iseam_stitch_map* map = NULL;
    iseam_status s;
    for (l = 0; l < levels; ++l) {
        const uint32_t lw = width >> l ? width >> l : 1, lh = height >> l ? height >> l : 1;
        const uint32_t n = lw * lh;
        waves_per_level[l] = 1 + (uint32_t)(fuzz_take(&b, 1) % 3);
        for (k = 0; k < waves_per_level[l]; ++k, ++nw) {
            const uint32_t rows = (uint32_t)(fuzz_take(&b, 1) % 17);
            uint32_t terms = 0;
            offsets[l][k][0] = 0;
            for (r = 0; r < rows; ++r) {
                const uint32_t m = 1 + (uint32_t)(fuzz_take(&b, 1) % 4);
                dst[l][k][r] = (uint32_t)(fuzz_take(&b, 2) % (n + 1));
                for (t = 0; t < m && terms < 64; ++t, ++terms) {
                    uint32_t bits = (uint32_t)fuzz_take(&b, 4);
                    src[l][k][terms] = (uint32_t)(fuzz_take(&b, 2) % (n + 1));
                    if (bits & 1) {
                        memcpy(&weights[l][k][terms], &bits, sizeof(float));
                    } else {
                        weights[l][k][terms] = (float)(bits % 9) / 8.0f;
                    }
                }
                offsets[l][k][r + 1] = terms;
            }
            waves[nw].rows = rows;
            waves[nw].terms = terms;
            waves[nw].dst = dst[l][k];
            waves[nw].offsets = offsets[l][k];
            waves[nw].src = src[l][k];
            waves[nw].weights = weights[l][k];
        }
    }
    s = iseam_stitch_map_create(filter, width, height, levels, waves_per_level, waves, &map);
    fuzz_check_status(s, "iseam_stitch_map_create");
    if (s == ISEAM_STATUS_OK) {
        iseam_image image;
        iseam_stitch_options so;
        const uint32_t level = (uint32_t)(fuzz_take(&b, 1) % 4);
        const unsigned shape = (unsigned)fuzz_take(&b, 1);
        size_t bytes, pixel;
        uint8_t *buffer, *before;
        image.width = (shape & 1) ? (uint32_t)(fuzz_take(&b, 1) % 50) : (width >> level ? width >> level : 1);
        image.height = (shape & 2) ? (uint32_t)(fuzz_take(&b, 1) % 50) : (height >> level ? height >> level : 1);
        image.channels = (shape & 4) ? (uint32_t)(fuzz_take(&b, 1) % 6) : 4;
        image.format = (iseam_format)((shape >> 3) % 5);
        pixel = (image.channels ? image.channels : 1) * (iseam_format_size(image.format) ? iseam_format_size(image.format) : 1);
        image.row_pitch = (shape & 64) ? (size_t)(fuzz_take(&b, 1) % 512) : 0;
        bytes = (size_t)(image.height ? image.height : 1) *
                (image.row_pitch > image.width * pixel ? image.row_pitch : image.width * pixel + 1);
        buffer = malloc(bytes);
        before = malloc(bytes);
        if (!buffer || !before) abort();
        memset(buffer, 0x5a, bytes);
        memcpy(before, buffer, bytes);
        image.data = (shape & 128) && size % 7 == 0 ? NULL : buffer;
        iseam_stitch_options_init(&so);
        so.srgb = (int)(size & 1);
        s = iseam_stitch_map_apply(map, level, &image, &so);
        fuzz_check_status(s, "iseam_stitch_map_apply");
        if (s != ISEAM_STATUS_OK && s != ISEAM_STATUS_SIZE_MISMATCH && s != ISEAM_STATUS_INVALID_ARGUMENT) abort();
        if (s != ISEAM_STATUS_OK && memcmp(buffer, before, bytes) != 0) {
            fprintf(stderr, "a failed apply changed the image\n");
            abort();
        }
        if (s == ISEAM_STATUS_OK) {
            uint8_t* full = malloc(bytes);
            iseam_rect rect;
            size_t y, x, pitch = image.row_pitch ? image.row_pitch : image.width * pixel;
            if (!full) abort();
            rect.x = (uint32_t)(fuzz_take(&b, 1) % 52);
            rect.y = (uint32_t)(fuzz_take(&b, 1) % 52);
            rect.width = (uint32_t)(fuzz_take(&b, 1) % 52);
            rect.height = (uint32_t)(fuzz_take(&b, 1) % 52);
            /* change the rectangle's texels (those inside the image) */
            for (y = rect.y; y < (size_t)rect.y + rect.height && y < image.height; ++y)
                for (x = rect.x; x < (size_t)rect.x + rect.width && x < image.width; ++x)
                    buffer[y * pitch + x * pixel] ^= (uint8_t)(fuzz_take(&b, 1) | 1);
            memcpy(before, buffer, bytes);
            memcpy(full, buffer, bytes);
            image.data = full;
            fuzz_check_status(iseam_stitch_map_apply(map, level, &image, &so), "full stitch");
            image.data = buffer;
            s = iseam_stitch_map_apply_region(map, level, &image, &rect, 1, &so);
            fuzz_check_status(s, "iseam_stitch_map_apply_region");
            if (s == ISEAM_STATUS_OK && memcmp(buffer, full, bytes) != 0) {
                fprintf(stderr, "a partial re-stitch differs from a full stitch\n");
                abort();
            }
            if (s != ISEAM_STATUS_OK && (s != ISEAM_STATUS_INVALID_ARGUMENT || memcmp(buffer, before, bytes) != 0)) {
                fprintf(stderr, "a failed partial re-stitch: %s, or it changed the image\n", iseam_status_name(s));
                abort();
            }
            free(full);
        }
        free(buffer);
        free(before);
    }
    iseam_stitch_map_destroy(map);
    return 0;
}
