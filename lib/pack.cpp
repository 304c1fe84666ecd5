// Stage 7 (DESIGN §4.7): raster packing of chart footprints.
//
// A bitmap packer in the spirit of xatlas's (J. Young, xatlas, PackCharts with
// a bit image per chart): charts are placed one by one, largest first, at the
// lowest-then-leftmost position where their exact texel set is free, on a
// bitmap of the atlas. Only quarter turns and whole-texel translations, which
// keep the texel grid and therefore every transition exact.
//
// The position search is word-parallel. Each atlas row keeps, besides its
// occupancy bits, the "any occupied in [x, x + 2^k)" rows for k = 0..K-1 (a
// sparse table of ORs over the row, updated where a chart lands). A chart row
// is a list of runs [a, b); whether it collides at column x is then two reads,
// D_k(x + a) | D_k(x + b - 2^k) with 2^k <= b - a < 2^(k+1), so one pass over
// a chart's runs tests 64 columns at once. Rows whose longest free run is
// shorter than the chart's longest run in that row are skipped before any
// bit is read (a per-row number, with a per-64-row maximum to skip blocks).
#include "pack.hpp"

#include "error.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numeric>

namespace iseam {

namespace {

using u64 = uint64_t;

constexpr u64 kAll = ~u64(0);

inline uint32_t floor_log2(uint32_t v) { return 31u - uint32_t(__builtin_clz(v)); }

inline uint64_t next_pow2(uint64_t v) {
    uint64_t p = 1;
    while (p < v) p <<= 1;
    return p;
}

inline uint32_t prev_pow2(uint32_t v) { return v ? 1u << floor_log2(v) : 0u; }

struct Run {
    uint32_t a, b;  // columns [a, b)
};

// A set of texels in rows: row y holds runs[start[y]] .. runs[start[y + 1] - 1],
// sorted, disjoint and not touching.
struct RunRows {
    uint32_t w = 0, h = 0;
    std::vector<uint32_t> start;
    std::vector<Run> runs;

    bool operator==(const RunRows& o) const {
        if (w != o.w || h != o.h || start != o.start || runs.size() != o.runs.size()) return false;
        for (size_t k = 0; k < runs.size(); ++k)
            if (runs[k].a != o.runs[k].a || runs[k].b != o.runs[k].b) return false;
        return true;
    }
    uint64_t texels() const {
        uint64_t n = 0;
        for (const Run& r : runs) n += r.b - r.a;
        return n;
    }
};

// Runs of n texels given by row_of(t) in [0, h) and col_of(t) in [0, w):
// counting sort by column, then stably by row, O(n + w + h). Duplicates merge.
template <class RowOf, class ColOf>
RunRows runs_of(size_t n, uint32_t w, uint32_t h, RowOf row_of, ColOf col_of) {
    std::vector<uint32_t> count(size_t(std::max(w, h)) + 1, 0), by_col(n), by_row(n);
    for (size_t t = 0; t < n; ++t) ++count[col_of(t) + 1];
    for (uint32_t c = 0; c < w; ++c) count[c + 1] += count[c];
    for (size_t t = 0; t < n; ++t) by_col[count[col_of(t)]++] = uint32_t(t);
    std::fill(count.begin(), count.end(), 0);
    for (size_t t = 0; t < n; ++t) ++count[row_of(t) + 1];
    for (uint32_t r = 0; r < h; ++r) count[r + 1] += count[r];
    for (uint32_t t : by_col) by_row[count[row_of(t)]++] = t;

    RunRows s;
    s.w = w, s.h = h;
    s.start.assign(size_t(h) + 1, 0);
    uint32_t row = 0;
    for (uint32_t t : by_row) {
        const uint32_t y = row_of(t), x = col_of(t);
        while (row < y) s.start[++row] = uint32_t(s.runs.size());
        if (s.runs.size() > s.start[y] && x <= s.runs.back().b) {
            if (x == s.runs.back().b) ++s.runs.back().b;  // x < b: a duplicate texel
        } else {
            s.runs.push_back({x, x + 1});
        }
    }
    while (row < h) s.start[++row] = uint32_t(s.runs.size());
    return s;
}

// The same set turned by a half turn: (x, y) -> (w - 1 - x, h - 1 - y).
RunRows half_turned(const RunRows& s) {
    RunRows o;
    o.w = s.w, o.h = s.h;
    o.start.assign(size_t(s.h) + 1, 0);
    o.runs.reserve(s.runs.size());
    for (uint32_t y = 0; y < s.h; ++y) {
        const uint32_t src = s.h - 1 - y;
        for (uint32_t k = s.start[src + 1]; k-- > s.start[src];) o.runs.push_back({s.w - s.runs[k].b, s.w - s.runs[k].a});
        o.start[y + 1] = uint32_t(o.runs.size());
    }
    return o;
}

// Dilation by a (2p+1)^2 square, in a frame grown by p on every side: the
// texels that must be free so that the set keeps p free texels to any other.
RunRows dilated(const RunRows& s, uint32_t p) {
    if (p == 0) return s;
    RunRows o;
    o.w = s.w + 2 * p, o.h = s.h + 2 * p;
    o.start.assign(size_t(o.h) + 1, 0);
    std::vector<Run> buf;
    for (uint32_t t = 0; t < o.h; ++t) {
        buf.clear();
        // Source row r covers rows [r, r + 2p] of the grown frame, column c covers [c, c + 2p].
        const uint32_t r0 = t >= 2 * p ? t - 2 * p : 0, r1 = std::min(t + 1, s.h);
        for (uint32_t r = r0; r < r1; ++r)
            for (uint32_t k = s.start[r]; k < s.start[r + 1]; ++k) buf.push_back({s.runs[k].a, s.runs[k].b + 2 * p});
        std::sort(buf.begin(), buf.end(), [](const Run& x, const Run& y) { return x.a < y.a || (x.a == y.a && x.b < y.b); });
        const size_t first = o.runs.size();
        for (const Run& r : buf) {
            if (o.runs.size() > first && r.a <= o.runs.back().b) o.runs.back().b = std::max(o.runs.back().b, r.b);
            else o.runs.push_back(r);
        }
        o.start[t + 1] = uint32_t(o.runs.size());
    }
    return o;
}

// Row bands of the position filter: a placement needs, for each band height
// b and chart row cy, a free run in the OR of atlas rows y + cy .. y + cy + b - 1
// at least as long as the longest run in the AND of chart rows cy .. cy + b - 1
// (a 2D necessary condition, cheap to test).
constexpr int kBands = 3;
constexpr uint32_t kBandRows[kBands] = {1, 4, 16};

// One quarter turn of one chart.
struct Shape {
    RunRows test;                  // the footprint dilated by the padding: what must be free
    RunRows raw;                   // the footprint, at (padding, padding) inside test; empty when padding == 0
    std::array<std::vector<uint32_t>, kBands> need;  // per band and test row (see kBandRows)
    std::array<uint32_t, kBands> key{};  // per band: the lowest row with the largest need
    std::vector<uint32_t> probe;   // test rows, longest run first (ties: lower row): the order of the bit tests
    uint32_t raw_w = 0, raw_h = 0;
    int64_t min_i = 0, min_j = 0;  // the turned chart index that lands on raw column 0, row 0
    bool usable = false;           // allowed and not the same shape as a smaller turn

