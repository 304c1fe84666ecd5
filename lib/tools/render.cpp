// Software renderer (lib/tools/render.hpp): a textbook z-buffer rasterizer with
// perspective-correct attribute interpolation (attributes / w interpolated in
// screen space, then divided by the interpolated 1 / w).
#include "tools/render.hpp"

#include "build/input.hpp"
#include "error.hpp"
#include "tools/sampler.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace iseam {

namespace {

struct Vec3 {
    double x, y, z;
};
Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Vec3 operator*(double s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec3 cross(Vec3 a, Vec3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
Vec3 normalize(Vec3 a) {
    const double n = std::sqrt(dot(a, a));
    return n > 0 ? (1 / n) * a : Vec3{0, 0, 1};
}

Vec3 position(const Mesh& mesh, size_t vertex) {
    return {mesh.positions[3 * vertex], mesh.positions[3 * vertex + 1], mesh.positions[3 * vertex + 2]};
}

Vec3 facet_normal(const Mesh& mesh, size_t f) {
    Vec3 n{0, 0, 0};
    const uint32_t c0 = mesh.facet_offsets[f];
    const Vec3 p0 = position(mesh, mesh.corners[c0]);
    for (uint32_t k = 1; k + 1 < mesh.facet_size(f); ++k)
        n = n + cross(position(mesh, mesh.corners[c0 + k]) - p0, position(mesh, mesh.corners[c0 + k + 1]) - p0);
    return normalize(n);
}

struct Camera {
    Vec3 eye, forward, right, up;
    double focal;  // pixels
};

Camera look_at(Vec3 eye, Vec3 target, Vec3 up_hint, double fov, uint32_t height) {
    Camera cam;
    cam.eye = eye;
    cam.forward = normalize(target - eye);
    if (std::fabs(dot(normalize(up_hint), cam.forward)) > 0.999) up_hint = {1, 0, 0};
    cam.right = normalize(cross(cam.forward, up_hint));
    cam.up = cross(cam.right, cam.forward);
    cam.focal = 0.5 * height / std::tan(0.5 * fov * kPi / 180);
    return cam;
}

// The longest interior edge whose two sides have different UVs, as a camera
// looking straight at its midpoint; false if there is no seam.
bool seam_camera(const Mesh& mesh, double fov, uint32_t height, Camera* cam) {
    const Connectivity conn = build_connectivity(mesh);
    double longest = -1;
    size_t best = 0;
    for (size_t c = 0; c < mesh.corner_count(); ++c) {
        const int32_t o = conn.opposite[c];
        if (o < 0 || size_t(o) < c) continue;
        const size_t cn = conn.next[c], on = conn.next[size_t(o)];
        const bool same = mesh.uvs[2 * c] == mesh.uvs[2 * on] && mesh.uvs[2 * c + 1] == mesh.uvs[2 * on + 1] &&
                          mesh.uvs[2 * cn] == mesh.uvs[2 * size_t(o)] &&
                          mesh.uvs[2 * cn + 1] == mesh.uvs[2 * size_t(o) + 1];
        if (same) continue;
        const Vec3 d = position(mesh, mesh.corners[cn]) - position(mesh, mesh.corners[c]);
        const double len = std::sqrt(dot(d, d));
        if (len > longest) longest = len, best = c;
    }
    if (longest <= 0) return false;
    const size_t cn = conn.next[best];
    const Vec3 a = position(mesh, mesh.corners[best]), b = position(mesh, mesh.corners[cn]);
    const Vec3 mid = 0.5 * (a + b);
    const Vec3 n = normalize(facet_normal(mesh, conn.corner_facet[best]) +
                             facet_normal(mesh, conn.corner_facet[size_t(conn.opposite[best])]));
    // The edge fills about two thirds of the picture height, running upwards.
    const double distance = 0.75 * longest / std::tan(0.5 * fov * kPi / 180);
    *cam = look_at(mid + distance * n, mid, b - a, fov, height);
    return true;
}

}  // namespace

double texel_space(double u, uint32_t size, iseam_filter filter) {
    return texels_on_integers(filter) ? u * size - 0.5 : u * size;
}

vector<float> render(const Mesh& mesh, const ImageView& texture, const RenderOptions& options, uint32_t width,
                          uint32_t height) {
    ISEAM_CHECK(width >= 1 && height >= 1 && width <= 16384 && height <= 16384, ISEAM_STATUS_INVALID_ARGUMENT,
                "render: picture size %ux%u is out of [1, 16384]", width, height);
    ISEAM_CHECK(mesh.has_uvs(), ISEAM_STATUS_INVALID_MESH, "render: the mesh has no UVs");
    ISEAM_CHECK(influence_half_width(options.filter) > 0, ISEAM_STATUS_INVALID_ARGUMENT, "render: unknown filter %d",
                int(options.filter));
    ISEAM_CHECK(std::isfinite(options.fov) && options.fov > 1 && options.fov < 170, ISEAM_STATUS_INVALID_ARGUMENT,
                "render: field of view %g is out of (1, 170) degrees", options.fov);
    ISEAM_CHECK(mesh.vertex_count() > 0, ISEAM_STATUS_INVALID_MESH, "render: the mesh has no vertices");

    // Bounding sphere (box centre, farthest vertex).
    Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (size_t v = 0; v < mesh.vertex_count(); ++v) {
        const Vec3 p = position(mesh, v);
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    const Vec3 centre = 0.5 * (lo + hi);
    double radius = 0;
    for (size_t v = 0; v < mesh.vertex_count(); ++v) {
        const Vec3 d = position(mesh, v) - centre;
        radius = std::max(radius, std::sqrt(dot(d, d)));
    }
    if (radius == 0) radius = 1;

    Camera cam;
    if (!(options.zoom_on_seams && seam_camera(mesh, options.fov, height, &cam))) {
        ISEAM_CHECK(!options.zoom_on_seams, ISEAM_STATUS_INVALID_MESH, "render: --zoom-on-seams: the mesh has no seam edge");
        const double az = options.azimuth * kPi / 180, el = options.elevation * kPi / 180;
        const Vec3 dir{std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
        const double fov = std::min(options.fov * width / height, options.fov);
        const double distance = 1.05 * radius / std::sin(0.5 * fov * kPi / 180);
        cam = look_at(centre + distance * dir, centre, {0, 1, 0}, options.fov, height);
    }

    vector<float> rgb(size_t(width) * height * 3, options.output_uvs ? 0.0f : 0.2f);
    vector<double> depth(size_t(width) * height, std::numeric_limits<double>::infinity());
    const double near_plane = 1e-4 * radius;
    const double cx = 0.5 * width, cy = 0.5 * height;
    for (size_t f = 0; f < mesh.facet_count(); ++f) {
        const Vec3 normal = facet_normal(mesh, f);
        const uint32_t c0 = mesh.facet_offsets[f];
        for (uint32_t k = 1; k + 1 < mesh.facet_size(f); ++k) {
            const uint32_t cs[3] = {c0, c0 + k, c0 + k + 1};
            Vec3 world[3];
            double sx[3], sy[3], inv_w[3];
            bool visible = true;
            for (int a = 0; a < 3; ++a) {
                world[a] = position(mesh, mesh.corners[cs[a]]);
                const Vec3 d = world[a] - cam.eye;
                const double z = dot(d, cam.forward);
                if (z < near_plane) visible = false;  // crosses the near plane: skipped, not clipped
                inv_w[a] = 1 / z;
                sx[a] = cx + cam.focal * dot(d, cam.right) * inv_w[a];
                sy[a] = cy - cam.focal * dot(d, cam.up) * inv_w[a];
            }
            if (!visible) continue;
            const double area = (sx[1] - sx[0]) * (sy[2] - sy[0]) - (sx[2] - sx[0]) * (sy[1] - sy[0]);
            if (area == 0 || !std::isfinite(area)) continue;
            const int x0 = std::max(0, int(std::floor(std::min({sx[0], sx[1], sx[2]}))));
            const int x1 = std::min(int(width) - 1, int(std::ceil(std::max({sx[0], sx[1], sx[2]}))));
            const int y0 = std::max(0, int(std::floor(std::min({sy[0], sy[1], sy[2]}))));
            const int y1 = std::min(int(height) - 1, int(std::ceil(std::max({sy[0], sy[1], sy[2]}))));
            const double view = std::fabs(dot(normal, normalize(cam.eye - (1.0 / 3) * (world[0] + world[1] + world[2]))));
            for (int y = y0; y <= y1; ++y)
                for (int x = x0; x <= x1; ++x) {
                    const double px = x + 0.5, py = y + 0.5;
                    double b[3];
                    for (int a = 0; a < 3; ++a) {
                        const int p = (a + 1) % 3, q = (a + 2) % 3;
                        b[a] = ((sx[q] - sx[p]) * (py - sy[p]) - (px - sx[p]) * (sy[q] - sy[p])) / area;
                    }
                    if (b[0] < 0 || b[1] < 0 || b[2] < 0) continue;
                    const double iw = b[0] * inv_w[0] + b[1] * inv_w[1] + b[2] * inv_w[2];
                    const double z = 1 / iw;
                    const size_t pixel = size_t(y) * width + size_t(x);
                    if (!(z < depth[pixel])) continue;
                    depth[pixel] = z;
                    double pc[3];  // perspective-correct barycentrics
                    for (int a = 0; a < 3; ++a) pc[a] = b[a] * inv_w[a] * z;
                    double u = 0, v = 0;
                    for (int a = 0; a < 3; ++a) {
                        u += pc[a] * mesh.uvs[2 * cs[a]];
                        v += pc[a] * mesh.uvs[2 * cs[a] + 1];
                    }
                    float* out = &rgb[3 * pixel];
                    if (options.output_uvs) {
                        out[0] = float(u), out[1] = float(v), out[2] = 1.0f;
                        continue;
                    }
                    float s[4] = {0, 0, 0, 1};
                    sample(texture, options.filter, texel_space(u, texture.width, options.filter),
                           texel_space(v, texture.height, options.filter), s);
                    if (texture.channels <= 2) s[1] = s[2] = s[0];
                    if (options.diff) {
                        const Vec3 w = pc[0] * world[0] + pc[1] * world[1] + pc[2] * world[2];
                        const double p3[3] = {w.x, w.y, w.z};
                        float exact[3];
                        eval_pattern(*options.diff, p3, exact);
                        for (int c = 0; c < 3; ++c)
                            out[c] = float(std::min(1.0, options.diff_gain * std::fabs(double(s[c]) - exact[c])));
                    } else {
                        const double shade = options.shading ? 0.3 + 0.7 * view : 1.0;
                        for (int c = 0; c < 3; ++c) out[c] = float(shade * s[c]);
                    }
                }
        }
    }
    return rgb;
}

}  // namespace iseam
