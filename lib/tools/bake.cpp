// Baking into an atlas (lib/tools/bake.hpp). Which texels: the required texels of
// DESIGN §2 (influence square meets the closed facet), so that stitching then
// overwrites the constrained ones and leaves the others with plausible values.
// Closest points: Ericson, "Real-Time Collision Detection", §5.1.5.
#include "tools/bake.hpp"

#include "error.hpp"
#include "filters.hpp"
#include "half.hpp"
#include "tools/sampler.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>

namespace iseam {

namespace {

// splitmix64 finaliser: the fixed hash of the value noise lattice.
uint64_t mix(uint64_t z) {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

double lattice(int64_t x, int64_t y, int64_t z, uint64_t channel) {
    uint64_t h = mix(uint64_t(x) * 0x9E3779B97F4A7C15ull ^ mix(uint64_t(y) + 0x632BE59BD9B4E019ull) ^
                     mix(uint64_t(z) * 0x85EBCA77C2B2AE63ull + channel));
    return double(h >> 11) * 0x1p-53;
}

// Smooth value noise in [0, 1]: trilinear lattice values with a quintic fade.
double value_noise(const double p[3], uint64_t channel) {
    int64_t i[3];
    double t[3];
    for (int a = 0; a < 3; ++a) {
        const double f = std::floor(p[a]);
        i[a] = int64_t(f);
        const double g = p[a] - f;
        t[a] = g * g * g * (g * (g * 6 - 15) + 10);
    }
    double sum = 0;
    for (int c = 0; c < 8; ++c) {
        const int dx = c & 1, dy = (c >> 1) & 1, dz = c >> 2;
        const double w = (dx ? t[0] : 1 - t[0]) * (dy ? t[1] : 1 - t[1]) * (dz ? t[2] : 1 - t[2]);
        sum += w * lattice(i[0] + dx, i[1] + dy, i[2] + dz, channel);
    }
    return sum;
}

// Closest point of triangle abc to p: barycentrics (Ericson §5.1.5), any dimension 2 or 3.
template <int D>
void closest_on_triangle(const double* p, const double* a, const double* b, const double* c, double bary[3]) {
    double ab[D], ac[D], ap[D], bp[D], cp[D];
    for (int k = 0; k < D; ++k) {
        ab[k] = b[k] - a[k], ac[k] = c[k] - a[k], ap[k] = p[k] - a[k];
        bp[k] = p[k] - b[k], cp[k] = p[k] - c[k];
    }
    auto dot = [](const double* x, const double* y) {
        double s = 0;
        for (int k = 0; k < D; ++k) s += x[k] * y[k];
        return s;
    };
    const double d1 = dot(ab, ap), d2 = dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) { bary[0] = 1, bary[1] = 0, bary[2] = 0; return; }
    const double d3 = dot(ab, bp), d4 = dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) { bary[0] = 0, bary[1] = 1, bary[2] = 0; return; }
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        const double v = d1 / (d1 - d3);
        bary[0] = 1 - v, bary[1] = v, bary[2] = 0;
        return;
    }
    const double d5 = dot(ab, cp), d6 = dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) { bary[0] = 0, bary[1] = 0, bary[2] = 1; return; }
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        const double w = d2 / (d2 - d6);
        bary[0] = 1 - w, bary[1] = 0, bary[2] = w;
        return;
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
        const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        bary[0] = 0, bary[1] = 1 - w, bary[2] = w;
        return;
    }
    const double denom = 1 / (va + vb + vc);
    bary[1] = vb * denom, bary[2] = vc * denom, bary[0] = 1 - bary[1] - bary[2];
}