    const RunRows& blit() const { return raw.h ? raw : test; }
};

struct Chart {
    std::array<Shape, 4> turn;
    uint64_t texels = 0;       // footprint texels
    uint64_t test_texels = 0;  // with padding
    uint32_t side = 0;         // longer bounding-box side
    bool empty = true;
};

// Intersection of two sorted run lists.
void and_runs(const std::vector<Run>& x, const std::vector<Run>& y, std::vector<Run>& out) {
    out.clear();
    size_t i = 0, j = 0;
    while (i < x.size() && j < y.size()) {
        const uint32_t a = std::max(x[i].a, y[j].a), b = std::min(x[i].b, y[j].b);
        if (a < b) out.push_back({a, b});
        if (x[i].b < y[j].b) ++i;
        else ++j;
    }
}

uint32_t longest_run(const std::vector<Run>& runs) {
    uint32_t m = 0;
    for (const Run& r : runs) m = std::max(m, r.b - r.a);
    return m;
}

void finish_shape(Shape& s, RunRows raw, uint32_t padding) {
    s.raw_w = raw.w, s.raw_h = raw.h;
    s.test = dilated(raw, padding);
    if (padding) s.raw = std::move(raw);
    const uint32_t h = s.test.h;
    // and_of[cy]: the AND of rows cy .. cy + 2^e - 1, for e = 0, 1, 2, ...
    std::vector<std::vector<Run>> and_of(h), next(h);
    for (uint32_t y = 0; y < h; ++y) and_of[y].assign(s.test.runs.begin() + s.test.start[y], s.test.runs.begin() + s.test.start[y + 1]);
    for (int b = 0; b < kBands; ++b) s.need[b].assign(h, 0);
    for (uint32_t rows = 1, b = 0; b < uint32_t(kBands) && rows <= h; rows *= 2) {
        if (rows == kBandRows[b]) {
            for (uint32_t y = 0; y + rows <= h; ++y) s.need[b][y] = longest_run(and_of[y]);
            ++b;
        }
        if (b == uint32_t(kBands)) break;
        for (uint32_t y = 0; y + 2 * rows <= h; ++y) and_runs(and_of[y], and_of[y + rows], next[y]);
        std::swap(and_of, next);
    }
    for (int b = 0; b < kBands; ++b)
        for (uint32_t y = 0; y < h; ++y)
            if (s.need[b][y] > s.need[b][s.key[b]]) s.key[b] = y;
    s.probe.resize(h);
    std::iota(s.probe.begin(), s.probe.end(), 0u);
    std::stable_sort(s.probe.begin(), s.probe.end(), [&](uint32_t a, uint32_t b) { return s.need[0][a] > s.need[0][b]; });
}

// The four turns of a footprint (DESIGN §2: R (i, j) = (-j, i)). With the
// bounding box [i0, i1] x [j0, j1]: R^0 puts (i, j) at column i - i0, row j - j0;
// R^1 at column j1 - j, row i - i0; R^2 and R^3 are R^0 and R^1 half turned.
Chart chart_of(const Footprint& fp, size_t index, const PackOptions& o) {
    Chart c;
    if (fp.empty()) return c;
    c.empty = false;
    int64_t i0 = INT64_MAX, i1 = INT64_MIN, j0 = INT64_MAX, j1 = INT64_MIN;
    for (const auto& t : fp) {
        i0 = std::min<int64_t>(i0, t.first), i1 = std::max<int64_t>(i1, t.first);
        j0 = std::min<int64_t>(j0, t.second), j1 = std::max<int64_t>(j1, t.second);
    }
    const uint64_t w = uint64_t(i1 - i0 + 1), h = uint64_t(j1 - j0 + 1);
    // Larger than any atlas: refuse before sizing anything by it.
    const uint64_t limit = std::max<uint64_t>(o.max_size, std::max(o.fixed_width, o.fixed_height));
    ISEAM_CHECK(std::max(w, h) <= limit, ISEAM_STATUS_LIMIT_EXCEEDED,
                "chart %zu spans %llux%llu texels, more than the maximum size %llu", index, (unsigned long long)w,
                (unsigned long long)h, (unsigned long long)limit);
    const size_t n = fp.size();
    RunRows r0 = runs_of(
        n, uint32_t(w), uint32_t(h), [&](size_t t) { return uint32_t(fp[t].second - j0); },
        [&](size_t t) { return uint32_t(fp[t].first - i0); });
    c.texels = r0.texels();
    c.side = uint32_t(std::max(w, h));
    finish_shape(c.turn[0], r0, o.padding);
    c.turn[0].min_i = i0, c.turn[0].min_j = j0;
    c.turn[0].usable = true;
    if (o.rotate) {
        RunRows r1 = runs_of(
            n, uint32_t(h), uint32_t(w), [&](size_t t) { return uint32_t(fp[t].first - i0); },
            [&](size_t t) { return uint32_t(j1 - fp[t].second); });
        RunRows r2 = half_turned(r0), r3 = half_turned(r1);
        finish_shape(c.turn[1], std::move(r1), o.padding);
        finish_shape(c.turn[2], std::move(r2), o.padding);
        finish_shape(c.turn[3], std::move(r3), o.padding);
        c.turn[1].min_i = -j1, c.turn[1].min_j = i0;
        c.turn[2].min_i = -i1, c.turn[2].min_j = -j1;
        c.turn[3].min_i = j0, c.turn[3].min_j = -i1;
        for (int r = 1; r < 4; ++r) {
            bool seen = false;
            for (int q = 0; q < r && !seen; ++q) seen = c.turn[q].usable && c.turn[q].blit() == c.turn[r].blit();
            c.turn[r].usable = !seen;
        }
    }
    c.test_texels = c.turn[0].test.texels();
    return c;
}

// Reads 64 bits of a row starting at bit s (bits past the row read as 0 when
// the row has a zero word after its last one).
inline u64 bits_at(const u64* row, uint32_t s) {
    const uint32_t w = s >> 6, o = s & 63;
    return o ? (row[w] >> o) | (row[w + 1] << (64 - o)) : row[w];
}

inline u64 bits_at_bounded(const u64* row, uint32_t s, uint32_t words) {
    const uint32_t w = s >> 6, o = s & 63;
    if (w >= words) return 0;
    if (!o) return row[w];
    return (row[w] >> o) | (w + 1 < words ? row[w + 1] << (64 - o) : 0);
}

// The atlas being filled: rows of occupancy bits with their OR levels (see
// the top of the file), grown upwards on demand, and per band (kBandRows) the
// longest free run of each row's band.
class Bitmap {
public:
    Bitmap(uint32_t width, uint32_t levels)
        : width_(width), words_((width + 63) / 64), stride_(words_ + 1), levels_(levels) {}

