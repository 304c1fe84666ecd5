/* Generated GPP meshes, see models.h. */
#include "models.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------- helpers */

static uint64_t models_splitmix64(uint64_t* state) {
    uint64_t z = (*state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/* Allocates the arrays of *m (uvs only if with_uvs); zeroes *m on failure. */
static int models_alloc(model_mesh* m, size_t vertices, size_t facets, size_t corners, int with_uvs) {
    memset(m, 0, sizeof *m);
    m->positions = (double*)malloc((vertices ? vertices : 1) * 3 * sizeof(double));
    m->facet_sizes = (uint32_t*)malloc((facets ? facets : 1) * sizeof(uint32_t));
    m->corners = (uint32_t*)malloc((corners ? corners : 1) * sizeof(uint32_t));
    m->uvs = with_uvs ? (double*)malloc((corners ? corners : 1) * 2 * sizeof(double)) : NULL;
    if (!m->positions || !m->facet_sizes || !m->corners || (with_uvs && !m->uvs)) {
        model_free(m);
        return -1;
    }
    m->vertex_count = vertices;
    m->facet_count = facets;
    m->corner_count = corners;
    return 0;
}

static void models_normalize(double* p) {
    double l = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    if (l > 0) {
        p[0] /= l;
        p[1] /= l;
        p[2] /= l;
    }
}

/* Appends quad (a, b, c, d) with UVs (u0,v0), (u0+1,v0), (u0+1,v0+1), (u0,v0+1). */
static void models_put_quad(model_mesh* m, size_t* f, uint32_t a, uint32_t b, uint32_t c, uint32_t d, double u0,
                            double v0) {
    const size_t k = 4 * *f;
    const uint32_t q[4] = {a, b, c, d};
    const double du[4] = {0, 1, 1, 0}, dv[4] = {0, 0, 1, 1};
    int i;
    m->facet_sizes[*f] = 4;
    for (i = 0; i < 4; ++i) {
        m->corners[k + i] = q[i];
        if (m->uvs) {
            m->uvs[2 * (k + i)] = u0 + du[i];
            m->uvs[2 * (k + i) + 1] = v0 + dv[i];
        }
    }
    ++*f;
}

/* The model's UVs, or for a pure quad mesh without UVs a new array of unit
 * squares (*owned set to 1). NULL if neither (or out of memory). */
static const double* models_uvs_or_unit_squares(const model_mesh* in, int* owned) {
    size_t f, c = 0;
    double* uvs;
    *owned = 0;
    if (in->uvs) return in->uvs;
    for (f = 0; f < in->facet_count; ++f)
        if (in->facet_sizes[f] != 4) return NULL;
    uvs = (double*)malloc((in->corner_count ? in->corner_count : 1) * 2 * sizeof(double));
    if (!uvs) return NULL;
    for (f = 0; f < in->facet_count; ++f, c += 4) {
        const double sq[8] = {0, 0, 1, 0, 1, 1, 0, 1};
        memcpy(uvs + 2 * c, sq, sizeof sq);
    }
    *owned = 1;
    return uvs;
}

static int models_valid(const model_mesh* in) {
    return in && in->positions && in->facet_sizes && in->corners && in->facet_count > 0;
}

/* ---------------------------------------------------------- generators */

int model_cube_sphere(uint32_t n, model_mesh* out) {
    /* Each cube face: origin O, axes U, V in the integer lattice [0, n]^3, with
     * U x V pointing outwards so that quads run counter-clockwise seen from
     * outside and their UVs (i, j) have positive area. */
    static const int face[6][3][3] = {
        {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, /* +X: O = (n,0,0) */
        {{0, 0, 0}, {0, 0, 1}, {0, 1, 0}}, /* -X */
        {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}}, /* +Y: O = (0,n,0) */
        {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}, /* -Y */
        {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}}, /* +Z: O = (0,0,n) */
        {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}}, /* -Z */
    };
    size_t side, lattice_size, next_vertex = 0, f = 0;
    int32_t* lattice;
    uint32_t* grid;
    int s;
    if (!out) return -1;
    memset(out, 0, sizeof *out);
    if (n < 1 || n > 1024) return -1;
    side = (size_t)n + 1;
    lattice_size = side * side * side;
    lattice = (int32_t*)malloc(lattice_size * sizeof(int32_t));
    grid = (uint32_t*)malloc(side * side * sizeof(uint32_t));
    if (!lattice || !grid || models_alloc(out, 6 * (size_t)n * n + 2, 6 * (size_t)n * n, 24 * (size_t)n * n, 1)) {
        free(lattice);
        free(grid);
        return -1;
    }
    for (size_t k = 0; k < lattice_size; ++k) lattice[k] = -1;
    for (s = 0; s < 6; ++s) {
        uint32_t i, j;
        for (j = 0; j <= n; ++j)
            for (i = 0; i <= n; ++i) {
                long p[3];
                int a;
                size_t key;
                for (a = 0; a < 3; ++a) p[a] = (long)face[s][0][a] * n + (long)face[s][1][a] * i + (long)face[s][2][a] * j;
                key = ((size_t)p[0] * side + (size_t)p[1]) * side + (size_t)p[2];
                if (lattice[key] < 0) {
                    double* q = out->positions + 3 * next_vertex;
                    for (a = 0; a < 3; ++a) q[a] = (double)p[a] - 0.5 * n;
                    models_normalize(q);
                    lattice[key] = (int32_t)next_vertex++;
                }
                grid[j * side + i] = (uint32_t)lattice[key];
            }
        for (j = 0; j < n; ++j)
            for (i = 0; i < n; ++i)
                models_put_quad(out, &f, grid[j * side + i], grid[j * side + i + 1], grid[(j + 1) * side + i + 1],
                                grid[(j + 1) * side + i], i, j);
    }
    free(lattice);
    free(grid);
    out->vertex_count = next_vertex; /* 6n^2 + 2 by Euler's formula */
    return 0;
}

