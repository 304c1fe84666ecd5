// Stage 7 (lib/build/pack.*, DESIGN §4.7): the raster packer of chart footprints.
#include "build/pack.hpp"
#include "stage_test.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>
#include <vector>

using namespace iseam;

namespace {

const Progress quiet(nullptr, nullptr);

struct Lcg {
    uint64_t s;
    uint32_t next() {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        return uint32_t(s >> 33);
    }
};

// Blob: a union of a few discs, minus a small one (a hole or a bite), at an
// arbitrary (possibly negative) origin.
Footprint blob(Lcg& g, int radius) {
    struct Disc {
        int x, y, r;
    };
    iseam::vector<Disc> add;
    int x = 0, y = 0;
    for (int k = 0, n = 1 + int(g.next() % 4); k < n; ++k) {
        const int r = std::max(1, radius / 2 + int(g.next() % uint32_t(radius / 2 + 1)));
        add.push_back({x, y, r});
        x += int(g.next() % uint32_t(2 * r + 1)) - r, y += int(g.next() % uint32_t(2 * r + 1)) - r;
    }
    const Disc cut{add[0].x + 1, add[0].y, add[0].r / 2};
    const int ox = int(g.next() % 200) - 100, oy = int(g.next() % 200) - 100;
    Footprint fp;
    for (int j = -3 * radius; j <= 3 * radius; ++j)
        for (int i = -3 * radius; i <= 3 * radius; ++i) {
            bool in = false;
            for (const Disc& d : add) in = in || (i - d.x) * (i - d.x) + (j - d.y) * (j - d.y) <= d.r * d.r;
            if (in && (i - cut.x) * (i - cut.x) + (j - cut.y) * (j - cut.y) < cut.r * cut.r) in = false;
            if (in) fp.push_back({i + ox, j + oy});
        }
    if (fp.empty()) fp.push_back({ox, oy});
    return fp;
}

iseam::vector<Footprint> blobs(uint64_t seed, int count, int max_radius) {
    Lcg g{seed};
    iseam::vector<Footprint> out;
    for (int c = 0; c < count; ++c) out.push_back(blob(g, 1 + int(g.next() % uint32_t(max_radius))));
    return out;
}

// R^r (i, j) with R (i, j) = (-j, i), by turning r times: independent of place_texel.
std::pair<int64_t, int64_t> turned(int r, int64_t i, int64_t j) {
    for (int k = 0; k < r; ++k) {
        const int64_t t = i;
        i = -j, j = t;
    }
    return {i, j};
}

// Every texel inside the atlas, no texel shared, and place_texel agrees with
// R^r + (dx, dy); returns the owner of each atlas texel (-1: free).
iseam::vector<int> check_packing(const iseam::vector<Footprint>& fps, const FootprintPacking& p) {
    assert_int_equal(p.placed.size(), fps.size());
    iseam::vector<int> owner(size_t(p.width) * p.height, -1);
    for (size_t c = 0; c < fps.size(); ++c) {
        const ChartPlacement& pl = p.placed[c];
        assert_true(pl.r >= 0 && pl.r < 4);
        for (const auto& t : fps[c]) {
            const auto q = turned(pl.r, t.first, t.second);
            const auto a = place_texel(pl, t.first, t.second);
            assert_true(a.first == q.first + pl.dx && a.second == q.second + pl.dy);
            assert_true(a.first >= 0 && a.second >= 0 && a.first < int64_t(p.width) && a.second < int64_t(p.height));
            int& o = owner[size_t(a.second) * p.width + size_t(a.first)];
            assert_int_equal(o, -1);
            o = int(c);
        }
    }
    return owner;
}

uint64_t texel_count(const iseam::vector<Footprint>& fps) {
    uint64_t n = 0;
    for (const Footprint& f : fps) n += f.size();
    return n;
}

bool is_pow2(uint32_t v) { return v && !(v & (v - 1)); }

// An L: a w x 1 bar and a 1 x h leg at its left end; no turn maps it onto itself.
Footprint ell(int w, int h, int ox, int oy) {
    Footprint fp;
    for (int i = 0; i < w; ++i) fp.push_back({ox + i, oy});
    for (int j = 1; j < h; ++j) fp.push_back({ox, oy + j});
    return fp;
}

// No two texels of different charts closer than padding + 1 (Chebyshev);
// reports the first pair that is.
bool charts_keep_padding(const iseam::vector<int>& owner, const FootprintPacking& p, int d) {
    for (int64_t y = 0; y < int64_t(p.height); ++y)
        for (int64_t x = 0; x < int64_t(p.width); ++x) {
            const int c = owner[size_t(y) * p.width + size_t(x)];
            if (c < 0) continue;
            for (int64_t v = std::max<int64_t>(0, y - d); v <= std::min<int64_t>(p.height - 1, y + d); ++v)
                for (int64_t u = std::max<int64_t>(0, x - d); u <= std::min<int64_t>(p.width - 1, x + d); ++u) {
                    const int o2 = owner[size_t(v) * p.width + size_t(u)];
                    if (o2 >= 0 && o2 != c) {
                        print_message("charts %d and %d closer than the padding at (%lld, %lld)\n", c, o2,
                                      (long long)x, (long long)y);
                        return false;
                    }
                }
        }
    return true;
}

// The same size and every chart placed the same.
bool same_packing(const FootprintPacking& a, const FootprintPacking& b) {
    if (a.width != b.width || a.height != b.height || a.placed.size() != b.placed.size()) return false;
    for (size_t c = 0; c < a.placed.size(); ++c)
        if (a.placed[c].r != b.placed[c].r || a.placed[c].dx != b.placed[c].dx || a.placed[c].dy != b.placed[c].dy)
            return false;
    return true;
}

}  // namespace