    void ensure_rows(uint32_t rows) {
        if (rows <= rows_) return;
        bits_.resize(size_t(rows) * levels_ * stride_, 0);
        scratch_.resize(stride_);
        or4_.resize(size_t(rows) * stride_, 0);
        for (int b = 0; b < kBands; ++b) {
            free_[b].resize(rows, width_);
            blocks_[b].resize((size_t(rows) + 63) / 64, 0);
            for (size_t k = rows_ / 64; k < blocks_[b].size(); ++k) blocks_[b][k] = width_;  // new rows are empty
        }
        rows_ = rows;
    }

    // Smallest row >= y whose band b has a free run of at least need (rows
    // past the allocated ones are empty).
    uint32_t next_row(int b, uint32_t y, uint32_t need) const {
        const std::vector<uint32_t>& f = free_[b];
        const std::vector<uint32_t>& blocks = blocks_[b];
        while (y < rows_) {
            if (blocks[y >> 6] < need) {
                y = (y | 63) + 1;
                continue;
            }
            if (f[y] >= need) return y;
            ++y;
        }
        return y;
    }

    // Cheap necessary condition for s at row y (see kBandRows), widest bands first.
    bool rows_may_fit(const Shape& s, uint32_t y) const {
        for (int b = kBands - 1; b >= 0; --b) {
            const uint32_t* f = &free_[b][y];
            const uint32_t* need = s.need[b].data();
            for (uint32_t cy = 0; cy < s.test.h; ++cy)
                if (f[cy] < need[cy]) return false;
        }
        return true;
    }