int model_torus(uint32_t n, uint32_t m, model_mesh* out) {
    const double pi = 3.14159265358979323846, R = 1.0, r = 0.4;
    uint32_t i, j;
    size_t f = 0;
    if (!out) return -1;
    memset(out, 0, sizeof *out);
    if (n < 3 || m < 3 || (uint64_t)n * m > (1u << 26)) return -1;
    if (models_alloc(out, (size_t)n * m, (size_t)n * m, 4 * (size_t)n * m, 1)) return -1;
    for (j = 0; j < m; ++j)
        for (i = 0; i < n; ++i) {
            /* u = i follows the major circle, v = j the tube: dp/du x dp/dv points outwards. */
            const double theta = 2 * pi * i / n, phi = 2 * pi * j / m;
            double* p = out->positions + 3 * ((size_t)j * n + i);
            p[0] = (R + r * cos(phi)) * cos(theta);
            p[1] = (R + r * cos(phi)) * sin(theta);
            p[2] = r * sin(phi);
        }
    for (j = 0; j < m; ++j)
        for (i = 0; i < n; ++i) {
            const uint32_t i1 = (i + 1) % n, j1 = (j + 1) % m;
            models_put_quad(out, &f, j * n + i, j * n + i1, j1 * n + i1, j1 * n + i, i, j);
        }
    return 0;
}

int model_cylinder(uint32_t n, uint32_t m, model_mesh* out) {
    const double pi = 3.14159265358979323846;
    uint32_t i, j;
    size_t f = 0;
    if (!out) return -1;
    memset(out, 0, sizeof *out);
    if (n < 3 || m < 1 || (uint64_t)n * (m + 1) > (1u << 26)) return -1;
    if (models_alloc(out, (size_t)n * (m + 1), (size_t)n * m, 4 * (size_t)n * m, 1)) return -1;
    for (j = 0; j <= m; ++j)
        for (i = 0; i < n; ++i) {
            const double theta = 2 * pi * i / n;
            double* p = out->positions + 3 * ((size_t)j * n + i);
            p[0] = cos(theta);
            p[1] = sin(theta);
            p[2] = (double)j / m;
        }
    for (j = 0; j < m; ++j)
        for (i = 0; i < n; ++i) {
            const uint32_t i1 = (i + 1) % n;
            models_put_quad(out, &f, j * n + i, j * n + i1, (j + 1) * n + i1, (j + 1) * n + i, i, j);
        }
    return 0;
}

int model_grid(uint32_t n, uint32_t m, model_mesh* out) {
    uint32_t i, j;
    size_t f = 0;
    const double scale = 1.0 / (n > m ? n : m);
    if (!out) return -1;
    memset(out, 0, sizeof *out);
    if (n < 1 || m < 1 || (uint64_t)(n + 1) * (m + 1) > (1u << 26)) return -1;
    if (models_alloc(out, (size_t)(n + 1) * (m + 1), (size_t)n * m, 4 * (size_t)n * m, 1)) return -1;
    for (j = 0; j <= m; ++j)
        for (i = 0; i <= n; ++i) {
            double* p = out->positions + 3 * ((size_t)j * (n + 1) + i);
            p[0] = i * scale;
            p[1] = j * scale;
            p[2] = 0;
        }
    for (j = 0; j < m; ++j)
        for (i = 0; i < n; ++i) {
            const uint32_t w = n + 1;
            models_put_quad(out, &f, j * w + i, j * w + i + 1, (j + 1) * w + i + 1, (j + 1) * w + i, i, j);
        }
    return 0;
}

