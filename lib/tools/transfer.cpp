// Transfer between two atlases of one mesh (lib/tools/transfer.hpp).
//
// Per facet, both atlases' chart coordinates (DESIGN §2: u*W - ½ for the
// integer-texel filters, u*W for the centred ones) are snapped to the 2^-21
// dyadic grid, where the build's texel coordinates lie exactly, and the facet's
// map between them is found with integer arithmetic: new = 2^d R^r old + t
// (d >= 0, t whole texels of the new grid) or old = 2^-d R^-r new + t (d < 0, t
// whole texels of the old grid), R the quarter turn. Along each axis the d-fold
// refinement of DESIGN §4.5 gives the old texels and weights of a finer texel,
// and the transpose of that refinement, divided by 2^|d| (its column sum), the
// old texels and weights of a coarser one; the rotation needs no care, since
// every mask is symmetric about its texel. Tensor products, accumulated in
// double, rounded once to the image format as the stitch rounds weighted rows.
#include "tools/transfer.hpp"

#include "error.hpp"
#include "filters.hpp"
#include "half.hpp"
#include "run/pixel_codec.hpp"
#include "run/tables.hpp"
#include "tools/bake.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>

namespace iseam {

namespace {

constexpr int kFracBits = 21;
constexpr int64_t kOne = int64_t(1) << kFracBits;
constexpr int kMaxLevelStep = 8;

struct Vec {
    int64_t x, y;
    bool operator==(const Vec& o) const { return x == o.x && y == o.y; }
};

// R^r v, R the counter-clockwise quarter turn; r taken mod 4.
Vec rot(int r, Vec v) {
    switch (((r % 4) + 4) % 4) {
        case 0: return v;
        case 1: return {-v.y, v.x};
        case 2: return {-v.x, -v.y};
        default: return {v.y, -v.x};
    }
}

Vec scaled(Vec v, int s) { return {v.x * (int64_t(1) << s), v.y * (int64_t(1) << s)}; }

int64_t floor_div(int64_t a, int64_t b) {  // b > 0
    const int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}

// One facet's map between the atlases. d >= 0: new = 2^d R^r old + t;
// d < 0: old = 2^-d R^-r new + t. t in whole texels. point: the facet is a
// single point in both atlases (its texels come from its neighbours).
struct FacetMap {
    int r = 0, d = 0;
    Vec t{0, 0};
    bool point = false;
};

// Fixed-point chart coordinates of every corner (2 per corner, units 2^-21).
vector<int64_t> chart_coords(const Mesh& mesh, uint32_t width, uint32_t height, bool centred, const char* which) {
    vector<int64_t> out(mesh.uvs.size());
    const double size[2] = {double(width), double(height)};
    for (size_t f = 0; f < mesh.facet_count(); ++f)
        for (uint32_t c = mesh.facet_offsets[f]; c < mesh.facet_offsets[f + 1]; ++c)
            for (int a = 0; a < 2; ++a) {
                const double x = mesh.uvs[2 * size_t(c) + a] * size[a];
                ISEAM_CHECK(std::isfinite(x) && std::fabs(x) < 0x1p31, ISEAM_STATUS_INVALID_MESH,
                            "transfer: facet %zu of the %s mesh has the UV %g, not finite or more than 2^31 texels "
                            "from the atlas",
                            f, which, mesh.uvs[2 * size_t(c) + a]);
                out[2 * size_t(c) + a] = int64_t(std::llround(x * double(kOne))) - (centred ? 0 : kOne / 2);
            }
    return out;
}

FacetMap facet_map(size_t f, const Mesh& old_mesh, const vector<int64_t>& P, const vector<int64_t>& Q) {
    const uint32_t c0 = old_mesh.facet_offsets[f], n = old_mesh.facet_size(f);
    auto at = [](const vector<int64_t>& X, uint32_t c) { return Vec{X[2 * size_t(c)], X[2 * size_t(c) + 1]}; };
    const Vec p0 = at(P, c0), q0 = at(Q, c0);
    bool old_point = true, new_point = true;
    for (uint32_t k = 1; k < n; ++k) {
        old_point = old_point && at(P, c0 + k) == p0;
        new_point = new_point && at(Q, c0 + k) == q0;
    }
    FacetMap m;
    if (old_point && new_point) {
        m.point = true;
        return m;
    }
    ISEAM_CHECK(old_point == new_point, ISEAM_STATUS_INVALID_ARGUMENT,
                "transfer: facet %zu is a single point in the %s atlas but not in the %s one: the two UV maps of the "
                "facet are not related by a quarter turn, a power-of-two scale and a shift",
                f, old_point ? "old" : "new", old_point ? "new" : "old");
    for (int d = -kMaxLevelStep; d <= kMaxLevelStep; ++d)
        for (int r = 0; r < 4; ++r) {
            bool ok = true;
            for (uint32_t k = 1; k < n && ok; ++k) {
                const Vec dp{at(P, c0 + k).x - p0.x, at(P, c0 + k).y - p0.y};
                const Vec dq{at(Q, c0 + k).x - q0.x, at(Q, c0 + k).y - q0.y};
                ok = d >= 0 ? scaled(rot(r, dp), d) == dq : rot(r, dp) == scaled(dq, -d);
            }
            if (!ok) continue;
            const Vec base = d >= 0 ? q0 : p0;
            const Vec image = d >= 0 ? scaled(rot(r, p0), d) : scaled(rot(-r, q0), -d);
            const Vec shift{base.x - image.x, base.y - image.y};
            ISEAM_CHECK(shift.x % kOne == 0 && shift.y % kOne == 0, ISEAM_STATUS_INVALID_ARGUMENT,
                        "transfer: facet %zu: its new texels are its old ones turned %d quarter turns and scaled by "
                        "2^%d, but shifted by (%.9g, %.9g) %s texels, not whole texels: the two texel grids do not nest",
                        f, r, d, double(shift.x) / double(kOne), double(shift.y) / double(kOne),
                        d >= 0 ? "new" : "old");
            m.r = r, m.d = d;
            m.t = {shift.x / kOne, shift.y / kOne};
            return m;
        }
    // What the facet's texels do instead: the size ratio of its longest old edge.
    double old_len = 0, new_len = 0;
    for (uint32_t k = 1; k < n; ++k) {
        const double px = double(at(P, c0 + k).x - p0.x), py = double(at(P, c0 + k).y - p0.y);
        const double qx = double(at(Q, c0 + k).x - q0.x), qy = double(at(Q, c0 + k).y - q0.y);
        if (std::hypot(px, py) > old_len) old_len = std::hypot(px, py), new_len = std::hypot(qx, qy);
    }
    const double ratio = old_len > 0 ? new_len / old_len : 0;
    const double nearest = ratio > 0 ? std::exp2(std::round(std::log2(ratio))) : 0;
    if (ratio > 0 && std::fabs(ratio / nearest - 1) > 1e-6)
        fail(ISEAM_STATUS_INVALID_ARGUMENT,
             format("transfer: facet %zu: an old texel spans %.6g new ones, not a power of two, so its texels "
                    "cannot be transferred: the new atlas's base scale must be the old one's times a power of two "
                    "(an automatic scale usually is not: build the new atlas with --scale / scale = the old one's)",
                    f, ratio));
    fail(ISEAM_STATUS_INVALID_ARGUMENT,
         format("transfer: facet %zu: its texel coordinates in the new atlas are not those of the old atlas under a "
                "quarter turn, a scale 2^d (|d| <= %d) and a shift, so its texels cannot be transferred (are both "
                "atlases of the same mesh, with the same filter?)",
                f, kMaxLevelStep));
}

// Old charts: facets joined across edges along which their old UVs agree.
struct Charts {
    vector<uint32_t> parent;
    uint32_t find(uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    }
};

vector<uint32_t> old_charts(const Mesh& mesh, const vector<int64_t>& P) {
    struct Edge {
        uint32_t lo, hi, from, to;  // vertices; corners at its two ends, from -> to along the facet
    };
    vector<Edge> edges;
    edges.reserve(mesh.corner_count());
    for (size_t f = 0; f < mesh.facet_count(); ++f) {
        const uint32_t c0 = mesh.facet_offsets[f], n = mesh.facet_size(f);
        for (uint32_t k = 0; k < n; ++k) {
            const uint32_t a = c0 + k, b = c0 + (k + 1) % n;
            const uint32_t va = mesh.corners[a], vb = mesh.corners[b];
            if (va != vb) edges.push_back({std::min(va, vb), std::max(va, vb), a, b});
        }
    }
    std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) {
        return x.lo != y.lo ? x.lo < y.lo : x.hi != y.hi ? x.hi < y.hi : x.from < y.from;
    });
    vector<uint32_t> facet_of(mesh.corner_count());
    for (size_t f = 0; f < mesh.facet_count(); ++f)
        for (uint32_t c = mesh.facet_offsets[f]; c < mesh.facet_offsets[f + 1]; ++c) facet_of[c] = uint32_t(f);
    Charts charts;
    charts.parent.resize(mesh.facet_count());
    std::iota(charts.parent.begin(), charts.parent.end(), 0u);
    auto same = [&](uint32_t c, uint32_t e) { return P[2 * size_t(c)] == P[2 * size_t(e)] && P[2 * size_t(c) + 1] == P[2 * size_t(e) + 1]; };
    for (size_t i = 0; i + 1 < edges.size(); ++i) {
        const Edge& x = edges[i];
        for (size_t k = i + 1; k < edges.size() && edges[k].lo == x.lo && edges[k].hi == x.hi; ++k) {
            const Edge& y = edges[k];
            const bool aligned = mesh.corners[x.from] == mesh.corners[y.from];
            const bool agree = aligned ? same(x.from, y.from) && same(x.to, y.to) : same(x.from, y.to) && same(x.to, y.from);
            if (agree) charts.parent[charts.find(facet_of[x.from])] = charts.find(facet_of[y.from]);
        }
    }
    vector<uint32_t> out(mesh.facet_count());
    for (size_t f = 0; f < out.size(); ++f) out[f] = charts.find(uint32_t(f));
    return out;
}

