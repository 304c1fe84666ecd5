// Benchmark of the raster packer (lib/build/pack.*, DESIGN §4.7) on generated chart
// footprints: blobs (unions of discs, some with holes), and in the mixed family
// also thick random-walk strokes and rings, with a long-tailed size
// distribution like coalesced charts have. Prints, per configuration, the atlas
// size (first chart set), the texel utilisation (footprint texels / atlas
// texels, mean over the chart sets) and the packing time (mean over the chart
// sets of the best of the repeats), and checks every result (inside the atlas,
// no shared texel; square and power-of-two sides where asked).
//
// usage: bench_pack [repeats [configuration [seeds]]]
//   repeats: runs per chart set, the time is the best (default 3); configuration:
//   the row to run alone (default all); seeds: chart sets per row (default 3)
#include "error.hpp"
#include "build/pack.hpp"
#include "build/parallel.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

using namespace iseam;

namespace {

struct Rng {
    uint64_t s;
    uint32_t next() {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        return uint32_t(s >> 33);
    }
    double uniform() { return next() / 2147483648.0; }  // [0, 1)
};

struct Disc {
    double x, y, r;
};

// A footprint of roughly `area` texels of the given kind.
Footprint make_chart(Rng& rng, double area, int kind) {
    iseam::vector<Disc> add, cut;
    double thick = 0;
    const double rad = std::sqrt(area / M_PI);
    if (kind == 0 || kind == 1) {  // blob: a random walk of discs; kind 1 gets holes
        const int n = 2 + int(rng.next() % 6);
        double x = 0, y = 0;
        for (int k = 0; k < n; ++k) {
            const double r = rad * (0.45 + 0.4 * rng.uniform());
            add.push_back({x, y, r});
            const double a = 2 * M_PI * rng.uniform();
            x += std::cos(a) * r * 0.9, y += std::sin(a) * r * 0.9;
        }
        if (kind == 1)
            for (int k = 0; k < 1 + int(rng.next() % 3); ++k) {
                const Disc& d = add[rng.next() % add.size()];
                cut.push_back({d.x + (rng.uniform() - 0.5) * d.r * 0.6, d.y + (rng.uniform() - 0.5) * d.r * 0.6,
                               d.r * (0.2 + 0.25 * rng.uniform())});
            }
    } else if (kind == 2) {  // stroke: a thick random walk
        thick = std::max(1.5, std::sqrt(area) / (4 + 4 * rng.uniform()));
        const double len = area / (2 * thick);
        double x = 0, y = 0, a = 2 * M_PI * rng.uniform();
        for (double t = 0; t < len; t += thick * 0.5) {
            add.push_back({x, y, thick});
            a += (rng.uniform() - 0.5) * 0.6;
            x += std::cos(a) * thick * 0.5, y += std::sin(a) * thick * 0.5;
        }
    } else {  // ring: a chart around a handle
        const double outer = rad * (1.2 + 0.5 * rng.uniform());
        add.push_back({0, 0, outer});
        cut.push_back({0, 0, std::sqrt(std::max(0.0, outer * outer - area / M_PI))});
    }
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const Disc& d : add) x0 = std::min(x0, d.x - d.r), x1 = std::max(x1, d.x + d.r), y0 = std::min(y0, d.y - d.r),
                              y1 = std::max(y1, d.y + d.r);
    // Any origin: shift by a random offset, possibly negative.
    const int ox = int(rng.next() % 200) - 100, oy = int(rng.next() % 200) - 100;
    const int gx = int(std::floor(x0)), gy = int(std::floor(y0));
    const int gw = int(std::ceil(x1)) - gx + 1, gh = int(std::ceil(y1)) - gy + 1;
    iseam::vector<uint8_t> grid(size_t(gw) * gh, 0);
    auto paint = [&](const Disc& d, uint8_t v, bool closed) {
        const int j0 = std::max(gy, int(std::floor(d.y - d.r))), j1 = std::min(gy + gh - 1, int(std::ceil(d.y + d.r)));
        const int i0 = std::max(gx, int(std::floor(d.x - d.r))), i1 = std::min(gx + gw - 1, int(std::ceil(d.x + d.r)));
        for (int j = j0; j <= j1; ++j)
            for (int i = i0; i <= i1; ++i) {
                const double q = (i - d.x) * (i - d.x) + (j - d.y) * (j - d.y);
                if (closed ? q <= d.r * d.r : q < d.r * d.r) grid[size_t(j - gy) * gw + size_t(i - gx)] = v;
            }
    };
    for (const Disc& d : add) paint(d, 1, true);
    for (const Disc& d : cut) paint(d, 0, false);
    Footprint fp;
    for (int j = 0; j < gh; ++j)
        for (int i = 0; i < gw; ++i)
            if (grid[size_t(j) * gw + size_t(i)]) fp.push_back({i + gx + ox, j + gy + oy});
    if (fp.empty()) fp.push_back({ox, oy});
    return fp;
}

