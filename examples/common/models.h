/*
 * Small generated meshes with grid-preserving parameterizations (GPP), for the
 * demo, the tests and the Python tests. C99, depends on the public header only
 * (for iseam_mesh_desc) and needs no symbol of the library.
 *
 * Every generator fills a model_mesh whose arrays it allocates (malloc); free
 * them with model_free(). Generators return 0 on success, -1 on an invalid
 * argument or out of memory (then *out is left zeroed). Output is
 * deterministic (own splitmix64 stream, no rand()): connectivity and UVs are
 * exact integers, the same on every platform; positions of the curved models
 * come from libm (cos / sin may differ in the last bit between C libraries).
 *
 * Shapes, as in iseam_mesh_desc:
 *   positions     vertex_count by 3 doubles
 *   facet_sizes   facet_count corner counts
 *   corners       corner_count vertex indices (0-based), facets one after the
 *                 other, counter-clockwise seen from outside
 *   uvs           corner_count by 2 doubles (GPP coordinates, grid unit 1), or
 *                 NULL for a pure quad mesh in which every quad is one grid cell
 * Every facet with UVs has positive UV area (UV orientation agrees with the
 * facet orientation).
 */
#ifndef ISEAM_EXAMPLES_MODELS_H
#define ISEAM_EXAMPLES_MODELS_H

#include <stddef.h>
#include <stdint.h>

#include "iseam/iseam.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct model_mesh {
    double* positions;
    size_t vertex_count;
    uint32_t* facet_sizes;
    uint32_t* corners;
    size_t facet_count;
    size_t corner_count;
    double* uvs;
} model_mesh;

/* Cube-sphere: each of the 6 faces of a cube is an n x n grid of quads
 * (n >= 1), vertices shared along the cube's edges and projected onto the unit
 * sphere. UVs in a per-cube-face frame: quad (i, j) of a face has corners
 * (i,j), (i+1,j), (i+1,j+1), (i,j+1), so transitions between cube faces are
 * quarter turns plus integer shifts, and the 8 cube corners are valence-3
 * singular vertices (index +1/4 each). 6n^2 quads, 6n^2 + 2 vertices. */
int model_cube_sphere(uint32_t n, model_mesh* out);

/* Torus (major radius 1, minor radius 0.4), n quads around the axis by m
 * around the tube (n, m >= 3). Global UVs: quad (i, j) has corners (i,j) ..
 * (i,j+1), so the two wrap seams are integer shifts (n, 0) and (0, m). No
 * singular vertex. n*m quads, n*m vertices. */
int model_torus(uint32_t n, uint32_t m, model_mesh* out);

/* Open cylinder (radius 1, height 1) with two boundary loops: n quads around
 * (n >= 3) by m along the axis (m >= 1); UVs (i, j) as for the torus, one wrap
 * seam of shift (n, 0). n*m quads, n*(m+1) vertices. */
int model_cylinder(uint32_t n, uint32_t m, model_mesh* out);

/* Flat n x m grid patch in the z = 0 plane (a disk: one boundary loop, no
 * seam), normal +z, UVs (i, j). n*m quads, (n+1)*(m+1) vertices. */
int model_grid(uint32_t n, uint32_t m, model_mesh* out);

/* Regular tetrahedron / octahedron inscribed in the unit sphere: closed
 * triangle meshes without UVs, to feed model_catmull_clark(). */
int model_tetrahedron(model_mesh* out);
int model_octahedron(model_mesh* out);

/* A closed quad-dominant-like polygon mesh without UVs: a pentagonal prism
 * (bottom cap one pentagon, five quads around) whose top is a fan of five
 * triangles about a raised apex. Triangles, quads and a pentagon, as a
 * quad-dominant remesher gives them; the library splits it into quads. 11
 * facets, 11 vertices. */
int model_mixed_polygons(model_mesh* out);

/* The connectivity of one Catmull-Clark step of a closed or open polygon mesh:
 * a k-gon gives k quads (vertex, edge point, face point, edge point), edge
 * points at edge midpoints and face points at centroids, all projected onto the
 * unit sphere (the bases above are centred at the origin). with_uvs = 0 leaves
 * uvs NULL (each quad is then one grid cell for the library); with_uvs = 1
 * gives every quad the unit square (0,0), (1,0), (1,1), (0,1) explicitly,
 * starting at its original-vertex corner. */
int model_catmull_clark(const model_mesh* in, int with_uvs, model_mesh* out);

/* Splits every facet into triangles by a fan from its first corner (a quad
 * along its corner 0 - corner 2 diagonal), keeping per-corner UVs. A model
 * without UVs gets its unit squares first (only for pure quad meshes). */
int model_triangulate(const model_mesh* in, model_mesh* out);

/* Re-randomisation (DESIGN §8): moves each facet's UVs by its own random
 * quarter turn and integer translation in [-max_shift, max_shift]^2 (a
 * splitmix64 stream seeded with seed). The result is still a GPP, with other
 * seams. A model without UVs gets its unit squares first (pure quad meshes
 * only). max_shift <= 2^20. */
int model_rerandomize(const model_mesh* in, uint64_t seed, int32_t max_shift, model_mesh* out);

/* The positions of d scaled by 8^t, t = (x - min x) / (max x - min x) the
 * vertex's place along x: a grid cell's size on the surface then varies 8x
 * over the mesh, its GPP unchanged (adaptive levels from a texel density).
 * 3 * d->vertex_count doubles from malloc, for the caller to free; NULL when
 * out of memory. */
double* model_stretched_positions(const iseam_mesh_desc* d);

/* A view of the model for iseam_atlas_build(); borrows the arrays. */
iseam_mesh_desc model_desc(const model_mesh* model);

/* Frees the arrays and zeroes *model; NULL is fine. */
void model_free(model_mesh* model);

#ifdef __cplusplus
}
#endif

#endif /* ISEAM_EXAMPLES_MODELS_H */
