// Baking into an atlas (issue 6): every texel an atlas facet needs under its
// filter gets a value from a field evaluated at the texel's 3D surface point —
// a built-in procedural pattern, or a textured / vertex-coloured source mesh
// matched by closest point ("selected to active").
#pragma once

#include "types.hpp"

#include "memory.hpp"

namespace iseam {

// A built-in 3D pattern, evaluated at world-space points.
struct Pattern {
    enum Kind { Checker, Noise, Stripes } kind = Noise;
    double frequency = 8.0;  // cells (checker, noise) or stripe periods per world unit
};

// "checker", "noise", "stripes", with `frequency` cells across `size` world
// units, or across the longest side of mesh's bounding box when size is 0
// (per world unit without a mesh). Throws INVALID_ARGUMENT naming the pattern
// and the known ones, or a frequency that is not finite and > 0, or a size
// that is not finite and >= 0.
Pattern parse_pattern(const char* name, double frequency, double size, const Mesh* mesh);

// RGB in [0, 1] at p. Deterministic: value noise from a fixed integer hash.
void eval_pattern(const Pattern& pattern, const double p[3], float rgb[3]);

// One baked texel: its memory index (row * W + column) and the 3D point it
// reads, from the facet that needs it most (see bake_points()).
struct TexelPoint {
    uint32_t index;
    uint32_t facet;
    double point[3];
};

// The texels of a W x H atlas that the facets of mesh (hardware-convention
// UVs, DESIGN §2) need under filter: every texel whose open influence square
// meets a facet (polygons as fans from corner 0). A texel needed by several
// facets takes the one nearest in the L-infinity sense (0 = inside), ties to
// the lower facet; its point is the closest point of that facet's UV triangle,
// mapped to 3D by the triangle's barycentric map. Sorted by index.
vector<TexelPoint> bake_points(const Mesh& mesh, iseam_filter filter, uint32_t width, uint32_t height);
// The same choice of facet without the points: for each memory index the
// facet bake_points() gives the texel, UINT32_MAX where no facet needs it.
// Facets f with skip[f] != 0 are left out (skip: empty, or one per facet).
vector<uint32_t> required_texel_owners(const Mesh& mesh, iseam_filter filter, uint32_t width, uint32_t height,
                                       const vector<uint8_t>& skip);

// A source surface for bake_from_source(): triangles (fans of the facets) of
// mesh, with either a texture looked up bilinearly at the mesh's hardware UVs
// or per-vertex colours (#V by 3) interpolated barycentrically.
struct BakeSource {
    const Mesh* mesh = nullptr;
    const ImageView* texture = nullptr;  // or nullptr
    const float* vertex_colors = nullptr;  // #V by 3 when texture is nullptr
};

// RGBA floats (4 per texel, W*H*4, memory order) of the baked atlas; texels no
// facet needs are 0 (alpha too), baked texels have alpha 1.
vector<float> bake_procedural(const Mesh& mesh, iseam_filter filter, uint32_t width, uint32_t height,
                                   const Pattern& pattern);
// Same from a source surface. max_distance: largest accepted distance from a
// texel's point to the source surface (world units); <= 0 means 2% of the
// target mesh's bounding-box diagonal. Farther points fail with
// INVALID_MESH naming the atlas facet: the source is not the same surface.
vector<float> bake_from_source(const Mesh& mesh, iseam_filter filter, uint32_t width, uint32_t height,
                                    const BakeSource& source, double max_distance);

// Writes RGBA floats (as above) into image (same size): channels 1 = R,
// 2 = R + A, 3 = RGB, 4 = RGBA; integers rounded to nearest and clamped.
void store_rgba(const vector<float>& rgba, const ImageView& image);

// Closest points on a triangle soup (a bounding volume hierarchy).
class ClosestPoint {
public:
    explicit ClosestPoint(const Mesh& mesh);  // fans of the facets
    struct Hit {
        uint32_t facet = 0;
        uint32_t corner[3] = {0, 0, 0};  // corner indices of the fan triangle
        double bary[3] = {0, 0, 0};
        double distance = 0;
    };
    Hit query(const double p[3]) const;

private:
    struct Node {
        double lo[3], hi[3];
        uint32_t first, count;  // leaf: triangles [first, first + count); inner: count 0, children first, right
        uint32_t right;
    };
    struct Tri {
        uint32_t facet, c[3];
    };
    const Mesh& mesh_;
    vector<Tri> tris_;
    vector<Node> nodes_;
    uint32_t build(uint32_t first, uint32_t count, vector<double>& centroids);
};

}  // namespace iseam