// Old texels and weights along one axis.
struct Taps {
    vector<int64_t> index;
    vector<double> weight;
};

// One refinement step (DESIGN §4.5) along an axis: the coarse texels and
// weights of fine texel p.
void refine_step(iseam_filter filter, int64_t p, Taps& out) {
    const int64_t i = floor_div(p, 2);
    const bool even = p == 2 * i;
    out.index.clear(), out.weight.clear();
    auto add = [&](int64_t c, double w) { out.index.push_back(c), out.weight.push_back(w); };
    switch (filter) {
        case ISEAM_FILTER_NEAREST: add(i, 1.0); break;
        case ISEAM_FILTER_BILINEAR:
            if (even) add(i, 1.0);
            else add(i, 0.5), add(i + 1, 0.5);
            break;
        case ISEAM_FILTER_BIQUADRATIC:  // Chaikin: fine cells 2i, 2i+1 inside coarse cell i
            if (even) add(i - 1, 0.25), add(i, 0.75);
            else add(i, 0.75), add(i + 1, 0.25);
            break;
        default:  // bicubic
            if (even) add(i - 1, 0.125), add(i, 0.75), add(i + 1, 0.125);
            else add(i, 0.5), add(i + 1, 0.5);
            break;
    }
}

// Fine texel p of level d (above the coarse grid) as coarse texels: the
// refinement step applied d times, terms of one texel merged, increasing.
Taps refine(iseam_filter filter, int64_t p, int d) {
    Taps cur;
    cur.index.push_back(p), cur.weight.push_back(1.0);
    Taps step, next;
    for (int level = 0; level < d; ++level) {
        vector<std::pair<int64_t, double>> terms;
        for (size_t k = 0; k < cur.index.size(); ++k) {
            refine_step(filter, cur.index[k], step);
            for (size_t s = 0; s < step.index.size(); ++s) terms.push_back({step.index[s], cur.weight[k] * step.weight[s]});
        }
        std::sort(terms.begin(), terms.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
        next.index.clear(), next.weight.clear();
        for (const auto& t : terms) {
            if (!next.index.empty() && next.index.back() == t.first) next.weight.back() += t.second;
            else next.index.push_back(t.first), next.weight.push_back(t.second);
        }
        std::swap(cur, next);
    }
    return cur;
}

// The per-axis tables of one filter, made on first use per level step.
class Tables {
public:
    explicit Tables(iseam_filter filter) : filter_(filter), fine_(kMaxLevelStep + 1), coarse_(kMaxLevelStep + 1) {}

    // d >= 1: the old texels of refined texel q (level d above the old grid).
    void finer(int d, int64_t q, Taps& out) {
        vector<Taps>& table = fine_[d];
        const int64_t period = int64_t(1) << d;
        if (table.empty()) {
            table.resize(size_t(period));
            for (int64_t rho = 0; rho < period; ++rho) table[size_t(rho)] = refine(filter_, rho, d);
        }
        const int64_t b = floor_div(q, period);
        const Taps& t = table[size_t(q - b * period)];
        out.weight = t.weight;
        out.index.resize(t.index.size());
        for (size_t k = 0; k < t.index.size(); ++k) out.index[k] = t.index[k] + b;
    }

    // e >= 1: old (finer) texels under the coarse new texel whose refinement's
    // first fine texel along the axis is `first` (integer filters: the coarse
    // texel sits on fine texel `first`; centred: its cell starts at fine cell
    // `first`): the transpose of the e-fold refinement, divided by 2^e.
    void coarser(int e, int64_t first, Taps& out) {
        Taps& column = coarse_[e];
        const int64_t period = int64_t(1) << e;
        if (column.index.empty()) {
            for (int64_t p = -4 * period; p <= 5 * period; ++p) {
                const Taps t = refine(filter_, p, e);
                for (size_t k = 0; k < t.index.size(); ++k)
                    if (t.index[k] == 0 && t.weight[k] != 0) {
                        column.index.push_back(p);
                        column.weight.push_back(t.weight[k] / double(period));
                    }
            }
        }
        out.weight = column.weight;
        out.index.resize(column.index.size());
        for (size_t k = 0; k < column.index.size(); ++k) out.index[k] = column.index[k] + first;
    }

private:
    iseam_filter filter_;
    vector<vector<Taps>> fine_;
    vector<Taps> coarse_;
};

void check_same_facets(const Mesh& old_mesh, const Mesh& new_mesh) {
    ISEAM_CHECK(old_mesh.has_uvs() && new_mesh.has_uvs(), ISEAM_STATUS_INVALID_MESH, "transfer: the %s mesh has no UVs",
                old_mesh.has_uvs() ? "new" : "old");
    ISEAM_CHECK(old_mesh.facet_count() == new_mesh.facet_count(), ISEAM_STATUS_INVALID_ARGUMENT,
                "transfer: the old mesh has %zu facets and the new one %zu: not atlases of the same mesh",
                old_mesh.facet_count(), new_mesh.facet_count());
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (size_t v = 0; v < old_mesh.vertex_count(); ++v)
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], old_mesh.positions[3 * v + a]);
            hi[a] = std::max(hi[a], old_mesh.positions[3 * v + a]);
        }
    double diagonal = 0;
    for (int a = 0; a < 3; ++a) diagonal = std::max(diagonal, hi[a] - lo[a]);
    const double tolerance = 1e-7 * diagonal;
    for (size_t f = 0; f < old_mesh.facet_count(); ++f) {
        ISEAM_CHECK(old_mesh.facet_size(f) == new_mesh.facet_size(f), ISEAM_STATUS_INVALID_ARGUMENT,
                    "transfer: facet %zu has %u corners in the old mesh and %u in the new one: not atlases of the same "
                    "mesh",
                    f, old_mesh.facet_size(f), new_mesh.facet_size(f));
        for (uint32_t k = 0; k < old_mesh.facet_size(f); ++k) {
            const double* p = &old_mesh.positions[3 * size_t(old_mesh.corners[old_mesh.facet_offsets[f] + k])];
            const double* q = &new_mesh.positions[3 * size_t(new_mesh.corners[new_mesh.facet_offsets[f] + k])];
            for (int a = 0; a < 3; ++a)
                ISEAM_CHECK(std::fabs(p[a] - q[a]) <= tolerance, ISEAM_STATUS_INVALID_ARGUMENT,
                            "transfer: corner %u of facet %zu is at (%g, %g, %g) in the old mesh but at (%g, %g, %g) in "
                            "the new one: not atlases of the same mesh",
                            k, f, p[0], p[1], p[2], q[0], q[1], q[2]);
        }
    }
}

}  // namespace