    // Leftmost column x in [0, xmax] where t put at (x, y) meets no occupied
    // bit, or -1. Rows go in `probe` order, each over the words of candidate
    // columns still open (a run's reads share one shift, so the word loop has
    // no branches). Requires rows y .. y + t.h - 1.
    int64_t leftmost(const RunRows& t, const std::vector<uint32_t>& probe, uint32_t y, uint32_t xmax) const {
        u64* f = scratch_.data();  // bit x - 64q of f[q]: column x collides
        uint32_t lo = 0, hi = xmax >> 6;
        std::fill(f, f + hi + 1, u64(0));
        if ((xmax & 63) != 63) f[hi] = kAll << ((xmax & 63) + 1);
        const u64* at_y = &bits_[size_t(y) * levels_ * stride_];
        const size_t row_stride = size_t(levels_) * stride_;
        for (uint32_t cy : probe) {
            const u64* row = at_y + cy * row_stride;
            for (uint32_t k = t.start[cy]; k < t.start[cy + 1]; ++k) {
                const Run run = t.runs[k];
                uint32_t lv = floor_log2(run.b - run.a);
                if (lv < levels_) {
                    const u64* d = row + size_t(lv) * stride_;
                    or_shifted(f, lo, hi, d, run.a);
                    if (run.b - run.a != (1u << lv)) or_shifted(f, lo, hi, d, run.b - (1u << lv));
                } else {
                    // Longer than the widest level: cover it in overlapping windows.
                    lv = levels_ - 1;
                    const u64* d = row + size_t(lv) * stride_;
                    const uint32_t span = 1u << lv;
                    for (uint32_t s = run.a;; s += span) {
                        const uint32_t at = std::min(s, run.b - span);
                        or_shifted(f, lo, hi, d, at);
                        if (at + span >= run.b) break;
                    }
                }
            }
            while (lo <= hi && f[lo] == kAll) ++lo;
            if (lo > hi) return -1;
            while (f[hi] == kAll) --hi;
        }
        return int64_t(64) * lo + __builtin_ctzll(~f[lo]);
    }

