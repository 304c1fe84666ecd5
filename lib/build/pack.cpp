// Stage 7 (DESIGN §4.7): raster packing of chart footprints.
//
// A bitmap packer in the spirit of xatlas's (J. Young, xatlas, PackCharts: a
// bit image per chart tried against a bit image of the atlas). Charts go in one
// by one, largest first, each at the lowest, then leftmost, position where its
// exact texel set is free, in each of its quarter turns; the turn that keeps the
// atlas lowest wins. Only quarter turns and whole-texel translations, which keep
// the texel grid and therefore every transition exact.
//
// Footprints are rows of runs [a, b). The position search is word-parallel and
// filtered, cheapest test first:
//  * Bands: per atlas row and band of 2^b rows (b < kBands), the longest free
//    run of the OR of the band's rows; a chart needs there at least the longest
//    run of the AND of its own rows. Blocks of 64 rows keep their largest value,
//    so whole blocks are skipped.
//  * Erosions: the chart eroded by B rows (its texels present in B consecutive
//    rows) lies inside the chart put at any of B consecutive rows; where it fits
//    nowhere, those B rows are skipped (kErosions).
//  * Words: per row and level, a mask of the 64-column words not all occupied;
//    one AND per chart row leaves the words where a placement may start.
//  * Bits: each atlas row keeps its occupancy and the rows D_k(x) = "a texel of
//    [x, x + 2^k) is occupied" (a sparse table of ORs along the row, updated
//    where a chart lands). A run [a, b) collides at column x iff
//    D_k(x + a) | D_k(x + b - 2^k), 2^k <= b - a < 2^(k+1): two reads test 64
//    columns.
// These are all exact (necessary conditions), so the placement found is the
// lowest-leftmost one; the one heuristic step is the hole memory of pack_strip.
#include "build/pack.hpp"

#include "bits.hpp"
#include "build/parallel.hpp"
#include "error.hpp"
#include "function_ref.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <memory>
#include <cmath>
#include <thread>

