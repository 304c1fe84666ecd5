/* Test-side mesh helpers, independent of the library: edge finding, exact
 * transitions from edge endpoints, UV areas. Used by test_models.c and
 * test_seam_oracle.c (the oracle must not trust the library's own edges). */
#ifndef ISEAM_TESTS_MESH_CHECK_H
#define ISEAM_TESTS_MESH_CHECK_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Half-edge connectivity. Corner c's edge runs from vertex corners[c] to
 * corners[next[c]]; opposite[c] is the corner of the other facet on that edge
 * (running the other way), -1 on the boundary or on a bad edge. */
typedef struct mc_topology {
    size_t vertex_count, facet_count, corner_count;
    uint32_t* facet_first;  /* facet_count + 1 */
    uint32_t* corner_facet; /* corner_count */
    uint32_t* next;         /* corner_count */
    int64_t* opposite;      /* corner_count */
    size_t edges;           /* distinct (min, max) vertex pairs */
    size_t boundary_edges;  /* used once */
    size_t bad_edges;       /* used 3+ times, or twice in the same direction */
    size_t interior_edges;
    uint32_t* edge_corner;  /* interior_edges: side-1 corner of each interior edge, in
                               (min vertex, max vertex) order; side 2 is opposite[] */
} mc_topology;

/* facet_sizes NULL: all triangles. Returns 0, or -1 on out of memory / bad sizes. */
int mc_topology_build(const uint32_t* facet_sizes, const uint32_t* corners, size_t facet_count,
                      size_t vertex_count, mc_topology* out);
void mc_topology_free(mc_topology* t);

/* The map x -> R^r x + t taking side 1's edge endpoints (a1, b1) exactly onto
 * side 2's (a2, b2), R the counter-clockwise quarter turn, t integer (in the
 * units of the coordinates). Returns 1 and sets *r, t[2] when one exists
 * exactly (bitwise equal doubles), 0 otherwise. For a zero-length edge any r
 * with an integer t is accepted (the first, r = 0..3). */
int mc_transition(const double* a1, const double* b1, const double* a2, const double* b2, int* r, double* t);

/* The same with a scale: x -> 2^s R^r x + t, |s| <= 8, t any double (edges
 * between facets of different levels, DESIGN §4.5). */
int mc_similarity(const double* a1, const double* b1, const double* a2, const double* b2, int* r, int* s,
                  double* t);

/* x -> R^r x + t. */
void mc_apply(int r, const double* t, const double* x, double* out);

/* Signed UV area (shoelace) of facet f's corners. */
double mc_uv_area(const mc_topology* t, const double* uvs, size_t f);

/* Holonomy of the GPP around each vertex: the sum, mod 4, of the quarter
 * turns of the transitions met walking once around it (0 = regular). Writes
 * vertex_count values: 0..3, or -1 for a boundary vertex, a vertex no facet
 * uses, or one where a transition is not exact. Returns the number of interior
 * vertices with a non-zero value. */
size_t mc_vertex_holonomy(const mc_topology* t, const double* uvs, const uint32_t* corners, int* out);

#ifdef __cplusplus
}
#endif

#endif