/* Triangles of a convex solid around the origin, each turned to face outwards. */
static int models_convex_triangles(const double* positions, size_t vertices, const uint32_t* triangles,
                                   size_t count, model_mesh* out) {
    size_t f;
    if (models_alloc(out, vertices, count, 3 * count, 0)) return -1;
    memcpy(out->positions, positions, vertices * 3 * sizeof(double));
    for (f = 0; f < vertices; ++f) models_normalize(out->positions + 3 * f);
    for (f = 0; f < count; ++f) {
        const double* a = out->positions + 3 * triangles[3 * f];
        const double* b = out->positions + 3 * triangles[3 * f + 1];
        const double* c = out->positions + 3 * triangles[3 * f + 2];
        const double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        const double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        const double nrm[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                               e1[0] * e2[1] - e1[1] * e2[0]};
        const double outward = nrm[0] * (a[0] + b[0] + c[0]) + nrm[1] * (a[1] + b[1] + c[1]) + nrm[2] * (a[2] + b[2] + c[2]);
        out->facet_sizes[f] = 3;
        out->corners[3 * f] = triangles[3 * f];
        out->corners[3 * f + 1] = outward > 0 ? triangles[3 * f + 1] : triangles[3 * f + 2];
        out->corners[3 * f + 2] = outward > 0 ? triangles[3 * f + 2] : triangles[3 * f + 1];
    }
    return 0;
}

int model_tetrahedron(model_mesh* out) {
    static const double p[12] = {1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1};
    static const uint32_t t[12] = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2};
    if (!out) return -1;
    return models_convex_triangles(p, 4, t, 4, out);
}

int model_mixed_polygons(model_mesh* out) {
    /* Vertices 0-4: bottom ring (z = -0.5), 5-9: top ring (z = 0.5), 10: apex. */
    uint32_t k, f = 0, c = 0;
    if (!out || models_alloc(out, 11, 11, 5 + 4 * 5 + 3 * 5, 0)) return -1;
    for (k = 0; k < 5; ++k) {
        const double a = 2.0 * 3.14159265358979323846 * k / 5;
        out->positions[3 * k] = out->positions[3 * (k + 5)] = cos(a);
        out->positions[3 * k + 1] = out->positions[3 * (k + 5) + 1] = sin(a);
        out->positions[3 * k + 2] = -0.5;
        out->positions[3 * (k + 5) + 2] = 0.5;
    }
    out->positions[30] = out->positions[31] = 0, out->positions[32] = 1.0;
    /* Outward orientation: the bottom seen from below, the sides from outside. */
    out->facet_sizes[f++] = 5;
    for (k = 0; k < 5; ++k) out->corners[c++] = 4 - k;
    for (k = 0; k < 5; ++k) {
        out->facet_sizes[f++] = 4;
        out->corners[c++] = k, out->corners[c++] = (k + 1) % 5;
        out->corners[c++] = 5 + (k + 1) % 5, out->corners[c++] = 5 + k;
    }
    for (k = 0; k < 5; ++k) {
        out->facet_sizes[f++] = 3;
        out->corners[c++] = 5 + k, out->corners[c++] = 5 + (k + 1) % 5, out->corners[c++] = 10;
    }
    return 0;
}

int model_octahedron(model_mesh* out) {
    /* 0: +x, 1: -x, 2: +y, 3: -y, 4: +z, 5: -z; one triangle per octant. */
    static const double p[18] = {1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1};
    uint32_t t[24];
    int o;
    if (!out) return -1;
    for (o = 0; o < 8; ++o) {
        t[3 * o] = (uint32_t)(o & 1);
        t[3 * o + 1] = (uint32_t)(2 + ((o >> 1) & 1));
        t[3 * o + 2] = (uint32_t)(4 + ((o >> 2) & 1));
    }
    return models_convex_triangles(p, 6, t, 8, out);
}

/* Half-edge key for sorting: (min vertex, max vertex), then corner. */
typedef struct models_half_edge {
    uint64_t key;
    uint32_t corner;
} models_half_edge;

static int models_half_edge_cmp(const void* pa, const void* pb) {
    const models_half_edge* a = (const models_half_edge*)pa;
    const models_half_edge* b = (const models_half_edge*)pb;
    if (a->key != b->key) return a->key < b->key ? -1 : 1;
    return a->corner < b->corner ? -1 : (a->corner > b->corner);
}