    // Marks t's texels at (x, y) occupied; they must be free. Rows up to
    // y + t.h + 15 must be allocated... or are treated as empty.
    void blit(const RunRows& t, uint32_t x, uint32_t y) {
        uint32_t c0 = UINT32_MAX, c1 = 0;
        for (uint32_t cy = 0; cy < t.h; ++cy) {
            if (t.start[cy] == t.start[cy + 1]) continue;
            u64* row = &bits_[size_t(y + cy) * levels_ * stride_];
            for (uint32_t k = t.start[cy]; k < t.start[cy + 1]; ++k) set_bits(row, x + t.runs[k].a, x + t.runs[k].b);
            const uint32_t r0 = x + t.runs[t.start[cy]].a, r1 = x + t.runs[t.start[cy + 1] - 1].b;
            update_levels(row, r0, r1);
            free_[0][y + cy] = longest_free_run(row);
            c0 = std::min(c0, r0), c1 = std::max(c1, r1);
        }
        if (c1 == 0) return;
        // Band of 4 rows: its OR row, kept where it changed; band of 16 rows: four of those.
        const uint32_t y1 = y + t.h;
        const uint32_t w0 = c0 >> 6, w1 = (c1 - 1) >> 6;
        for (uint32_t yy = y >= 3 ? y - 3 : 0; yy < y1; ++yy) {
            u64* o = &or4_[size_t(yy) * stride_];
            for (uint32_t w = w0; w <= w1; ++w) {
                u64 v = 0;
                for (uint32_t d = 0; d < 4 && yy + d < rows_; ++d) v |= bits_[size_t(yy + d) * levels_ * stride_ + w];
                o[w] = v;
            }
            free_[1][yy] = longest_free_run(o);
        }
        u64* tmp = scratch_.data();
        for (uint32_t yy = y >= 15 ? y - 15 : 0; yy < y1; ++yy) {
            for (uint32_t w = 0; w < words_; ++w) {
                u64 v = 0;
                for (uint32_t d = 0; d < 16 && yy + d < rows_; d += 4) v |= or4_[size_t(yy + d) * stride_ + w];
                tmp[w] = v;
            }
            free_[2][yy] = longest_free_run(tmp);
        }
        for (int b = 0; b < kBands; ++b) {
            const uint32_t from = y >= kBandRows[b] - 1 ? y - (kBandRows[b] - 1) : 0;
            for (uint32_t k = from / 64; k <= (y1 - 1) / 64 && k < blocks_[b].size(); ++k) {
                uint32_t m = 0;
                for (uint32_t r = 64 * k; r < std::min(rows_, 64 * k + 64); ++r) m = std::max(m, free_[b][r]);
                blocks_[b][k] = m;
            }
        }
    }

private:
    // f[q] |= 64 bits of d from bit 64q + s, for q in [lo, hi].
    static void or_shifted(u64* f, uint32_t lo, uint32_t hi, const u64* d, uint32_t s) {
        const u64* src = d + (s >> 6);
        const uint32_t o = s & 63;
        for (uint32_t q = lo; q <= hi; ++q) f[q] |= (src[q] >> o) | ((src[q + 1] << 1) << (63 - o));
    }

    void set_bits(u64* row, uint32_t from, uint32_t to) {
        for (uint32_t w = from >> 6; w <= (to - 1) >> 6; ++w) {
            const uint32_t lo = std::max(from, 64 * w) - 64 * w, hi = std::min(to, 64 * w + 64) - 64 * w;
            const u64 m = (hi == 64 ? kAll : (u64(1) << hi) - 1) & (kAll << lo);
            ISEAM_CHECK((row[w] & m) == 0, ISEAM_STATUS_INTERNAL_ERROR,
                        "packer placed a chart over another at columns [%u, %u)", from, to);
            row[w] |= m;
        }
    }

    // Level k of a row: D_k(x) = D_(k-1)(x) | D_(k-1)(x + 2^(k-1)). Columns
    // [c0, c1) changed, so D_k changed in [c0 - 2^k + 1, c1).
    void update_levels(u64* row, uint32_t c0, uint32_t c1) {
        for (uint32_t k = 1; k < levels_; ++k) {
            const uint32_t span = 1u << (k - 1), reach = (1u << k) - 1;
            const uint32_t lo = (c0 > reach ? c0 - reach : 0) >> 6, hi = (c1 - 1) >> 6;
            const u64* prev = row + size_t(k - 1) * stride_;
            u64* cur = row + size_t(k) * stride_;
            for (uint32_t w = lo; w <= hi; ++w) cur[w] = prev[w] | bits_at_bounded(prev, 64 * w + span, words_);
        }
    }

    uint32_t longest_free_run(const u64* row) const {
        uint32_t best = 0, cur = 0;
        for (uint32_t w = 0; w < words_; ++w) {
            u64 v = row[w];
            const uint32_t valid = std::min<uint32_t>(64, width_ - 64 * w);
            if (valid < 64) v |= kAll << valid;
            if (v == 0) {
                cur += 64;
                continue;
            }
            uint32_t pos = 0;
            while (pos < 64) {
                const u64 s = v >> pos;
                if (!(s & 1)) {
                    const uint32_t z = s ? uint32_t(__builtin_ctzll(s)) : 64 - pos;
                    cur += z, pos += z;
                } else {
                    best = std::max(best, cur), cur = 0;
                    pos += uint32_t(__builtin_ctzll(~s));
                }
            }
        }
        return std::max(best, cur);
    }