// Smallest s such that the closed square of half-width s around c meets the
// triangle t (texel space): 0 inside. The separating-axis bounds are linear
// in s, so the least s is the largest of them.
double linf_distance(const double c[2], const double t[3][2]) {
    double s = 0;
    for (int a = 0; a < 2; ++a) {
        const double lo = std::min({t[0][a], t[1][a], t[2][a]}), hi = std::max({t[0][a], t[1][a], t[2][a]});
        s = std::max({s, lo - c[a], c[a] - hi});
    }
    const double area = (t[1][0] - t[0][0]) * (t[2][1] - t[0][1]) - (t[2][0] - t[0][0]) * (t[1][1] - t[0][1]);
    const double orient = area >= 0 ? 1.0 : -1.0;
    for (int e = 0; e < 3; ++e) {
        const double* p = t[e];
        const double* q = t[(e + 1) % 3];
        // Outward normal of edge pq.
        const double nx = orient * (q[1] - p[1]), ny = -orient * (q[0] - p[0]);
        const double norm1 = std::fabs(nx) + std::fabs(ny);
        if (norm1 == 0) continue;
        s = std::max(s, (nx * (c[0] - p[0]) + ny * (c[1] - p[1])) / norm1);
    }
    return s;
}

// The sides of the mesh's bounding box.
std::array<double, 3> box_sides(const Mesh& mesh) {
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (size_t v = 0; v < mesh.vertex_count(); ++v)
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], mesh.positions[3 * v + a]);
            hi[a] = std::max(hi[a], mesh.positions[3 * v + a]);
        }
    return {std::max(0.0, hi[0] - lo[0]), std::max(0.0, hi[1] - lo[1]), std::max(0.0, hi[2] - lo[2])};
}

// Longest side of the mesh's bounding box (0 for a mesh without extent).
double longest_side(const Mesh& mesh) {
    const std::array<double, 3> s = box_sides(mesh);
    return std::max({s[0], s[1], s[2]});
}

double diagonal(const Mesh& mesh) {
    const std::array<double, 3> s = box_sides(mesh);
    return std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
}

}  // namespace

Pattern parse_pattern(const char* name, double frequency, double size, const Mesh* mesh) {
    ISEAM_CHECK(name != nullptr, ISEAM_STATUS_INVALID_ARGUMENT, "pattern name is NULL");
    Pattern p;
    if (!std::strcmp(name, "checker")) p.kind = Pattern::Checker;
    else if (!std::strcmp(name, "noise")) p.kind = Pattern::Noise;
    else if (!std::strcmp(name, "stripes")) p.kind = Pattern::Stripes;
    else fail(ISEAM_STATUS_INVALID_ARGUMENT, format("unknown pattern '%s' (expected checker, noise or stripes)", name));
    ISEAM_CHECK(std::isfinite(frequency) && frequency > 0, ISEAM_STATUS_INVALID_ARGUMENT,
                "pattern frequency %g must be finite and > 0", frequency);
    ISEAM_CHECK(std::isfinite(size) && size >= 0, ISEAM_STATUS_INVALID_ARGUMENT,
                "pattern size %g must be finite and >= 0", size);
    if (size == 0 && mesh) size = longest_side(*mesh);
    p.frequency = size > 0 ? frequency / size : frequency;
    return p;
}

void eval_pattern(const Pattern& pattern, const double p[3], float rgb[3]) {
    const double q[3] = {p[0] * pattern.frequency, p[1] * pattern.frequency, p[2] * pattern.frequency};
    switch (pattern.kind) {
        case Pattern::Checker: {
            const int64_t parity = int64_t(std::floor(q[0])) + int64_t(std::floor(q[1])) + int64_t(std::floor(q[2]));
            const bool odd = (parity & 1) != 0;
            rgb[0] = odd ? 0.9f : 0.15f, rgb[1] = odd ? 0.85f : 0.2f, rgb[2] = odd ? 0.7f : 0.35f;
            return;
        }
        case Pattern::Stripes: {
            const double s = 0.5 + 0.5 * std::sin(2 * kPi * (q[0] + 0.5 * q[1] + 0.25 * q[2]));
            rgb[0] = float(0.1 + 0.8 * s), rgb[1] = float(0.3 + 0.4 * s), rgb[2] = float(0.9 - 0.7 * s);
            return;
        }
        case Pattern::Noise: {
            // Two octaves per channel, channels from distinct lattices, contrast stretched.
            for (uint64_t c = 0; c < 3; ++c) {
                const double q2[3] = {2 * q[0] + 17.25, 2 * q[1] - 5.5, 2 * q[2] + 3.125};
                const double v = (2.0 * value_noise(q, c) + value_noise(q2, c + 3)) / 3.0;
                rgb[c] = float(std::clamp(0.5 + 2.0 * (v - 0.5), 0.0, 1.0));  // contrast: the sum clusters near ½
            }
            return;
        }
    }
}

