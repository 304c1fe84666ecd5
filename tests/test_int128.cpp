// lib/build/int128.hpp against the compiler's __int128 (GCC and Clang; skipped, exit
// 77, elsewhere): products of random and extreme 64-bit values, sums,
// negation, every comparison and the conversion to double, bit for bit.
#include "build/int128.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>

#if defined(__SIZEOF_INT128__)
using iseam::Int128;
__extension__ typedef __int128 Native;

static uint64_t g_state = 0x9e3779b97f4a7c15ull;
static uint64_t next() {
    uint64_t z = (g_state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}
// Random values of every magnitude, and the extremes.
static int64_t value() {
    static const int64_t extremes[] = {0, 1, -1, 2, -2, INT64_MAX, INT64_MIN, INT64_MAX - 1, INT64_MIN + 1,
                                       int64_t(1) << 32, -(int64_t(1) << 32), (int64_t(1) << 58) - 1};
    const uint64_t r = next();
    if (r % 8 == 0) return extremes[(r >> 8) % (sizeof extremes / sizeof extremes[0])];
    return int64_t(next()) >> ((r >> 16) % 64);
}
static bool same(Int128 a, Native b) {
    return a.low() == uint64_t(b) && a.high() == uint64_t((unsigned __int128)b >> 64);
}
static int g_failures = 0;
static void check(bool ok, const char* what, int64_t a, int64_t b) {
    if (!ok && g_failures++ < 10) std::fprintf(stderr, "FAIL: %s for %lld, %lld\n", what, (long long)a, (long long)b);
}

int main() {
    const int n = 2000000;
    for (int i = 0; i < n; ++i) {
        const int64_t a = value(), b = value(), c = value(), d = value();
        const Int128 p = Int128::mul(a, b), q = Int128::mul(c, d);
        const Native np = Native(a) * Native(b), nq = Native(c) * Native(d);
        check(same(p, np), "mul", a, b);
        check(same(p + q, np + nq), "add", a, c);
        check(same(p - q, np - nq), "sub", a, c);
        check(same(-p, -np), "neg", a, b);
        check((p < q) == (np < nq) && (p <= q) == (np <= nq) && (p > q) == (np > nq) && (p >= q) == (np >= nq) &&
                  (p == q) == (np == nq) && (p != q) == (np != nq),
              "compare", a, c);
        check((p < Int128(0)) == (np < 0), "sign", a, b);
        const double x = double(p + q), y = double(np + nq);
        check(std::memcmp(&x, &y, sizeof x) == 0, "to double", a, c);
        check(same(Int128(a), Native(a)), "from int64", a, 0);
    }
    // Ties and sticky bits of the conversion: 2^64 + 2^11 (a tie between
    // 2^64 and 2^64 + 2^12), 2^64 + 2^11 + 1 (above it), and near 2^127.
    const Int128 two64 = Int128::mul(int64_t(1) << 32, int64_t(1) << 32);
    const Native n64 = Native(1) << 64;
    const int64_t offsets[] = {2048, 2049, 2047, 4096 + 2048, 1};
    for (int64_t o : offsets) {
        const double x = double(two64 + Int128(o)), y = double(n64 + o);
        check(std::memcmp(&x, &y, sizeof x) == 0, "to double near 2^64", o, 0);
    }
    const Int128 big = Int128::mul(INT64_MIN, INT64_MIN) + Int128::mul(INT64_MIN, INT64_MIN) - Int128(1);
    const Native nbig = Native(((unsigned __int128)1 << 127) - 1);
    const double x = double(big), y = double(nbig), xn = double(-big - Int128(1)), yn = double(-nbig - 1);
    check(std::memcmp(&x, &y, 8) == 0 && std::memcmp(&xn, &yn, 8) == 0, "to double near 2^127", 0, 0);
    if (g_failures) {
        std::fprintf(stderr, "%d failures\n", g_failures);
        return 1;
    }
    std::printf("int128: %d random cases and the rounding edges equal __int128\n", n);
    return 0;
}
#else
int main() {
    std::puts("no __int128 in this compiler: nothing to compare with");
    return 77;
}
#endif