    uint32_t width_, words_, stride_, levels_;
    uint32_t rows_ = 0;
    std::vector<u64> bits_;  // [row][level][word]
    std::vector<u64> or4_;   // [row][word]: OR of rows row .. row + 3
    std::array<std::vector<uint32_t>, kBands> free_;    // per band and row: longest free run
    std::array<std::vector<uint32_t>, kBands> blocks_;  // per band and 64 rows: the largest free_
    mutable std::vector<u64> scratch_;  // leftmost's masks, then blit's band row
};

struct Spot {
    uint32_t x = 0, y = 0;  // test shape's corner in the bitmap (= the raw footprint's in the atlas)
    int r = 0;
};

struct Strip {
    bool complete = false;
    uint32_t used_width = 0, height = 0;  // atlas texels covered by the footprints
    std::vector<Spot> spot;
};

// Packs the charts in order into a strip `width` texels wide. Stops early
// (complete = false) as soon as hopeless(used width, height) says the result
// cannot win. `tick` is called after each chart.
Strip pack_strip(const std::vector<Chart>& charts, const std::vector<uint32_t>& order, uint32_t width,
                 uint32_t padding, uint32_t levels, const std::function<bool(uint32_t, uint32_t)>& hopeless,
                 const std::function<void()>& tick) {
    Strip out;
    out.spot.resize(charts.size());
    const uint32_t p = padding, wb = width + 2 * p;  // bitmap column = atlas column + p, row likewise
    Bitmap bm(wb, levels);
    uint32_t top = 0;  // atlas rows [0, top) hold every footprint so far
    for (uint32_t c : order) {
        const Chart& ch = charts[c];
        uint32_t tallest = 0;
        for (const Shape& s : ch.turn)
            if (s.usable) tallest = std::max(tallest, s.test.h);
        // Rows at or above top + p are empty, so every chart fits at y = top + p.
        bm.ensure_rows(top + p + tallest + 16);
        bool found = false;
        uint64_t best_e = 0;
        Spot best;
        for (int r = 0; r < 4; ++r) {
            const Shape& s = ch.turn[r];
            if (!s.usable || s.test.w > wb) continue;
            const uint32_t xmax = wb - s.test.w;
            for (uint32_t y = 0;;) {
                const uint64_t e = std::max<uint64_t>(top, uint64_t(y) + s.raw_h);
                if (found && (e > best_e || (e == best_e && y > best.y))) break;
                uint32_t next = y;
                for (int b = 0; b < kBands; ++b) {
                    const uint32_t need = s.need[b][s.key[b]];
                    if (need) next = std::max(next, bm.next_row(b, y + s.key[b], need) - s.key[b]);
                }
                if (next != y) {
                    y = next;
                    continue;
                }
                if (bm.rows_may_fit(s, y)) {
                    const int64_t x = bm.leftmost(s.test, s.probe, y, xmax);
                    if (x >= 0) {
                        if (!found || e < best_e || (e == best_e && (y < best.y || (y == best.y && x < best.x)))) {
                            found = true;
                            best_e = e;
                            best = {uint32_t(x), y, r};
                        }
                        break;
                    }
                }
                ++y;
            }
        }
        ISEAM_CHECK(found, ISEAM_STATUS_INTERNAL_ERROR, "packer found no place for chart %u in a strip %u wide", c,
                    width);
        const Shape& s = ch.turn[best.r];
        bm.blit(s.blit(), best.x + p, best.y + p);  // the footprint sits p texels inside its test shape
        out.spot[c] = best;
        top = uint32_t(best_e);
        out.used_width = std::max(out.used_width, best.x + s.raw_w);
        out.height = top;
        tick();
        if (hopeless(out.used_width, out.height)) return out;
    }
    out.complete = true;
    return out;
}

struct Size {
    uint64_t w = 0, h = 0;
};

Size final_size(uint64_t used_w, uint64_t height, const PackOptions& o) {
    if (o.fixed_width && o.fixed_height) return {o.fixed_width, o.fixed_height};
    Size s{std::max<uint64_t>(used_w, 1), std::max<uint64_t>(height, 1)};
    if (o.square) s.w = s.h = std::max(s.w, s.h);
    if (o.power_of_two) s.w = next_pow2(s.w), s.h = next_pow2(s.h);
    return s;
}

FootprintPacking pack_charts(const std::vector<Chart>& charts, const PackOptions& o, const Progress* progress) {
    const bool fixed = o.fixed_width && o.fixed_height;
    ISEAM_CHECK((o.fixed_width == 0) == (o.fixed_height == 0), ISEAM_STATUS_INVALID_ARGUMENT,
                "packing: fixed_width and fixed_height must be both zero or both nonzero (%u, %u)", o.fixed_width,
                o.fixed_height);
    ISEAM_CHECK(o.max_size >= 1 && o.max_size <= 65536, ISEAM_STATUS_INVALID_ARGUMENT,
                "packing: max_size %u out of range [1, 65536]", o.max_size);
    ISEAM_CHECK(o.padding <= 4096, ISEAM_STATUS_INVALID_ARGUMENT, "packing: padding %u is too large (at most 4096)",
                o.padding);
    // The largest sides the result may have.
    const uint32_t lim_w = fixed ? o.fixed_width : o.power_of_two ? prev_pow2(o.max_size) : o.max_size;
    const uint32_t lim_h = fixed ? o.fixed_height : lim_w;

    FootprintPacking result;
    result.placed.assign(charts.size(), ChartPlacement{});
    std::vector<uint32_t> order;
    uint64_t texels = 0, test_texels = 0;
    uint32_t min_width = 1, longest = 1;
    for (uint32_t c = 0; c < charts.size(); ++c) {
        const Chart& ch = charts[c];
        if (ch.empty) continue;
        order.push_back(c);
        texels += ch.texels, test_texels += ch.test_texels;
        uint32_t narrowest = UINT32_MAX;
        for (const Shape& s : ch.turn) {
            if (!s.usable) continue;
            if (s.raw_w <= lim_w && s.raw_h <= lim_h) narrowest = std::min(narrowest, s.raw_w);
            longest = std::max(longest, s.need[0][s.key[0]]);
        }
        ISEAM_CHECK(narrowest != UINT32_MAX, ISEAM_STATUS_LIMIT_EXCEEDED,
                    "chart %u spans %ux%u texels, which does not fit %s %ux%u%s", c, ch.turn[0].raw_w,
                    ch.turn[0].raw_h, fixed ? "the fixed atlas size" : "the maximum size", lim_w, lim_h,
                    o.rotate ? " in any quarter turn" : " (chart rotation is off)");
        min_width = std::max(min_width, narrowest);
    }
    // Most texels first; ties: the longer side, then the chart index.
    std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
        if (charts[a].texels != charts[b].texels) return charts[a].texels > charts[b].texels;
        if (charts[a].side != charts[b].side) return charts[a].side > charts[b].side;
        return a < b;
    });
    if (order.empty()) {
        const Size s = final_size(1, 1, o);
        result.width = uint32_t(s.w), result.height = uint32_t(s.h);
        return result;
    }
    // Padding is shared between neighbours: count half of each dilation.
    const double area = double(texels) + 0.5 * double(test_texels - texels);