static void footprints_never_overlap_and_stay_inside(void** state) {
    (void)state;
    const iseam::vector<Footprint> fps = blobs(11, 300, 14);
    const FootprintPacking p = pack_footprints(fps, PackOptions(), quiet);
    check_packing(fps, p);
    // The exact texel sets interlock: far better than their bounding boxes would.
    const double utilisation = double(texel_count(fps)) / (double(p.width) * p.height);
    assert_true(utilisation > 0.7);
}

static void every_quarter_turn_is_used_and_maps_by_r(void** state) {
    (void)state;
    // Many asymmetric shapes: all four turns show up, each checked texel by texel.
    iseam::vector<Footprint> fps = blobs(5, 400, 9);
    Lcg g{99};
    for (int c = 0; c < 100; ++c) fps.push_back(ell(2 + int(g.next() % 12), 2 + int(g.next() % 12), -50, 7));
    const FootprintPacking p = pack_footprints(fps, PackOptions(), quiet);
    check_packing(fps, p);
    std::set<int> used;
    for (const ChartPlacement& pl : p.placed) used.insert(pl.r);
    assert_int_equal(used.size(), 4);
}

static void a_chart_too_long_for_the_width_is_turned(void** state) {
    (void)state;
    // 10 x 3 L in a fixed 3 x 10 atlas: only a quarter turn (r = 1 or 3) fits.
    const iseam::vector<Footprint> fps{ell(10, 3, -4, 20)};
    PackOptions o;
    o.fixed_width = 3, o.fixed_height = 10;
    const FootprintPacking p = pack_footprints(fps, o, quiet);
    assert_int_equal(p.width, 3);
    assert_int_equal(p.height, 10);
    assert_true(p.placed[0].r == 1 || p.placed[0].r == 3);
    check_packing(fps, p);
    // Without turns it cannot fit.
    o.rotate = false;
    const Error e = expect_error([&] { pack_footprints(fps, o, quiet); });
    assert_int_equal(e.status(), ISEAM_STATUS_LIMIT_EXCEEDED);
}

static void small_charts_go_into_holes(void** state) {
    (void)state;
    // A 9 x 9 ring with a 5 x 5 hole and a 5 x 5 square, in a fixed 9 x 9 atlas:
    // only the exact texel sets (not boxes) fit.
    Footprint ring, square;
    for (int j = 0; j < 9; ++j)
        for (int i = 0; i < 9; ++i)
            if (i < 2 || i > 6 || j < 2 || j > 6) ring.push_back({i, j});
    for (int j = 0; j < 5; ++j)
        for (int i = 0; i < 5; ++i) square.push_back({i - 3, j + 100});
    const iseam::vector<Footprint> fps{square, ring};
    PackOptions o;
    o.fixed_width = o.fixed_height = 9;
    const FootprintPacking p = pack_footprints(fps, o, quiet);
    const iseam::vector<int> owner = check_packing(fps, p);
    assert_true(std::count(owner.begin(), owner.end(), -1) == 0);
}

