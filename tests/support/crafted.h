/* Crafted stitch maps and random images for the runtime tests
 * (test_opencl.c, test_region.c): maps no pipeline makes (several waves and
 * levels, weighted rows of up to 16 terms) and pixels of every format. Uses
 * cmocka's asserts; include after cmocka.h. */
#ifndef ISEAM_TESTS_CRAFTED_H
#define ISEAM_TESTS_CRAFTED_H

#include <stddef.h>
#include <stdint.h>

#include "iseam/iseam.h"

/* xorshift64; crafted_rng_state may be set for another sequence. */
extern uint64_t crafted_rng_state;
uint64_t crafted_rng(void);
uint32_t crafted_rng_below(uint32_t n);

/* A random valid map: `levels` levels of `waves` waves each. Per level,
 * destinations are distinct texels (a `fraction` of them); a row of wave k
 * reads only texels no wave >= k writes. kind: 0 copies only, 1 weighted rows
 * only, 2 both mixed in every wave (weighted waves then also hold some exact
 * copies). */
typedef struct crafted_map {
    iseam_stitch_map* map;
    uint32_t width, height, levels;
} crafted_map;
crafted_map craft_map(uint32_t width, uint32_t height, uint32_t levels, uint32_t waves, int kind, double fraction);

/* Random pixels: rows of `row_bytes` bytes, `pitch` apart (padding random
 * too). finite: no NaN / infinity in half and float, so weighted rows
 * exercise the arithmetic rather than NaN propagation. */
void fill_random(uint8_t* bytes, size_t size, iseam_format format, int finite, size_t pitch, size_t row_bytes);

/* An image of random pixels (fill_random) that owns its bytes (free them). */
typedef struct host_image {
    iseam_image image;
    uint8_t* bytes;
    size_t size;
} host_image;
host_image host_image_new(uint32_t w, uint32_t h, uint32_t channels, iseam_format format, size_t padding,
                          int finite);

#endif
