// lib/run/tables.hpp: srgb_encode finds the code from the float's bucket and
// one comparison instead of a search. Against its definition (the number of
// thresholds at or below x, counted one by one) on every float where the
// answer changes and around it, on special values and on random floats; and
// the property the shortcut rests on: thresholds ascend, lie in the buckets'
// range, and no bucket holds two.
#include "run/tables.hpp"
#include "stage_test.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

using namespace iseam;

namespace {

float from_bits(uint32_t b) {
    float f;
    std::memcpy(&f, &b, sizeof f);
    return f;
}
uint32_t bits_of(float f) {
    uint32_t b;
    std::memcpy(&b, &f, sizeof b);
    return b;
}

// The definition: thresholds n in 1..255 with x >= threshold n.
uint8_t counted(const float* lut, float x) {
    uint32_t n = 0;
    for (uint32_t k = 1; k < 256; ++k) n += x >= lut[kLutSrgbEncode + k];
    return uint8_t(n);
}

int mismatches = 0;
void check(const float* lut, float x) {
    const uint8_t want = counted(lut, x), got = srgb_encode(lut, x);
    if (want != got && ++mismatches <= 10)
        print_message("srgb_encode(%a = bits %08x): %u, the thresholds count %u\n", double(x), bits_of(x), got, want);
}

void thresholds_fit_the_buckets(void**) {
    const float* t = conversion_table() + kLutSrgbEncode;
    for (uint32_t n = 1; n < 256; ++n) {
        const uint32_t bucket = bits_of(t[n]) >> kSrgbBucketShift;
        assert_true(bucket >= kSrgbBucketFirst && bucket < kSrgbBucketFirst + kSrgbBucketCount);
        if (n > 1) {
            assert_true(t[n] > t[n - 1]);
            assert_true(bucket != bits_of(t[n - 1]) >> kSrgbBucketShift);  // one threshold per bucket at most
        }
    }
}

void srgb_encode_equals_the_count(void**) {
    const float* lut = conversion_table();
    const float* t = lut + kLutSrgbEncode;
    mismatches = 0;
    for (uint32_t n = 1; n < 256; ++n)
        for (int d = -3; d <= 3; ++d) check(lut, from_bits(bits_of(t[n]) + uint32_t(d)));
    for (uint32_t b = 0; b <= kSrgbBucketCount; ++b) {
        const uint32_t start = (kSrgbBucketFirst + b) << kSrgbBucketShift;
        for (int d = -1; d <= 1; ++d) check(lut, from_bits(start + uint32_t(d)));
    }
    const float inf = std::numeric_limits<float>::infinity();
    const float special[] = {0.0f, -0.0f, 1.0f, -1.0f, 2.0f, inf, -inf, std::nanf(""), -std::nanf(""),
                             std::numeric_limits<float>::denorm_min(), std::numeric_limits<float>::min(),
                             std::numeric_limits<float>::max(), 0.5f, 1e-30f, 0.99999994f};
    for (float x : special) check(lut, x);
    uint64_t s = 0x2545f4914f6cdd1dull;
    for (int i = 0; i < 1 << 20; ++i) {
        s ^= s << 13, s ^= s >> 7, s ^= s << 17;
        check(lut, float(double(s >> 11) / double(uint64_t(1) << 53) * 1.1));  // [0, 1.1)
        check(lut, from_bits(uint32_t(s >> 32)));                               // any bits
    }
    assert_int_equal(mismatches, 0);
}

}  // namespace

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(thresholds_fit_the_buckets),
        cmocka_unit_test(srgb_encode_equals_the_count),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
