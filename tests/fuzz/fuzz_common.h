/* Shared by the libFuzzer harnesses (tests/fuzz/README.md): a byte reader
 * over the fuzzer's input and the one way a harness reports a bug it found
 * (abort, which libFuzzer records as a crash with its input). */
#ifndef ISEAM_FUZZ_COMMON_H
#define ISEAM_FUZZ_COMMON_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "iseam/iseam.h"

typedef struct fuzz_bytes {
    const uint8_t* data;
    size_t size, pos;
} fuzz_bytes;

/* The next n bytes as a little-endian integer; zeros once the input is used up. */
static inline uint64_t fuzz_take(fuzz_bytes* b, int n) {
    uint64_t v = 0;
    int i;
    for (i = 0; i < n; ++i) v |= (uint64_t)(b->pos < b->size ? b->data[b->pos++] : 0) << (8 * i);
    return v;
}

/* A failed call must name what is wrong: an empty message is a bug, and so is
 * a status outside the enum. */
static inline void fuzz_check_status(iseam_status s, const char* call) {
    if (s == ISEAM_STATUS_OK) return;
    if ((int)s < 0 || s > ISEAM_STATUS_UNSUPPORTED || iseam_last_error()[0] == '\0' ||
        s == ISEAM_STATUS_INTERNAL_ERROR) {
        fprintf(stderr, "%s: status %s, message '%s'\n", call, iseam_status_name(s), iseam_last_error());
        abort();
    }
}

#endif