namespace {

// The required texels of DESIGN §2 for every facet of mesh (skip[f] != 0: left
// out; skip may be empty), each given to the facet nearest in the L-infinity
// sense (0 = inside), ties to the lower facet: owner[index] (UINT32_MAX: no
// facet requires it). on_best(index, facet, c, t, cs) is called each time a
// texel gets a nearer facet (c its texel-space point, t and cs the fan
// triangle in texel space and its corners), so the last call for an index is
// its owner's.
template <class OnBest>
vector<uint32_t> enumerate_required(const Mesh& mesh, iseam_filter filter, uint32_t width, uint32_t height,
                                    const vector<uint8_t>& skip, OnBest&& on_best) {
    ISEAM_CHECK(mesh.has_uvs(), ISEAM_STATUS_INVALID_MESH, "bake: the atlas mesh has no UVs");
    ISEAM_CHECK(width >= 1 && height >= 1, ISEAM_STATUS_INVALID_ARGUMENT, "bake: empty atlas %ux%u", width, height);
    const double h = influence_half_width(filter);
    ISEAM_CHECK(h > 0, ISEAM_STATUS_INVALID_ARGUMENT, "bake: unknown filter %d", int(filter));
    // Texel (i, j) sits at (i, j) in X = u*W - ½, Y = v*H - ½, for every filter
    // (DESIGN §2: the centred filters' chart coordinate is u*W, texel at i+½).
    const size_t n = size_t(width) * height;
    vector<double> best(n, std::numeric_limits<double>::infinity());
    vector<uint32_t> owner(n, UINT32_MAX);
    const double tolerance = 1e-9 * std::max(width, height);
    const bool closed = filter_traits(filter).closed;
    for (size_t f = 0; f < mesh.facet_count(); ++f) {
        if (!skip.empty() && skip[f]) continue;
        const uint32_t c0 = mesh.facet_offsets[f];
        for (uint32_t k = 1; k + 1 < mesh.facet_size(f); ++k) {
            const uint32_t cs[3] = {c0, c0 + k, c0 + k + 1};
            double t[3][2];
            for (int a = 0; a < 3; ++a) {
                t[a][0] = mesh.uvs[2 * cs[a]] * width - 0.5;
                t[a][1] = mesh.uvs[2 * cs[a] + 1] * height - 0.5;
                ISEAM_CHECK(std::isfinite(t[a][0]) && std::isfinite(t[a][1]), ISEAM_STATUS_INVALID_MESH,
                            "bake: facet %zu has a NaN or Inf UV", f);
            }
            const double lo_x = std::min({t[0][0], t[1][0], t[2][0]}) - h, hi_x = std::max({t[0][0], t[1][0], t[2][0]}) + h;
            const double lo_y = std::min({t[0][1], t[1][1], t[2][1]}) - h, hi_y = std::max({t[0][1], t[1][1], t[2][1]}) + h;
            const int i0 = std::max(0, int(std::ceil(lo_x))), i1 = std::min(int(width) - 1, int(std::floor(hi_x)));
            const int j0 = std::max(0, int(std::ceil(lo_y))), j1 = std::min(int(height) - 1, int(std::floor(hi_y)));
            for (int j = j0; j <= j1; ++j)
                for (int i = i0; i <= i1; ++i) {
                    const double c[2] = {double(i), double(j)};
                    const double s = linf_distance(c, t);
                    // The influence square meets the closed triangle: s < h for
                    // the open squares; nearest's is closed (its ring of texels
                    // just outside an edge on a cell boundary is read too).
                    if (closed ? !(s <= h + tolerance) : !(s < h - tolerance)) continue;
                    const size_t index = (size_t(height) - 1 - size_t(j)) * width + size_t(i);
                    if (!(s < best[index])) continue;
                    best[index] = s;
                    owner[index] = uint32_t(f);
                    on_best(index, f, c, t, cs);
                }
        }
    }
    return owner;
}

}  // namespace

