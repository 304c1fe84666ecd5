#include "mesh_check.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct mc_half_edge {
    uint64_t key;
    uint32_t corner;
    int forward;
} mc_half_edge;

static int mc_half_edge_cmp(const void* pa, const void* pb) {
    const mc_half_edge* a = (const mc_half_edge*)pa;
    const mc_half_edge* b = (const mc_half_edge*)pb;
    if (a->key != b->key) return a->key < b->key ? -1 : 1;
    return a->corner < b->corner ? -1 : (a->corner > b->corner);
}

int mc_topology_build(const uint32_t* facet_sizes, const uint32_t* corners, size_t facet_count,
                      size_t vertex_count, mc_topology* out) {
    size_t f, c, i, n = 0;
    mc_half_edge* he;
    memset(out, 0, sizeof *out);
    out->vertex_count = vertex_count;
    out->facet_count = facet_count;
    out->facet_first = (uint32_t*)malloc((facet_count + 1) * sizeof(uint32_t));
    if (!out->facet_first) return -1;
    out->facet_first[0] = 0;
    for (f = 0; f < facet_count; ++f) {
        const uint32_t s = facet_sizes ? facet_sizes[f] : 3;
        if (s < 3) return mc_topology_free(out), -1;
        out->facet_first[f + 1] = out->facet_first[f] + s;
    }
    n = out->corner_count = out->facet_first[facet_count];
    out->corner_facet = (uint32_t*)malloc((n ? n : 1) * sizeof(uint32_t));
    out->next = (uint32_t*)malloc((n ? n : 1) * sizeof(uint32_t));
    out->opposite = (int64_t*)malloc((n ? n : 1) * sizeof(int64_t));
    out->edge_corner = (uint32_t*)malloc((n ? n : 1) * sizeof(uint32_t));
    he = (mc_half_edge*)malloc((n ? n : 1) * sizeof(mc_half_edge));
    if (!out->corner_facet || !out->next || !out->opposite || !out->edge_corner || !he) {
        free(he);
        mc_topology_free(out);
        return -1;
    }
    for (f = 0; f < facet_count; ++f)
        for (c = out->facet_first[f]; c < out->facet_first[f + 1]; ++c) {
            const uint32_t nc = c + 1 < out->facet_first[f + 1] ? (uint32_t)c + 1 : out->facet_first[f];
            const uint64_t a = corners[c], b = corners[nc];
            out->corner_facet[c] = (uint32_t)f;
            out->next[c] = nc;
            out->opposite[c] = -1;
            he[c].key = a < b ? (a << 32) | b : (b << 32) | a;
            he[c].corner = (uint32_t)c;
            he[c].forward = a < b;
        }
    qsort(he, n, sizeof *he, mc_half_edge_cmp);
    for (i = 0; i < n;) {
        size_t j = i;
        while (j < n && he[j].key == he[i].key) ++j;
        ++out->edges;
        if (j - i == 1) {
            ++out->boundary_edges;
        } else if (j - i == 2 && he[i].forward != he[i + 1].forward) {
            out->opposite[he[i].corner] = he[i + 1].corner;
            out->opposite[he[i + 1].corner] = he[i].corner;
            out->edge_corner[out->interior_edges++] = he[i].corner;
        } else {
            ++out->bad_edges;
        }
        i = j;
    }
    free(he);
    return 0;
}

void mc_topology_free(mc_topology* t) {
    if (!t) return;
    free(t->facet_first);
    free(t->corner_facet);
    free(t->next);
    free(t->opposite);
    free(t->edge_corner);
    memset(t, 0, sizeof *t);
}

void mc_apply(int r, const double* t, const double* x, double* out) {
    double rx, ry;
    switch (r & 3) {
        case 0: rx = x[0]; ry = x[1]; break;
        case 1: rx = -x[1]; ry = x[0]; break;
        case 2: rx = -x[0]; ry = -x[1]; break;
        default: rx = x[1]; ry = -x[0]; break;
    }
    out[0] = rx + t[0];
    out[1] = ry + t[1];
}

