// The seam metric of DESIGN §8 for any textured mesh: random points on every
// seam edge, located on each side by that side's UVs, sampled with the shared
// sampler (sampler.hpp), compared. It finds edges itself, so it also judges
// meshes the build never saw (a re-exported OBJ, another tool's atlas).
//
// Rules (the contract of iseam_seam_error() in iseam.h, made precise):
//  * interior edge: a (min vertex, max vertex) pair used by exactly two facets,
//    in opposite directions; seam edge: its two sides' endpoint UVs differ
//    (bitwise);
//  * texel space: x = u*W - ½ for BILINEAR / BICUBIC, x = u*W otherwise;
//  * s uniform in (0, 1) from a splitmix64 stream seeded with `seed`, edges in
//    (min vertex, max vertex) order: deterministic;
//  * NEAREST: the edge point is moved perpendicular to the edge, to a random
//    side, by 2e-3 texel of the finer side (the sides' texels differ in size
//    across a level change) and mapped to side 2 by the similarity taking side
//    1's endpoints onto side 2's; points closer than 4e-3 texel to a grid line
//    they could cross are redrawn (64 tries), lines the edge lies on (up to UV
//    rounding) are what the offset leaves. Offsets and tolerances grow with the
//    float32 rounding of UVs in atlases above 4096 texels. Zero-length edges
//    get no NEAREST sample;
//  * errors in normalised units (uint8 / 255, uint16 / 65535, half and float
//    as is), max and RMS over samples x channels.
#include "tools/seam_metric.hpp"

#include "error.hpp"
#include "memory.hpp"
#include "tools/sampler.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace iseam {