vector<TexelPoint> bake_points(const Mesh& mesh, iseam_filter filter, uint32_t width, uint32_t height) {
    const size_t n = size_t(width) * height;
    vector<double> point;
    auto on_best = [&](size_t index, size_t, const double c[2], const double t[3][2], const uint32_t cs[3]) {
        if (point.empty()) point.resize(3 * n);
        double bary[3];
        closest_on_triangle<2>(c, t[0], t[1], t[2], bary);
        for (int a = 0; a < 3; ++a) {
            double v = 0;
            for (int b = 0; b < 3; ++b) v += bary[b] * mesh.positions[3 * size_t(mesh.corners[cs[b]]) + a];
            point[3 * index + a] = v;
        }
    };
    const vector<uint32_t> owner = enumerate_required(mesh, filter, width, height, {}, on_best);
    vector<TexelPoint> out;
    for (size_t index = 0; index < n; ++index) {
        if (owner[index] == UINT32_MAX) continue;
        TexelPoint tp;
        tp.index = uint32_t(index);
        tp.facet = owner[index];
        std::memcpy(tp.point, &point[3 * index], sizeof tp.point);
        out.push_back(tp);
    }
    return out;
}

vector<uint32_t> required_texel_owners(const Mesh& mesh, iseam_filter filter, uint32_t width, uint32_t height,
                                       const vector<uint8_t>& skip) {
    return enumerate_required(mesh, filter, width, height, skip,
                              [](size_t, size_t, const double*, const double (*)[2], const uint32_t*) {});
}

vector<float> bake_procedural(const Mesh& mesh, iseam_filter filter, uint32_t width, uint32_t height,
                                   const Pattern& pattern) {
    const vector<TexelPoint> points = bake_points(mesh, filter, width, height);
    vector<float> rgba(size_t(width) * height * 4, 0.0f);
    for (const TexelPoint& tp : points) {
        float* out = &rgba[4 * size_t(tp.index)];
        eval_pattern(pattern, tp.point, out);
        out[3] = 1.0f;
    }
    return rgba;
}

// ------------------------------------------------------- closest points

ClosestPoint::ClosestPoint(const Mesh& mesh) : mesh_(mesh) {
    for (size_t f = 0; f < mesh.facet_count(); ++f) {
        const uint32_t c0 = mesh.facet_offsets[f];
        for (uint32_t k = 1; k + 1 < mesh.facet_size(f); ++k) tris_.push_back({uint32_t(f), {c0, c0 + k, c0 + k + 1}});
    }
    ISEAM_CHECK(!tris_.empty(), ISEAM_STATUS_INVALID_MESH, "bake: the source mesh has no facets");
    vector<double> centroids(3 * tris_.size());
    for (size_t t = 0; t < tris_.size(); ++t)
        for (int a = 0; a < 3; ++a) {
            double s = 0;
            for (int b = 0; b < 3; ++b) s += mesh.positions[3 * size_t(mesh.corners[tris_[t].c[b]]) + a];
            centroids[3 * t + a] = s / 3;
        }
    nodes_.reserve(2 * tris_.size());
    build(0, uint32_t(tris_.size()), centroids);
}