static void fixed_size_overflow_is_an_error(void** state) {
    (void)state;
    const iseam::vector<Footprint> fps = blobs(3, 60, 10);
    const uint64_t n = texel_count(fps);
    PackOptions o;
    // Less area than the footprints cover.
    const uint32_t side = uint32_t(std::sqrt(double(n))) - 2;
    o.fixed_width = o.fixed_height = side;
    Error e = expect_error([&] { pack_footprints(fps, o, quiet); });
    assert_int_equal(e.status(), ISEAM_STATUS_LIMIT_EXCEEDED);
    assert_true(contains(e.what(), "fixed atlas size"));
    assert_true(contains(e.what(), format("%llu texels", (unsigned long long)n).c_str()));
    // Enough area in total, but no packing reaches 100 %.
    o.fixed_width = o.fixed_height = uint32_t(std::ceil(std::sqrt(double(n)))) + 1;
    e = expect_error([&] { pack_footprints(fps, o, quiet); });
    assert_int_equal(e.status(), ISEAM_STATUS_LIMIT_EXCEEDED);
    assert_true(contains(e.what(), "ran out of rows"));
    // Roomy: exactly the fixed size.
    o.fixed_width = 2 * side, o.fixed_height = 3 * side;
    const FootprintPacking p = pack_footprints(fps, o, quiet);
    assert_int_equal(p.width, 2 * side);
    assert_int_equal(p.height, 3 * side);
    check_packing(fps, p);
}

static void exceeding_the_maximum_size_is_an_error(void** state) {
    (void)state;
    const iseam::vector<Footprint> fps = blobs(4, 200, 12);
    PackOptions o;
    o.max_size = 64;
    Error e = expect_error([&] { pack_footprints(fps, o, quiet); });
    assert_int_equal(e.status(), ISEAM_STATUS_LIMIT_EXCEEDED);
    assert_true(contains(e.what(), "maximum size 64"));
    // One chart longer than the maximum in every turn, naming the chart.
    iseam::vector<Footprint> one{ell(3, 3, 0, 0), ell(100, 2, 0, 0)};
    e = expect_error([&] { pack_footprints(one, o, quiet); });
    assert_int_equal(e.status(), ISEAM_STATUS_LIMIT_EXCEEDED);
    assert_true(contains(e.what(), "chart 1"));
    // Within the limit every side stays within it.
    o.max_size = 1024;
    const FootprintPacking p = pack_footprints(fps, o, quiet);
    assert_true(p.width <= 1024 && p.height <= 1024);
    check_packing(fps, p);
}

static void power_of_two_and_square_are_honoured(void** state) {
    (void)state;
    const iseam::vector<Footprint> fps = blobs(8, 150, 12);
    PackOptions o;
    o.power_of_two = true;
    FootprintPacking p = pack_footprints(fps, o, quiet);
    assert_true(is_pow2(p.width) && is_pow2(p.height));
    check_packing(fps, p);
    o.power_of_two = false, o.square = true;
    p = pack_footprints(fps, o, quiet);
    assert_int_equal(p.width, p.height);
    check_packing(fps, p);
    o.power_of_two = true;
    p = pack_footprints(fps, o, quiet);
    assert_int_equal(p.width, p.height);
    assert_true(is_pow2(p.width));
    check_packing(fps, p);
}

static void padding_keeps_free_texels_between_charts(void** state) {
    (void)state;
    const iseam::vector<Footprint> fps = blobs(21, 120, 8);
    PackOptions o;
    o.padding = 2;
    const FootprintPacking p = pack_footprints(fps, o, quiet);
    const iseam::vector<int> owner = check_packing(fps, p);
    // Any two texels of different charts are at least padding + 1 apart (Chebyshev).
    assert_true(charts_keep_padding(owner, p, int(o.padding)));
    // Without padding the same charts do touch somewhere (the test above could fail).
    const FootprintPacking q = pack_footprints(fps, PackOptions(), quiet);
    const iseam::vector<int> tight = check_packing(fps, q);
    bool neighbours = false;
    for (uint32_t y = 0; y < q.height && !neighbours; ++y)
        for (uint32_t x = 0; x + 1 < q.width; ++x) {
            const int a = tight[size_t(y) * q.width + x], b = tight[size_t(y) * q.width + x + 1];
            if (a >= 0 && b >= 0 && a != b) neighbours = true;
        }
    assert_true(neighbours);
}

