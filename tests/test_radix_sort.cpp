// lib/radix_sort.hpp against std::stable_sort: the adaptive stitch map sorts
// millions of rows with it, and their order is part of the map's bytes.
#include "radix_sort.hpp"
#include "stage_test.hpp"

#include <algorithm>
#include <cstdint>
#include <utility>

using namespace iseam;

namespace {

uint64_t splitmix64(uint64_t& s) {
    uint64_t z = (s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

// (key, position in the input): equal keys must keep their input order.
void check_against_stable_sort(size_t n, uint32_t max_key, uint64_t seed) {
    vector<std::pair<uint32_t, uint32_t>> v(n);
    for (size_t i = 0; i < n; ++i) {
        const uint64_t r = splitmix64(seed);
        v[i] = {max_key == UINT32_MAX ? uint32_t(r) : uint32_t(r % (uint64_t(max_key) + 1)), uint32_t(i)};
    }
    if (n > 2) v[n / 2].first = max_key, v[1].first = 0;  // both ends of the key range
    auto expected = v;
    std::stable_sort(expected.begin(), expected.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    radix_sort(v, [](const std::pair<uint32_t, uint32_t>& x) { return x.first; }, max_key);
    assert_true(v == expected);
}

}  // namespace

static void radix_sort_equals_stable_sort(void** state) {
    (void)state;
    const size_t sizes[] = {0, 1, 2, 255, 256, 257, 5000, 100000};
    const uint32_t keys[] = {0, 1, 7, 2047, 2048, 70000, 4194303, UINT32_MAX};
    uint64_t seed = 12;
    for (size_t n : sizes)
        for (uint32_t k : keys) check_against_stable_sort(n, k, seed++);
}

static void radix_sort_by_two_keys_in_turn(void** state) {
    (void)state;
    // Sorting by the minor key, then stably by the major one, sorts by both
    // (the stitch map's rows: by texel, then by wave).
    vector<std::pair<uint32_t, uint32_t>> v(20000);
    uint64_t seed = 7;
    for (auto& x : v) x = {uint32_t(splitmix64(seed) % 5), uint32_t(splitmix64(seed) % 3000000)};
    auto expected = v;
    std::sort(expected.begin(), expected.end());
    radix_sort(v, [](const std::pair<uint32_t, uint32_t>& x) { return x.second; }, 2999999);
    radix_sort(v, [](const std::pair<uint32_t, uint32_t>& x) { return x.first; }, 4);
    assert_true(v == expected);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(radix_sort_equals_stable_sort),
        cmocka_unit_test(radix_sort_by_two_keys_in_turn),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