uint32_t ClosestPoint::build(uint32_t first, uint32_t count, vector<double>& centroids) {
    const uint32_t id = uint32_t(nodes_.size());
    nodes_.push_back(Node{});
    Node node;
    for (int a = 0; a < 3; ++a) node.lo[a] = 1e300, node.hi[a] = -1e300;
    for (uint32_t t = first; t < first + count; ++t)
        for (int b = 0; b < 3; ++b)
            for (int a = 0; a < 3; ++a) {
                const double x = mesh_.positions[3 * size_t(mesh_.corners[tris_[t].c[b]]) + a];
                node.lo[a] = std::min(node.lo[a], x);
                node.hi[a] = std::max(node.hi[a], x);
            }
    if (count <= 4) {
        node.first = first, node.count = count, node.right = 0;
        nodes_[id] = node;
        return id;
    }
    int axis = 0;
    for (int a = 1; a < 3; ++a)
        if (node.hi[a] - node.lo[a] > node.hi[axis] - node.lo[axis]) axis = a;
    // Median split on centroids (triangles and centroids permuted together).
    vector<uint32_t> order(count);
    std::iota(order.begin(), order.end(), first);
    const uint32_t half = count / 2;
    std::nth_element(order.begin(), order.begin() + half, order.end(), [&](uint32_t x, uint32_t y) {
        const double cx = centroids[3 * x + axis], cy = centroids[3 * y + axis];
        return cx < cy || (cx == cy && x < y);
    });
    vector<Tri> tris(count);
    vector<double> cents(3 * size_t(count));
    for (uint32_t k = 0; k < count; ++k) {
        tris[k] = tris_[order[k]];
        std::memcpy(&cents[3 * k], &centroids[3 * size_t(order[k])], 3 * sizeof(double));
    }
    std::copy(tris.begin(), tris.end(), tris_.begin() + first);
    std::copy(cents.begin(), cents.end(), centroids.begin() + 3 * size_t(first));
    const uint32_t left = build(first, half, centroids);
    const uint32_t right = build(first + half, count - half, centroids);
    node.first = left, node.count = 0, node.right = right;
    nodes_[id] = node;
    return id;
}

ClosestPoint::Hit ClosestPoint::query(const double p[3]) const {
    Hit hit;
    double best = std::numeric_limits<double>::infinity();
    auto box_distance2 = [&](const Node& n) {
        double d = 0;
        for (int a = 0; a < 3; ++a) {
            const double e = std::max({n.lo[a] - p[a], 0.0, p[a] - n.hi[a]});
            d += e * e;
        }
        return d;
    };
    vector<uint32_t> stack{0};
    while (!stack.empty()) {
        const Node& n = nodes_[stack.back()];
        stack.pop_back();
        if (box_distance2(n) >= best) continue;
        if (n.count == 0) {
            // Nearer child last, so it is visited first.
            const uint32_t left = n.first, right = n.right;
            const double dl = box_distance2(nodes_[left]), dr = box_distance2(nodes_[right]);
            if (dl < dr) stack.push_back(right), stack.push_back(left);
            else stack.push_back(left), stack.push_back(right);
            continue;
        }
        for (uint32_t t = n.first; t < n.first + n.count; ++t) {
            const Tri& tri = tris_[t];
            const double* v[3];
            for (int b = 0; b < 3; ++b) v[b] = &mesh_.positions[3 * size_t(mesh_.corners[tri.c[b]])];
            double bary[3];
            closest_on_triangle<3>(p, v[0], v[1], v[2], bary);
            double d2 = 0;
            for (int a = 0; a < 3; ++a) {
                const double e = bary[0] * v[0][a] + bary[1] * v[1][a] + bary[2] * v[2][a] - p[a];
                d2 += e * e;
            }
            if (d2 < best) {
                best = d2;
                hit.facet = tri.facet;
                for (int b = 0; b < 3; ++b) hit.corner[b] = tri.c[b], hit.bary[b] = bary[b];
            }
        }
    }
    hit.distance = std::sqrt(best);
    return hit;
}