namespace iseam {

namespace {

using u64 = uint64_t;

constexpr u64 kAll = ~u64(0);

inline uint32_t floor_log2(uint32_t v) { return 31u - uint32_t(count_leading_zeros(v)); }

inline uint64_t next_pow2(uint64_t v) {
    uint64_t p = 1;
    while (p < v) p <<= 1;
    return p;
}

inline uint32_t prev_pow2(uint32_t v) { return v ? 1u << floor_log2(v) : 0u; }

struct Run {
    uint32_t a, b;  // columns [a, b)
};

// Where the charts' arrays come from. Random facet levels make tens of
// thousands of charts of a few texels, each with a few dozen small arrays
// (nefertiti: 54,081 charts, 1.3 M blocks); from the heap, allocating and
// freeing them took a third of the packer, and freeing on the pool did not
// help (glibc frees another thread's blocks under a lock). So each chunk of
// charts is prepared with an arena of its own: its arrays are bump-allocated
// from blocks that are freed together when the charts are gone.
class ChartArena : public Allocated {
public:
    ChartArena() = default;
    ChartArena(const ChartArena&) = delete;
    ChartArena& operator=(const ChartArena&) = delete;
    ~ChartArena() {
        for (void* b : blocks_) deallocate(b);
    }
    // bytes (a multiple of 16) from the current block, or NULL for an array
    // too large to share a block (it goes to the heap).
    void* get(size_t bytes) {
        if (bytes > kBlock / 8) return nullptr;
        if (bytes > left_) {
            blocks_.push_back(allocate(kBlock));
            next_ = static_cast<char*>(blocks_.back()), left_ = kBlock;
        }
        void* p = next_;
        next_ += bytes, left_ -= bytes;
        return p;
    }

private:
    static constexpr size_t kBlock = size_t(64) << 10;
    vector<void*> blocks_;
    char* next_ = nullptr;
    size_t left_ = 0;
};

// The arena of the chunk this thread prepares (ArenaScope), or NULL.
thread_local ChartArena* t_arena = nullptr;

struct ArenaScope {
    explicit ArenaScope(ChartArena& a) { t_arena = &a; }
    ~ArenaScope() { t_arena = nullptr; }
    ArenaScope(const ArenaScope&) = delete;
    ArenaScope& operator=(const ArenaScope&) = delete;
};

// The charts' arrays: from the thread's arena when it has one, else the heap
// (the library's hook). A 16-byte header says which, so that any array frees
// correctly whoever made it: arena blocks are freed with their arena, which
// outlives the charts (pack_footprints).
template <class T>
struct ArenaAllocator {
    using value_type = T;
    static constexpr size_t kHeader = 16;  // keeps the arrays 16-byte aligned
    ArenaAllocator() noexcept = default;
    template <class U>
    ArenaAllocator(const ArenaAllocator<U>&) noexcept {}
    T* allocate(size_t n) {
        static_assert(alignof(T) <= kHeader, "arena arrays are 16-byte aligned");
        if (n > (size_t(-1) - 2 * kHeader) / sizeof(T)) throw std::bad_alloc();
        const size_t bytes = (n * sizeof(T) + kHeader + 15) & ~size_t(15);
        void* p = t_arena ? t_arena->get(bytes) : nullptr;
        const bool heap = p == nullptr;
        if (heap) p = iseam::allocate(bytes);
        *static_cast<unsigned char*>(p) = heap;
        return reinterpret_cast<T*>(static_cast<char*>(p) + kHeader);
    }
    void deallocate(T* p, size_t) noexcept {
        char* base = reinterpret_cast<char*>(p) - kHeader;
        if (*reinterpret_cast<unsigned char*>(base)) iseam::deallocate(base);
    }
};
template <class T, class U>
bool operator==(const ArenaAllocator<T>&, const ArenaAllocator<U>&) noexcept { return true; }
template <class T, class U>
bool operator!=(const ArenaAllocator<T>&, const ArenaAllocator<U>&) noexcept { return false; }

template <class T>
using chart_vector = std::vector<T, ArenaAllocator<T>>;

// A set of texels in rows: row y holds runs[start[y]] .. runs[start[y + 1] - 1],
// sorted, disjoint and not touching.
struct RunRows {
    uint32_t w = 0, h = 0;
    chart_vector<uint32_t> start;
    chart_vector<Run> runs;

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

// The same set turned by a half turn: (x, y) -> (w - 1 - x, h - 1 - y).
RunRows half_turned(const RunRows& s) {
    RunRows o;
    o.w = s.w, o.h = s.h;
    o.start.assign(size_t(s.h) + 1, 0);
    o.runs.reserve(s.runs.size());
    for (uint32_t y = 0; y < s.h; ++y) {
        const uint32_t src = s.h - 1 - y;
        for (uint32_t k = s.start[src + 1]; k-- > s.start[src];)
            o.runs.push_back({s.w - s.runs[k].b, s.w - s.runs[k].a});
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
    vector<Run> buf;
    for (uint32_t t = 0; t < o.h; ++t) {
        buf.clear();
        // Source row r covers rows [r, r + 2p] of the grown frame, column c covers [c, c + 2p].
        const uint32_t r0 = t >= 2 * p ? t - 2 * p : 0, r1 = std::min(t + 1, s.h);
        for (uint32_t r = r0; r < r1; ++r)
            for (uint32_t k = s.start[r]; k < s.start[r + 1]; ++k) buf.push_back({s.runs[k].a, s.runs[k].b + 2 * p});
        std::sort(buf.begin(), buf.end(),
                  [](const Run& x, const Run& y) { return x.a < y.a || (x.a == y.a && x.b < y.b); });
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
constexpr int kBands = 6;  // band b: 2^b rows

// Block heights of the eroded tests (coarsest first): the test shape eroded
// downwards by B rows (its texels present in B consecutive rows) lies inside
// the shape put at any of B consecutive rows, so if it fits nowhere at row y,
// the shape fits nowhere in rows y .. y + B - 1.
constexpr uint32_t kErosions[] = {16, 4};
// A shape gets the erosion by B rows only when it is at least this many
// times B rows tall: a shorter one's eroded test costs a search of its own
// per B rows and rarely skips them (random facet levels: tens of thousands
// of charts of a few texels, whose placement the erosions slowed by 10 %).
constexpr uint32_t kErosionMinRows = 4;

// Rows tested together against the atlas, `dy` rows above the candidate row.
struct Probe {
    RunRows rows;
    uint32_t dy = 0;
    struct Row {
        uint32_t row;           // a non-empty row
        uint32_t level, shift;  // of its longest run: read level `level`'s word mask from word `shift` on
        bool two;               // the run starts inside a word: its window also reaches the next word
    };
    chart_vector<Row> order;  // longest run first (ties: lower row)
};

// One quarter turn of one chart.
struct Shape {
    RunRows raw;                   // the footprint, at (padding, padding) inside test; empty when padding == 0
    chart_vector<uint32_t> need;  // per band, per test row (kBands rows of test().h; see kBands)
    std::array<uint32_t, kBands> key{};  // per band: the lowest row with the largest need
    Probe exact;                   // the footprint dilated by the padding: what must be free
    chart_vector<std::pair<uint32_t, Probe>> eroded;  // (B, test eroded by B rows), see kErosions
    uint32_t raw_w = 0, raw_h = 0;
    int64_t min_i = 0, min_j = 0;  // the turned chart index that lands on raw column 0, row 0
    bool usable = false;           // allowed and not the same shape as a smaller turn

    const RunRows& test() const { return exact.rows; }
    const uint32_t* need_of(int b) const { return need.data() + size_t(b) * test().h; }
    uint32_t largest_need(int b) const { return need_of(b)[key[b]]; }
    const RunRows& blit() const { return raw.h ? raw : test(); }
};

struct Chart {
    std::array<Shape, 4> turn;
    uint64_t texels = 0;       // footprint texels
    uint64_t test_texels = 0;  // with padding
    uint32_t side = 0;         // longer bounding-box side
    bool empty = true;
};

// Row y of the result: the AND of rows y and y + gap of s (rows y + gap < s.h).
RunRows and_rows(const RunRows& s, uint32_t gap) {
    RunRows o;
    o.w = s.w, o.h = s.h > gap ? s.h - gap : 0;
    o.start.assign(size_t(o.h) + 1, 0);
    o.runs.reserve(s.runs.size());
    for (uint32_t y = 0; y < o.h; ++y) {
        uint32_t i = s.start[y], j = s.start[y + gap];
        const uint32_t ie = s.start[y + 1], je = s.start[y + gap + 1];
        while (i < ie && j < je) {
            const Run x = s.runs[i], z = s.runs[j];
            const uint32_t a = std::max(x.a, z.a), b = std::min(x.b, z.b);
            if (a < b) o.runs.push_back({a, b});
            if (x.b < z.b) ++i;
            else ++j;
        }
        o.start[y + 1] = uint32_t(o.runs.size());
    }
    return o;
}

Probe probe_of(RunRows rows, uint32_t dy) {
    Probe p;
    p.dy = dy;
    vector<uint32_t> longest(rows.h, 0), count(size_t(rows.w) + 2, 0);
    for (uint32_t y = 0; y < rows.h; ++y) {
        for (uint32_t k = rows.start[y]; k < rows.start[y + 1]; ++k)
            longest[y] = std::max(longest[y], rows.runs[k].b - rows.runs[k].a);
        if (longest[y]) ++count[rows.w - longest[y] + 1];
    }
    // Counting sort: longest first, ties by row.
    for (uint32_t v = 0; v <= rows.w; ++v) count[v + 1] += count[v];
    p.order.resize(count[rows.w + 1]);
    for (uint32_t y = 0; y < rows.h; ++y)
        if (longest[y]) p.order[count[rows.w - longest[y]]++].row = y;
    for (Probe::Row& o : p.order) {
        const Run* best = nullptr;
        for (uint32_t k = rows.start[o.row]; k < rows.start[o.row + 1]; ++k)
            if (!best || rows.runs[k].b - rows.runs[k].a > best->b - best->a) best = &rows.runs[k];
        o.level = floor_log2(best->b - best->a), o.shift = best->a >> 6, o.two = (best->a & 63) != 0;
    }
    p.rows = std::move(rows);
    return p;
}

void finish_shape(Shape& s, RunRows raw, uint32_t padding) {
    s.raw_w = raw.w, s.raw_h = raw.h;
    RunRows test;
    if (padding) {
        test = dilated(raw, padding);
        s.raw = std::move(raw);
    } else {
        test = std::move(raw);
    }
    const uint32_t h = test.h;
    s.need.assign(size_t(kBands) * h, 0);
    auto need = [&](uint32_t b, uint32_t y) -> uint32_t& { return s.need[size_t(b) * h + y]; };
    // band: row y is the AND of test rows y .. y + rows - 1.
    RunRows band;
    chart_vector<std::pair<uint32_t, Probe>> eroded;
    for (uint32_t b = 0, rows = 1; b < uint32_t(kBands) && rows <= h; ++b, rows *= 2) {
        const RunRows& cur = b ? band : test;
        for (uint32_t y = 0; y < cur.h; ++y)
            for (uint32_t k = cur.start[y]; k < cur.start[y + 1]; ++k)
                need(b, y) = std::max(need(b, y), cur.runs[k].b - cur.runs[k].a);
        if (rows > 1 && !cur.runs.empty() && h >= kErosionMinRows * rows &&
            std::find(std::begin(kErosions), std::end(kErosions), rows) != std::end(kErosions))
            eroded.emplace_back(rows, probe_of(cur, rows - 1));
        if (2 * rows <= h) band = and_rows(cur, rows);
    }
    for (int b = 0; b < kBands; ++b)
        for (uint32_t y = 0; y < h; ++y)
            if (need(uint32_t(b), y) > need(uint32_t(b), s.key[b])) s.key[b] = y;
    std::sort(eroded.begin(), eroded.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
    s.eroded = std::move(eroded);
    s.exact = probe_of(std::move(test), 0);
}

// The set s turned by a quarter turn: texel (x, y) goes to (s.h - 1 - y, x).
// Sweeps the rows of s from the top down (the new columns left to right) and
// opens or closes a run of new row x where x enters or leaves the coverage, so
// the cost follows the runs of both sets, not their texels.
RunRows quarter_turned(const RunRows& s) {
    RunRows o;
    o.w = s.h, o.h = s.w;
    vector<uint32_t> open(s.w, UINT32_MAX);
    struct Piece {
        uint32_t row;
        Run run;
    };
    vector<Piece> pieces;
    // x in the runs [pa, pe) but not in [qa, qe): calls fn(x).
    auto minus = [&](const Run* pa, const Run* pe, const Run* qa, const Run* qe, auto fn) {
        for (; pa < pe; ++pa) {
            uint32_t x = pa->a;
            while (qa < qe && qa->b <= x) ++qa;
            for (const Run* q = qa; x < pa->b; ++q) {
                const uint32_t stop = q < qe ? std::min(pa->b, q->a) : pa->b;
                for (; x < stop; ++x) fn(x);
                if (q >= qe) break;
                x = std::max(x, q->b);
            }
        }
    };
    const Run* none = nullptr;
    const Run *prev_a = none, *prev_e = none;
    for (uint32_t k = 0; k <= s.h; ++k) {
        const uint32_t column = k;  // new column k is old row s.h - 1 - k
        const Run *cur_a = none, *cur_e = none;
        if (k < s.h) {
            const uint32_t y = s.h - 1 - k;
            cur_a = s.runs.data() + s.start[y], cur_e = s.runs.data() + s.start[y + 1];
        }
        minus(prev_a, prev_e, cur_a, cur_e, [&](uint32_t x) {
            pieces.push_back({x, {open[x], column}});
            open[x] = UINT32_MAX;
        });
        minus(cur_a, cur_e, prev_a, prev_e, [&](uint32_t x) { open[x] = column; });
        prev_a = cur_a, prev_e = cur_e;
    }
    // Pieces of one row came in column order: a stable counting sort by row.
    o.start.assign(size_t(o.h) + 1, 0);
    for (const Piece& p : pieces) ++o.start[p.row + 1];
    for (uint32_t y = 0; y < o.h; ++y) o.start[y + 1] += o.start[y];
    o.runs.resize(pieces.size());
    vector<uint32_t> fill(o.start.begin(), o.start.end() - 1);
    for (const Piece& p : pieces) o.runs[fill[p.row]++] = p.run;
    return o;
}

// The four turns of a footprint (DESIGN §2: R (i, j) = (-j, i)). With the
// bounding box [i0, i1] x [j0, j1]: R^0 puts (i, j) at column i - i0, row j - j0;
// R^1 at column j1 - j, row i - i0; R^2 and R^3 are R^0 and R^1 half turned.
Chart chart_of(const SpanFootprint& fp, size_t index, const PackOptions& o) {
    Chart c;
    if (fp.empty()) return c;
    c.empty = false;
    int64_t i0 = INT64_MAX, i1 = INT64_MIN;
    const int64_t j0 = fp.front().j, j1 = fp.back().j;
    for (const Span& s : fp) i0 = std::min<int64_t>(i0, s.a), i1 = std::max<int64_t>(i1, s.b);
    const uint64_t w = uint64_t(i1 - i0 + 1), h = uint64_t(j1 - j0 + 1);
    // Larger than any atlas: refuse before sizing anything by it.
    const uint64_t limit = std::max<uint64_t>(o.max_size, std::max(o.fixed_width, o.fixed_height));
    ISEAM_CHECK(std::max(w, h) <= limit, ISEAM_STATUS_LIMIT_EXCEEDED,
                "chart %zu spans %llux%llu texels, more than the maximum size %llu", index, (unsigned long long)w,
                (unsigned long long)h, (unsigned long long)limit);
    RunRows r0;
    r0.w = uint32_t(w), r0.h = uint32_t(h);
    r0.start.assign(size_t(h) + 1, 0);
    r0.runs.reserve(fp.size());
    for (const Span& s : fp) {
        ++r0.start[size_t(s.j - j0) + 1];
        r0.runs.push_back({uint32_t(s.a - i0), uint32_t(s.b - i0 + 1)});
    }
    for (uint32_t y = 0; y < r0.h; ++y) r0.start[y + 1] += r0.start[y];
    c.texels = r0.texels();
    c.side = uint32_t(std::max(w, h));
    // Turns that give the same texel set as a smaller one are not used, and
    // not prepared.
    std::array<RunRows, 4> rows;
    rows[0] = std::move(r0);
    if (o.rotate) {
        rows[1] = quarter_turned(rows[0]);
        rows[2] = half_turned(rows[0]);
        rows[3] = half_turned(rows[1]);
    }
    c.turn[0].min_i = i0, c.turn[0].min_j = j0;
    c.turn[1].min_i = -j1, c.turn[1].min_j = i0;
    c.turn[2].min_i = -i1, c.turn[2].min_j = -j1;
    c.turn[3].min_i = j0, c.turn[3].min_j = -i1;
    for (int r = 0; r < (o.rotate ? 4 : 1); ++r) {
        bool seen = false;
        for (int q = 0; q < r && !seen; ++q) seen = c.turn[q].usable && rows[q] == rows[r];
        c.turn[r].usable = !seen;
    }
    for (int r = 3; r >= 0; --r)
        if (c.turn[r].usable) finish_shape(c.turn[r], std::move(rows[r]), o.padding);
    c.test_texels = c.turn[0].test().texels();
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
// the top of the file), grown upwards on demand, and per band (kBands) the
// OR of each row's band and its longest free run.
class Bitmap {
public:
    // rows_hint: the rows the strip is expected to reach. Their storage is
    // reserved at once (untouched pages cost no memory), so growing the
    // bitmap row by row copies nothing until it passes the hint.
    Bitmap(uint32_t width, uint32_t levels, uint32_t rows_hint)
        : width_(width), words_((width + 63) / 64), stride_(words_ + 1), levels_(levels), masks_((words_ + 63) / 64),
          rows_hint_(rows_hint) {
        // The word mask of an empty row: a bit per word.
        empty_mask_.assign(masks_, 0);
        for (uint32_t w = 0; w < words_; ++w) empty_mask_[w >> 6] |= u64(1) << (w & 63);
    }

    void ensure_rows(uint32_t rows) {
        if (rows <= rows_) return;
        if (level_.empty()) {
            const size_t hint = std::max<size_t>(rows, rows_hint_);
            level_.resize(levels_);
            open_.resize(levels_);
            for (uint32_t k = 0; k < levels_; ++k) level_[k].reserve(hint * stride_), open_[k].reserve(hint * masks_);
            for (int b = 1; b < kBands; ++b) band_[b].reserve(hint * stride_);
        }
        for (uint32_t k = 0; k < levels_; ++k) {
            level_[k].resize(size_t(rows) * stride_, 0);
            open_[k].resize(size_t(rows) * masks_);
            for (size_t r = rows_; r < rows; ++r)
                std::copy(empty_mask_.begin(), empty_mask_.end(), open_[k].begin() + r * masks_);
        }
        scratch_.resize(size_t(masks_) + 1);
        for (int b = 1; b < kBands; ++b) band_[b].resize(size_t(rows) * stride_, 0);
        for (int b = 0; b < kBands; ++b) {
            free_[b].resize(rows, width_);
            free_at_[b].resize(rows, 0);
            blocks_[b].resize((size_t(rows) + 63) / 64, 0);
            for (size_t k = rows_ / 64; k < blocks_[b].size(); ++k) blocks_[b][k] = width_;  // new rows are empty
        }
        rows_ = rows;
    }

    // Smallest row >= y whose band b has a free run of at least need (rows
    // past the allocated ones are empty).
    uint32_t next_row(int b, uint32_t y, uint32_t need) const {
        const vector<uint32_t>& f = free_[b];
        const vector<uint32_t>& blocks = blocks_[b];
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

    // Cheap necessary condition for s at row y (see kBands), widest bands first.
    bool rows_may_fit(const Shape& s, uint32_t y) const {
        for (int b = kBands - 1; b >= 0; --b) {
            const uint32_t* f = &free_[b][y];
            const uint32_t* need = s.need_of(b);
            for (uint32_t cy = 0; cy < s.test().h; ++cy)
                if (f[cy] < need[cy]) return false;
        }
        return true;
    }

    // Leftmost column x in [0, xmax] where probe pr put at (x, y + pr.dy)
    // meets no occupied bit, or -1. Requires those rows allocated.
    //
    // Two steps. Word level: x can lie in word q only if, for every row, the
    // row's longest run fits in a free window that starts within 64 columns of
    // 64q + a, i.e. its level has a word there that is not all occupied (the
    // `open_` masks: one AND of a mask per chart row). Bit level: the exact test
    // of the surviving words, rows in probe order, stopping at a full mask.
    int64_t leftmost(const Probe& pr, uint32_t y, uint32_t xmax) const {
        const RunRows& t = pr.rows;
        y += pr.dy;
        const uint32_t last = xmax >> 6;
        u64* cand = scratch_.data();
        for (uint32_t m = 0; m < masks_; ++m) {
            const uint32_t lo = 64 * m;
            cand[m] = last < lo ? 0 : last - lo >= 63 ? kAll : (u64(2) << (last - lo)) - 1;
        }
        cand[masks_] = 0;
        const uint32_t top_level = levels_ - 1;
        for (const Probe::Row& wp : pr.order) {
            const u64* open = &open_[std::min(wp.level, top_level)][(size_t(y) + wp.row) * masks_];
            u64 any = 0;
            for (uint32_t m = 0; m < masks_; ++m) {
                // Bit q of the result: word q + shift (or + shift + 1 when two) is open.
                u64 v = mask_bits(open, m * 64 + wp.shift);
                if (wp.two) v |= mask_bits(open, m * 64 + wp.shift + 1);
                any |= (cand[m] &= v);
            }
            if (!any) return -1;
        }
        for (uint32_t m = 0; m < masks_; ++m) {
            for (u64 c = cand[m]; c; c &= c - 1) {
                const uint32_t base = 64 * (64 * m + uint32_t(count_trailing_zeros(c)));
                u64 f = 0;  // bit x - base: column x collides
                if (base + 63 > xmax) f = kAll << (xmax - base + 1);
                for (size_t n = 0; n < pr.order.size() && f != kAll; ++n) {
                    const uint32_t cy = pr.order[n].row;
                    const size_t row = (size_t(y) + cy) * stride_;
                    for (uint32_t k = t.start[cy]; k < t.start[cy + 1]; ++k) {
                        const Run run = t.runs[k];
                        uint32_t lv = floor_log2(run.b - run.a);
                        if (lv < levels_) {
                            const u64* d = &level_[lv][row];
                            f |= bits_at(d, base + run.a) | bits_at(d, base + run.b - (1u << lv));
                        } else {
                            // Longer than the widest level: cover it in overlapping windows.
                            lv = top_level;
                            const u64* d = &level_[lv][row];
                            const uint32_t span = 1u << lv;
                            for (uint32_t a = run.a;; a += span) {
                                const uint32_t at = std::min(a, run.b - span);
                                f |= bits_at(d, base + at);
                                if (at + span >= run.b) break;
                            }
                        }
                    }
                }
                if (f != kAll) return int64_t(base) + count_trailing_zeros(~f);
            }
        }
        return -1;
    }

    // Marks t's texels at (x, y) occupied (rows y .. y + t.h - 1 allocated);
    // they must be free. Updates the levels, word masks, bands and free runs
    // where they changed.
    void blit(const RunRows& t, uint32_t x, uint32_t y) {
        uint32_t c0 = UINT32_MAX, c1 = 0;
        for (uint32_t cy = 0; cy < t.h; ++cy) {
            if (t.start[cy] == t.start[cy + 1]) continue;
            u64* row = &level_[0][size_t(y + cy) * stride_];
            for (uint32_t k = t.start[cy]; k < t.start[cy + 1]; ++k) set_bits(row, x + t.runs[k].a, x + t.runs[k].b);
            const uint32_t r0 = x + t.runs[t.start[cy]].a, r1 = x + t.runs[t.start[cy + 1] - 1].b;
            for (uint32_t w = r0 >> 6; w <= (r1 - 1) >> 6; ++w) refresh_mask(y + cy, 0, w, row[w]);
            update_levels(y + cy, r0, r1);
            refresh_free(0, y + cy, row, r0, r1);
            c0 = std::min(c0, r0), c1 = std::max(c1, r1);
        }
        if (c1 == 0) return;
        // Band b's OR rows where they changed: OR of two rows of band b - 1.
        const uint32_t y1 = y + t.h;
        const uint32_t w0 = c0 >> 6, w1 = (c1 - 1) >> 6;
        for (int b = 1; b < kBands; ++b) {
            const uint32_t half = 1u << (b - 1), reach = (1u << b) - 1;
            for (uint32_t r = y >= reach ? y - reach : 0; r < y1; ++r) {
                u64* o = &band_[b][size_t(r) * stride_];
                const u64* x0 = band_row(b - 1, r);
                if (r + half < rows_) {
                    const u64* x1 = band_row(b - 1, r + half);
                    for (uint32_t w = w0; w <= w1; ++w) o[w] = x0[w] | x1[w];
                } else {
                    for (uint32_t w = w0; w <= w1; ++w) o[w] = x0[w];
                }
                refresh_free(b, r, o, c0, c1);
            }
        }
        for (int b = 0; b < kBands; ++b) {
            const uint32_t reach = (1u << b) - 1, from = y >= reach ? y - reach : 0;
            for (uint32_t k = from / 64; k <= (y1 - 1) / 64 && k < blocks_[b].size(); ++k) {
                uint32_t m = 0;
                for (uint32_t r = 64 * k; r < std::min(rows_, 64 * k + 64); ++r) m = std::max(m, free_[b][r]);
                blocks_[b][k] = m;
            }
        }
    }

private:
    const u64* band_row(int b, uint32_t r) const {
        return &(b ? band_[b] : level_[0])[size_t(r) * stride_];
    }

    // 64 bits of a word mask from bit s on (0 past its end).
    u64 mask_bits(const u64* mask, uint32_t s) const {
        const uint32_t m = s >> 6, o = s & 63;
        if (m >= masks_) return 0;
        u64 v = mask[m] >> o;
        if (o && m + 1 < masks_) v |= mask[m + 1] << (64 - o);
        return v;
    }

    // Word w of level k of row r changed: its bit in the row's word mask.
    void refresh_mask(uint32_t r, uint32_t k, uint32_t w, u64 word) {
        u64& m = open_[k][size_t(r) * masks_ + (w >> 6)];
        const u64 bit = u64(1) << (w & 63);
        m = word == kAll ? m & ~bit : m | bit;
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
    void update_levels(uint32_t r, uint32_t c0, uint32_t c1) {
        for (uint32_t k = 1; k < levels_; ++k) {
            const uint32_t span = 1u << (k - 1), reach = (1u << k) - 1;
            const uint32_t lo = (c0 > reach ? c0 - reach : 0) >> 6, hi = (c1 - 1) >> 6;
            const u64* prev = &level_[k - 1][size_t(r) * stride_];
            u64* cur = &level_[k][size_t(r) * stride_];
            for (uint32_t w = lo; w <= hi; ++w) {
                cur[w] = prev[w] | bits_at_bounded(prev, 64 * w + span, words_);
                refresh_mask(r, k, w, cur[w]);
            }
        }
    }

    // Columns [c0, c1) of row r of band b got occupied: its longest free run
    // changes only if it met them (free runs elsewhere did not change).
    void refresh_free(int b, uint32_t r, const u64* row, uint32_t c0, uint32_t c1) {
        const uint32_t a = free_at_[b][r], e = a + free_[b][r];
        if (e <= c0 || a >= c1) return;
        free_[b][r] = longest_free_run(row, free_at_[b][r]);
    }

    // The longest run of free columns of a row, and where it starts (the first such run).
    uint32_t longest_free_run(const u64* row, uint32_t& at) const {
        uint32_t best = 0, cur = 0;
        at = 0;
        for (uint32_t w = 0; w < words_; ++w) {
            u64 v = row[w];
            const uint32_t valid = std::min<uint32_t>(64, width_ - 64 * w);
            if (valid < 64) v |= kAll << valid;
            if (v == 0) {
                cur += 64;
                continue;
            }
            if (v == kAll) {
                if (cur > best) best = cur, at = 64 * w - cur;
                cur = 0;
                continue;
            }
            uint32_t pos = 0;
            while (pos < 64) {
                const u64 s = v >> pos;
                if (!(s & 1)) {
                    const uint32_t z = s ? uint32_t(count_trailing_zeros(s)) : 64 - pos;
                    cur += z, pos += z;
                } else {
                    if (cur > best) best = cur, at = 64 * w + pos - cur;
                    cur = 0;
                    pos += uint32_t(count_trailing_zeros(~s));
                }
            }
        }
        if (cur > best) best = cur, at = width_ - cur;
        return best;
    }

    uint32_t width_, words_, stride_, levels_, masks_;
    uint32_t rows_ = 0;
    vector<vector<u64>> level_;  // [level][row][word]: level 0 = occupancy
    std::array<vector<u64>, kBands> band_;  // b >= 1: [row][word], OR of rows row .. row + 2^b - 1
    std::array<vector<uint32_t>, kBands> free_;    // per band and row: longest free run
    std::array<vector<uint32_t>, kBands> free_at_; // and its first column
    std::array<vector<uint32_t>, kBands> blocks_;  // per band and 64 rows: the largest free_
    vector<vector<u64>> open_;  // [level][row][masks_]: bit w set when word w of the level is not all ones
    vector<u64> empty_mask_;  // open_ of an empty row
    size_t rows_hint_;
    mutable vector<u64> scratch_;  // leftmost's candidate words
};

constexpr uint32_t kHoleRows = 16, kHoleTries = 16;
constexpr double kHoleShrink = 0.75;
// Split packing (pack_charts): from PackOptions::split_from charts, in this many parts.
constexpr uint32_t kSplitParts = 2;

struct Spot {
    uint32_t x = 0, y = 0;  // test shape's corner in the bitmap (= the raw footprint's in the atlas)
    int r = 0;
};

struct Strip {
    bool complete = false;
    size_t placed = 0;                    // charts placed (all of them when complete)
    uint32_t used_width = 0, height = 0;  // atlas texels covered by the footprints
    vector<Spot> spot;
};

// Packs the charts in order into a strip `width` texels wide. Stops early
// (complete = false) as soon as hopeless(used width, height) says the result
// cannot win. `tick` is called after each chart.
Strip pack_strip(const vector<Chart>& charts, const vector<uint32_t>& order, uint32_t width,
                 uint32_t padding, uint32_t levels, uint32_t rows_hint, FunctionRef<bool(uint32_t, uint32_t)> hopeless,
                 FunctionRef<void()> tick) {
    Strip out;
    out.spot.resize(charts.size());
    const uint32_t p = padding, wb = width + 2 * p;  // bitmap column = atlas column + p, row likewise
    Bitmap bm(wb, levels, rows_hint);
    // Hole memory (a heuristic, the one inexact step of the search): a block of
    // kHoleRows atlas rows that kHoleTries charts in a row passed over (placed
    // higher up) is skipped by charts with more than kHoleShrink times the
    // texels of the last of them. Without it every small chart would test every
    // near-miss hole of the whole atlas again; sizes only fall, so each block
    // is retried a few times per size class.
    vector<uint64_t> hole_cap;     // per block: charts with more texels skip it
    vector<uint32_t> hole_misses;  // per block: charts in a row that passed over it
    uint32_t top = 0;  // atlas rows [0, top) hold every footprint so far
    for (uint32_t c : order) {
        const Chart& ch = charts[c];
        uint32_t tallest = 0;
        for (const Shape& s : ch.turn)
            if (s.usable) tallest = std::max(tallest, s.test().h);
        // Rows at or above top + p are empty, so every chart fits at y = top + p.
        bm.ensure_rows(top + p + tallest + 1);
        if (hole_cap.size() < (top + p + tallest) / kHoleRows + 1) {
            hole_cap.resize((top + p + tallest) / kHoleRows + 1, UINT64_MAX);
            hole_misses.resize(hole_cap.size(), 0);
        }
        auto skip_holes = [&](uint32_t y) {
            while (y / kHoleRows < hole_cap.size() && ch.texels > hole_cap[y / kHoleRows])
                y = (y / kHoleRows + 1) * kHoleRows;
            return y;
        };
        bool found = false;
        uint64_t best_e = 0;
        Spot best;
        for (int r = 0; r < 4; ++r) {
            const Shape& s = ch.turn[r];
            if (!s.usable || s.test().w > wb) continue;
            const uint32_t xmax = wb - s.test().w;
            // Placements at or past y can still win (monotone in y).
            auto allowed = [&](uint32_t y) {
                const uint64_t e = std::max<uint64_t>(top, uint64_t(y) + s.raw_h);
                return !found || e < best_e || (e == best_e && y <= best.y);
            };
            // The lowest row at or after y that passes every band filter and
            // the hole memory.
            auto band_next = [&](uint32_t y) {
                for (;;) {
                    uint32_t next = skip_holes(y);
                    for (int b = 0; b < kBands; ++b) {
                        const uint32_t need = s.largest_need(b);
                        if (need) next = std::max(next, bm.next_row(b, next + s.key[b], need) - s.key[b]);
                    }
                    if (next == y) return y;
                    y = next;
                }
            };
            // Lowest y in [y0, y1) where s fits, with its leftmost x; erosion
            // level `level` and finer.
            // (a generic lambda that receives itself: recursion without std::function)
            auto find = [&](auto& self, size_t level, uint32_t y0, uint32_t y1, Spot& at) -> bool {
                if (level == s.eroded.size()) {
                    for (uint32_t y = y0; y < y1 && allowed(y);) {
                        const uint32_t next = band_next(y);
                        if (next != y) {
                            y = next;
                            continue;
                        }
                        if (bm.rows_may_fit(s, y)) {
                            const int64_t x = bm.leftmost(s.exact, y, xmax);
                            if (x >= 0) {
                                at = {uint32_t(x), y, r};
                                return true;
                            }
                        }
                        ++y;
                    }
                    return false;
                }
                const uint32_t rows = s.eroded[level].first;
                for (uint32_t y = band_next(y0); y < y1 && allowed(y); y = band_next(y + rows)) {
                    if (bm.leftmost(s.eroded[level].second, y, xmax) < 0) continue;
                    if (self(self, level + 1, y, uint32_t(std::min<uint64_t>(y1, uint64_t(y) + rows)), at)) return true;
                }
                return false;
            };
            Spot at;
            if (find(find, 0, 0, UINT32_MAX, at)) {
                const uint64_t e = std::max<uint64_t>(top, uint64_t(at.y) + s.raw_h);
                if (!found || e < best_e || (e == best_e && (at.y < best.y || (at.y == best.y && at.x < best.x)))) {
                    found = true;
                    best_e = e;
                    best = at;
                }
            }
        }
        ISEAM_CHECK(found, ISEAM_STATUS_INTERNAL_ERROR, "packer found no place for chart %u in a strip %u wide", c,
                    width);
        const Shape& s = ch.turn[best.r];
        bm.blit(s.blit(), best.x + p, best.y + p);  // the footprint sits p texels inside its test shape
        out.spot[c] = best;
        const uint32_t placed_block = best.y / kHoleRows;
        for (uint32_t k = 0; k < placed_block; ++k)
            if (ch.texels <= hole_cap[k] && ++hole_misses[k] >= kHoleTries) {
                hole_cap[k] = uint64_t(double(ch.texels) * kHoleShrink);
                hole_misses[k] = 0;
            }
        hole_misses[placed_block] = 0;
        top = uint32_t(best_e);
        out.used_width = std::max(out.used_width, best.x + s.raw_w);
        out.height = top;
        ++out.placed;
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

FootprintPacking pack_charts(const vector<Chart>& charts, const PackOptions& o, const Progress* progress) {
    const bool fixed = o.fixed_width && o.fixed_height;
    ISEAM_CHECK((o.fixed_width == 0) == (o.fixed_height == 0), ISEAM_STATUS_INVALID_ARGUMENT,
                "packing: fixed_width and fixed_height must be both zero or both nonzero (%u, %u)", o.fixed_width,
                o.fixed_height);
    ISEAM_CHECK(o.max_size >= 1 && o.max_size <= ISEAM_MAX_ATLAS_SIDE, ISEAM_STATUS_INVALID_ARGUMENT,
                "packing: max_size %u out of range [1, %u]", o.max_size, ISEAM_MAX_ATLAS_SIDE);
    ISEAM_CHECK(o.padding <= 4096, ISEAM_STATUS_INVALID_ARGUMENT, "packing: padding %u is too large (at most 4096)",
                o.padding);
    // The largest sides the result may have.
    const uint32_t lim_w = fixed ? o.fixed_width : o.power_of_two ? prev_pow2(o.max_size) : o.max_size;
    const uint32_t lim_h = fixed ? o.fixed_height : lim_w;

    FootprintPacking result;
    result.placed.assign(charts.size(), ChartPlacement{});
    vector<uint32_t> order;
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
            longest = std::max(longest, s.largest_need(0));
        }
        ISEAM_CHECK(narrowest != UINT32_MAX, ISEAM_STATUS_LIMIT_EXCEEDED,
                    "chart %u spans %ux%u texels, which does not fit %s %ux%u%s", c, ch.turn[0].raw_w,
                    ch.turn[0].raw_h, fixed ? "the fixed atlas size" : "the maximum size", lim_w, lim_h,
                    o.rotate ? " in any quarter turn" : " (chart rotation is off)");
        min_width = std::max(min_width, narrowest);
    }
    // Two orders: most texels first (ties: the longer side, then the chart
    // index), and largest bounding box first (ties: most texels, then the
    // chart index); the second is tried where trials are cheap.
    vector<uint32_t> by_box = order;
    std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
        if (charts[a].texels != charts[b].texels) return charts[a].texels > charts[b].texels;
        if (charts[a].side != charts[b].side) return charts[a].side > charts[b].side;
        return a < b;
    });
    auto box = [&](uint32_t c) { return uint64_t(charts[c].turn[0].raw_w) * charts[c].turn[0].raw_h; };
    std::sort(by_box.begin(), by_box.end(), [&](uint32_t a, uint32_t b) {
        if (box(a) != box(b)) return box(a) > box(b);
        if (charts[a].texels != charts[b].texels) return charts[a].texels > charts[b].texels;
        return a < b;
    });
    if (order.empty()) {
        const Size s = final_size(1, 1, o);
        result.width = uint32_t(s.w), result.height = uint32_t(s.h);
        return result;
    }
    // Padding is shared between neighbours: count half of each dilation.
    const double area = double(texels) + 0.5 * double(test_texels - texels);

    // OR levels up to the longest run, within a memory budget for the bitmap;
    // `share` of the area goes into the strip (a part of a split, below).
    auto expected_rows = [&](uint32_t width, double share) {  // generous: half the expected utilisation
        return std::min<double>(std::max<double>(width, 2.0 * share * area / width) + 2.0 * o.padding,
                                lim_h + 2.0 * o.padding);
    };
    auto bitmap_words = [&](uint32_t width, uint32_t levels, double share) {
        const double words = std::ceil((width + 2.0 * o.padding) / 64.0) + 1;
        return levels * words * expected_rows(width, share);
    };
    auto levels_for = [&](uint32_t width, double share) {
        const double budget = double(size_t(1) << 28) / 8;  // 256 MiB of words
        // Runs longer than the widest level are tested in several windows:
        // past 2^7 columns the extra reads cost less than the memory levels
        // take (a full bitmap each).
        uint32_t lv = std::min(floor_log2(longest) + 1, 8u);
        while (lv > 1 && bitmap_words(width, lv, share) > budget) --lv;
        return lv;
    };

    // Split packing. Tens of thousands of charts (random facet levels give one
    // per two facets) fill any strip evenly, and one thread placing them took
    // most of such a build. So `order` is dealt, largest first, to kSplitParts
    // lists of about equal padded area (each chart to the list with the least
    // so far; ties: the first), each list is packed into its share of the
    // width, and the parts are set side by side, `padding` apart. The deal
    // depends on the charts alone: the result is the same on any thread count.
    vector<vector<uint32_t>> parts;
    if (o.split_from && !fixed && order.size() >= o.split_from) {
        parts.resize(kSplitParts);
        vector<uint64_t> dealt(kSplitParts, 0);
        for (uint32_t c : order) {
            const size_t k = size_t(std::min_element(dealt.begin(), dealt.end()) - dealt.begin());
            parts[k].push_back(c);
            dealt[k] += charts[c].test_texels;
        }
    }

    const double trials = fixed ? 1 : order.size() <= 200 ? 12 : order.size() <= 1000 ? 4 : 2;  // roughly, see below
    const double total_work = double(order.size()) * trials;
    double done = 0;
    auto tick = [&] {
        done += 1;
        if (progress && (uint64_t(done) & 255) == 0) (*progress)("pack", std::min(0.99, done / total_work));
    };

    // Smaller area, then the smaller longer side (squarer), then narrower.
    auto better = [](const Size& x, const Size& y) {
        if (x.w * x.h != y.w * y.h) return x.w * x.h < y.w * y.h;
        if (std::max(x.w, x.h) != std::max(y.w, y.h)) return std::max(x.w, x.h) < std::max(y.w, y.h);
        return x.w < y.w;
    };
    Strip best, last;
    Size best_size;
    bool have = false;
    vector<std::pair<uint32_t, const vector<uint32_t>*>> tried;
    // Keeps a finished trial if it fits and beats the best so far (earlier
    // trials win ties).
    auto keep = [&](Strip& strip) {
        if (!strip.complete) return;
        const Size s = final_size(strip.used_width, strip.height, o);
        if (!have || better(s, best_size)) {
            have = true;
            best_size = s;
            best = std::move(strip);
        }
    };
    // The final size is at least final_size(used width, height so far) on
    // both sides: a trial stops once it cannot beat `bound`.
    auto hopeless_against = [&](bool bounded, Size bound) {
        return [&o, &better, lim_w, lim_h, bounded, bound](uint32_t uw, uint32_t h) {
            const Size s = final_size(uw, h, o);
            if (h > lim_h || s.w > lim_w || s.h > lim_h) return true;
            return bounded && s.w * s.h >= bound.w * bound.h && !better(s, bound);
        };
    };
    // The width of each part of a split strip `width` wide (0: no split).
    auto split_width = [&](uint32_t width) -> uint32_t {
        if (parts.empty() || width < (kSplitParts - 1) * o.padding) return 0;
        const uint32_t w = (width - (kSplitParts - 1) * o.padding) / kSplitParts;
        return w >= min_width ? w : 0;
    };
    // The parts of a split packed at once, one per thread, each stopped when
    // `hopeless` says so of its own used width and height (lower bounds of
    // the whole's) or another part stopped; progress from the building thread.
    auto pack_split = [&](uint32_t width, FunctionRef<bool(uint32_t, uint32_t)> hopeless) {
        const uint32_t w = split_width(width);
        vector<Strip> strips(parts.size());
        std::atomic<bool> stop{false};
        std::atomic<size_t> placed{0};
        size_t reported = 0;
        const std::thread::id building = std::this_thread::get_id();
        parallel_chunks(parts.size(), parts.size(), o.threads, [&](size_t k, size_t, size_t) {
            auto part_hopeless = [&](uint32_t used, uint32_t height) {
                if (stop.load(std::memory_order_relaxed) || hopeless(used, height)) stop = true;
                return stop.load(std::memory_order_relaxed);
            };
            auto part_tick = [&] {
                const size_t n = placed.fetch_add(1, std::memory_order_relaxed) + 1;
                if (std::this_thread::get_id() != building) return;
                try {
                    for (; reported < n; ++reported) tick();
                } catch (...) {  // cancelled: the other parts stop too
                    stop = true;
                    throw;
                }
            };
            const double share = 1.0 / double(parts.size());
            strips[k] = pack_strip(charts, parts[k], w, o.padding, levels_for(w, share),
                                   uint32_t(expected_rows(w, share)), part_hopeless, part_tick);
        });
        for (; reported < placed; ++reported) tick();
        Strip out;
        out.complete = true;
        out.spot.resize(charts.size());
        uint32_t x0 = 0;  // the part's first atlas column
        for (size_t k = 0; k < parts.size(); ++k) {
            const Strip& part = strips[k];
            out.complete = out.complete && part.complete;
            out.placed += part.placed;
            out.height = std::max(out.height, part.height);
            for (uint32_t c : parts[k]) {
                out.spot[c] = part.spot[c];
                out.spot[c].x += x0;
            }
            if (part.used_width) {
                out.used_width = x0 + part.used_width;
                x0 = out.used_width + o.padding;
            }
        }
        return out;
    };
    // Trials queued by attempt() while `batch` is set run together on the
    // pool, each stopped against the best found before the batch. A trial
    // that a sequential run would stop cannot beat the best it would meet
    // (sizes only grow), so keeping the finished ones in trial order picks
    // the same strip as a sequential run.
    bool batch = false;
    vector<std::pair<uint32_t, const vector<uint32_t>*>> queued;
    // Packs a strip `width` wide in the order `ord` (or queues it).
    auto attempt = [&](uint32_t width, const vector<uint32_t>& ord) {
        width = std::max(min_width, std::min(width, lim_w));
        if (std::find(tried.begin(), tried.end(), std::make_pair(width, &ord)) != tried.end()) return;
        tried.emplace_back(width, &ord);
        const bool split = &ord == &order && split_width(width);
        if (batch && !split) {  // split trials use every thread themselves
            queued.emplace_back(width, &ord);
            return;
        }
        last = split ? pack_split(width, hopeless_against(have, best_size))
                     : pack_strip(charts, ord, width, o.padding, levels_for(width, 1), uint32_t(expected_rows(width, 1)),
                                  hopeless_against(have, best_size), tick);
        keep(last);
    };
    // Bitmaps of the batch's trials exist at once: only small ones run in parallel.
    auto run_batch = [&] {
        batch = false;
        double largest = 0;
        for (const auto& q : queued) largest = std::max(largest, 8 * bitmap_words(q.first, levels_for(q.first, 1), 1));
        const unsigned threads = largest * std::max(1u, o.threads) <= double(256u << 20) ? o.threads : 1;
        vector<Strip> strips(queued.size());
        const auto bounded = hopeless_against(have, best_size);
        parallel_chunks(
            queued.size(), queued.size(), threads,
            [&](size_t k, size_t, size_t) {
                const uint32_t width = queued[k].first;
                strips[k] = pack_strip(charts, *queued[k].second, width, o.padding, levels_for(width, 1),
                                       uint32_t(expected_rows(width, 1)), bounded, [] {});
            },
            [&](size_t finished, size_t all) {
                if (progress) (*progress)("pack", std::min(0.99, (done + double(finished * order.size())) / total_work));
                (void)all;
            });
        done += double(queued.size() * order.size());
        for (Strip& strip : strips) keep(strip);
        queued.clear();
    };
    const uint64_t available = uint64_t(lim_w) * lim_h;
    auto share = [&] { return 100.0 * double(texels) / double(available); };

    if (fixed) {
        ISEAM_CHECK(texels <= available, ISEAM_STATUS_LIMIT_EXCEEDED,
                    "the charts do not fit the fixed atlas size %ux%u (%llu texels): their footprints cover %llu "
                    "texels (%.0f%% of it); lower the scale or enlarge the atlas",
                    lim_w, lim_h, (unsigned long long)available, (unsigned long long)texels, share());
        attempt(o.fixed_width, order);
        if (!have && order.size() <= 1000) attempt(o.fixed_width, by_box);
        ISEAM_CHECK(have, ISEAM_STATUS_LIMIT_EXCEEDED,
                    "the charts do not fit the fixed atlas size %ux%u (%llu texels): their footprints cover %llu "
                    "texels (%.0f%% of it)%s, and the packer ran out of rows after %zu of %zu charts; lower the scale "
                    "or enlarge the atlas",
                    lim_w, lim_h, (unsigned long long)available, (unsigned long long)texels, share(),
                    o.padding ? " before padding" : "", last.placed, order.size());
    } else {
        ISEAM_CHECK(texels <= available, ISEAM_STATUS_LIMIT_EXCEEDED,
                    "the atlas would exceed the maximum size %u: the chart footprints cover %llu texels, more than the "
                    "%ux%u (%llu texels) available; lower the scale or raise the maximum size",
                    o.max_size, (unsigned long long)texels, lim_w, lim_h, (unsigned long long)available);
        // Trial widths. The first is the side of a square of the expected area
        // (utilisation 0.8); its result measures the real utilisation and
        // refines the guess. Few charts pack fast and gain most from more
        // widths; many charts fill any strip evenly, so they get fewer trials.
        const double guess = std::sqrt(area / 0.8);
        const size_t n = order.size();
        const bool few = n <= 200, some = n <= 1000;
        if (o.power_of_two) {
            // W * pow2(H) hardly depends on the power-of-two width W; the
            // smallest W >= the guess keeps the atlas square-ish.
            uint32_t k = 0;
            while (k < 16 && double(1u << k) < guess) ++k;
            attempt(1u << k, order);
            batch = true;
            if (some) {
                if (k > 0) attempt(1u << (k - 1), order);
                attempt(1u << (k + 1), order);
            }
            if (few)
                for (uint32_t e : {k, k > 0 ? k - 1 : k, k + 1}) attempt(1u << e, by_box);
            run_batch();
        } else {
            attempt(uint32_t(std::ceil(guess)), order);
            if (have) {
                const double measured = std::sqrt(double(best.used_width) * best.height);
                auto width = [&](double f) { return uint32_t(std::ceil(measured * (o.square ? 1 + (f - 1) / 3 : f))); };
                batch = true;
                if (o.square || some) attempt(width(1), order);
                if (some)
                    for (double f : {0.92, 1.08}) attempt(width(f), order);
                if (few) {
                    for (double f : {0.84, 1.16, 0.96, 1.04}) attempt(width(f), order);
                    for (double f : {1.0, 0.92, 1.08, 0.84, 1.16}) attempt(width(f), by_box);
                }
                run_batch();
            }
        }
        // Nothing fitted within max_size: the widest strip allowed is the last
        // chance, in one piece if split in two did not fit (a split costs a
        // little fill).
        if (!have) attempt(lim_w, order);
        if (!have && !parts.empty()) {
            parts.clear();
            tried.clear();
            attempt(lim_w, order);
        }
        ISEAM_CHECK(have, ISEAM_STATUS_LIMIT_EXCEEDED,
                    "the atlas would exceed the maximum size %u: the chart footprints cover %llu texels (%.0f%% of the "
                    "%ux%u available), and even %u wide the packer ran out of rows after %zu of %zu charts; lower the "
                    "scale or raise the maximum size",
                    o.max_size, (unsigned long long)texels, share(), lim_w, lim_h, lim_w, last.placed, order.size());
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

SpanFootprint spans_of(const Footprint& texels) {
    SpanFootprint s;
    s.reserve(texels.size());
    for (const auto& t : texels) s.push_back({t.second, t.first, t.first});
    merge_spans(s);
    return s;
}

FootprintPacking pack_footprints(const vector<Footprint>& footprints, const PackOptions& options,
                                 const Progress& progress) {
    vector<SpanFootprint> spans;
    spans.reserve(footprints.size());
    for (const Footprint& fp : footprints) spans.push_back(spans_of(fp));
    return pack_footprints(spans, options, progress);
}

FootprintPacking pack_footprints(const vector<SpanFootprint>& footprints, const PackOptions& options,
                                 const Progress& progress) {
    // Declared first, the arenas outlive the charts, whose arrays they hold.
    const size_t n = footprints.size(), chunks = chunk_count(n, 256, options.threads);
    vector<std::unique_ptr<ChartArena>> arenas(chunks);
    vector<Chart> charts(n);
    parallel_chunks(
        n, chunks, options.threads,
        [&](size_t chunk, size_t begin, size_t end) {
            arenas[chunk].reset(new ChartArena);
            const ArenaScope scope(*arenas[chunk]);
            for (size_t c = begin; c < end; ++c) charts[c] = chart_of(footprints[c], c, options);
        },
        [&](size_t, size_t) { progress("pack", 0.0); });  // lets a long setup be cancelled
    return pack_charts(charts, options, &progress);
}

}  // namespace iseam
