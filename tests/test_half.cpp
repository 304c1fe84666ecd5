// lib/half.hpp against the compiler's own binary16 (_Float16, round to nearest
// even): the sampler reads half texels and the stitcher writes them with it.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "half.hpp"

static int failures = 0;
#define EXPECT(cond, ...)                      \
    do {                                       \
        if (!(cond)) {                         \
            if (++failures <= 10) {            \
                std::printf("FAIL %s: ", #cond); \
                std::printf(__VA_ARGS__);      \
                std::printf("\n");             \
            }                                  \
        }                                      \
    } while (0)

#if !defined(__FLT16_MAX__)
int main() {
    std::printf("skipped: this compiler has no _Float16 to compare with\n");
    return 77;
}
#else
static uint16_t reference_to_half(float f) {
    _Float16 h = (_Float16)f;
    uint16_t bits;
    std::memcpy(&bits, &h, sizeof bits);
    return bits;
}

int main() {
    // Every half converts exactly to float and back.
    for (uint32_t h = 0; h < 65536; ++h) {
        _Float16 ref;
        const uint16_t bits = uint16_t(h);
        std::memcpy(&ref, &bits, sizeof ref);
        const float f = iseam::half_to_float(bits);
        const bool nan = ((h >> 10) & 0x1f) == 0x1f && (h & 0x3ff) != 0;
        if (nan) {
            EXPECT(std::isnan(f), "half %04x", h);
            EXPECT((iseam::float_to_half(f) & 0x7e00) == 0x7e00, "half NaN %04x", h);
        } else {
            EXPECT(f == float(ref) && std::signbit(f) == std::signbit(float(ref)),
                   "half %04x -> %.9g, expected %.9g", h, f, double(float(ref)));
            EXPECT(iseam::float_to_half(f) == bits, "half %04x round trip gives %04x", h, iseam::float_to_half(f));
        }
    }
    // Floats across the whole range (every 997th bit pattern: all exponents, many ties).
    for (uint64_t x = 0; x < (uint64_t(1) << 32); x += 997) {
        float f;
        const uint32_t bits = uint32_t(x);
        std::memcpy(&f, &bits, sizeof f);
        if (std::isnan(f)) continue;
        EXPECT(iseam::float_to_half(f) == reference_to_half(f), "float %08x (%.9g) -> %04x, expected %04x", bits,
               double(f), iseam::float_to_half(f), reference_to_half(f));
    }
    // Exact ties around the normal / subnormal boundary and overflow.
    const float ties[] = {65504.0f, 65519.99f, 65520.0f, 0x1p-25f, 0x1.8p-24f, 0x1.8p-25f, 0x1p-14f, 0x1.ffcp-15f,
                          0x1.002p0f, 0x1.006p0f, -0x1.002p0f, 1e-10f, -0.0f};
    for (float f : ties)
        EXPECT(iseam::float_to_half(f) == reference_to_half(f), "tie %a -> %04x, expected %04x", double(f),
               iseam::float_to_half(f), reference_to_half(f));
    std::printf("%s (%d failures)\n", failures ? "FAILED" : "OK", failures);
    return failures ? 1 : 0;
}
#endif