void transfer(const Mesh& old_mesh, const ImageView& old_image, const Mesh& new_mesh, const ImageView& new_image,
              iseam_filter filter, bool srgb) {
    ISEAM_CHECK(influence_half_width(filter) > 0, ISEAM_STATUS_INVALID_ARGUMENT, "transfer: unknown filter %d",
                int(filter));
    auto format_name = [](iseam_format f) {
        return f == ISEAM_FORMAT_UINT8 ? "uint8" : f == ISEAM_FORMAT_UINT16 ? "uint16" : f == ISEAM_FORMAT_HALF ? "half" : "float32";
    };
    ISEAM_CHECK(old_image.channels == new_image.channels && old_image.format == new_image.format,
                ISEAM_STATUS_INVALID_ARGUMENT,
                "transfer: the old image has %u %s channels and the new one %u %s channels: their format and "
                "channels must agree",
                old_image.channels, format_name(old_image.format), new_image.channels, format_name(new_image.format));
    {
        const uint8_t* o0 = old_image.data;
        const uint8_t* o1 = o0 + (old_image.height - 1) * old_image.row_pitch + old_image.width * old_image.pixel_size();
        const uint8_t* n0 = new_image.data;
        const uint8_t* n1 = n0 + (new_image.height - 1) * new_image.row_pitch + new_image.width * new_image.pixel_size();
        ISEAM_CHECK(!(o0 < n1 && n0 < o1), ISEAM_STATUS_INVALID_ARGUMENT,
                    "transfer: the old and the new image share memory: the new image must be another buffer");
    }
    check_same_facets(old_mesh, new_mesh);

    const bool centred = filter_traits(filter).centred;
    const vector<int64_t> P = chart_coords(old_mesh, old_image.width, old_image.height, centred, "old");
    const vector<int64_t> Q = chart_coords(new_mesh, new_image.width, new_image.height, centred, "new");
    const size_t facets = old_mesh.facet_count();
    vector<FacetMap> maps(facets);
    vector<uint8_t> skip(facets, 0);
    for (size_t f = 0; f < facets; ++f) {
        maps[f] = facet_map(f, old_mesh, P, Q);
        skip[f] = maps[f].point ? 1 : 0;
    }
    const vector<uint32_t> chart = old_charts(old_mesh, P);
    const vector<uint32_t> old_owner = required_texel_owners(old_mesh, filter, old_image.width, old_image.height, skip);
    const vector<uint32_t> new_owner = required_texel_owners(new_mesh, filter, new_image.width, new_image.height, skip);

    const PixelCodec codec{old_image.format, old_image.channels, srgb && old_image.format == ISEAM_FORMAT_UINT8,
                           conversion_table()};
    const size_t pixel = old_image.pixel_size();
    const int64_t ow = old_image.width, oh = old_image.height;
    auto old_pixel = [&](int64_t i, int64_t j) {
        return old_image.data + size_t(oh - 1 - j) * old_image.row_pitch + size_t(i) * pixel;
    };
    Tables tables(filter);
    Taps ax, ay;
    vector<size_t> dst;
    vector<uint8_t> values;
    double acc[4];
    for (size_t index = 0; index < new_owner.size(); ++index) {
        const uint32_t f = new_owner[index];
        if (f == UINT32_MAX) continue;
        const FacetMap& m = maps[f];
        const int64_t i = int64_t(index % new_image.width), j = int64_t(new_image.height - 1 - index / new_image.width);
        if (m.d >= 0) {
            // The new texel in the old frame refined d times.
            Vec q;
            if (!centred) {
                q = rot(-m.r, Vec{i - m.t.x, j - m.t.y});
            } else {
                const Vec c2 = rot(-m.r, Vec{2 * (i - m.t.x) + 1, 2 * (j - m.t.y) + 1});
                q = {(c2.x - 1) / 2, (c2.y - 1) / 2};
            }
            if (m.d == 0) {
                ISEAM_CHECK(q.x >= 0 && q.x < ow && q.y >= 0 && q.y < oh, ISEAM_STATUS_INVALID_ARGUMENT,
                            "transfer: facet %u needs new texel (%lld, %lld), which is old texel (%lld, %lld), outside "
                            "the old %lldx%lld image: is the old image of the old mesh's atlas?",
                            f, (long long)i, (long long)j, (long long)q.x, (long long)q.y, (long long)ow,
                            (long long)oh);
                dst.push_back(index);
                const uint8_t* src = old_pixel(q.x, q.y);
                values.insert(values.end(), src, src + pixel);
                continue;
            }
            tables.finer(m.d, q.x, ax);
            tables.finer(m.d, q.y, ay);
        } else {
            const int e = -m.d;
            Vec first;
            if (!centred) {
                const Vec c = scaled(rot(-m.r, Vec{i, j}), e);
                first = {c.x + m.t.x, c.y + m.t.y};
            } else {
                const Vec c2 = scaled(rot(-m.r, Vec{2 * i + 1, 2 * j + 1}), e);
                const int64_t half = int64_t(1) << e;
                first = {(c2.x + 2 * m.t.x - half) / 2, (c2.y + 2 * m.t.y - half) / 2};
            }
            tables.coarser(e, first.x, ax);
            tables.coarser(e, first.y, ay);
        }
        // Weighted old texels: those of the facet's old chart (required by one
        // of its facets), renormalised; if none (cannot happen for a required
        // texel of two valid atlases), every one inside the old image.
        for (int pass = 0; pass < 2; ++pass) {
            double total = 0;
            for (uint32_t c = 0; c < codec.channels; ++c) acc[c] = 0;
            for (size_t b = 0; b < ay.index.size(); ++b) {
                const int64_t y = ay.index[b];
                if (y < 0 || y >= oh) continue;
                for (size_t a = 0; a < ax.index.size(); ++a) {
                    const int64_t x = ax.index[a];
                    if (x < 0 || x >= ow) continue;
                    if (pass == 0) {
                        const uint32_t owner = old_owner[size_t(oh - 1 - y) * size_t(ow) + size_t(x)];
                        if (owner == UINT32_MAX || chart[owner] != chart[f]) continue;
                    }
                    const double w = ax.weight[a] * ay.weight[b];
                    total += w;
                    const uint8_t* src = old_pixel(x, y);
                    for (uint32_t c = 0; c < codec.channels; ++c) acc[c] += w * double(codec.decode(src, c));
                }
            }
            if (!(total > 0)) {
                ISEAM_CHECK(pass == 0, ISEAM_STATUS_INVALID_ARGUMENT,
                            "transfer: facet %u needs new texel (%lld, %lld), whose old texels lie outside the old "
                            "%lldx%lld image: is the old image of the old mesh's atlas?",
                            f, (long long)i, (long long)j, (long long)ow, (long long)oh);
                continue;
            }
            dst.push_back(index);
            const size_t at = values.size();
            values.resize(at + pixel);
            for (uint32_t c = 0; c < codec.channels; ++c) codec.encode(float(acc[c] / total), &values[at], c);
            break;
        }
    }
    // Everything is known: write.
    for (size_t k = 0; k < dst.size(); ++k) {
        const size_t row = dst[k] / new_image.width, col = dst[k] % new_image.width;
        std::memcpy(new_image.data + row * new_image.row_pitch + col * pixel, &values[k * pixel], pixel);
    }
}

}  // namespace iseam