namespace {

uint64_t splitmix64(uint64_t& state) {
    uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

// Uniform in the open interval (0, 1).
double uniform_open(uint64_t& state) { return (double(splitmix64(state) >> 11) + 0.5) * 0x1p-53; }

struct V2 {
    double x, y;
};

// An interior edge seen from its two facets: side 1 runs a -> b through corner
// c1 (and its next corner n1), side 2 runs b -> a through c2 (next n2).
struct InteriorEdge {
    uint32_t c1, n1, c2, n2;
};

// Edges used by exactly two facets, in opposite directions, in the order of
// (min vertex, max vertex): boundary and non-manifold edges have no two sides.
vector<InteriorEdge> interior_edges(const Mesh& mesh) {
    struct HalfEdge {
        uint64_t key;
        uint32_t corner, next;
        bool forward;
    };
    vector<HalfEdge> half_edges;
    half_edges.reserve(mesh.corner_count());
    for (size_t f = 0; f < mesh.facet_count(); ++f) {
        const uint32_t b = mesh.facet_offsets[f], e = mesh.facet_offsets[f + 1];
        for (uint32_t c = b; c < e; ++c) {
            const uint32_t n = c + 1 < e ? c + 1 : b;
            const uint32_t va = mesh.corners[c], vb = mesh.corners[n];
            if (va == vb) continue;
            const uint64_t key = (uint64_t(std::min(va, vb)) << 32) | std::max(va, vb);
            half_edges.push_back({key, c, n, va < vb});
        }
    }
    std::sort(half_edges.begin(), half_edges.end(), [](const HalfEdge& p, const HalfEdge& q) {
        return p.key != q.key ? p.key < q.key : p.corner < q.corner;
    });
    vector<InteriorEdge> edges;
    for (size_t i = 0; i < half_edges.size();) {
        size_t j = i;
        while (j < half_edges.size() && half_edges[j].key == half_edges[i].key) ++j;
        if (j - i == 2 && half_edges[i].forward != half_edges[i + 1].forward)
            edges.push_back({half_edges[i].corner, half_edges[i].next, half_edges[i + 1].corner, half_edges[i + 1].next});
        i = j;
    }
    return edges;
}

bool same_bits(const double* p, const double* q) { return std::memcmp(p, q, 2 * sizeof(double)) == 0; }

double distance_to_integer(double t) { return std::fabs(t - std::nearbyint(t)); }

// Whether the segment p0 p1 lies on one grid line of axis a (coordinate a
// constant and integer), up to `tolerance` texels of rounding in the UVs.
bool on_grid_line(V2 p0, V2 p1, int a, double tolerance) {
    const double t0 = a == 0 ? p0.x : p0.y;
    const double t1 = a == 0 ? p1.x : p1.y;
    return std::nearbyint(t0) == std::nearbyint(t1) && distance_to_integer(t0) <= tolerance &&
           distance_to_integer(t1) <= tolerance;
}

// NEAREST is ambiguous on texel boundaries: a point q on the edge must be well
// inside one texel column / row along every grid line it could cross. Lines the
// edge lies on are left by the perpendicular offset, which is the point of it.
bool clear_of_grid_lines(V2 q, V2 p0, V2 p1, double on_line_tolerance, double clearance) {
    for (int a = 0; a < 2; ++a) {
        if (on_grid_line(p0, p1, a, on_line_tolerance)) continue;
        if (distance_to_integer(a == 0 ? q.x : q.y) < clearance) return false;
    }
    return true;
}

}  // namespace

iseam_seam_error_result seam_error(const Mesh& mesh, const ImageView& image, iseam_filter filter,
                                   uint32_t samples_per_edge, uint64_t seed) {
    ISEAM_CHECK(mesh.has_uvs(), ISEAM_STATUS_INVALID_MESH, "seam error: the mesh has no UVs");
    ISEAM_CHECK(image.channels >= 1 && image.channels <= 4, ISEAM_STATUS_INVALID_ARGUMENT,
                "seam error: image has %u channels, expected 1 to 4", image.channels);

    const double W = image.width, H = image.height;
    const double shift = texels_on_integers(filter) ? 0.5 : 0.0;
    auto texel_point = [&](uint32_t corner) {
        return V2{mesh.uvs[2 * corner] * W - shift, mesh.uvs[2 * corner + 1] * H - shift};
    };
    // UVs are often float32 in files: their rounding, in texels, sets how close
    // to a grid line counts as on it, and the NEAREST offset stays well above it.
    const double rounding = 0x1p-24 * std::max(W, H);
    const double on_line_tolerance = std::max(5e-4, 4.0 * rounding);
    const double offset = std::max(2e-3, 8.0 * rounding);
    const double clearance = 2.0 * offset;
    constexpr int kRedraws = 64;

    iseam_seam_error_result result{};
    uint64_t state = seed;
    double sum_squares = 0.0;
    float v1[4], v2[4];

    for (const InteriorEdge& e : interior_edges(mesh)) {
        const double* uv = mesh.uvs.data();
        if (same_bits(uv + 2 * e.c1, uv + 2 * e.n2) && same_bits(uv + 2 * e.n1, uv + 2 * e.c2)) continue;
        ++result.seam_edges;
        // Both sides' endpoints, a then b.
        const V2 a1 = texel_point(e.c1), b1 = texel_point(e.n1);
        const V2 a2 = texel_point(e.n2), b2 = texel_point(e.c2);
        const V2 d1{b1.x - a1.x, b1.y - a1.y}, d2{b2.x - a2.x, b2.y - a2.y};
        const double len1_sq = d1.x * d1.x + d1.y * d1.y, len2_sq = d2.x * d2.x + d2.y * d2.y;
        // NEAREST's offset, in side 1's texels, is at most `offset` on either
        // side: where the sides' resolutions differ (adaptive levels), it is
        // measured on the finer one.
        const double side_offset = len2_sq > len1_sq ? offset * std::sqrt(len1_sq / len2_sq) : offset;

        for (uint32_t k = 0; k < samples_per_edge; ++k) {
            V2 p{}, q{};
            bool found = false;
            if (filter != ISEAM_FILTER_NEAREST) {
                const double s = uniform_open(state);
                p = {a1.x + s * d1.x, a1.y + s * d1.y};
                q = {a2.x + s * d2.x, a2.y + s * d2.y};
                found = true;
            } else if (len1_sq > 0.0) {
                for (int attempt = 0; attempt < kRedraws && !found; ++attempt) {
                    const double s = uniform_open(state);
                    const bool left = (splitmix64(state) >> 63) != 0;
                    const V2 e1{a1.x + s * d1.x, a1.y + s * d1.y};
                    const V2 e2{a2.x + s * d2.x, a2.y + s * d2.y};
                    if (!clear_of_grid_lines(e1, a1, b1, on_line_tolerance, clearance) ||
                        !clear_of_grid_lines(e2, a2, b2, on_line_tolerance, clearance))
                        continue;
                    // Offset perpendicular to the edge, then the similarity
                    // z -> a2 + (z - a1) * d2 / d1 (complex numbers) to side 2.
                    const double len1 = std::sqrt(len1_sq);
                    const double sign = left ? 1.0 : -1.0;
                    p = {e1.x - sign * side_offset * d1.y / len1, e1.y + sign * side_offset * d1.x / len1};
                    const V2 z{p.x - a1.x, p.y - a1.y};
                    const V2 ratio{(d2.x * d1.x + d2.y * d1.y) / len1_sq, (d2.y * d1.x - d2.x * d1.y) / len1_sq};
                    q = {a2.x + z.x * ratio.x - z.y * ratio.y, a2.y + z.x * ratio.y + z.y * ratio.x};
                    found = true;
                }
            }
            // Zero-length edges give NEAREST no direction to offset along; edges
            // that hug a grid line give it no clear point: no sample there.
            if (!found) continue;
            sample(image, filter, p.x, p.y, v1);
            sample(image, filter, q.x, q.y, v2);
            ++result.samples;
            for (uint32_t c = 0; c < image.channels; ++c) {
                const double diff = std::fabs(double(v1[c]) - double(v2[c]));
                if (diff > result.max_error || std::isnan(diff)) result.max_error = diff;  // a NaN sticks
                sum_squares += diff * diff;
            }
        }
    }
    if (result.samples > 0) result.rms_error = std::sqrt(sum_squares / (double(result.samples) * image.channels));
    return result;
}

}  // namespace iseam
