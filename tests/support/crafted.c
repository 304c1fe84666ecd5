/* Crafted stitch maps and random images (crafted.h). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "crafted.h"

uint64_t crafted_rng_state = 0x2545f4914f6cdd1dull;
uint64_t crafted_rng(void) {
    crafted_rng_state ^= crafted_rng_state << 13;
    crafted_rng_state ^= crafted_rng_state >> 7;
    crafted_rng_state ^= crafted_rng_state << 17;
    return crafted_rng_state;
}
uint32_t crafted_rng_below(uint32_t n) { return (uint32_t)(crafted_rng() % n); }

static void expect_ok(iseam_status s, const char* what) {
    if (s != ISEAM_STATUS_OK) print_error("%s: %s (%s)\n", what, iseam_status_name(s), iseam_last_error());
    assert_int_equal(s, ISEAM_STATUS_OK);
}

crafted_map craft_map(uint32_t width, uint32_t height, uint32_t levels, uint32_t waves, int kind,
                             double fraction) {
    uint32_t total_waves = levels * waves;
    iseam_wave_view* views = calloc(total_waves, sizeof *views);
    uint32_t* per_level = calloc(levels, sizeof *per_level);
    void** owned = calloc(4 * total_waves, sizeof(void*));
    for (uint32_t l = 0; l < levels; ++l) {
        per_level[l] = waves;
        const uint32_t w = width >> l ? width >> l : 1, h = height >> l ? height >> l : 1, n = w * h;
        /* writer[t]: the wave that writes texel t, or waves (= none) */
        uint32_t* writer = malloc(n * sizeof *writer);
        for (uint32_t t = 0; t < n; ++t) writer[t] = waves;
        uint32_t rows_total = (uint32_t)(fraction * n);
        if (rows_total < waves) rows_total = waves < n / 2 ? waves : n / 2;
        uint32_t* order = malloc(n * sizeof *order);
        for (uint32_t t = 0; t < n; ++t) order[t] = t;
        for (uint32_t t = n - 1; t > 0; --t) {
            const uint32_t j = crafted_rng_below(t + 1), x = order[t];
            order[t] = order[j];
            order[j] = x;
        }
        for (uint32_t r = 0; r < rows_total; ++r) writer[order[r]] = r % waves;
        for (uint32_t k = 0; k < waves; ++k) {
            iseam_wave_view* v = &views[l * waves + k];
            uint32_t rows = 0;
            for (uint32_t r = 0; r < rows_total; ++r)
                if (r % waves == k) ++rows;
            uint32_t* dst = malloc((rows + 1) * sizeof *dst);
            uint32_t* offsets = malloc((rows + 1) * sizeof *offsets);
            uint32_t* src = malloc((rows * 16 + 1) * sizeof *src);
            float* weights = malloc((rows * 16 + 1) * sizeof *weights);
            uint32_t row = 0, terms = 0;
            offsets[0] = 0;
            for (uint32_t r = 0; r < rows_total; ++r) {
                if (r % waves != k) continue;
                dst[row] = order[r];
                const int weighted = kind == 1 || (kind == 2 && crafted_rng_below(3) != 0);
                const uint32_t count = weighted ? 1 + crafted_rng_below(16) : 1;
                const int exact_copy = weighted && crafted_rng_below(8) == 0;
                for (uint32_t c = 0; c < count; ++c) {
                    uint32_t s;
                    do s = crafted_rng_below(n);
                    while (writer[s] != waves && writer[s] >= k); /* free or written earlier */
                    src[terms] = s;
                    if (!weighted || (exact_copy && count == 1)) weights[terms] = 1.0f;
                    else weights[terms] = (float)((double)crafted_rng_below(2000) / 1000.0 - 0.4) / (float)count;
                    ++terms;
                }
                offsets[++row] = terms;
            }
            v->rows = rows;
            v->terms = terms;
            v->dst = dst;
            v->offsets = offsets;
            v->src = src;
            v->weights = weights;
            owned[4 * (l * waves + k) + 0] = dst;
            owned[4 * (l * waves + k) + 1] = offsets;
            owned[4 * (l * waves + k) + 2] = src;
            owned[4 * (l * waves + k) + 3] = weights;
        }
        free(order);
        free(writer);
    }
    crafted_map out = {NULL, width, height, levels};
    expect_ok(iseam_stitch_map_create(ISEAM_FILTER_BICUBIC, width, height, levels, per_level, views, &out.map),
              "iseam_stitch_map_create");
    for (uint32_t i = 0; i < 4 * total_waves; ++i) free(owned[i]);
    free(owned);
    free(views);
    free(per_level);
    return out;
}

void fill_random(uint8_t* bytes, size_t size, iseam_format format, int finite, size_t pitch, size_t row_bytes) {
    for (size_t i = 0; i < size; ++i) bytes[i] = (uint8_t)crafted_rng();
    if (!finite) return;
    for (size_t row = 0; row * pitch + row_bytes <= size; ++row) {
        uint8_t* p = bytes + row * pitch;
        if (format == ISEAM_FORMAT_HALF) {
            for (size_t i = 0; i + 1 < row_bytes; i += 2)
                if ((p[i + 1] & 0x7c) == 0x7c) p[i + 1] &= 0xbf; /* clear an exponent bit */
        } else if (format == ISEAM_FORMAT_FLOAT32) {
            for (size_t i = 0; i + 3 < row_bytes; i += 4) {
                /* exponents spread over [-40, 40] plus some subnormals */
                const uint32_t r = (uint32_t)crafted_rng();
                uint32_t e = 127 - 40 + r % 81;
                if (r % 53 == 0) e = 0;
                const uint32_t bits = (r & 0x80000000u) | (e << 23) | ((uint32_t)crafted_rng() & 0x7fffffu);
                memcpy(p + i, &bits, 4);
            }
        }
    }
}


host_image host_image_new(uint32_t w, uint32_t h, uint32_t channels, iseam_format format, size_t padding,
                                 int finite) {
    host_image t;
    const size_t pixel = channels * iseam_format_size(format);
    t.image.width = w;
    t.image.height = h;
    t.image.channels = channels;
    t.image.format = format;
    t.image.row_pitch = w * pixel + padding;
    t.size = t.image.row_pitch * h;
    t.bytes = malloc(t.size);
    assert_non_null(t.bytes);
    fill_random(t.bytes, t.size, format, finite, t.image.row_pitch, w * pixel);
    t.image.data = t.bytes;
    return t;
}