vector<float> bake_from_source(const Mesh& mesh, iseam_filter filter, uint32_t width, uint32_t height,
                                    const BakeSource& source, double max_distance) {
    ISEAM_CHECK(source.mesh != nullptr, ISEAM_STATUS_INVALID_ARGUMENT, "bake: no source mesh");
    const Mesh& src = *source.mesh;
    ISEAM_CHECK(source.texture != nullptr || source.vertex_colors != nullptr, ISEAM_STATUS_INVALID_ARGUMENT,
                "bake: the source has neither a texture nor vertex colours");
    if (source.texture)
        ISEAM_CHECK(src.has_uvs(), ISEAM_STATUS_INVALID_MESH, "bake: the textured source mesh has no UVs");
    if (max_distance <= 0) max_distance = 0.02 * diagonal(mesh);
    const vector<TexelPoint> points = bake_points(mesh, filter, width, height);
    const ClosestPoint closest(src);
    vector<float> rgba(size_t(width) * height * 4, 0.0f);
    for (const TexelPoint& tp : points) {
        const ClosestPoint::Hit hit = closest.query(tp.point);
        ISEAM_CHECK(hit.distance <= max_distance, ISEAM_STATUS_INVALID_MESH,
                    "bake: atlas facet %u: the source surface is %g away from the point (%g, %g, %g), more than "
                    "the limit %g: is the source the same surface?",
                    tp.facet, hit.distance, tp.point[0], tp.point[1], tp.point[2], max_distance);
        float* out = &rgba[4 * size_t(tp.index)];
        if (source.texture) {
            const ImageView& tex = *source.texture;
            double u = 0, v = 0;
            for (int b = 0; b < 3; ++b) {
                u += hit.bary[b] * src.uvs[2 * size_t(hit.corner[b])];
                v += hit.bary[b] * src.uvs[2 * size_t(hit.corner[b]) + 1];
            }
            // Hardware convention: bilinear texel (i, j) at uv ((i+½)/W, (j+½)/H).
            float s[4] = {0, 0, 0, 1};
            sample(tex, ISEAM_FILTER_BILINEAR, u * tex.width - 0.5, v * tex.height - 0.5, s);
            if (tex.channels <= 2) out[0] = out[1] = out[2] = s[0];
            else out[0] = s[0], out[1] = s[1], out[2] = s[2];
        } else {
            for (int a = 0; a < 3; ++a) {
                double x = 0;
                for (int b = 0; b < 3; ++b)
                    x += hit.bary[b] * double(source.vertex_colors[3 * size_t(src.corners[hit.corner[b]]) + a]);
                out[a] = float(x);
            }
        }
        out[3] = 1.0f;
    }
    return rgba;
}

void store_rgba(const vector<float>& rgba, const ImageView& image) {
    const size_t bytes = image.pixel_size() / image.channels;
    for (uint32_t row = 0; row < image.height; ++row)
        for (uint32_t i = 0; i < image.width; ++i) {
            const float* in = &rgba[4 * (size_t(row) * image.width + i)];
            uint8_t* p = image.data + row * image.row_pitch + i * image.pixel_size();
            for (uint32_t c = 0; c < image.channels; ++c) {
                const float v = (image.channels == 2 && c == 1) ? in[3] : in[c];
                uint8_t* q = p + c * bytes;
                switch (image.format) {
                    case ISEAM_FORMAT_UINT8: *q = uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); break;
                    case ISEAM_FORMAT_UINT16: {
                        const uint16_t x = uint16_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 65535.0f));
                        std::memcpy(q, &x, 2);
                        break;
                    }
                    case ISEAM_FORMAT_HALF: {
                        const uint16_t x = float_to_half(v);
                        std::memcpy(q, &x, 2);
                        break;
                    }
                    default: std::memcpy(q, &v, 4); break;
                }
            }
        }
}

}  // namespace iseam