int model_catmull_clark(const model_mesh* in, int with_uvs, model_mesh* out) {
    size_t f, c, k, edges = 0, first;
    uint32_t* facet_first = NULL;
    uint32_t* corner_edge = NULL;
    models_half_edge* he = NULL;
    size_t q = 0;
    if (!out) return -1;
    memset(out, 0, sizeof *out);
    if (!models_valid(in)) return -1;
    facet_first = (uint32_t*)malloc((in->facet_count + 1) * sizeof(uint32_t));
    corner_edge = (uint32_t*)malloc(in->corner_count * sizeof(uint32_t));
    he = (models_half_edge*)malloc(in->corner_count * sizeof(models_half_edge));
    if (!facet_first || !corner_edge || !he) goto fail;
    facet_first[0] = 0;
    for (f = 0; f < in->facet_count; ++f) facet_first[f + 1] = facet_first[f] + in->facet_sizes[f];
    if (facet_first[in->facet_count] != in->corner_count) goto fail;
    /* Number the edges: corner c's edge runs from c to the next corner. */
    for (f = 0; f < in->facet_count; ++f)
        for (c = facet_first[f]; c < facet_first[f + 1]; ++c) {
            const size_t nc = c + 1 < facet_first[f + 1] ? c + 1 : facet_first[f];
            const uint64_t a = in->corners[c], b = in->corners[nc];
            he[c].key = a < b ? (a << 32) | b : (b << 32) | a;
            he[c].corner = (uint32_t)c;
        }
    qsort(he, in->corner_count, sizeof *he, models_half_edge_cmp);
    for (k = 0; k < in->corner_count; ++k) {
        if (k > 0 && he[k].key != he[k - 1].key) ++edges;
        corner_edge[he[k].corner] = (uint32_t)edges;
    }
    ++edges;
    if (models_alloc(out, in->vertex_count + edges + in->facet_count, in->corner_count, 4 * in->corner_count,
                     with_uvs != 0))
        goto fail;
    /* Vertices: originals, then edge points, then face points. */
    memcpy(out->positions, in->positions, in->vertex_count * 3 * sizeof(double));
    for (k = 0; k < in->vertex_count; ++k) models_normalize(out->positions + 3 * k);
    first = 0;
    for (k = 0; k < in->corner_count; ++k) {
        if (k == 0 || he[k].key != he[k - 1].key) {
            const uint32_t a = (uint32_t)(he[k].key >> 32), b = (uint32_t)(he[k].key & 0xffffffffu);
            double* p = out->positions + 3 * (in->vertex_count + first);
            int d;
            for (d = 0; d < 3; ++d) p[d] = 0.5 * (in->positions[3 * a + d] + in->positions[3 * b + d]);
            models_normalize(p);
            ++first;
        }
    }
    for (f = 0; f < in->facet_count; ++f) {
        double* p = out->positions + 3 * (in->vertex_count + edges + f);
        int d;
        for (d = 0; d < 3; ++d) {
            double s = 0;
            for (c = facet_first[f]; c < facet_first[f + 1]; ++c) s += in->positions[3 * in->corners[c] + d];
            p[d] = s / in->facet_sizes[f];
        }
        models_normalize(p);
    }
    /* Quad of corner c: (vertex, its edge point, face point, previous edge point). */
    for (f = 0; f < in->facet_count; ++f)
        for (c = facet_first[f]; c < facet_first[f + 1]; ++c) {
            const size_t pc = c > facet_first[f] ? c - 1 : facet_first[f + 1] - 1;
            models_put_quad(out, &q, in->corners[c], (uint32_t)(in->vertex_count + corner_edge[c]),
                            (uint32_t)(in->vertex_count + edges + f), (uint32_t)(in->vertex_count + corner_edge[pc]),
                            0, 0);
        }
    free(facet_first);
    free(corner_edge);
    free(he);
    return 0;
fail:
    free(facet_first);
    free(corner_edge);
    free(he);
    model_free(out);
    return -1;
}