// count charts totalling about `total` texels, sizes long-tailed (Pareto-like).
// Compact family (what a segmentation into disk-like regions gives): blobs,
// a third of them with holes. Mixed family: also thick strokes and rings.
iseam::vector<Footprint> make_charts(uint64_t seed, int count, double total, bool mixed) {
    Rng rng{seed};
    iseam::vector<double> w(count);
    double sum = 0;
    for (double& v : w) sum += (v = std::pow(1.0 - rng.uniform() * 0.999, -1.0 / 1.3));
    iseam::vector<Footprint> charts;
    for (int c = 0; c < count; ++c) {
        const double a = std::max(1.0, total * w[c] / sum);
        const uint32_t k = rng.next() % 20;
        const int kind = mixed ? (k < 8 ? 0 : k < 13 ? 1 : k < 18 ? 2 : 3) : (k < 13 ? 0 : 1);
        charts.push_back(make_chart(rng, a, kind));
    }
    return charts;
}

bool check(const iseam::vector<Footprint>& fps, const FootprintPacking& p) {
    iseam::vector<uint8_t> used(size_t(p.width) * p.height, 0);
    for (size_t c = 0; c < fps.size(); ++c)
        for (const auto& t : fps[c]) {
            const auto a = place_texel(p.placed[c], t.first, t.second);
            if (a.first < 0 || a.second < 0 || a.first >= p.width || a.second >= p.height) return false;
            uint8_t& u = used[size_t(a.second) * p.width + size_t(a.first)];
            if (u) return false;
            u = 1;
        }
    return true;
}

}  // namespace

// Progress::operator() lives in lib/build/atlas.cpp; the benchmark links the objects.
int main(int argc, char** argv) {
    const int repeats = argc > 1 ? std::max(1, atoi(argv[1])) : 3;
    const int only = argc > 2 ? atoi(argv[2]) : -1;  // one configuration (its row, from 0)
    const int seeds = argc > 3 ? std::max(1, atoi(argv[3])) : 3;
    struct Config {
        const char* name;
        bool mixed;
        int charts;
        double texels;
        PackOptions o;
    };
    PackOptions def, norot, pow2, square, pad2, many, one_piece;
    many.threads = one_piece.threads = thread_count(0);  // a split packs its halves on two threads
    one_piece.split_from = 0;
    norot.rotate = false;
    pow2.power_of_two = true;
    square.square = true;
    pad2.padding = 2;
    const Config configs[] = {
        {"compact, 4000 charts, 2M", false, 4000, 2e6, def},
        {"compact, 1000 charts, 1M", false, 1000, 1e6, def},
        {"compact, 300 charts, 1M", false, 300, 1e6, def},
        {"compact, 60 charts, 1M", false, 60, 1e6, def},
        {"compact, 20 charts, 250K", false, 20, 2.5e5, def},
        {"mixed, 4000 charts, 2M", true, 4000, 2e6, def},
        {"mixed, 4000, no turns", true, 4000, 2e6, norot},
        {"mixed, 4000, power of two", true, 4000, 2e6, pow2},
        {"mixed, 4000, square", true, 4000, 2e6, square},
        {"mixed, 4000, padding 2", true, 4000, 2e6, pad2},
        {"mixed, 1000 charts, 1M", true, 1000, 1e6, def},
        {"mixed, 300 charts, 1M", true, 300, 1e6, def},
        {"mixed, 60 charts, 1M", true, 60, 1e6, def},
        {"mixed, 60, no turns", true, 60, 1e6, norot},
        {"mixed, 20 charts, 250K", true, 20, 2.5e5, def},
        {"small, 30000 charts, 1M", true, 30000, 1e6, many},
        {"small, 30000, one piece", true, 30000, 1e6, one_piece},
    };
    const Progress quiet(nullptr, nullptr);
    std::printf("%-28s %7s %9s %11s %11s %9s\n", "configuration", "charts", "texels", "atlas", "utilisation", "ms");
    for (const Config& cfg : configs) {
        if (only >= 0 && &cfg - configs != only) continue;
        double util_sum = 0, best_ms = 0;
        uint32_t w = 0, h = 0;
        uint64_t texels = 0;
        bool ok = true;
        for (int seed = 1; seed <= seeds; ++seed) {
            const iseam::vector<Footprint> fps =
                make_charts(uint64_t(seed) * 7919 + uint64_t(cfg.charts), cfg.charts, cfg.texels, cfg.mixed);
            uint64_t n = 0;
            for (const Footprint& f : fps) n += f.size();
            double ms = 1e300;
            FootprintPacking p;
            for (int r = 0; r < repeats; ++r) {
                const auto t0 = std::chrono::steady_clock::now();
                p = pack_footprints(fps, cfg.o, quiet);
                const auto t1 = std::chrono::steady_clock::now();
                ms = std::min(ms, std::chrono::duration<double, std::milli>(t1 - t0).count());
            }
            ok = ok && check(fps, p);
            if (cfg.o.square) ok = ok && p.width == p.height;
            if (cfg.o.power_of_two) ok = ok && !(p.width & (p.width - 1)) && !(p.height & (p.height - 1));
            util_sum += double(n) / (double(p.width) * p.height);
            best_ms += ms / seeds;
            if (seed == 1) w = p.width, h = p.height, texels = n;
        }
        char atlas[32];
        std::snprintf(atlas, sizeof atlas, "%ux%u", w, h);
        std::printf("%-28s %7d %9llu %11s %11.3f %9.1f%s\n", cfg.name, cfg.charts, (unsigned long long)texels, atlas,
                    util_sum / seeds, best_ms, ok ? "" : "  INVALID PACKING");
    }
    return 0;
}