int mc_transition(const double* a1, const double* b1, const double* a2, const double* b2, int* r, double* t) {
    const double d1[2] = {b1[0] - a1[0], b1[1] - a1[1]};
    const double d2[2] = {b2[0] - a2[0], b2[1] - a2[1]};
    const double zero[2] = {0, 0};
    int k;
    for (k = 0; k < 4; ++k) {
        double rd[2], ra[2], tt[2], check[2];
        mc_apply(k, zero, d1, rd);
        if (rd[0] != d2[0] || rd[1] != d2[1]) continue;
        mc_apply(k, zero, a1, ra);
        tt[0] = a2[0] - ra[0];
        tt[1] = a2[1] - ra[1];
        if (tt[0] != floor(tt[0]) || tt[1] != floor(tt[1])) continue;
        /* The subtraction above must have been exact: map both ends back. */
        mc_apply(k, tt, a1, check);
        if (check[0] != a2[0] || check[1] != a2[1]) continue;
        mc_apply(k, tt, b1, check);
        if (check[0] != b2[0] || check[1] != b2[1]) continue;
        *r = k;
        t[0] = tt[0];
        t[1] = tt[1];
        return 1;
    }
    return 0;
}

int mc_similarity(const double* a1, const double* b1, const double* a2, const double* b2, int* r, int* s,
                  double* t) {
    const double d1[2] = {b1[0] - a1[0], b1[1] - a1[1]};
    const double d2[2] = {b2[0] - a2[0], b2[1] - a2[1]};
    const double zero[2] = {0, 0};
    int k, e;
    for (e = -8; e <= 8; ++e)
        for (k = 0; k < 4; ++k) {
            const double f = ldexp(1.0, e);
            double rd[2], ra[2], x[2], check[2];
            mc_apply(k, zero, d1, rd);
            if (rd[0] * f != d2[0] || rd[1] * f != d2[1]) continue;
            mc_apply(k, zero, a1, ra);
            x[0] = a2[0] - f * ra[0];
            x[1] = a2[1] - f * ra[1];
            mc_apply(k, zero, b1, ra);
            check[0] = f * ra[0] + x[0];
            check[1] = f * ra[1] + x[1];
            if (check[0] != b2[0] || check[1] != b2[1]) continue;
            *r = k;
            *s = e;
            t[0] = x[0];
            t[1] = x[1];
            return 1;
        }
    return 0;
}

double mc_uv_area(const mc_topology* t, const double* uvs, size_t f) {
    double s = 0;
    uint32_t c;
    for (c = t->facet_first[f]; c < t->facet_first[f + 1]; ++c) {
        const uint32_t nc = t->next[c];
        s += uvs[2 * c] * uvs[2 * nc + 1] - uvs[2 * nc] * uvs[2 * c + 1];
    }
    return 0.5 * s;
}

size_t mc_vertex_holonomy(const mc_topology* t, const double* uvs, const uint32_t* corners, int* out) {
    size_t v, c, singular = 0;
    int64_t* first = (int64_t*)malloc((t->vertex_count ? t->vertex_count : 1) * sizeof(int64_t));
    if (!first) return (size_t)-1;
    for (v = 0; v < t->vertex_count; ++v) {
        first[v] = -1;
        out[v] = -1;
    }
    for (c = 0; c < t->corner_count; ++c)
        if (first[corners[c]] < 0) first[corners[c]] = (int64_t)c;
    for (v = 0; v < t->vertex_count; ++v) {
        /* Corner c sits at v; its edge leaves v. The opposite corner o runs
         * back into v, so next[o] is the neighbour facet's corner at v. */
        int64_t c0 = first[v], cur;
        int rot = 0, ok = 1;
        size_t steps = 0;
        if (c0 < 0) continue;
        cur = c0;
        do {
            const int64_t o = t->opposite[cur];
            int r;
            double tt[2];
            if (o < 0 || ++steps > t->corner_count) {
                ok = 0;
                break;
            }
            if (!mc_transition(uvs + 2 * cur, uvs + 2 * t->next[cur], uvs + 2 * t->next[o], uvs + 2 * o, &r, tt)) {
                ok = 0;
                break;
            }
            rot += r;
            cur = t->next[o];
        } while (cur != c0);
        if (!ok) continue;
        out[v] = rot & 3;
        if (out[v] != 0) ++singular;
    }
    free(first);
    return singular;
}