static void packing_is_deterministic(void** state) {
    (void)state;
    const iseam::vector<Footprint> fps = blobs(17, 250, 12);
    const FootprintPacking a = pack_footprints(fps, PackOptions(), quiet);
    const FootprintPacking b = pack_footprints(fps, PackOptions(), quiet);
    assert_true(same_packing(a, b));
}

static void empty_footprints_and_no_charts(void** state) {
    (void)state;
    FootprintPacking p = pack_footprints(iseam::vector<Footprint>{}, PackOptions(), quiet);
    assert_true(p.width >= 1 && p.height >= 1);
    assert_int_equal(p.placed.size(), 0);
    const iseam::vector<Footprint> fps{Footprint{}, ell(4, 2, 5, 5), Footprint{}};
    p = pack_footprints(fps, PackOptions(), quiet);
    check_packing(fps, p);
    assert_int_equal(p.placed[0].r, 0);
    assert_int_equal(p.placed[0].dx, 0);
    assert_int_equal(p.placed[2].dy, 0);
}

static void duplicate_texels_are_merged(void** state) {
    (void)state;
    Footprint twice = ell(6, 4, -9, -9);
    twice.push_back(twice[2]);
    twice.push_back(twice[0]);
    const iseam::vector<Footprint> fps{twice, ell(5, 5, 3, 3)};
    const FootprintPacking p = pack_footprints(fps, PackOptions(), quiet);
    // The distinct texels of both charts: inside and disjoint.
    iseam::vector<Footprint> distinct = fps;
    distinct[0].resize(distinct[0].size() - 2);
    check_packing(distinct, p);
    // The merged chart is no larger: a 6 x 5 and a 5 x 5 L fit 11 x 5 or better.
    assert_true(uint64_t(p.width) * p.height <= 11 * 6);
}

static int cancel_packing(void* user, const char* stage, double fraction) {
    (void)fraction;
    ++*static_cast<int*>(user);
    return iseam::string(stage) == "pack";
}

static void progress_can_cancel_packing(void** state) {
    (void)state;
    int calls = 0;
    const Progress cancel(cancel_packing, &calls);
    const Error e = expect_error([&] { pack_footprints(blobs(2, 40, 6), PackOptions(), cancel); });
    assert_int_equal(e.status(), ISEAM_STATUS_CANCELLED);
    assert_true(calls >= 1);
}

// Enough small charts for the split packing (kPackSplitCharts): the halves
// side by side still keep the padding between any two charts and take little
// more area than one piece, the result is the same on one thread and on
// three, and it can be cancelled.
static void many_charts_pack_in_parts(void** state) {
    (void)state;
    const iseam::vector<Footprint> fps = blobs(5, int(kPackSplitCharts) + 500, 3);
    PackOptions o;
    o.padding = 1;
    const FootprintPacking p = pack_footprints(fps, o, quiet);
    assert_true(charts_keep_padding(check_packing(fps, p), p, int(o.padding)));
    // padded area over the atlas: the two halves waste little
    uint64_t padded = 0;
    for (const Footprint& f : fps) {
        std::set<std::pair<int32_t, int32_t>> grown;
        for (const auto& t : f)
            for (int dj = 0; dj <= 1; ++dj)
                for (int di = 0; di <= 1; ++di) grown.insert({t.first + di, t.second + dj});
        padded += grown.size();
    }
    const double fill = double(padded) / (double(p.width) * p.height);
    print_message("many charts: %zu in %ux%u, padded fill %.3f\n", fps.size(), p.width, p.height, fill);
    assert_true(fill > 0.6);
    // and cost little area against one piece
    PackOptions whole = o;
    whole.split_from = 0;
    const FootprintPacking w = pack_footprints(fps, whole, quiet);
    check_packing(fps, w);
    const double ratio = double(p.width) * p.height / (double(w.width) * w.height);
    print_message("many charts: split %ux%u, one piece %ux%u (area x %.4f)\n", p.width, p.height, w.width, w.height,
                  ratio);
    assert_true(ratio < 1.02);
    assert_false(same_packing(p, w));  // the split did happen
    o.threads = 3;
    assert_true(same_packing(pack_footprints(fps, o, quiet), p));
    o.threads = 2;
    int calls = 0;
    const Progress cancel(cancel_packing, &calls);
    const Error e = expect_error([&] { pack_footprints(fps, o, cancel); });
    assert_int_equal(e.status(), ISEAM_STATUS_CANCELLED);
}