int model_triangulate(const model_mesh* in, model_mesh* out) {
    size_t f, c = 0, triangles = 0, t = 0;
    int owned = 0;
    const double* uvs;
    if (!out) return -1;
    memset(out, 0, sizeof *out);
    if (!models_valid(in)) return -1;
    for (f = 0; f < in->facet_count; ++f) {
        if (in->facet_sizes[f] < 3) return -1;
        triangles += in->facet_sizes[f] - 2;
    }
    uvs = models_uvs_or_unit_squares(in, &owned);
    if (!uvs) return -1;
    if (models_alloc(out, in->vertex_count, triangles, 3 * triangles, 1)) {
        if (owned) free((void*)uvs);
        return -1;
    }
    memcpy(out->positions, in->positions, in->vertex_count * 3 * sizeof(double));
    for (f = 0; f < in->facet_count; c += in->facet_sizes[f], ++f) {
        uint32_t k;
        for (k = 1; k + 1 < in->facet_sizes[f]; ++k, ++t) {
            const size_t src[3] = {c, c + k, c + k + 1};
            int i;
            out->facet_sizes[t] = 3;
            for (i = 0; i < 3; ++i) {
                out->corners[3 * t + i] = in->corners[src[i]];
                out->uvs[2 * (3 * t + i)] = uvs[2 * src[i]];
                out->uvs[2 * (3 * t + i) + 1] = uvs[2 * src[i] + 1];
            }
        }
    }
    if (owned) free((void*)uvs);
    return 0;
}

int model_rerandomize(const model_mesh* in, uint64_t seed, int32_t max_shift, model_mesh* out) {
    size_t f, c = 0;
    int owned = 0;
    const double* uvs;
    uint64_t state = seed;
    if (!out) return -1;
    memset(out, 0, sizeof *out);
    if (!models_valid(in) || max_shift < 0 || max_shift > (1 << 20)) return -1;
    uvs = models_uvs_or_unit_squares(in, &owned);
    if (!uvs) return -1;
    if (models_alloc(out, in->vertex_count, in->facet_count, in->corner_count, 1)) {
        if (owned) free((void*)uvs);
        return -1;
    }
    memcpy(out->positions, in->positions, in->vertex_count * 3 * sizeof(double));
    memcpy(out->facet_sizes, in->facet_sizes, in->facet_count * sizeof(uint32_t));
    memcpy(out->corners, in->corners, in->corner_count * sizeof(uint32_t));
    for (f = 0; f < in->facet_count; c += in->facet_sizes[f], ++f) {
        const uint64_t range = 2 * (uint64_t)max_shift + 1;
        const int r = (int)(models_splitmix64(&state) & 3);
        const double tx = (double)(int64_t)(models_splitmix64(&state) % range) - max_shift;
        const double ty = (double)(int64_t)(models_splitmix64(&state) % range) - max_shift;
        uint32_t k;
        for (k = 0; k < in->facet_sizes[f]; ++k) {
            const double x = uvs[2 * (c + k)], y = uvs[2 * (c + k) + 1];
            double rx, ry;
            switch (r) {
                case 0: rx = x; ry = y; break;
                case 1: rx = -y; ry = x; break;
                case 2: rx = -x; ry = -y; break;
                default: rx = y; ry = -x; break;
            }
            out->uvs[2 * (c + k)] = rx + tx;
            out->uvs[2 * (c + k) + 1] = ry + ty;
        }
    }
    if (owned) free((void*)uvs);
    return 0;
}

double* model_stretched_positions(const iseam_mesh_desc* d) {
    double* p = (double*)malloc(d->vertex_count * 3 * sizeof(double) + 1);
    double lo = INFINITY, hi = -INFINITY;
    size_t v;
    if (!p) return NULL;
    for (v = 0; v < d->vertex_count; ++v) lo = fmin(lo, d->positions[3 * v]), hi = fmax(hi, d->positions[3 * v]);
    for (v = 0; v < d->vertex_count; ++v) {
        const double t = hi > lo ? (d->positions[3 * v] - lo) / (hi - lo) : 0, scale = pow(8.0, t);
        int a;
        for (a = 0; a < 3; ++a) p[3 * v + a] = d->positions[3 * v + a] * scale;
    }
    return p;
}

iseam_mesh_desc model_desc(const model_mesh* model) {
    /* Filled by hand (not iseam_mesh_desc_init) so this file needs no symbol of the library. */
    iseam_mesh_desc d;
    memset(&d, 0, sizeof d);
    d.struct_size = sizeof d;
    if (!model) return d;
    d.positions = model->positions;
    d.vertex_count = model->vertex_count;
    d.facet_sizes = model->facet_sizes;
    d.corners = model->corners;
    d.facet_count = model->facet_count;
    d.uvs = model->uvs;
    return d;
}

void model_free(model_mesh* model) {
    if (!model) return;
    free(model->positions);
    free(model->facet_sizes);
    free(model->corners);
    free(model->uvs);
    memset(model, 0, sizeof *model);
}