    // OR levels up to the longest run, within a memory budget for the bitmap.
    auto levels_for = [&](uint32_t width) {
        const double words = std::ceil((width + 2.0 * o.padding) / 64.0) + 1;
        const double rows = std::max<double>(width, 2.0 * area / width) + 2.0 * o.padding;
        const double budget = double(size_t(1) << 28) / 8;  // 256 MiB of words
        uint32_t lv = floor_log2(longest) + 1;
        while (lv > 1 && lv * words * rows > budget) --lv;
        return lv;
    };

    const double total_work = double(order.size()) * (fixed ? 1 : 4);
    double done = 0;
    auto tick = [&] {
        done += 1;
        if (progress && (uint64_t(done) & 255) == 0) (*progress)("pack", std::min(0.99, done / total_work));
    };

    Strip best;
    Size best_size;
    uint64_t best_area = UINT64_MAX;
    std::vector<uint32_t> tried;
    auto attempt = [&](uint32_t width, bool bounded) {
        width = std::max(min_width, std::min(width, lim_w));
        if (std::find(tried.begin(), tried.end(), width) != tried.end()) return;
        tried.push_back(width);
        auto hopeless = [&](uint32_t uw, uint32_t h) {
            if (!bounded) return false;
            const Size s = final_size(uw, h, o);
            return s.w > lim_w || s.h > lim_h || s.w * s.h >= best_area;
        };
        Strip st = pack_strip(charts, order, width, o.padding, levels_for(width), hopeless, tick);
        if (!st.complete) return;
        const Size s = final_size(st.used_width, st.height, o);
        if (bounded && (s.w > lim_w || s.h > lim_h)) return;
        if (s.w * s.h < best_area || !bounded) {
            best_area = s.w * s.h;
            best_size = s;
            best = std::move(st);
        }
    };