// Near the maximum size a split can fail where one piece fits: the packer
// then tries the widest strip in one piece. With a split from 2 charts, at
// every maximum size where one piece fits the split packing fits too, and at
// some of them it gave exactly the one-piece result (the fallback ran).
static void a_split_that_does_not_fit_falls_back_to_one_piece(void** state) {
    (void)state;
    const iseam::vector<Footprint> fps = blobs(8, 80, 6);
    PackOptions split, whole;
    split.split_from = 2;
    whole.split_from = 0;
    const FootprintPacking free_split = pack_footprints(fps, split, quiet);
    const FootprintPacking free_whole = pack_footprints(fps, whole, quiet);
    assert_false(same_packing(free_split, free_whole));  // unconstrained, the split does differ
    int fits = 0, fell_back = 0;
    for (uint32_t m = std::max(free_whole.width, free_whole.height); m > 0; --m) {
        whole.max_size = split.max_size = m;
        FootprintPacking w;
        try {
            w = pack_footprints(fps, whole, quiet);
        } catch (const Error& e) {
            assert_int_equal(e.status(), ISEAM_STATUS_LIMIT_EXCEEDED);
            break;  // one piece no longer fits
        }
        ++fits;
        FootprintPacking p;
        try {
            p = pack_footprints(fps, split, quiet);
        } catch (const Error& e) {
            fail_msg("maximum size %u: one piece fits, the split packing failed: %s", m, e.what());
        }
        check_packing(fps, p);
        assert_true(p.width <= m && p.height <= m);
        fell_back += same_packing(p, w) ? 1 : 0;
    }
    print_message("fallback: one piece fits %d maximum sizes, the split fell back at %d\n", fits, fell_back);
    assert_true(fits > 0);
    assert_true(fell_back > 0);
}

static void boxes_pack_without_overlap(void** state) {
    (void)state;
    // The box interface (pack_boxes) on the same packer: 200 boxes, some negative corners.
    iseam::vector<Rect> boxes;
    Lcg g{7};
    for (int i = 0; i < 200; ++i)
        boxes.push_back({int64_t(g.next() % 20) - 10, -3, 1 + int64_t(g.next() % 30), 1 + int64_t(g.next() % 20)});
    const Packing p = pack_boxes(boxes, 4096);
    int64_t area = 0;
    for (size_t a = 0; a < boxes.size(); ++a) {
        const Rect& r = p.placed[a];
        area += r.w * r.h;
        assert_true(r.w == boxes[a].w && r.h == boxes[a].h);
        assert_true(r.x >= 0 && r.y >= 0 && r.x + r.w <= p.width && r.y + r.h <= p.height);
        for (size_t b = 0; b < a; ++b) {
            const Rect& q = p.placed[b];
            assert_true(r.x + r.w <= q.x || q.x + q.w <= r.x || r.y + r.h <= q.y || q.y + q.h <= r.y);
        }
    }
    assert_true(double(area) / (double(p.width) * p.height) > 0.75);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(footprints_never_overlap_and_stay_inside),
        cmocka_unit_test(every_quarter_turn_is_used_and_maps_by_r),
        cmocka_unit_test(a_chart_too_long_for_the_width_is_turned),
        cmocka_unit_test(small_charts_go_into_holes),
        cmocka_unit_test(fixed_size_overflow_is_an_error),
        cmocka_unit_test(exceeding_the_maximum_size_is_an_error),
        cmocka_unit_test(power_of_two_and_square_are_honoured),
        cmocka_unit_test(padding_keeps_free_texels_between_charts),
        cmocka_unit_test(packing_is_deterministic),
        cmocka_unit_test(empty_footprints_and_no_charts),
        cmocka_unit_test(duplicate_texels_are_merged),
        cmocka_unit_test(progress_can_cancel_packing),
        cmocka_unit_test(boxes_pack_without_overlap),
        cmocka_unit_test(many_charts_pack_in_parts),
        cmocka_unit_test(a_split_that_does_not_fit_falls_back_to_one_piece),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