    if (fixed) {
        attempt(o.fixed_width, false);
        if (best.height > o.fixed_height)
            fail(ISEAM_STATUS_LIMIT_EXCEEDED,
                 format("the charts do not fit the fixed atlas size %ux%u (%llu texels): their footprints cover "
                        "%llu texels%s, and packed %u wide they need %u rows (%llu texels); lower the scale or "
                        "enlarge the atlas",
                        o.fixed_width, o.fixed_height, (unsigned long long)(uint64_t(o.fixed_width) * o.fixed_height),
                        (unsigned long long)texels, o.padding ? " before padding" : "", o.fixed_width, best.height,
                        (unsigned long long)(uint64_t(o.fixed_width) * best.height)));
    } else {
        // Trial widths around the side of a square of the expected area; the
        // first trial measures the utilisation and refines that guess.
        const double guess = std::sqrt(area / 0.8);
        if (o.power_of_two) {
            const uint32_t k = floor_log2(std::max<uint32_t>(1, uint32_t(std::min(guess, 65536.0))));
            for (uint32_t e : {k, k + 1, k > 0 ? k - 1 : k})
                if (e < 31) attempt(1u << e, true);
        } else {
            attempt(uint32_t(std::ceil(guess)), true);
            if (best_area != UINT64_MAX) {
                const double measured = std::sqrt(double(best.used_width) * best.height);
                attempt(uint32_t(std::ceil(measured)), true);
                if (!o.square) {
                    attempt(uint32_t(std::ceil(measured * 0.9)), true);
                    attempt(uint32_t(std::ceil(measured * 1.1)), true);
                } else {
                    attempt(uint32_t(std::ceil(measured * 1.03)), true);
                    attempt(uint32_t(std::ceil(measured * 0.97)), true);
                }
            }
        }
        if (best_area == UINT64_MAX) {
            // Nothing fitted within max_size: the widest strip allowed is the last chance.
            tried.clear();
            attempt(lim_w, false);
            const Size s = final_size(best.used_width, best.height, o);
            if (s.w > lim_w || s.h > lim_h)
                fail(ISEAM_STATUS_LIMIT_EXCEEDED,
                     format("the atlas needs %llux%llu texels (footprints cover %llu texels, the widest chart needs "
                            "%u columns), more than the maximum size %u; lower the scale or raise the maximum size",
                            (unsigned long long)s.w, (unsigned long long)s.h, (unsigned long long)texels, min_width,
                            o.max_size));
        }
    }

    result.width = uint32_t(best_size.w), result.height = uint32_t(best_size.h);
    for (uint32_t c : order) {
        const Spot& sp = best.spot[c];
        const Shape& s = charts[c].turn[sp.r];
        result.placed[c] = {sp.r, int64_t(sp.x) - s.min_i, int64_t(sp.y) - s.min_j};
    }
    if (progress) (*progress)("pack", 1.0);
    return result;
}

}  // namespace

FootprintPacking pack_footprints(const std::vector<Footprint>& footprints, const PackOptions& options,
                                 const Progress& progress) {
    std::vector<Chart> charts;
    charts.reserve(footprints.size());
    for (size_t c = 0; c < footprints.size(); ++c) {
        charts.push_back(chart_of(footprints[c], c, options));
        if ((c & 1023) == 1023) progress("pack", 0.0);  // lets a long setup be cancelled
    }
    return pack_charts(charts, options, &progress);
}

Packing pack_boxes(const std::vector<Rect>& boxes, uint32_t max_size) {
    PackOptions o;
    o.max_size = max_size;
    o.rotate = false;
    std::vector<Chart> charts(boxes.size());
    for (size_t c = 0; c < boxes.size(); ++c) {
        const Rect& b = boxes[c];
        if (b.w <= 0 || b.h <= 0) continue;
        ISEAM_CHECK(b.w <= int64_t(max_size) && b.h <= int64_t(max_size), ISEAM_STATUS_LIMIT_EXCEEDED,
                    "chart %zu spans %lldx%lld texels, more than the maximum size %u", c, (long long)b.w,
                    (long long)b.h, max_size);
        RunRows r;
        r.w = uint32_t(b.w), r.h = uint32_t(b.h);
        r.start.resize(r.h + 1);
        r.runs.assign(r.h, Run{0, r.w});
        std::iota(r.start.begin(), r.start.end(), 0u);
        Chart& ch = charts[c];
        ch.empty = false;
        ch.texels = ch.test_texels = uint64_t(b.w) * uint64_t(b.h);
        ch.side = uint32_t(std::max(b.w, b.h));
        finish_shape(ch.turn[0], std::move(r), 0);
        ch.turn[0].min_i = b.x, ch.turn[0].min_j = b.y;
        ch.turn[0].usable = true;
    }
    const FootprintPacking f = pack_charts(charts, o, nullptr);
    Packing out;
    out.width = f.width, out.height = f.height;
    out.placed.resize(boxes.size());
    for (size_t c = 0; c < boxes.size(); ++c)
        out.placed[c] = {f.placed[c].dx + boxes[c].x, f.placed[c].dy + boxes[c].y, boxes[c].w, boxes[c].h};
    return out;
}

}  // namespace iseam
