/* The seam oracle (DESIGN §8), the acceptance test of the whole pipeline.
 *
 * For generated GPPs (examples/common/models.h) and the meshes of
 * ../shared/gpp, for every filter and a few base scales: build an atlas through
 * the public API, fill it with random texels (RGBA uint8 and RGBA float32),
 * stitch, and check, with this file's own edge finding and its own sampler
 * (tests/support/ref_sampler.c, not iseam_sample):
 *   - exact: on every interior edge the two facets' exact texel coordinates
 *     differ by a quarter turn + integer shift; random points of the edge seen
 *     from both sides give the same filtered value (|diff| <= 1e-9);
 *   - written UVs: the same with the float32-rounded atlas UVs (< 0.25/255),
 *     and iseam_seam_error() agrees (< 0.25/255);
 *   - before stitching the seams are visible (the check can fail);
 *   - texels that no stitch row writes keep their bits; stitching twice equals
 *     stitching once;
 *   - the UV map is one-to-one (exact integer overlap test) and every texel a
 *     facet may read lies inside the atlas;
 *   - bilinear with an even scale leaves no constrained inner texel;
 *   - the build is deterministic (UVs and stitch map bytes);
 *   - the outputs are the ones recorded in tests/data/golden_outputs.txt: the
 *     FNV-1a digests of atlas.ism and atlas.obj per configuration (the
 *     adaptive ones of --levels too, keyed by their level mode), written by
 *     an earlier build of the pipeline (ISEAM_GOLDEN_WRITE=FILE appends this
 *     run's lines to FILE instead of checking). A restructured pipeline must
 *     give the same bytes; a deliberate change regenerates the file.
 * One line per model x filter x scale is printed.
 *
 * ISEAM_TEST_QUICK=1 trims the model list (sanitizer runs). Run with --large
 * for the large models (nefertiti_100k_gpp, bunny_7k_ccquad_gpp), with --mip
 * for the seamless MIP levels (run_mip_config: every level < L exact, a
 * trilinear blend of two levels continuous, level L reported).
 * ISEAM_ORACLE_TESTS=oracle_generated* runs only the matching tests, and
 * ISEAM_ORACLE_MODELS=bunny only the models whose name contains "bunny". */
#define _POSIX_C_SOURCE 200809L

#include <dirent.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <cmocka.h>

#include "iseam/iseam.h"
#include "models.h"
#include "support/mesh_check.h"
#include "support/ref_sampler.h"

#ifndef ISEAM_SHARED_GPP_DIR
#define ISEAM_SHARED_GPP_DIR "../shared/gpp"
#endif

static const iseam_filter kFilters[4] = {ISEAM_FILTER_NEAREST, ISEAM_FILTER_BILINEAR, ISEAM_FILTER_BIQUADRATIC,
                                         ISEAM_FILTER_BICUBIC};

/* ------------------------------------------------------------ failures */

/* Checks inside the loops count failures and print the first few of each
 * configuration (model, filter, scale), so one run shows the whole picture;
 * each cmocka test asserts the total at its end. */
static struct {
    char model[96];
    const char* filter;
    uint32_t scale;
    int failures;
} g_ctx;
static int g_total_failures;

#define ORACLE_CHECK(cond, ...)                                                                              \
    do {                                                                                                     \
        if (!(cond)) {                                                                                       \
            ++g_total_failures;                                                                              \
            if (g_ctx.failures++ < 8) {                                                                      \
                fprintf(stderr, "  FAIL [%s %s k=%u] %s:%d: ", g_ctx.model, g_ctx.filter, g_ctx.scale, __FILE__, \
                        __LINE__);                                                                           \
                fprintf(stderr, __VA_ARGS__);                                                                \
                fputc('\n', stderr);                                                                         \
            }                                                                                                \
        }                                                                                                    \
    } while (0)

/* ---------------------------------------------------------------- random */

static uint64_t splitmix64(uint64_t* state) {
    uint64_t z = (*state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}
/* Uniform in the open interval (0, 1). */
static double uniform_open(uint64_t* state) { return ((double)(splitmix64(state) >> 11) + 0.5) * 0x1p-53; }

static double now_seconds(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* ----------------------------------------------------------------- inputs */

typedef struct oracle_input {
    char name[96];
    char path[512];    /* built from this file when has_model is 0 */
    model_mesh model;  /* owned */
    int has_model;
} oracle_input;

typedef struct oracle_stats {
    size_t seam_edges;    /* interior edges whose two sides differ */
    size_t samples;       /* points compared */
    size_t skipped_edges; /* seam edges without a usable sample (NEAREST) */
    double max_error;     /* over samples and channels, normalised units */
} oracle_stats;

/* --------------------------------------------------------- the exact check */

static double distance_to_integer(double t) { return fabs(t - floor(t + 0.5)); }

/* What the exact check samples at a texel-space point: one image with the
 * oracle's sampler, or a trilinear blend of MIP level l (image) and l + 1
 * (coarser) with the library's sampler (iseam_sample), the point given in
 * level l's texel space. */
typedef struct seam_sampler {
    const iseam_image* image;
    iseam_filter filter;
    const iseam_image* coarser; /* NULL: image alone */
    double blend;               /* weight of coarser */
} seam_sampler;

/* Texel space of the next coarser MIP level: texel centres at (i + ½) / W at
 * every level, so x' = (x + ½) / 2 - ½ for the integer-texel filters. */
static double coarser_coordinate(iseam_filter filter, double x) {
    const double c = (filter == ISEAM_FILTER_BILINEAR || filter == ISEAM_FILTER_BICUBIC) ? 0.5 : 0.0;
    return (x + c) / 2 - c;
}

static void seam_sample(const seam_sampler* s, double x, double y, double* out) {
    if (!s->coarser) {
        rs_sample(s->image, s->filter, x, y, out);
    } else {
        float a[4], b[4];
        uint32_t c;
        assert_int_equal(iseam_sample(s->image, s->filter, x, y, a), ISEAM_STATUS_OK);
        assert_int_equal(iseam_sample(s->coarser, s->filter, coarser_coordinate(s->filter, x),
                                      coarser_coordinate(s->filter, y), b),
                         ISEAM_STATUS_OK);
        for (c = 0; c < s->image->channels; ++c) out[c] = (1 - s->blend) * a[c] + s->blend * b[c];
    }
}

/* Exact texel coordinates, side 1 at point x and side 2 at tau(x) (DESIGN §8).
 * Also checks that every interior edge's transition is a quarter turn plus an
 * integer shift, exactly. NEAREST: x is moved off the edge by a perpendicular
 * offset of 1e-3 (random side), points within 1e-2 of a grid line crossing the
 * edge are redrawn, so side 1's texel and side 2's texel both touch the edge. */
/* scaled (not NULL): edges between facets of different levels (DESIGN §4.5),
 * where side 2 is 2^s R side 1 + t with s != 0, are sampled too and counted
 * there; with scaled NULL such an edge is an error (check_transitions). */
static oracle_stats exact_seams_with(const mc_topology* t, const uint32_t* corners, const double* tc,
                                     const seam_sampler* sampler, uint32_t samples_per_edge, uint64_t seed,
                                     int check_transitions, oracle_stats* scaled) {
    const iseam_image* image = sampler->image;
    const iseam_filter filter = sampler->filter;
    oracle_stats st = {0, 0, 0, 0.0};
    uint64_t rng = seed;
    size_t k;
    double v1[4], v2[4];
    for (k = 0; k < t->interior_edges; ++k) {
        const uint32_t c1 = t->edge_corner[k], n1 = t->next[c1];
        const uint32_t c2 = (uint32_t)t->opposite[c1], n2 = t->next[c2];
        const double *a1 = tc + 2 * c1, *b1 = tc + 2 * n1, *a2 = tc + 2 * n2, *b2 = tc + 2 * c2;
        double d[2] = {b1[0] - a1[0], b1[1] - a1[1]};
        int r, e = 0;
        double shift[2];
        uint32_t s;
        oracle_stats* into = &st;
        if (!mc_transition(a1, b1, a2, b2, &r, shift) && !(scaled && mc_similarity(a1, b1, a2, b2, &r, &e, shift))) {
            if (check_transitions)
                ORACLE_CHECK(0,
                             "edge %u-%u (facets %u, %u): side 1 (%.17g, %.17g)-(%.17g, %.17g), side 2 (%.17g, "
                             "%.17g)-(%.17g, %.17g): not a quarter turn + integer shift",
                             corners[c1], corners[n1], t->corner_facet[c1], t->corner_facet[c2], a1[0], a1[1], b1[0],
                             b1[1], a2[0], a2[1], b2[0], b2[1]);
            continue;
        }
        if (e == 0 && r == 0 && shift[0] == 0 && shift[1] == 0) continue; /* same chart */
        if (e > 0) {
            /* Sample from the finer side: the coarser side's grid lines are
             * among its own, which the nearest offsets keep clear of. */
            const double *ta = a1, *tb = b1;
            a1 = a2, b1 = b2, a2 = ta, b2 = tb;
            d[0] = b1[0] - a1[0], d[1] = b1[1] - a1[1];
            if (!mc_similarity(a1, b1, a2, b2, &r, &e, shift)) continue;
        }
        /* A zero-length edge (two singular vertices on one point) near a level
         * change: its sides are texels of distinct classes that refine to one
         * exact value, which uint8 may round apart. */
        if (e != 0 || (scaled && d[0] == 0 && d[1] == 0)) into = scaled;
        ++into->seam_edges;
        if (filter == ISEAM_FILTER_NEAREST && d[0] == 0 && d[1] == 0) {
            ++into->skipped_edges; /* no direction to offset along */
            continue;
        }
        for (s = 0; s < samples_per_edge; ++s) {
            double x1[2], x2[2];
            if (filter != ISEAM_FILTER_NEAREST) {
                const double u = uniform_open(&rng);
                x1[0] = a1[0] + u * d[0];
                x1[1] = a1[1] + u * d[1];
            } else {
                int attempt, found = 0;
                for (attempt = 0; attempt < 64 && !found; ++attempt) {
                    const double u = uniform_open(&rng);
                    const double sign = (splitmix64(&rng) >> 63) ? 1.0 : -1.0;
                    const double q[2] = {a1[0] + u * d[0], a1[1] + u * d[1]};
                    const double len = sqrt(d[0] * d[0] + d[1] * d[1]);
                    double offset = 1e-3;
                    int a, ok = 1;
                    for (a = 0; a < 2; ++a) {
                        const double dist = distance_to_integer(q[a]);
                        if (d[a] != 0) {
                            if (dist < 1e-2) ok = 0; /* a grid line crosses the edge nearby */
                        } else if (dist != 0 && dist < 2e-3) {
                            offset = dist / 2; /* parallel line close by: do not cross it */
                        }
                    }
                    if (!ok) continue;
                    x1[0] = q[0] - sign * offset * d[1] / len;
                    x1[1] = q[1] + sign * offset * d[0] / len;
                    found = 1;
                }
                if (!found) continue;
            }
            {
                const double zero[2] = {0, 0};
                mc_apply(r, zero, x1, x2);
                x2[0] = ldexp(x2[0], e) + shift[0];
                x2[1] = ldexp(x2[1], e) + shift[1];
            }
            seam_sample(sampler, x1[0], x1[1], v1);
            seam_sample(sampler, x2[0], x2[1], v2);
            ++into->samples;
            {
                uint32_t c;
                for (c = 0; c < image->channels; ++c) {
                    const double diff = fabs(v1[c] - v2[c]);
                    if (diff > into->max_error || isnan(diff)) into->max_error = diff;

                }
            }
        }
    }
    return st;
}

static oracle_stats exact_seams(const mc_topology* t, const uint32_t* corners, const double* tc,
                                const iseam_image* image, iseam_filter filter, uint32_t samples_per_edge,
                                uint64_t seed, int check_transitions) {
    const seam_sampler sampler = {image, filter, NULL, 0};
    return exact_seams_with(t, corners, tc, &sampler, samples_per_edge, seed, check_transitions, NULL);
}

/* ------------------------------------------------------ the written-UV check */

/* The atlas UVs as a file would hold them (float32), interpolated on each side
 * of every seam edge, sampled with the oracle's sampler. NEAREST: perpendicular
 * offset and the similarity defined by the two sides' edge endpoints. */
static oracle_stats float_uv_seams(const mc_topology* t, const double* uvf, const iseam_image* image,
                                   iseam_filter filter, uint32_t samples_per_edge, uint64_t seed) {
    oracle_stats st = {0, 0, 0, 0.0};
    const double W = image->width, H = image->height;
    const double centre = (filter == ISEAM_FILTER_BILINEAR || filter == ISEAM_FILTER_BICUBIC) ? 0.5 : 0.0;
    const double rounding = 0x1p-24 * (W > H ? W : H); /* float32 rounding of a UV, in texels */
    const double on_line = fmax(5e-4, 4 * rounding), offset = fmax(2e-3, 8 * rounding), clearance = 2 * offset;
    uint64_t rng = seed;
    size_t k;
    double v1[4], v2[4];
    for (k = 0; k < t->interior_edges; ++k) {
        const uint32_t c1 = t->edge_corner[k], n1 = t->next[c1];
        const uint32_t c2 = (uint32_t)t->opposite[c1], n2 = t->next[c2];
        double a1[2], b1[2], a2[2], b2[2], d1[2], d2[2], len2;
        uint32_t s;
        if (memcmp(uvf + 2 * c1, uvf + 2 * n2, 16) == 0 && memcmp(uvf + 2 * n1, uvf + 2 * c2, 16) == 0) continue;
        ++st.seam_edges;
        a1[0] = uvf[2 * c1] * W - centre, a1[1] = uvf[2 * c1 + 1] * H - centre;
        b1[0] = uvf[2 * n1] * W - centre, b1[1] = uvf[2 * n1 + 1] * H - centre;
        a2[0] = uvf[2 * n2] * W - centre, a2[1] = uvf[2 * n2 + 1] * H - centre;
        b2[0] = uvf[2 * c2] * W - centre, b2[1] = uvf[2 * c2 + 1] * H - centre;
        d1[0] = b1[0] - a1[0], d1[1] = b1[1] - a1[1];
        d2[0] = b2[0] - a2[0], d2[1] = b2[1] - a2[1];
        if (d2[0] * d2[0] + d2[1] * d2[1] > 1.5 * (d1[0] * d1[0] + d1[1] * d1[1])) {
            /* Side 2 is finer (adaptive resolution): sample from it, whose grid
             * lines include the coarser side's. */
            int a;
            for (a = 0; a < 2; ++a) {
                double x = a1[a];
                a1[a] = a2[a], a2[a] = x;
                x = b1[a], b1[a] = b2[a], b2[a] = x;
                x = d1[a], d1[a] = d2[a], d2[a] = x;
            }
        }
        len2 = d1[0] * d1[0] + d1[1] * d1[1];
        if (filter == ISEAM_FILTER_NEAREST && len2 == 0) {
            ++st.skipped_edges;
            continue;
        }
        for (s = 0; s < samples_per_edge; ++s) {
            double p[2], q[2];
            if (filter != ISEAM_FILTER_NEAREST) {
                const double u = uniform_open(&rng);
                p[0] = a1[0] + u * d1[0], p[1] = a1[1] + u * d1[1];
                q[0] = a2[0] + u * d2[0], q[1] = a2[1] + u * d2[1];
            } else {
                int attempt, found = 0;
                for (attempt = 0; attempt < 64 && !found; ++attempt) {
                    const double u = uniform_open(&rng);
                    const double sign = (splitmix64(&rng) >> 63) ? 1.0 : -1.0;
                    const double e1[2] = {a1[0] + u * d1[0], a1[1] + u * d1[1]};
                    const double e2[2] = {a2[0] + u * d2[0], a2[1] + u * d2[1]};
                    const double len = sqrt(len2);
                    int a, ok = 1;
                    for (a = 0; a < 2 && ok; ++a) {
                        /* An edge on a grid line (up to rounding) is left by the offset;
                         * any other line must be clear of the point on both sides. */
                        const int line1 = floor(a1[a] + 0.5) == floor(b1[a] + 0.5) &&
                                          distance_to_integer(a1[a]) <= on_line && distance_to_integer(b1[a]) <= on_line;
                        const int line2 = floor(a2[a] + 0.5) == floor(b2[a] + 0.5) &&
                                          distance_to_integer(a2[a]) <= on_line && distance_to_integer(b2[a]) <= on_line;
                        if (!line1 && distance_to_integer(e1[a]) < clearance) ok = 0;
                        if (!line2 && distance_to_integer(e2[a]) < clearance) ok = 0;
                    }
                    if (!ok) continue;
                    p[0] = e1[0] - sign * offset * d1[1] / len;
                    p[1] = e1[1] + sign * offset * d1[0] / len;
                    {
                        /* z -> a2 + (z - a1) * d2 / d1, as complex numbers */
                        const double z[2] = {p[0] - a1[0], p[1] - a1[1]};
                        const double ratio[2] = {(d2[0] * d1[0] + d2[1] * d1[1]) / len2,
                                                 (d2[1] * d1[0] - d2[0] * d1[1]) / len2};
                        q[0] = a2[0] + z[0] * ratio[0] - z[1] * ratio[1];
                        q[1] = a2[1] + z[0] * ratio[1] + z[1] * ratio[0];
                    }
                    found = 1;
                }
                if (!found) continue;
            }
            rs_sample(image, filter, p[0], p[1], v1);
            rs_sample(image, filter, q[0], q[1], v2);
            ++st.samples;
            {
                uint32_t c;
                for (c = 0; c < image->channels; ++c) {
                    const double e = fabs(v1[c] - v2[c]);
                    if (e > st.max_error || isnan(e)) st.max_error = e;
                }
            }
        }
    }
    return st;
}

/* ------------------------------------------------ the UV map is one-to-one */

typedef struct ipt {
    int64_t x, y;
} ipt;

static __int128 orient(ipt a, ipt b, ipt c) {
    return (__int128)(b.x - a.x) * (c.y - a.y) - (__int128)(b.y - a.y) * (c.x - a.x);
}

/* Is there a line through an edge of the counter-clockwise triangle t with all
 * of the points p on its closed outer side? */
static int edge_separates(const ipt* t, const ipt* p, int np) {
    int e, k;
    for (e = 0; e < 3; ++e) {
        int all = 1;
        for (k = 0; k < np && all; ++k)
            if (orient(t[e], t[(e + 1) % 3], p[k]) > 0) all = 0;
        if (all) return 1;
    }
    return 0;
}

/* Do the open interiors of two triangles (either orientation) intersect? A
 * collapsed one is a segment (or a point) and overlaps if it enters the other's
 * interior. Separating axes of convex polygons: their edge normals. */
static int interiors_overlap(ipt t[3], ipt u[3]) {
    __int128 ot = orient(t[0], t[1], t[2]), ou = orient(u[0], u[1], u[2]);
    if (ot < 0) {
        ipt s = t[1];
        t[1] = t[2], t[2] = s, ot = -ot;
    }
    if (ou < 0) {
        ipt s = u[1];
        u[1] = u[2], u[2] = s, ou = -ou;
    }
    if (ot == 0 && ou == 0) return 0;
    if (ot == 0 || ou == 0) {
        ipt* tri = ot == 0 ? u : t;
        ipt* seg = ot == 0 ? t : u;
        /* the collapsed triangle's extreme points: its longest side */
        int a = 0, b = 1, k;
        for (k = 0; k < 3; ++k) {
            const int i = k, j = (k + 1) % 3;
            const int64_t lij = llabs(seg[i].x - seg[j].x) + llabs(seg[i].y - seg[j].y);
            const int64_t lab = llabs(seg[a].x - seg[b].x) + llabs(seg[a].y - seg[b].y);
            if (lij > lab) a = i, b = j;
        }
        {
            const ipt s2[2] = {seg[a], seg[b]};
            if (edge_separates(tri, s2, 2)) return 0;
            if (s2[0].x == s2[1].x && s2[0].y == s2[1].y) return 1; /* a point strictly inside */
            {
                int pos = 0, neg = 0;
                for (k = 0; k < 3; ++k) {
                    const __int128 o = orient(s2[0], s2[1], tri[k]);
                    pos |= o > 0;
                    neg |= o < 0;
                }
                return pos && neg;
            }
        }
    }
    return !edge_separates(t, u, 3) && !edge_separates(u, t, 3);
}

typedef struct tri_ref {
    uint32_t facet;
    ipt p[3];
    int64_t lox, loy, hix, hiy;
} tri_ref;

/* Exact: texel coordinates are dyadic; scaled by 2^bits they are integers. */
static int dyadic_bits(const double* v, size_t n) {
    int bits = 0;
    size_t i;
    for (i = 0; i < n; ++i) {
        double f = v[i] - floor(v[i]);
        while (f != 0 && bits < 62) {
            double s = ldexp(f, bits);
            if (s == floor(s)) break;
            ++bits;
        }
    }
    return bits;
}

static void check_uv_map(const mc_topology* t, const double* tc, uint32_t W, uint32_t H, iseam_filter filter,
                         size_t* out_pairs_tested) {
    const int closed = filter == ISEAM_FILTER_NEAREST;
    const double h = filter == ISEAM_FILTER_NEAREST ? 0.5
                     : filter == ISEAM_FILTER_BILINEAR ? 1.0
                     : filter == ISEAM_FILTER_BIQUADRATIC ? 1.5 : 2.0;
    const double centre = (filter == ISEAM_FILTER_BILINEAR || filter == ISEAM_FILTER_BICUBIC) ? 0.0 : 0.5;
    const int bits = dyadic_bits(tc, 2 * t->corner_count);
    size_t f, ntri = 0, k, pairs = 0;
    tri_ref* tris;
    double extent = 0;
    int64_t cell;
    size_t gx, gy, *count, *start, *items;
    ORACLE_CHECK(bits <= 40, "texel coordinates need %d fraction bits", bits);
    if (bits > 40) return;
    /* Every texel whose influence square meets the facet's bounding box is in the atlas. */
    for (f = 0; f < t->facet_count; ++f) {
        double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
        uint32_t c;
        int a;
        for (c = t->facet_first[f]; c < t->facet_first[f + 1]; ++c)
            for (a = 0; a < 2; ++a) {
                lo[a] = fmin(lo[a], tc[2 * c + a]);
                hi[a] = fmax(hi[a], tc[2 * c + a]);
            }
        for (a = 0; a < 2; ++a) {
            /* texel i sits at i + centre; open square: |i + centre - x| < h, closed: <= h */
            const double first = closed ? ceil(lo[a] - h - centre) : floor(lo[a] - h - centre) + 1;
            const double last = closed ? floor(hi[a] + h - centre) : ceil(hi[a] + h - centre) - 1;
            const double size = a == 0 ? W : H;
            ORACLE_CHECK(first >= 0 && last <= size - 1,
                         "facet %zu reads texels %.0f..%.0f along %c, outside the atlas [0, %.0f)", f, first, last,
                         a == 0 ? 'x' : 'y', size);
        }
        ntri += t->facet_first[f + 1] - t->facet_first[f] - 2;
        extent += (hi[0] - lo[0]) + (hi[1] - lo[1]);
    }
    /* Fan triangles of every facet in integers, bucketed on a grid. */
    tris = (tri_ref*)malloc(ntri * sizeof *tris);
    assert_non_null(tris);
    ntri = 0;
    for (f = 0; f < t->facet_count; ++f) {
        const uint32_t b = t->facet_first[f];
        uint32_t c;
        for (c = b + 1; c + 1 < t->facet_first[f + 1]; ++c) {
            const uint32_t cc[3] = {b, c, c + 1};
            tri_ref* r = &tris[ntri++];
            int i;
            r->facet = (uint32_t)f;
            for (i = 0; i < 3; ++i) {
                r->p[i].x = (int64_t)ldexp(tc[2 * cc[i]], bits);
                r->p[i].y = (int64_t)ldexp(tc[2 * cc[i] + 1], bits);
            }
            r->lox = r->hix = r->p[0].x;
            r->loy = r->hiy = r->p[0].y;
            for (i = 1; i < 3; ++i) {
                if (r->p[i].x < r->lox) r->lox = r->p[i].x;
                if (r->p[i].x > r->hix) r->hix = r->p[i].x;
                if (r->p[i].y < r->loy) r->loy = r->p[i].y;
                if (r->p[i].y > r->hiy) r->hiy = r->p[i].y;
            }
        }
    }
    /* Cell side: about the mean facet extent, in texels, at least 1. */
    extent = extent / (2.0 * (double)t->facet_count);
    cell = (int64_t)ceil(extent < 1 ? 1 : extent);
    gx = (size_t)((W + cell - 1) / cell) + 1;
    gy = (size_t)((H + cell - 1) / cell) + 1;
    count = (size_t*)calloc(gx * gy + 1, sizeof(size_t));
    start = (size_t*)calloc(gx * gy + 1, sizeof(size_t));
    assert_non_null(count);
    assert_non_null(start);
#define CELL_OF(v, n) ((size_t)((v) < 0 ? 0 : ((v) >> bits) / cell >= (int64_t)(n) ? (int64_t)(n)-1 : ((v) >> bits) / cell))
    for (k = 0; k < ntri; ++k) {
        size_t x, y;
        for (y = CELL_OF(tris[k].loy, gy); y <= CELL_OF(tris[k].hiy, gy); ++y)
            for (x = CELL_OF(tris[k].lox, gx); x <= CELL_OF(tris[k].hix, gx); ++x) ++count[y * gx + x];
    }
    for (k = 0; k < gx * gy; ++k) start[k + 1] = start[k] + count[k];
    items = (size_t*)malloc((start[gx * gy] + 1) * sizeof(size_t));
    assert_non_null(items);
    memset(count, 0, (gx * gy + 1) * sizeof(size_t));
    for (k = 0; k < ntri; ++k) {
        size_t x, y;
        for (y = CELL_OF(tris[k].loy, gy); y <= CELL_OF(tris[k].hiy, gy); ++y)
            for (x = CELL_OF(tris[k].lox, gx); x <= CELL_OF(tris[k].hix, gx); ++x)
                items[start[y * gx + x] + count[y * gx + x]++] = k;
    }
    for (k = 0; k < gx * gy; ++k) {
        size_t i, j;
        const size_t cx = k % gx, cy = k / gx;
        for (i = start[k]; i < start[k + 1]; ++i)
            for (j = i + 1; j < start[k + 1]; ++j) {
                tri_ref *p = &tris[items[i]], *q = &tris[items[j]];
                ipt tp[3], tq[3];
                if (p->facet == q->facet) continue;
                /* Open bounding boxes must overlap for the interiors to. */
                if (p->hix <= q->lox || q->hix <= p->lox || p->hiy <= q->loy || q->hiy <= p->loy) continue;
                /* Count each pair once: in the first cell of the boxes' intersection. */
                {
                    const int64_t ix = p->lox > q->lox ? p->lox : q->lox, iy = p->loy > q->loy ? p->loy : q->loy;
                    if (CELL_OF(ix, gx) != cx || CELL_OF(iy, gy) != cy) continue;
                }
                ++pairs;
                memcpy(tp, p->p, sizeof tp);
                memcpy(tq, q->p, sizeof tq);
                if (interiors_overlap(tp, tq)) {
                    ORACLE_CHECK(0, "facets %u and %u overlap in the atlas: (%.6f,%.6f) (%.6f,%.6f) (%.6f,%.6f) / (%.6f,%.6f) "
                                 "(%.6f,%.6f) (%.6f,%.6f)",
                                 p->facet, q->facet, ldexp((double)p->p[0].x, -bits), ldexp((double)p->p[0].y, -bits),
                                 ldexp((double)p->p[1].x, -bits), ldexp((double)p->p[1].y, -bits),
                                 ldexp((double)p->p[2].x, -bits), ldexp((double)p->p[2].y, -bits),
                                 ldexp((double)q->p[0].x, -bits), ldexp((double)q->p[0].y, -bits),
                                 ldexp((double)q->p[1].x, -bits), ldexp((double)q->p[1].y, -bits),
                                 ldexp((double)q->p[2].x, -bits), ldexp((double)q->p[2].y, -bits));
                }
            }
    }
#undef CELL_OF
    *out_pairs_tested = pairs;
    free(items);
    free(start);
    free(count);
    free(tris);
}

/* ---------------------------------------------------------------- images */

typedef struct oracle_image {
    iseam_image view;
    size_t bytes;
} oracle_image;

static oracle_image random_image(uint32_t W, uint32_t H, iseam_format format, uint64_t seed) {
    oracle_image im;
    const size_t n = (size_t)W * H * 4;
    size_t k;
    uint64_t rng = seed;
    im.bytes = n * (format == ISEAM_FORMAT_FLOAT32 ? 4 : 1);
    im.view.data = malloc(im.bytes);
    assert_non_null(im.view.data);
    im.view.width = W;
    im.view.height = H;
    im.view.channels = 4;
    im.view.format = format;
    im.view.row_pitch = 0;
    if (format == ISEAM_FORMAT_FLOAT32) {
        float* p = (float*)im.view.data;
        for (k = 0; k < n; ++k) p[k] = (float)((double)(splitmix64(&rng) >> 40) * 0x1p-24);
    } else {
        uint8_t* p = (uint8_t*)im.view.data;
        for (k = 0; k < n; k += 8) {
            uint64_t v = splitmix64(&rng);
            size_t b;
            for (b = 0; b < 8 && k + b < n; ++b) p[k + b] = (uint8_t)(v >> (8 * b));
        }
    }
    return im;
}

/* Appends to a fixed line, truncating. */
static void append(char* line, size_t size, size_t* len, const char* fmt, ...) {
    va_list ap;
    int n;
    if (*len + 1 >= size) return;
    va_start(ap, fmt);
    n = vsnprintf(line + *len, size - *len, fmt, ap);
    va_end(ap);
    if (n > 0) *len = *len + (size_t)n < size ? *len + (size_t)n : size - 1;
}

static long long json_number(const char* json, const char* key) {
    char pattern[128];
    const char* p;
    snprintf(pattern, sizeof pattern, "\"%s\"", key);
    p = json ? strstr(json, pattern) : NULL;
    if (!p) return -1;
    p = strchr(p + strlen(pattern), ':');
    return p ? strtoll(p + 1, NULL, 10) : -1;
}

/* ------------------------------------------------------ golden outputs */

#ifndef ISEAM_GOLDEN_FILE
#define ISEAM_GOLDEN_FILE "tests/data/golden_outputs.txt"
#endif

static uint64_t fnv1a(uint64_t h, const void* data, size_t n) {
    const uint8_t* p = (const uint8_t*)data;
    size_t k;
    for (k = 0; k < n; ++k) h = (h ^ p[k]) * 0x100000001b3ull;
    return h;
}

/* Digests of the stitch map file and the OBJ file the CLI would write. */
static void output_digests(const iseam_atlas* atlas, uint64_t* ism, uint64_t* obj) {
    void* blob = NULL;
    size_t size = 0;
    char path[] = "/tmp/iseam_golden_XXXXXX";
    char buf[65536];
    size_t got;
    FILE* f;
    int fd;
    assert_int_equal(iseam_stitch_map_save_memory(iseam_atlas_stitch_map(atlas), &blob, &size), ISEAM_STATUS_OK);
    *ism = fnv1a(0xcbf29ce484222325ull, blob, size);
    iseam_free(blob);
    fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    assert_int_equal(iseam_atlas_write_obj(atlas, path), ISEAM_STATUS_OK);
    f = fopen(path, "rb");
    assert_non_null(f);
    *obj = 0xcbf29ce484222325ull;
    while ((got = fread(buf, 1, sizeof buf, f)) > 0) *obj = fnv1a(*obj, buf, got);
    fclose(f);
    remove(path);
}

/* The recorded line for key, or NULL. Lines: "key|W|H|ism|obj". */
static const char* golden_line(const char* key) {
    static char* text = NULL;
    static int loaded = 0;
    const size_t kl = strlen(key);
    const char* p;
    if (!loaded) {
        FILE* f = fopen(ISEAM_GOLDEN_FILE, "rb");
        loaded = 1;
        if (f) {
            long n;
            fseek(f, 0, SEEK_END);
            n = ftell(f);
            fseek(f, 0, SEEK_SET);
            text = (char*)calloc((size_t)n + 1, 1);
            if (text && fread(text, 1, (size_t)n, f) != (size_t)n) text[0] = 0;
            fclose(f);
        }
    }
    for (p = text; p && *p; p = strchr(p, '\n') ? strchr(p, '\n') + 1 : NULL)
        if (strncmp(p, key, kl) == 0 && p[kl] == '|') return p + kl + 1;
    return NULL;
}

static void check_golden(const iseam_atlas* atlas, iseam_filter filter, uint32_t scale, int coalesce) {
    char key[160], mine[128];
    const char* out = getenv("ISEAM_GOLDEN_WRITE");
    const char* rec;
    uint64_t ism, obj;
    size_t ml;
    snprintf(key, sizeof key, "%s|%s|%u|%d", g_ctx.model, iseam_filter_name(filter), scale, coalesce);
    output_digests(atlas, &ism, &obj);
    snprintf(mine, sizeof mine, "%u|%u|%016llx|%016llx", iseam_atlas_width(atlas), iseam_atlas_height(atlas),
             (unsigned long long)ism, (unsigned long long)obj);
    if (out && *out) {
        FILE* f = fopen(out, "ab");
        assert_non_null(f);
        fprintf(f, "%s|%s\n", key, mine);
        fclose(f);
        return;
    }
    rec = golden_line(key);
    ml = strlen(mine);
    ORACLE_CHECK(rec != NULL, "no golden digest for '%s' in %s (regenerate it with ISEAM_GOLDEN_WRITE)", key,
                 ISEAM_GOLDEN_FILE);
    if (rec)
        ORACLE_CHECK(strncmp(rec, mine, ml) == 0 && (rec[ml] == '\n' || rec[ml] == 0),
                     "outputs differ from the recorded ones: %s, recorded %.*s", mine, (int)strcspn(rec, "\n"), rec);
}

/* --------------------------------------------------------- one build */

static iseam_status build(const oracle_input* in, iseam_filter filter, uint32_t scale, int coalesce,
                          iseam_atlas** out) {
    iseam_build_options o;
    iseam_build_options_init(&o);
    o.filter = filter;
    o.scale = scale;
    o.coalesce = coalesce;
    if (in->has_model) {
        const iseam_mesh_desc d = model_desc(&in->model);
        return iseam_atlas_build(&d, &o, out);
    }
    return iseam_atlas_build_from_file(in->path, &o, out);
}

enum { kExactSamples = 8, kUvSamples = 8 };

/* ISEAM_ORACLE_MODELS=substring: only models whose name contains it. */
static int model_selected(const char* name) {
    const char* only = getenv("ISEAM_ORACLE_MODELS");
    return !only || !*only || strstr(name, only) != NULL;
}

/* One build (default options but filter, scale and coalesce) and every check. */
static void run_config(const oracle_input* in, iseam_filter filter, uint32_t scale, int coalesce,
                       int check_determinism) {
    iseam_atlas* atlas = NULL;
    iseam_mesh_desc mesh;
    mc_topology topo;
    const double t0 = now_seconds();
    double t_build;
    uint32_t W, H, level_waves, w;
    size_t nc, k, pairs = 0, dst_count = 0;
    const double *uvs, *tc;
    double* uvf;
    uint8_t* is_dst;
    char* json;
    long long inner, flipped;
    int fmt;
    char line[1024];
    size_t len = 0;
    iseam_status status;

    if (!model_selected(in->name)) return;
    snprintf(g_ctx.model, sizeof g_ctx.model, "%.70s%s", in->name, coalesce ? "" : " (no coalescing)");
    g_ctx.filter = iseam_filter_name(filter);
    g_ctx.scale = scale;
    g_ctx.failures = 0;

    status = build(in, filter, scale, coalesce, &atlas);
    t_build = now_seconds() - t0;
    ORACLE_CHECK(status == ISEAM_STATUS_OK, "build failed: %s: %s", iseam_status_name(status), iseam_last_error());
    if (status != ISEAM_STATUS_OK) return;
    W = iseam_atlas_width(atlas);
    H = iseam_atlas_height(atlas);
    nc = iseam_atlas_corner_count(atlas);
    uvs = iseam_atlas_uvs(atlas);
    tc = iseam_atlas_texel_coords(atlas);
    assert_int_equal(iseam_atlas_get_mesh(atlas, &mesh), ISEAM_STATUS_OK);
    ORACLE_CHECK(iseam_atlas_filter(atlas) == filter, "atlas filter %d", (int)iseam_atlas_filter(atlas));
    ORACLE_CHECK(scale == 0 || iseam_atlas_scale(atlas) == scale, "atlas scale %u, asked %u", iseam_atlas_scale(atlas),
                 scale);
    assert_int_equal(mc_topology_build(mesh.facet_sizes, mesh.corners, mesh.facet_count, mesh.vertex_count, &topo), 0);
    assert_int_equal(topo.corner_count, nc);

    /* The UVs agree with the exact texel coordinates (hardware convention). */
    {
        const double centre = (filter == ISEAM_FILTER_BILINEAR || filter == ISEAM_FILTER_BICUBIC) ? 0.5 : 0.0;
        size_t bad = 0;
        for (k = 0; k < nc; ++k)
            if (fabs(uvs[2 * k] * W - centre - tc[2 * k]) > 1e-9 * W ||
                fabs(uvs[2 * k + 1] * H - centre - tc[2 * k + 1]) > 1e-9 * H)
                ++bad;
        ORACLE_CHECK(bad == 0, "%zu corners whose UVs disagree with their texel coordinates", bad);
    }

    /* Deterministic: same input and options, same bytes. */
    if (check_determinism) {
        iseam_atlas* again = NULL;
        void *m1 = NULL, *m2 = NULL;
        size_t s1 = 0, s2 = 0;
        ORACLE_CHECK(build(in, filter, scale, coalesce, &again) == ISEAM_STATUS_OK, "second build failed: %s", iseam_last_error());
        if (again) {
            ORACLE_CHECK(iseam_atlas_width(again) == W && iseam_atlas_height(again) == H, "second build has another size");
            ORACLE_CHECK(memcmp(iseam_atlas_uvs(again), uvs, nc * 2 * sizeof(double)) == 0, "UVs differ between builds");
            ORACLE_CHECK(memcmp(iseam_atlas_texel_coords(again), tc, nc * 2 * sizeof(double)) == 0,
                         "texel coordinates differ between builds");
            assert_int_equal(iseam_stitch_map_save_memory(iseam_atlas_stitch_map(atlas), &m1, &s1), ISEAM_STATUS_OK);
            assert_int_equal(iseam_stitch_map_save_memory(iseam_atlas_stitch_map(again), &m2, &s2), ISEAM_STATUS_OK);
            ORACLE_CHECK(s1 == s2 && memcmp(m1, m2, s1) == 0, "stitch maps differ between builds (%zu / %zu bytes)", s1, s2);
            iseam_free(m1);
            iseam_free(m2);
            iseam_atlas_destroy(again);
        }
    }

    check_uv_map(&topo, tc, W, H, filter, &pairs);
    check_golden(atlas, filter, scale, coalesce);

    /* Report: bilinear with an even scale has no constrained inner texel
     * (DESIGN §4.4), unless the GPP folds: a flipped facet's texels stand for
     * two surface points each (the raw MIQ meshes have a few). */
    json = iseam_atlas_report_json(atlas);
    ORACLE_CHECK(json != NULL, "no report: %s", iseam_last_error());
    inner = json_number(json, "constrained_inner_texels");
    flipped = json_number(json, "flipped_facets");
    ORACLE_CHECK(inner >= 0 && flipped >= 0, "report lacks constrained_inner_texels or flipped_facets");
    if (filter == ISEAM_FILTER_BILINEAR && iseam_atlas_scale(atlas) % 2 == 0 && flipped == 0)
        ORACLE_CHECK(inner == 0, "bilinear, even scale %u: %lld constrained inner texels", iseam_atlas_scale(atlas), inner);
    iseam_free(json);

    /* Texels the stitch map writes. */
    is_dst = (uint8_t*)calloc((size_t)W * H, 1);
    assert_non_null(is_dst);
    level_waves = iseam_stitch_map_level_waves(iseam_atlas_stitch_map(atlas), 0);
    for (w = 0; w < level_waves; ++w) {
        iseam_wave_view wave;
        uint32_t r;
        assert_int_equal(iseam_stitch_map_get_wave(iseam_atlas_stitch_map(atlas), 0, w, &wave), ISEAM_STATUS_OK);
        for (r = 0; r < wave.rows; ++r) {
            ORACLE_CHECK(wave.dst[r] < (uint64_t)W * H, "wave %u row %u writes texel %u", w, r, wave.dst[r]);
            if (wave.dst[r] < (uint64_t)W * H && !is_dst[wave.dst[r]]) {
                is_dst[wave.dst[r]] = 1;
                ++dst_count;
            }
        }
    }

    uvf = (double*)malloc(nc * 2 * sizeof(double));
    assert_non_null(uvf);
    for (k = 0; k < 2 * nc; ++k) uvf[k] = (double)(float)uvs[k];

    append(line, sizeof line, &len, "oracle: %-30s %-11s k=%-2u %5ux%-5u rows %7zu", g_ctx.model,
                            iseam_filter_name(filter), iseam_atlas_scale(atlas), W, H, dst_count);

    for (fmt = 0; fmt < 2; ++fmt) {
        const iseam_format format = fmt == 0 ? ISEAM_FORMAT_UINT8 : ISEAM_FORMAT_FLOAT32;
        const uint64_t seed = 0x5eed0000u + (uint64_t)fmt * 7919 + (uint64_t)filter * 104729 + scale;
        oracle_image im = random_image(W, H, format, seed);
        void* original = malloc(im.bytes);
        void* once;
        const size_t pixel = format == ISEAM_FORMAT_FLOAT32 ? 16 : 4;
        oracle_stats before, after, written;
        iseam_seam_error_result metric_before, metric_after;
        iseam_seam_error_options mo;
        iseam_mesh_desc fdesc = mesh;
        size_t untouched_changed = 0;
        assert_non_null(original);
        memcpy(original, im.view.data, im.bytes);
        iseam_seam_error_options_init(&mo);
        mo.seed = seed;

        before = exact_seams(&topo, mesh.corners, tc, &im.view, filter, kExactSamples, seed, fmt == 0);
        assert_int_equal(iseam_seam_error(&mesh, &im.view, filter, &mo, &metric_before), ISEAM_STATUS_OK);
        if (before.seam_edges > 0 && before.samples > 0)
            ORACLE_CHECK(before.max_error > 0.01, "seams invisible before stitching (max %.3g): the check cannot fail",
                         before.max_error);
        if (metric_before.samples > 0)
            ORACLE_CHECK(metric_before.max_error > 0.01, "iseam_seam_error sees no seam before stitching (max %.3g)",
                         metric_before.max_error);

        status = iseam_stitch_map_apply(iseam_atlas_stitch_map(atlas), 0, &im.view, NULL);
        ORACLE_CHECK(status == ISEAM_STATUS_OK, "stitch failed: %s", iseam_last_error());

        /* Texels no row writes keep their bits. */
        for (k = 0; k < (size_t)W * H; ++k)
            if (!is_dst[k] && memcmp((uint8_t*)im.view.data + k * pixel, (uint8_t*)original + k * pixel, pixel) != 0)
                ++untouched_changed;
        ORACLE_CHECK(untouched_changed == 0, "%zu texels outside the stitch map changed", untouched_changed);

        after = exact_seams(&topo, mesh.corners, tc, &im.view, filter, kExactSamples, seed + 1, 0);
        ORACLE_CHECK(after.max_error <= 1e-9, "exact seam error %.3g after stitching (%zu seam edges)", after.max_error,
                     after.seam_edges);
        ORACLE_CHECK(after.samples + after.skipped_edges * kExactSamples >= after.seam_edges * kExactSamples / 2,
                     "only %zu samples on %zu seam edges", after.samples, after.seam_edges);

        written.max_error = 0;
        written.samples = written.seam_edges = 0;
        if (W <= 4096 && H <= 4096) {
            written = float_uv_seams(&topo, uvf, &im.view, filter, kUvSamples, seed + 2);
            ORACLE_CHECK(written.max_error < 0.25 / 255, "float32 UV seam error %.3g (x255 = %.3f)", written.max_error,
                         written.max_error * 255);
            fdesc.uvs = uvf;
            mo.seed = seed + 3;
            assert_int_equal(iseam_seam_error(&fdesc, &im.view, filter, &mo, &metric_after), ISEAM_STATUS_OK);
            ORACLE_CHECK(metric_after.max_error < 0.25 / 255, "iseam_seam_error %.3g after stitching",
                         metric_after.max_error);
            ORACLE_CHECK(metric_after.seam_edges == written.seam_edges,
                         "iseam_seam_error counts %zu seam edges, the oracle %zu", metric_after.seam_edges,
                         written.seam_edges);
            ORACLE_CHECK(written.seam_edges == after.seam_edges,
                         "%zu seam edges in float32 UVs, %zu in texel coordinates", written.seam_edges, after.seam_edges);
        } else {
            metric_after.max_error = 0;
        }

        /* Idempotent: a second stitch changes nothing. */
        once = malloc(im.bytes);
        assert_non_null(once);
        memcpy(once, im.view.data, im.bytes);
        ORACLE_CHECK(iseam_stitch_map_apply(iseam_atlas_stitch_map(atlas), 0, &im.view, NULL) == ISEAM_STATUS_OK,
                     "second stitch failed");
        ORACLE_CHECK(memcmp(once, im.view.data, im.bytes) == 0, "stitching twice differs from stitching once");

        append(line, sizeof line, &len, " | %s seams %6zu samples %7zu before %.3f after %.1e uv %.1e",
                                fmt == 0 ? "u8" : "f32", after.seam_edges, after.samples + written.samples,
                                before.max_error, after.max_error, fmax(written.max_error, metric_after.max_error));
        if (after.skipped_edges)
            append(line, sizeof line, &len, " (skipped %zu)", after.skipped_edges);
        free(once);
        free(original);
        free(im.view.data);
    }
    append(line, sizeof line, &len, " | inner %lld%s pairs %zu | %.2fs (build %.2fs)", inner,
           flipped > 0 ? " (flipped facets)" : "", pairs,
             now_seconds() - t0, t_build);
    printf("%s%s\n", line, g_ctx.failures ? "  FAILED" : "");
    fflush(stdout);
    free(uvf);
    free(is_dst);
    mc_topology_free(&topo);
    iseam_atlas_destroy(atlas);
}

/* Every filter at the automatic scale; bilinear also at even scale 2 and odd
 * scale 3, the others at 3 when odd_scales_for_all. no_coalescing adds every
 * filter with one chart per facet (every interior edge a seam, transitions of
 * every rotation). */
static void run_input(const oracle_input* in, int odd_scales_for_all, int no_coalescing) {
    int n;
    run_config(in, ISEAM_FILTER_BILINEAR, 0, 1, 1);
    run_config(in, ISEAM_FILTER_BILINEAR, 2, 1, 0);
    run_config(in, ISEAM_FILTER_BILINEAR, 3, 1, 0);
    for (n = 0; n < 4; ++n) {
        if (kFilters[n] != ISEAM_FILTER_BILINEAR) {
            run_config(in, kFilters[n], 0, 1, 1);
            if (odd_scales_for_all) run_config(in, kFilters[n], 3, 1, 0);
        }
        if (no_coalescing) run_config(in, kFilters[n], 0, 0, 0);
    }
}

/* ---------------------------------------------------- seamless MIP levels */

/* Level l's exact texel coordinates from level 0's (exact in double). */
static double* level_coordinates(iseam_filter filter, const double* tc0, size_t n, uint32_t level) {
    double* out = (double*)malloc(n * sizeof(double));
    size_t k;
    uint32_t l;
    assert_non_null(out);
    for (k = 0; k < n; ++k) {
        double x = tc0[k];
        for (l = 0; l < level; ++l) x = coarser_coordinate(filter, x);
        out[k] = x;
    }
    return out;
}

/* The oracle's own 2x2 box of a float32 RGBA image (memory rows 2j, 2j+1). */
static oracle_image box_downsample(const iseam_image* src) {
    oracle_image im;
    const uint32_t W = src->width / 2, H = src->height / 2;
    const float* p = (const float*)src->data;
    float* q;
    uint32_t i, j, c;
    im.bytes = (size_t)W * H * 16;
    im.view = *src;
    im.view.width = W;
    im.view.height = H;
    im.view.data = q = (float*)malloc(im.bytes);
    assert_non_null(q);
    for (j = 0; j < H; ++j)
        for (i = 0; i < W; ++i)
            for (c = 0; c < 4; ++c) {
                const size_t a = ((size_t)(2 * j) * src->width + 2 * i) * 4 + c, b = a + (size_t)src->width * 4;
                q[((size_t)j * W + i) * 4 + c] = 0.25f * ((p[a] + p[a + 4]) + (p[b] + p[b + 4]));
            }
    return im;
}

/* One build with L seamless MIP levels (DESIGN §4.9) and the oracle at every
 * level: random texels drawn for each level on its own, stitched with that
 * level's map, must close every seam exactly (copies); a trilinear blend of
 * two seamless levels through the library's sampler is continuous; the first
 * level that is not seamless (the box average of level L - 1) is reported. */
static void run_mip_config(const oracle_input* in, iseam_filter filter, uint32_t L, int coalesce) {
    iseam_atlas* atlas = NULL;
    iseam_build_options o;
    iseam_report rep;
    iseam_mesh_desc mesh;
    mc_topology topo;
    const iseam_stitch_map* map;
    oracle_image levels[ISEAM_MAX_STITCH_LEVELS], stale;
    double *uvf, *tcl;
    const double* tc;
    const double t0 = now_seconds();
    uint32_t W, H, align = 1u << (L - 1), l;
    size_t nc, k, pairs = 0;
    double worst = 0, worst_uv = 0, worst_blend = 0, first_unseamless = -1;
    size_t seam_edges = 0, samples = 0;
    char line[1024];
    size_t len = 0;
    iseam_status status;

    if (!model_selected(in->name)) return;
    snprintf(g_ctx.model, sizeof g_ctx.model, "%.60s L=%u%s", in->name, L, coalesce ? "" : " (no coalescing)");
    g_ctx.filter = iseam_filter_name(filter);
    g_ctx.scale = 0;
    g_ctx.failures = 0;
    iseam_build_options_init(&o);
    o.filter = filter;
    o.coalesce = coalesce;
    o.mip_levels = L;
    if (in->has_model) {
        const iseam_mesh_desc d = model_desc(&in->model);
        status = iseam_atlas_build(&d, &o, &atlas);
    } else {
        status = iseam_atlas_build_from_file(in->path, &o, &atlas);
    }
    ORACLE_CHECK(status == ISEAM_STATUS_OK, "build failed: %s: %s", iseam_status_name(status), iseam_last_error());
    if (status != ISEAM_STATUS_OK) return;
    W = iseam_atlas_width(atlas);
    H = iseam_atlas_height(atlas);
    g_ctx.scale = iseam_atlas_scale(atlas);
    map = iseam_atlas_stitch_map(atlas);
    ORACLE_CHECK(W % align == 0 && H % align == 0 && g_ctx.scale % align == 0,
                 "atlas %ux%u, scale %u: not multiples of 2^(L-1) = %u", W, H, g_ctx.scale, align);
    rep.struct_size = sizeof rep;
    assert_int_equal(iseam_atlas_get_report(atlas, &rep), ISEAM_STATUS_OK);
    ORACLE_CHECK(rep.mip_levels == L, "report: %u MIP levels", rep.mip_levels);
    {
        iseam_stitch_map_info info;
        info.struct_size = sizeof info;
        assert_int_equal(iseam_stitch_map_get_info(map, &info), ISEAM_STATUS_OK);
        ORACLE_CHECK(info.levels == L, "stitch map has %u levels", info.levels);
    }
    for (l = 0; l < L && l < rep.mip_levels; ++l)
        ORACLE_CHECK(rep.level_width[l] == W >> l && rep.level_height[l] == H >> l &&
                         (rep.level_rows[l] > 0) == (rep.level_rows[0] > 0),
                     "report: level %u is %ux%u with %llu rows", l, rep.level_width[l], rep.level_height[l],
                     (unsigned long long)rep.level_rows[l]);
    nc = iseam_atlas_corner_count(atlas);
    tc = iseam_atlas_texel_coords(atlas);
    assert_int_equal(iseam_atlas_get_mesh(atlas, &mesh), ISEAM_STATUS_OK);
    assert_int_equal(mc_topology_build(mesh.facet_sizes, mesh.corners, mesh.facet_count, mesh.vertex_count, &topo), 0);
    uvf = (double*)malloc(nc * 2 * sizeof(double));
    assert_non_null(uvf);
    for (k = 0; k < 2 * nc; ++k) uvf[k] = (double)(float)iseam_atlas_uvs(atlas)[k];

    for (l = 0; l < L; ++l) {
        const uint32_t Wl = W >> l, Hl = H >> l;
        int fmt;
        tcl = level_coordinates(filter, tc, 2 * nc, l);
        /* One-to-one and inside the level, at the finest and the packed level. */
        if (l == 0 || l == L - 1) check_uv_map(&topo, tcl, Wl, Hl, filter, &pairs);
        for (fmt = 0; fmt < 2; ++fmt) {
            const iseam_format format = fmt == 0 ? ISEAM_FORMAT_UINT8 : ISEAM_FORMAT_FLOAT32;
            const uint64_t seed = 0x313e0000u + (uint64_t)fmt * 7919 + (uint64_t)filter * 104729 + l * 31 + L;
            oracle_image im = random_image(Wl, Hl, format, seed);
            oracle_stats before, after;
            before = exact_seams(&topo, mesh.corners, tcl, &im.view, filter, kExactSamples, seed, fmt == 0);
            if (before.seam_edges > 0 && before.samples > 0)
                ORACLE_CHECK(before.max_error > 0.01, "level %u: seams invisible before stitching (max %.3g)", l,
                             before.max_error);
            status = iseam_stitch_map_apply(map, l, &im.view, NULL);
            ORACLE_CHECK(status == ISEAM_STATUS_OK, "level %u: stitch failed: %s", l, iseam_last_error());
            after = exact_seams(&topo, mesh.corners, tcl, &im.view, filter, kExactSamples, seed + 1, 0);
            ORACLE_CHECK(after.max_error <= 1e-9, "level %u: exact seam error %.3g after stitching (%zu seam edges)",
                         l, after.max_error, after.seam_edges);
            ORACLE_CHECK(after.samples + after.skipped_edges * kExactSamples >= after.seam_edges * kExactSamples / 2,
                         "level %u: only %zu samples on %zu seam edges", l, after.samples, after.seam_edges);
            worst = fmax(worst, after.max_error);
            if (l == 0) seam_edges += after.seam_edges;
            samples += after.samples;
            if (Wl <= 4096 && Hl <= 4096) {
                const oracle_stats written = float_uv_seams(&topo, uvf, &im.view, filter, kUvSamples, seed + 2);
                ORACLE_CHECK(written.max_error < 0.25 / 255, "level %u: float32 UV seam error %.3g", l,
                             written.max_error);
                worst_uv = fmax(worst_uv, written.max_error);
            }
            if (fmt == 1)
                levels[l] = im; /* kept for the trilinear blend */
            else
                free(im.view.data);
        }
        free(tcl);
    }

    /* Trilinear: level l blended with level l + 1, both stitched: continuous;
     * with level l + 1 left unstitched the same check sees the seams. */
    stale = random_image(W >> 1, H >> 1, ISEAM_FORMAT_FLOAT32, 0x7a1e);
    for (l = 0; l + 1 < L; ++l) {
        seam_sampler blend = {&levels[l].view, filter, &levels[l + 1].view, 0.375};
        oracle_stats st;
        tcl = level_coordinates(filter, tc, 2 * nc, l);
        st = exact_seams_with(&topo, mesh.corners, tcl, &blend, kExactSamples, 0xb1e0d + l, 0, NULL);
        ORACLE_CHECK(st.max_error <= 1e-5, "trilinear blend of levels %u and %u: seam error %.3g", l, l + 1,
                     st.max_error);
        worst_blend = fmax(worst_blend, st.max_error);
        if (l == 0) {
            blend.coarser = &stale.view;
            st = exact_seams_with(&topo, mesh.corners, tcl, &blend, kExactSamples, 0xb1e0d, 0, NULL);
            if (st.seam_edges > 0 && st.samples > 0)
                ORACLE_CHECK(st.max_error > 0.01, "trilinear blend with an unstitched level sees no seam (%.3g)",
                             st.max_error);
        }
        free(tcl);
    }
    free(stale.view.data);

    /* Level L, the first one that is not seamless: reported, not asserted. */
    if ((W >> L) >= 4 && (H >> L) >= 4) {
        oracle_image down = box_downsample(&levels[L - 1].view);
        tcl = level_coordinates(filter, tc, 2 * nc, L);
        first_unseamless = exact_seams(&topo, mesh.corners, tcl, &down.view, filter, kExactSamples, 0x1e7e1, 0).max_error;
        free(tcl);
        free(down.view.data);
    }
    for (l = 0; l < L; ++l) free(levels[l].view.data);

    append(line, sizeof line, &len, "oracle mip: %-34s %-11s k=%-3u %5ux%-5u", g_ctx.model, iseam_filter_name(filter),
           g_ctx.scale, W, H);
    for (l = 0; l < L; ++l) append(line, sizeof line, &len, "%s%llu", l ? "/" : " rows ", (unsigned long long)rep.level_rows[l]);
    append(line, sizeof line, &len, " | seams %zu samples %zu after %.1e uv %.1e trilinear %.1e | level %u %.3f | %.2fs",
           seam_edges, samples, worst, worst_uv, worst_blend, L, first_unseamless, now_seconds() - t0);
    printf("%s%s\n", line, g_ctx.failures ? "  FAILED" : "");
    fflush(stdout);
    free(uvf);
    mc_topology_free(&topo);
    iseam_atlas_destroy(atlas);
}

static void run_mip_input(const oracle_input* in, int quick) {
    int f;
    for (f = 0; f < 4; ++f) {
        run_mip_config(in, kFilters[f], 2, 1);
        if (!quick) run_mip_config(in, kFilters[f], 3, 1);
    }
    run_mip_config(in, ISEAM_FILTER_BILINEAR, 4, 1);
    if (strstr(in->name, "~r1")) run_mip_config(in, ISEAM_FILTER_BICUBIC, 3, 0);
}

static int quick_mode(void) {
    const char* q = getenv("ISEAM_TEST_QUICK");
    return q && *q && strcmp(q, "0") != 0;
}

/* ------------------------------------------------------- the metric itself */

/* Two triangles on the edge v0-v1, placed in an 8 x 4 atlas by a half turn
 * tau(x, y) = (7 - x, 4 - y) in nearest texel space (tau(x, y) = (6 - x,
 * 3 - y) in bilinear texel space, half a texel off): side 1 has the edge on
 * the grid line x = 1 with its facet to the right, side 2 on x = 6 with its
 * facet to the right too. */
static void two_triangle_mesh(double* positions, uint32_t* corners, double* uvs, iseam_mesh_desc* d) {
    static const double p[12] = {0, 0, 0, 0, 1, 0, 1, 0.5, 0, -1, 0.5, 0};
    /* facet A = (v0, v2, v1), facet B = (v0, v1, v3); texel space (nearest) */
    static const uint32_t c[6] = {0, 2, 1, 0, 1, 3};
    static const double x[12] = {1, 1, 3, 2, 1, 3, 6, 3, 6, 1, 7.5, 2};
    int k;
    memcpy(positions, p, sizeof p);
    memcpy(corners, c, sizeof c);
    for (k = 0; k < 6; ++k) {
        uvs[2 * k] = x[2 * k] / 8;
        uvs[2 * k + 1] = x[2 * k + 1] / 4;
    }
    iseam_mesh_desc_init(d);
    d->positions = positions;
    d->vertex_count = 4;
    d->corners = corners;
    d->facet_count = 2;
    d->uvs = uvs;
}

/* An image invariant under texel (i, j) -> (6 - i, 3 - j), the half turn. */
static void symmetric_image(float* px) {
    int i, j;
    uint64_t rng = 99;
    for (j = 0; j < 4; ++j)
        for (i = 0; i < 8; ++i) px[(3 - j) * 8 + i] = (float)uniform_open(&rng);
    for (j = 0; j < 4; ++j)
        for (i = 0; i <= 6; ++i) px[(3 - (3 - j)) * 8 + (6 - i)] = px[(3 - j) * 8 + i];
    /* Bicubic on side 1 reads column -1, clamped to 0; its image is column 7. */
    for (j = 0; j < 4; ++j) px[j * 8 + 7] = px[(3 - j) * 8];
}

static void metric_is_zero_when_both_sides_read_the_same_texels(void** state) {
    double positions[12], uvs[12];
    uint32_t corners[6];
    float px[32];
    iseam_mesh_desc d;
    iseam_image img = {px, 8, 4, 1, ISEAM_FORMAT_FLOAT32, 0};
    iseam_seam_error_result r;
    int n;
    (void)state;
    two_triangle_mesh(positions, corners, uvs, &d);
    symmetric_image(px);
    for (n = 0; n < 4; ++n) {
        assert_int_equal(iseam_seam_error(&d, &img, kFilters[n], NULL, &r), ISEAM_STATUS_OK);
        assert_int_equal(r.seam_edges, 1);
        assert_int_equal(r.samples, 16);
        /* NEAREST sampled exactly on the line x = 1 / x = 6 would read columns 1
         * and 6, which differ: zero needs the perpendicular offset. */
        assert_true(r.max_error == 0);
    }
    /* Breaking the symmetry in a column that touches the edge shows up. */
    px[(3 - 1) * 8 + 5] += 0.5f; /* texel (5, 1): left of side 2's edge */
    {
        iseam_seam_error_options o;
        iseam_seam_error_options_init(&o);
        o.samples_per_edge = 64;
        assert_int_equal(iseam_seam_error(&d, &img, ISEAM_FILTER_NEAREST, &o, &r), ISEAM_STATUS_OK);
    }
    assert_true(r.max_error > 0.49 && r.max_error < 0.51);
    assert_true(r.rms_error > 0 && r.rms_error < r.max_error);
}

static void metric_measures_a_constant_offset_exactly(void** state) {
    double positions[12], uvs[12];
    uint32_t corners[6];
    float px[32];
    iseam_mesh_desc d;
    iseam_image img = {px, 8, 4, 1, ISEAM_FORMAT_FLOAT32, 0};
    iseam_seam_error_result r;
    iseam_seam_error_options o;
    int i, j;
    (void)state;
    two_triangle_mesh(positions, corners, uvs, &d);
    symmetric_image(px);
    /* Bilinear texel space: side 1's edge on x = 0.5 (columns 0 and 1), side
     * 2's on x = 5.5 (columns 5 and 6). Raise those two by 0.25: every sample
     * differs by exactly that. */
    for (j = 0; j < 4; ++j) px[j * 8 + 5] += 0.25f, px[j * 8 + 6] += 0.25f;
    iseam_seam_error_options_init(&o);
    o.samples_per_edge = 40;
    o.seed = 5;
    assert_int_equal(iseam_seam_error(&d, &img, ISEAM_FILTER_BILINEAR, &o, &r), ISEAM_STATUS_OK);
    assert_int_equal(r.samples, 40);
    assert_true(fabs(r.max_error - 0.25) < 1e-6);
    assert_true(fabs(r.rms_error - 0.25) < 1e-6);
    /* uint8 is measured in units of 1/255 */
    {
        uint8_t px8[32];
        iseam_image img8 = {px8, 8, 4, 1, ISEAM_FORMAT_UINT8, 0};
        for (i = 0; i < 32; ++i) px8[i] = 100;
        for (j = 0; j < 4; ++j) px8[j * 8 + 5] = px8[j * 8 + 6] = 103;
        assert_int_equal(iseam_seam_error(&d, &img8, ISEAM_FILTER_BILINEAR, &o, &r), ISEAM_STATUS_OK);
        assert_true(fabs(r.max_error - 3.0 / 255) < 1e-6);
    }
    /* Same seed, same answer; no UVs is an error. */
    {
        iseam_seam_error_result r2;
        assert_int_equal(iseam_seam_error(&d, &img, ISEAM_FILTER_BILINEAR, &o, &r), ISEAM_STATUS_OK);
        assert_int_equal(iseam_seam_error(&d, &img, ISEAM_FILTER_BILINEAR, &o, &r2), ISEAM_STATUS_OK);
        assert_memory_equal(&r, &r2, sizeof r);
        d.uvs = NULL;
        assert_int_equal(iseam_seam_error(&d, &img, ISEAM_FILTER_BILINEAR, &o, &r), ISEAM_STATUS_INVALID_MESH);
    }
}

/* The oracle's own pieces must be able to fail. */
static void oracle_detects_overlap_and_non_grid_transitions(void** state) {
    /* Triangles that overlap, that share an edge, a collapsed one inside another. */
    ipt a[3] = {{0, 0}, {4, 0}, {0, 4}}, b[3] = {{2, 0}, {6, 0}, {2, 4}}, c[3] = {{4, 0}, {4, 4}, {0, 4}};
    ipt seg[3] = {{1, 1}, {3, 1}, {2, 1}}, far[3] = {{9, 9}, {10, 10}, {9, 10}};
    const double a1[2] = {0.5, 0}, b1[2] = {0.5, 1}, a2[2] = {3.5, 2}, b2[2] = {2.5, 2};
    const double b2_off[2] = {2.5, 2.25};
    int r;
    double t[2];
    (void)state;
    assert_true(interiors_overlap(a, b));
    {
        ipt a2c[3] = {{0, 0}, {4, 0}, {0, 4}};
        assert_false(interiors_overlap(a2c, c)); /* share the hypotenuse */
    }
    {
        ipt a3[3] = {{0, 0}, {4, 0}, {0, 4}};
        assert_true(interiors_overlap(a3, seg)); /* collapsed facet inside */
    }
    {
        ipt a4[3] = {{0, 0}, {0, 4}, {4, 0}}; /* clockwise */
        assert_false(interiors_overlap(a4, far));
    }
    /* (0.5,0)-(0.5,1) onto (3.5,2)-(2.5,2): a quarter turn plus (3.5,2)-R(0.5,0) = (3.5,1.5): not integer */
    assert_false(mc_transition(a1, b1, a2, b2, &r, t));
    assert_false(mc_transition(a1, b1, a2, b2_off, &r, t));
    {
        const double a3[2] = {2, 2.5}, b3[2] = {1, 2.5};
        assert_true(mc_transition(a1, b1, a3, b3, &r, t));
        assert_int_equal(r, 1);
        assert_true(t[0] == 2 && t[1] == 2);
    }
}

/* The exact check sees a stitch map with rows missing (it can fail on a few
 * texels, not only on an unstitched atlas). */
static void oracle_detects_an_incomplete_stitch_map(void** state) {
    model_mesh base, m;
    int n;
    (void)state;
    assert_int_equal(model_cube_sphere(3, &base), 0);
    assert_int_equal(model_rerandomize(&base, 1, 50, &m), 0);
    for (n = 0; n < 4; ++n) {
        oracle_input in;
        iseam_atlas* atlas = NULL;
        iseam_mesh_desc mesh;
        mc_topology topo;
        const iseam_stitch_map* full;
        iseam_stitch_map* broken = NULL;
        uint32_t waves, w, kept = 0, dropped = 0;
        iseam_wave_view* views;
        uint32_t** arrays;
        float** weights;
        oracle_image im;
        oracle_stats st;
        memset(&in, 0, sizeof in);
        snprintf(in.name, sizeof in.name, "cube_sphere_3~r1");
        in.model = m;
        in.has_model = 1;
        assert_int_equal(build(&in, kFilters[n], 0, 0, &atlas), ISEAM_STATUS_OK);
        assert_int_equal(iseam_atlas_get_mesh(atlas, &mesh), ISEAM_STATUS_OK);
        assert_int_equal(mc_topology_build(mesh.facet_sizes, mesh.corners, mesh.facet_count, mesh.vertex_count, &topo), 0);
        full = iseam_atlas_stitch_map(atlas);
        waves = iseam_stitch_map_level_waves(full, 0);
        views = (iseam_wave_view*)calloc(waves + 1, sizeof *views);
        arrays = (uint32_t**)calloc(3 * (waves + 1), sizeof *arrays);
        weights = (float**)calloc(waves + 1, sizeof *weights);
        assert_true(views && arrays && weights);
        /* Every fifth row left out. */
        for (w = 0; w < waves; ++w) {
            iseam_wave_view v;
            uint32_t r, rows = 0, terms = 0, *dst, *off, *src;
            float* wt;
            assert_int_equal(iseam_stitch_map_get_wave(full, 0, w, &v), ISEAM_STATUS_OK);
            dst = arrays[3 * w] = (uint32_t*)malloc((v.rows + 1) * sizeof(uint32_t));
            off = arrays[3 * w + 1] = (uint32_t*)malloc((v.rows + 2) * sizeof(uint32_t));
            src = arrays[3 * w + 2] = (uint32_t*)malloc((v.terms + 1) * sizeof(uint32_t));
            wt = weights[w] = (float*)malloc((v.terms + 1) * sizeof(float));
            assert_true(dst && off && src && wt);
            off[0] = 0;
            for (r = 0; r < v.rows; ++r) {
                uint32_t k;
                if (r % 5 == 2) {
                    ++dropped;
                    continue;
                }
                dst[rows] = v.dst[r];
                for (k = v.offsets[r]; k < v.offsets[r + 1]; ++k) src[terms] = v.src[k], wt[terms++] = v.weights[k];
                off[++rows] = terms;
                ++kept;
            }
            views[w].rows = rows;
            views[w].terms = terms;
            views[w].dst = dst;
            views[w].offsets = off;
            views[w].src = src;
            views[w].weights = wt;
        }
        assert_true(dropped > 0 && kept > 0);
        assert_int_equal(iseam_stitch_map_create(kFilters[n], iseam_atlas_width(atlas), iseam_atlas_height(atlas), 1,
                                                 &waves, views, &broken),
                         ISEAM_STATUS_OK);
        im = random_image(iseam_atlas_width(atlas), iseam_atlas_height(atlas), ISEAM_FORMAT_UINT8, 77);
        assert_int_equal(iseam_stitch_map_apply(broken, 0, &im.view, NULL), ISEAM_STATUS_OK);
        st = exact_seams(&topo, mesh.corners, iseam_atlas_texel_coords(atlas), &im.view, kFilters[n], kExactSamples, 5, 1);
        printf("oracle: %s, %u of %u stitch rows dropped: exact seam error %.3f\n", iseam_filter_name(kFilters[n]),
               dropped, dropped + kept, st.max_error);
        assert_true(st.max_error > 0.01);
        /* ... and the whole map closes the same seams. */
        assert_int_equal(iseam_stitch_map_apply(full, 0, &im.view, NULL), ISEAM_STATUS_OK);
        st = exact_seams(&topo, mesh.corners, iseam_atlas_texel_coords(atlas), &im.view, kFilters[n], kExactSamples, 5, 1);
        assert_true(st.max_error <= 1e-9);
        for (w = 0; w < 3 * waves; ++w) free(arrays[w]);
        for (w = 0; w < waves; ++w) free(weights[w]);
        free(arrays);
        free(weights);
        free(views);
        free(im.view.data);
        iseam_stitch_map_destroy(broken);
        mc_topology_free(&topo);
        iseam_atlas_destroy(atlas);
    }
    model_free(&m);
    model_free(&base);
}

/* ------------------------------------------------------- model tests */

static void add_generated(oracle_input* list, size_t* n, const char* name, int rc, model_mesh m) {
    assert_int_equal(rc, 0);
    snprintf(list[*n].name, sizeof list[*n].name, "%s", name);
    list[*n].path[0] = 0;
    list[*n].model = m;
    list[*n].has_model = 1;
    ++*n;
}

static size_t generated_inputs(oracle_input* list, int quick) {
    size_t n = 0, base_count, k;
    model_mesh m, base;
    int rc;
    rc = model_cube_sphere(2, &m), add_generated(list, &n, "cube_sphere_2", rc, m);
    rc = model_cube_sphere(3, &m), add_generated(list, &n, "cube_sphere_3", rc, m);
    if (!quick) rc = model_cube_sphere(6, &m), add_generated(list, &n, "cube_sphere_6", rc, m);
    rc = model_torus(12, 7, &m), add_generated(list, &n, "torus_12x7", rc, m);
    assert_int_equal(model_tetrahedron(&base), 0);
    rc = model_catmull_clark(&base, 0, &m), add_generated(list, &n, "cc_tetrahedron_nouv", rc, m);
    model_free(&base);
    assert_int_equal(model_octahedron(&base), 0);
    rc = model_catmull_clark(&base, 1, &m), add_generated(list, &n, "cc_octahedron_uv", rc, m);
    if (!quick) rc = model_catmull_clark(&base, 0, &m), add_generated(list, &n, "cc_octahedron_nouv", rc, m);
    model_free(&base);
    rc = model_triangulate(&list[1].model, &m), add_generated(list, &n, "tri_cube_sphere_3", rc, m);
    for (k = 0; k < n; ++k)
        if (strcmp(list[k].name, "cc_octahedron_uv") == 0) break;
    rc = model_triangulate(&list[k].model, &m), add_generated(list, &n, "tri_cc_octahedron", rc, m);
    rc = model_cylinder(10, 3, &m), add_generated(list, &n, "cylinder_10x3", rc, m);
    rc = model_grid(5, 4, &m), add_generated(list, &n, "grid_5x4", rc, m);
    base_count = n;
    for (k = 0; k < base_count; ++k) {
        uint64_t seed;
        if (quick && k % 2) continue;
        for (seed = 1; seed <= (quick ? 1u : 2u); ++seed) {
            char name[96];
            snprintf(name, sizeof name, "%.80s~r%u", list[k].name, (unsigned)seed);
            rc = model_rerandomize(&list[k].model, seed, 50, &m);
            add_generated(list, &n, name, rc, m);
        }
    }
    /* No UVs and not all quads: the library splits it into quads (no
     * re-randomisation: that needs UVs). */
    rc = model_mixed_polygons(&m), add_generated(list, &n, "mixed_polygons_nouv", rc, m);
    return n;
}

static void oracle_generated_models(void** state) {
    oracle_input list[64];
    const int quick = quick_mode();
    size_t n, k;
    const double t0 = now_seconds();
    (void)state;
    g_total_failures = 0;
    n = generated_inputs(list, quick);
    for (k = 0; k < n; ++k) {
        /* The triangulated cube-sphere also goes through a glTF
         * file (float32 positions and UVs, vertices split at every UV seam and
         * welded back by the reader). */
        if (strcmp(list[k].name, "tri_cube_sphere_3") == 0) {
            oracle_input gltf;
            const iseam_mesh_desc d = model_desc(&list[k].model);
            char dir[] = "/tmp/iseam_oracle_gltf_XXXXXX";
            assert_non_null(mkdtemp(dir));
            memset(&gltf, 0, sizeof gltf);
            snprintf(gltf.name, sizeof gltf.name, "%.80s.glb", list[k].name);
            snprintf(gltf.path, sizeof gltf.path, "%s/model.glb", dir);
            assert_int_equal(iseam_mesh_write_gltf(gltf.path, &d, ISEAM_FILTER_BILINEAR, NULL), ISEAM_STATUS_OK);
            run_input(&gltf, 0, 0);
            remove(gltf.path);
            rmdir(dir);
        }
        run_input(&list[k], !quick, strstr(list[k].name, "~r1") != NULL);
        model_free(&list[k].model);
    }
    printf("oracle: %zu generated models in %.1fs, %d failures\n", n, now_seconds() - t0, g_total_failures);
    assert_int_equal(g_total_failures, 0);
}

/* The build gives the same bytes whatever the thread count (DESIGN §1). */
static void outputs_do_not_depend_on_threads(void** state) {
    static const uint32_t threads[] = {1, 2, 8};
    oracle_input list[64];
    size_t n, k;
    int f;
    (void)state;
    n = generated_inputs(list, 1);
    for (k = 0; k < n; ++k) {
        for (f = 0; f < 4; ++f) {
            uint64_t ism[3], obj[3];
            size_t t;
            if (k % 3 != (size_t)f % 3) continue; /* a spread of models x filters */
            for (t = 0; t < 3; ++t) {
                iseam_build_options o;
                iseam_atlas* atlas = NULL;
                const iseam_mesh_desc d = model_desc(&list[k].model);
                iseam_build_options_init(&o);
                o.filter = kFilters[f];
                o.threads = threads[t];
                assert_int_equal(iseam_atlas_build(&d, &o, &atlas), ISEAM_STATUS_OK);
                output_digests(atlas, &ism[t], &obj[t]);
                iseam_atlas_destroy(atlas);
            }
            if (ism[1] != ism[0] || ism[2] != ism[0] || obj[1] != obj[0] || obj[2] != obj[0])
                fail_msg("%s %s: outputs differ between 1, 2 and 8 threads", list[k].name, iseam_filter_name(kFilters[f]));
        }
    }
    /* A larger mesh, so that every stage splits into many chunks. */
    {
        model_mesh m;
        uint64_t ism[3], obj[3];
        size_t t;
        assert_int_equal(model_cube_sphere(40, &m), 0);
        for (t = 0; t < 3; ++t) {
            iseam_build_options o;
            iseam_atlas* atlas = NULL;
            const iseam_mesh_desc d = model_desc(&m);
            iseam_build_options_init(&o);
            o.filter = ISEAM_FILTER_BICUBIC;
            o.threads = threads[t];
            assert_int_equal(iseam_atlas_build(&d, &o, &atlas), ISEAM_STATUS_OK);
            output_digests(atlas, &ism[t], &obj[t]);
            iseam_atlas_destroy(atlas);
        }
        assert_true(ism[1] == ism[0] && ism[2] == ism[0] && obj[1] == obj[0] && obj[2] == obj[0]);
        model_free(&m);
    }
    for (k = 0; k < n; ++k) model_free(&list[k].model);
}

static int name_cmp(const void* a, const void* b) { return strcmp(*(const char* const*)a, *(const char* const*)b); }

/* The *.obj files of the shared folder: large ones (the 100k and
 * bunny_7k_ccquad) only when large is set, the others only when it is not. */
static size_t shared_files(char names[][128], size_t cap, int large) {
    DIR* dir = opendir(ISEAM_SHARED_GPP_DIR);
    struct dirent* e;
    size_t n = 0;
    char* ptrs[64];
    char sorted[64][128];
    size_t k;
    if (!dir) return 0;
    while ((e = readdir(dir)) != NULL && n < cap && n < 64) {
        const size_t l = strlen(e->d_name);
        int is_large;
        if (l < 5 || strcmp(e->d_name + l - 4, ".obj") != 0) continue;
        is_large = strstr(e->d_name, "100k") != NULL || strstr(e->d_name, "bunny_7k_ccquad") != NULL;
        if (is_large != large) continue;
        snprintf(sorted[n], sizeof sorted[n], "%.120s", e->d_name);
        ptrs[n] = sorted[n];
        ++n;
    }
    closedir(dir);
    qsort(ptrs, n, sizeof ptrs[0], name_cmp);
    for (k = 0; k < n; ++k) snprintf(names[k], 128, "%s", ptrs[k]);
    return n;
}

static void run_shared(int large) {
    static const char* quick_set[] = {"woody_1k_gpp.obj", "bumpy_2k_gpp.obj", "woody_1k_ccquad_gpp.obj"};
    char names[64][128];
    const int quick = quick_mode() && !large;
    size_t n = shared_files(names, 64, large), k;
    const double t0 = now_seconds();
    g_total_failures = 0;
    if (n == 0) {
        printf("oracle: %s has no meshes: shared models skipped\n", ISEAM_SHARED_GPP_DIR);
        skip();
    }
    for (k = 0; k < n; ++k) {
        oracle_input in;
        size_t q;
        int selected = !quick;
        for (q = 0; q < 3; ++q) selected |= strcmp(names[k], quick_set[q]) == 0;
        if (!selected) continue;
        memset(&in, 0, sizeof in);
        snprintf(in.name, sizeof in.name, "%.*s", (int)(strlen(names[k]) - 4), names[k]);
        snprintf(in.path, sizeof in.path, "%s/%s", ISEAM_SHARED_GPP_DIR, names[k]);
        if (quick || large) {
            int f;
            run_config(&in, ISEAM_FILTER_BILINEAR, 0, 1, 1);
            if (large) run_config(&in, ISEAM_FILTER_BILINEAR, 2, 1, 0);
            for (f = 0; f < 4; ++f)
                if (kFilters[f] != ISEAM_FILTER_BILINEAR) run_config(&in, kFilters[f], 0, 1, 0);
        } else {
            run_input(&in, 0, 0);
        }
        /* Re-randomised per facet: every edge becomes a seam. */
        if (!large && strcmp(names[k], "bumpy_2k_gpp.obj") == 0) {
            iseam_mesh* mesh = NULL;
            iseam_mesh_desc d;
            model_mesh view, re;
            uint64_t seed;
            size_t f;
            assert_int_equal(iseam_mesh_read(in.path, &mesh), ISEAM_STATUS_OK);
            assert_int_equal(iseam_mesh_get_desc(mesh, &d), ISEAM_STATUS_OK);
            memset(&view, 0, sizeof view);
            view.positions = (double*)d.positions;
            view.vertex_count = d.vertex_count;
            view.facet_sizes = (uint32_t*)d.facet_sizes;
            view.corners = (uint32_t*)d.corners;
            view.facet_count = d.facet_count;
            view.uvs = (double*)d.uvs;
            for (f = 0; f < d.facet_count; ++f) view.corner_count += d.facet_sizes ? d.facet_sizes[f] : 3;
            for (seed = 1; seed <= (quick ? 1u : 2u); ++seed) {
                oracle_input r;
                int fi;
                memset(&r, 0, sizeof r);
                snprintf(r.name, sizeof r.name, "%.80s~r%u", in.name, (unsigned)seed);
                assert_int_equal(model_rerandomize(&view, seed, 50, &re), 0);
                r.model = re;
                r.has_model = 1;
                for (fi = 0; fi < 4; ++fi) run_config(&r, kFilters[fi], 0, 1, fi == 1);
                if (seed == 1) run_config(&r, ISEAM_FILTER_BILINEAR, 0, 0, 0);
                model_free(&r.model);
            }
            iseam_mesh_destroy(mesh);
        }
    }
    /* Real quad-remesher output without UVs (../shared/remeshed): a pure quad
     * mesh, and a quad-dominant one that the library splits into quads. */
    for (k = 0; !large && k < 2; ++k) {
        static const char* remeshed[] = {"bunny_instantmeshes_quad", "bunny_instantmeshes_quaddominant"};
        oracle_input in;
        FILE* exists;
        int f;
        memset(&in, 0, sizeof in);
        snprintf(in.name, sizeof in.name, "%s", remeshed[k]);
        snprintf(in.path, sizeof in.path, "%s/../remeshed/%s.obj", ISEAM_SHARED_GPP_DIR, remeshed[k]);
        if (!(exists = fopen(in.path, "rb"))) continue;
        fclose(exists);
        for (f = 0; f < 4; ++f) run_config(&in, kFilters[f], 0, 1, f == 1);
    }
    printf("oracle: shared %s models in %.1fs, %d failures\n", large ? "large" : "default", now_seconds() - t0,
           g_total_failures);
    assert_int_equal(g_total_failures, 0);
}

static void oracle_shared_models(void** state) {
    (void)state;
    run_shared(0);
}

static void oracle_large_models(void** state) {
    (void)state;
    run_shared(1);
}

/* ------------------------------------------------- adaptive resolution */

enum level_mode { kPlane, kRandom, kDensity };
static const char* const kLevelModes[] = {"plane", "random 0-3", "density"};

/* Facet centroids' x, for the plane split. */
static double facet_centroid_x(const iseam_mesh_desc* d, size_t f, size_t first) {
    const uint32_t n = d->facet_sizes ? d->facet_sizes[f] : 3;
    double x = 0;
    uint32_t k;
    for (k = 0; k < n; ++k) x += d->positions[3 * d->corners[first + k]];
    return x / n;
}

static int cmp_double_asc(const void* a, const void* b) {
    const double x = *(const double*)a, y = *(const double*)b;
    return (x > y) - (x < y);
}

/* Levels for a mode: a plane through the median centroid (levels 0 / 1), or
 * 0..3 per facet from a hash of its index. */
static uint8_t* mode_levels(const iseam_mesh_desc* d, enum level_mode mode) {
    uint8_t* lv = (uint8_t*)calloc(d->facet_count ? d->facet_count : 1, 1);
    double* xs = (double*)malloc((d->facet_count ? d->facet_count : 1) * sizeof(double));
    size_t f, first = 0;
    assert_non_null(lv);
    assert_non_null(xs);
    for (f = 0; f < d->facet_count; ++f) {
        xs[f] = facet_centroid_x(d, f, first);
        first += d->facet_sizes ? d->facet_sizes[f] : 3;
    }
    if (mode == kPlane) {
        double* sorted = (double*)malloc(d->facet_count * sizeof(double));
        assert_non_null(sorted);
        memcpy(sorted, xs, d->facet_count * sizeof(double));
        qsort(sorted, d->facet_count, sizeof(double), cmp_double_asc);
        for (f = 0; f < d->facet_count; ++f) lv[f] = xs[f] > sorted[d->facet_count / 2];
        free(sorted);
    } else {
        for (f = 0; f < d->facet_count; ++f) {
            uint64_t h = 0x1e7e15u + f;
            lv[f] = (uint8_t)(splitmix64(&h) % 4);
        }
    }
    free(xs);
    return lv;
}

/* One adaptive build (DESIGN §4.5) and the oracle: random texels, stitched,
 * sampled on both sides of every seam edge. Edges between facets of one level
 * must be exact (copies, or both sides one refined value); edges where the
 * level changes within 1e-6 for float32 and, for uint8, half a step (the
 * rounding of a weighted row) with two levels, n - 1 half steps with n (at a
 * vertex where several levels meet a finer row reads a coarser row's rounded
 * result), and the public metric (iseam_seam_error) on the atlas's UVs
 * within the same bound. OpenCL must give the reference's bytes, sRGB too. */
static void run_levels_config(const oracle_input* in, iseam_filter filter, enum level_mode mode, int coalesce,
                              iseam_runtime* runtime) {
    iseam_atlas* atlas = NULL;
    iseam_build_options o;
    iseam_report rep;
    iseam_mesh_desc d, mesh;
    mc_topology topo;
    model_mesh loaded;
    iseam_mesh* file_mesh = NULL;
    uint8_t* lv = NULL;
    double* stretched = NULL;
    const double t0 = now_seconds();
    uint32_t W, H, l;
    size_t nc, k, pairs = 0;
    double worst_copy = 0, worst_level = 0, worst_uv = 0;
    size_t level_edges = 0, copy_edges = 0, samples = 0;
    int fmt, cl_same = -1, levels_present = 0;
    char line[1024];
    size_t len = 0;
    iseam_status status;

    if (!model_selected(in->name)) return;
    snprintf(g_ctx.model, sizeof g_ctx.model, "%.60s %s%s", in->name, kLevelModes[mode], coalesce ? "" : " (no coalescing)");
    g_ctx.filter = iseam_filter_name(filter);
    g_ctx.scale = 0;
    g_ctx.failures = 0;
    memset(&loaded, 0, sizeof loaded);
    if (in->has_model) {
        d = model_desc(&in->model);
    } else {
        assert_int_equal(iseam_mesh_read(in->path, &file_mesh), ISEAM_STATUS_OK);
        assert_int_equal(iseam_mesh_get_desc(file_mesh, &d), ISEAM_STATUS_OK);
    }
    iseam_build_options_init(&o);
    o.filter = filter;
    o.coalesce = coalesce;
    if (mode == kDensity) {
        stretched = model_stretched_positions(&d);
        assert_non_null(stretched);
        d.positions = stretched;
        o.texel_density = ISEAM_TEXEL_DENSITY_AUTO;
    } else {
        lv = mode_levels(&d, mode);
        o.facet_levels = lv;
        o.facet_level_count = d.facet_count;
    }
    status = iseam_atlas_build(&d, &o, &atlas);
    ORACLE_CHECK(status == ISEAM_STATUS_OK, "build failed: %s: %s", iseam_status_name(status), iseam_last_error());
    if (status != ISEAM_STATUS_OK) goto done;
    W = iseam_atlas_width(atlas);
    H = iseam_atlas_height(atlas);
    g_ctx.scale = iseam_atlas_scale(atlas);
    rep.struct_size = sizeof rep;
    assert_int_equal(iseam_atlas_get_report(atlas, &rep), ISEAM_STATUS_OK);
    assert_int_equal(iseam_atlas_get_mesh(atlas, &mesh), ISEAM_STATUS_OK);
    {
        uint64_t sum = 0;
        for (l = 0; l <= ISEAM_MAX_FACET_LEVEL; ++l) sum += rep.facets_per_level[l];
        ORACLE_CHECK(sum == mesh.facet_count, "report: %llu facets over the levels, %zu facets",
                     (unsigned long long)sum, mesh.facet_count);
        if (lv && mesh.facet_count == d.facet_count)
            ORACLE_CHECK(memcmp(iseam_atlas_facet_levels(atlas), lv, d.facet_count) == 0, "facet levels differ");
        if (mode == kDensity)
            ORACLE_CHECK(rep.facets_per_level[0] > 0 && rep.facets_per_level[0] < mesh.facet_count,
                         "density on an 8x stretch: levels %llu/%llu/%llu/%llu", (unsigned long long)rep.facets_per_level[0],
                         (unsigned long long)rep.facets_per_level[1], (unsigned long long)rep.facets_per_level[2],
                         (unsigned long long)rep.facets_per_level[3]);
    }
    for (l = 0; l <= ISEAM_MAX_FACET_LEVEL; ++l) levels_present += rep.facets_per_level[l] > 0;
    nc = iseam_atlas_corner_count(atlas);
    assert_int_equal(mc_topology_build(mesh.facet_sizes, mesh.corners, mesh.facet_count, mesh.vertex_count, &topo), 0);
    check_uv_map(&topo, iseam_atlas_texel_coords(atlas), W, H, filter, &pairs);
    check_golden(atlas, filter, g_ctx.scale, coalesce); /* the key's model names the level mode */
    for (fmt = 0; fmt < 2; ++fmt) {
        const iseam_format format = fmt == 0 ? ISEAM_FORMAT_UINT8 : ISEAM_FORMAT_FLOAT32;
        const uint64_t seed = 0x1e5e1000u + (uint64_t)fmt * 7919 + (uint64_t)filter * 104729 + mode * 31;
        /* uint8: a weighted row rounds once (half a step) from the texels of
         * the coarser side; where n levels meet at a vertex, a row may read
         * a coarser row's rounded result, and that one another's: n - 1 half
         * steps at most. */
        const double tolerance = fmt == 1 ? 1e-6 : 0.5 * (levels_present > 1 ? levels_present - 1 : 1) / 255 + 1e-9;
        oracle_image im = random_image(W, H, format, seed);
        void* painted = malloc(im.bytes);
        void* once = malloc(im.bytes);
        oracle_stats before, after, before_level = {0, 0, 0, 0.0}, after_level = {0, 0, 0, 0.0};
        const double* tc = iseam_atlas_texel_coords(atlas);
        assert_non_null(painted);
        assert_non_null(once);
        memcpy(painted, im.view.data, im.bytes);
        {
            const seam_sampler sampler = {&im.view, filter, NULL, 0};
            before = exact_seams_with(&topo, mesh.corners, tc, &sampler, kExactSamples, seed, 1, &before_level);
            if (before.samples > 0)
                ORACLE_CHECK(before.max_error > 0.01, "seams invisible before stitching (max %.3g)", before.max_error);
            if (before_level.samples > 0)
                ORACLE_CHECK(before_level.max_error > 0.01, "level changes invisible before stitching (max %.3g)",
                             before_level.max_error);
            status = iseam_stitch_map_apply(iseam_atlas_stitch_map(atlas), 0, &im.view, NULL);
            ORACLE_CHECK(status == ISEAM_STATUS_OK, "stitch failed: %s", iseam_last_error());
            after = exact_seams_with(&topo, mesh.corners, tc, &sampler, kExactSamples, seed + 1, 0, &after_level);
        }
        ORACLE_CHECK(after.max_error <= 1e-9, "%s: seam error %.3g between facets of one level (%zu edges)",
                     fmt ? "f32" : "u8", after.max_error, after.seam_edges);
        {
            /* The public metric (iseam_seam_error, `iseam check`) on the
             * atlas's UVs agrees: within the level changes' bound. */
            iseam_seam_error_options mo;
            iseam_seam_error_result metric;
            iseam_seam_error_options_init(&mo);
            mo.seed = seed + 5;
            assert_int_equal(iseam_seam_error(&mesh, &im.view, filter, &mo, &metric), ISEAM_STATUS_OK);
            ORACLE_CHECK(metric.max_error <= tolerance + 1e-6, "%s: iseam_seam_error %.3g (x255 = %.3f) after stitching",
                         fmt ? "f32" : "u8", metric.max_error, metric.max_error * 255);
        }
        ORACLE_CHECK(after_level.max_error <= tolerance, "%s: seam error %.3g (x255 = %.3f) where the level changes (%zu edges)",
                     fmt ? "f32" : "u8", after_level.max_error, after_level.max_error * 255, after_level.seam_edges);
        if (mode != kDensity || rep.facets_per_level[0] < mesh.facet_count)
            ORACLE_CHECK(after_level.seam_edges > 0, "no edge between two levels");
        worst_copy = fmax(worst_copy, after.max_error);
        worst_level = fmax(worst_level, after_level.max_error);
        copy_edges = after.seam_edges;
        level_edges = after_level.seam_edges;
        samples += after.samples + after_level.samples;
        if (fmt == 1 && W <= 4096 && H <= 4096) {
            double* uvf = (double*)malloc(nc * 2 * sizeof(double));
            oracle_stats written;
            assert_non_null(uvf);
            for (k = 0; k < 2 * nc; ++k) uvf[k] = (double)(float)iseam_atlas_uvs(atlas)[k];
            written = float_uv_seams(&topo, uvf, &im.view, filter, kUvSamples, seed + 2);
            ORACLE_CHECK(written.max_error < 0.25 / 255, "float32 UV seam error %.3g", written.max_error);
            worst_uv = written.max_error;
            free(uvf);
        }
        /* Idempotent. */
        memcpy(once, im.view.data, im.bytes);
        assert_int_equal(iseam_stitch_map_apply(iseam_atlas_stitch_map(atlas), 0, &im.view, NULL), ISEAM_STATUS_OK);
        ORACLE_CHECK(memcmp(once, im.view.data, im.bytes) == 0, "stitching twice differs from stitching once");
        /* OpenCL: the reference's bytes, and with sRGB for uint8. */
        if (runtime) {
            iseam_device_map* dmap = NULL;
            int srgb;
            assert_int_equal(iseam_runtime_upload(runtime, iseam_atlas_stitch_map(atlas), &dmap), ISEAM_STATUS_OK);
            for (srgb = 0; srgb <= (fmt == 0); ++srgb) {
                iseam_stitch_options so;
                iseam_stitch_options_init(&so);
                so.srgb = srgb;
                memcpy(once, painted, im.bytes);
                memcpy(im.view.data, painted, im.bytes);
                assert_int_equal(iseam_stitch_map_apply(iseam_atlas_stitch_map(atlas), 0, &im.view, &so), ISEAM_STATUS_OK);
                {
                    iseam_image dev = im.view;
                    dev.data = once;
                    assert_int_equal(iseam_runtime_apply(runtime, dmap, 0, &dev, &so), ISEAM_STATUS_OK);
                }
                cl_same = memcmp(once, im.view.data, im.bytes) == 0 && cl_same != 0;
                ORACLE_CHECK(memcmp(once, im.view.data, im.bytes) == 0, "OpenCL differs from the reference (%s%s)",
                             fmt ? "f32" : "u8", srgb ? ", sRGB" : "");
            }
            iseam_device_map_destroy(dmap);
        }
        free(once);
        free(painted);
        free(im.view.data);
    }
    append(line, sizeof line, &len, "oracle levels: %-38s %-11s k=%-3u %5ux%-5u levels", g_ctx.model,
           iseam_filter_name(filter), g_ctx.scale, W, H);
    for (l = 0; l < 4; ++l) append(line, sizeof line, &len, "%s%llu", l ? "/" : " ", (unsigned long long)rep.facets_per_level[l]);
    append(line, sizeof line, &len,
           " | rows %llu weighted %llu terms %llu waves %u | edges %zu + %zu level | samples %zu one-level %.1e level %.1e "
           "(x255 %.2f) uv %.1e | CL %s | %.2fs",
           (unsigned long long)rep.constrained_texels, (unsigned long long)rep.weighted_rows,
           (unsigned long long)rep.weighted_terms, rep.stitch_waves, copy_edges, level_edges, samples, worst_copy,
           worst_level, worst_level * 255, worst_uv, cl_same < 0 ? "-" : cl_same ? "same" : "DIFFERS", now_seconds() - t0);
    printf("%s%s\n", line, g_ctx.failures ? "  FAILED" : "");
    fflush(stdout);
    mc_topology_free(&topo);
    iseam_atlas_destroy(atlas);
done:
    free(lv);
    free(stretched);
    if (file_mesh) iseam_mesh_destroy(file_mesh);
}

static iseam_runtime* oracle_runtime(void) {
    iseam_runtime* rt = NULL;
    return iseam_runtime_create(NULL, &rt) == ISEAM_STATUS_OK ? rt : NULL;
}

static void oracle_levels_generated_models(void** state) {
    oracle_input list[64];
    const int quick = quick_mode();
    size_t n, k;
    int f;
    const double t0 = now_seconds();
    iseam_runtime* rt = oracle_runtime();
    (void)state;
    g_total_failures = 0;
    n = generated_inputs(list, quick);
    for (k = 0; k < n; ++k) {
        for (f = 0; f < 4; ++f) {
            run_levels_config(&list[k], kFilters[f], kPlane, 1, rt);
            run_levels_config(&list[k], kFilters[f], kRandom, 1, rt);
            if (!quick || k % 3 == 0) run_levels_config(&list[k], kFilters[f], kDensity, 1, rt);
        }
        if (strstr(list[k].name, "~r1")) run_levels_config(&list[k], ISEAM_FILTER_BICUBIC, kRandom, 0, rt);
        model_free(&list[k].model);
    }
    /* Enough charts for the packer's split (lib/build/pack.hpp
     * kPackSplitCharts): random levels leave about one chart per two facets. */
    {
        oracle_input big;
        model_mesh m;
        size_t one = 0;
        const int rc = model_cube_sphere(64, &m);
        add_generated(&big, &one, "cube_sphere_64", rc, m);
        run_levels_config(&big, ISEAM_FILTER_NEAREST, kRandom, 1, rt);
        run_levels_config(&big, ISEAM_FILTER_BILINEAR, kRandom, 1, rt);
        model_free(&big.model);
    }
    if (rt) iseam_runtime_destroy(rt);
    printf("oracle levels: %zu generated models in %.1fs, %d failures\n", n + 1, now_seconds() - t0, g_total_failures);
    assert_int_equal(g_total_failures, 0);
}

static void oracle_levels_shared_models(void** state) {
    char names[64][128];
    size_t n = shared_files(names, 64, 0), k;
    const double t0 = now_seconds();
    const int quick = quick_mode();
    iseam_runtime* rt;
    (void)state;
    g_total_failures = 0;
    if (n == 0) {
        printf("oracle levels: %s has no meshes: shared models skipped\n", ISEAM_SHARED_GPP_DIR);
        skip();
    }
    rt = oracle_runtime();
    for (k = 0; k < n; ++k) {
        oracle_input in;
        int f;
        if (quick && k % 3) continue;
        memset(&in, 0, sizeof in);
        snprintf(in.name, sizeof in.name, "%.*s", (int)(strlen(names[k]) - 4), names[k]);
        snprintf(in.path, sizeof in.path, "%s/%s", ISEAM_SHARED_GPP_DIR, names[k]);
        for (f = 0; f < 4; ++f) {
            run_levels_config(&in, kFilters[f], kPlane, 1, rt);
            run_levels_config(&in, kFilters[f], kRandom, 1, rt);
        }
        run_levels_config(&in, ISEAM_FILTER_BILINEAR, kDensity, 1, rt);
        run_levels_config(&in, ISEAM_FILTER_BICUBIC, kDensity, 1, rt);
    }
    if (rt) iseam_runtime_destroy(rt);
    printf("oracle levels: shared models in %.1fs, %d failures\n", now_seconds() - t0, g_total_failures);
    assert_int_equal(g_total_failures, 0);
}

/* Levels all 0 are a uniform build: the same bytes. */
static void zero_levels_are_a_uniform_build(void** state) {
    model_mesh m;
    iseam_mesh_desc d;
    iseam_build_options o;
    iseam_atlas *a = NULL, *b = NULL;
    uint8_t* zeros;
    void *ma = NULL, *mb = NULL;
    size_t sa = 0, sb = 0;
    int f;
    (void)state;
    assert_int_equal(model_torus(12, 7, &m), 0);
    d = model_desc(&m);
    zeros = (uint8_t*)calloc(d.facet_count, 1);
    for (f = 0; f < 4; ++f) {
        iseam_build_options_init(&o);
        o.filter = kFilters[f];
        assert_int_equal(iseam_atlas_build(&d, &o, &a), ISEAM_STATUS_OK);
        o.facet_levels = zeros;
        o.facet_level_count = d.facet_count;
        assert_int_equal(iseam_atlas_build(&d, &o, &b), ISEAM_STATUS_OK);
        assert_int_equal(iseam_stitch_map_save_memory(iseam_atlas_stitch_map(a), &ma, &sa), ISEAM_STATUS_OK);
        assert_int_equal(iseam_stitch_map_save_memory(iseam_atlas_stitch_map(b), &mb, &sb), ISEAM_STATUS_OK);
        assert_int_equal(sa, sb);
        assert_memory_equal(ma, mb, sa);
        assert_memory_equal(iseam_atlas_uvs(a), iseam_atlas_uvs(b), iseam_atlas_corner_count(a) * 2 * sizeof(double));
        iseam_free(ma);
        iseam_free(mb);
        iseam_atlas_destroy(a);
        iseam_atlas_destroy(b);
    }
    free(zeros);
    model_free(&m);
}

/* Levels the build cannot take are refused, naming what is wrong. */
static void levels_bad_input_is_refused(void** state) {
    model_mesh m;
    iseam_mesh_desc d;
    iseam_build_options o;
    iseam_atlas* a = NULL;
    uint8_t* lv;
    (void)state;
    assert_int_equal(model_cube_sphere(2, &m), 0);
    d = model_desc(&m);
    lv = (uint8_t*)calloc(d.facet_count, 1);
    iseam_build_options_init(&o);
    o.facet_levels = lv;
    o.facet_level_count = d.facet_count - 1;
    assert_int_equal(iseam_atlas_build(&d, &o, &a), ISEAM_STATUS_INVALID_ARGUMENT);
    assert_non_null(strstr(iseam_last_error(), "facet_levels has 23 entries, the mesh has 24 facets"));
    o.facet_level_count = d.facet_count;
    lv[5] = 3;
    o.max_level = 2;
    assert_int_equal(iseam_atlas_build(&d, &o, &a), ISEAM_STATUS_INVALID_ARGUMENT);
    assert_non_null(strstr(iseam_last_error(), "facet 5 has level 3, above max_level 2"));
    o.max_level = 9;
    assert_int_equal(iseam_atlas_build(&d, &o, &a), ISEAM_STATUS_INVALID_ARGUMENT);
    o.max_level = 8;
    o.texel_density = 4;
    assert_int_equal(iseam_atlas_build(&d, &o, &a), ISEAM_STATUS_INVALID_ARGUMENT);
    assert_non_null(strstr(iseam_last_error(), "alternatives"));
    o.facet_levels = NULL;
    o.facet_level_count = 0;
    o.texel_density = -2;
    assert_int_equal(iseam_atlas_build(&d, &o, &a), ISEAM_STATUS_INVALID_ARGUMENT);
    o.texel_density = NAN;
    assert_int_equal(iseam_atlas_build(&d, &o, &a), ISEAM_STATUS_INVALID_ARGUMENT);
    o.texel_density = 0;
    o.facet_levels = lv;
    o.facet_level_count = d.facet_count;
    o.mip_levels = 2;
    assert_int_equal(iseam_atlas_build(&d, &o, &a), ISEAM_STATUS_INVALID_ARGUMENT);
    assert_non_null(strstr(iseam_last_error(), "mip_levels 2"));
    /* Levels whose texels exceed max_size. */
    o.mip_levels = 1;
    memset(lv, 8, d.facet_count);
    o.scale = 64;
    o.max_size = 1024;
    assert_int_equal(iseam_atlas_build(&d, &o, &a), ISEAM_STATUS_LIMIT_EXCEEDED);
    assert_null(a);
    free(lv);
    model_free(&m);
}

static void oracle_mip_generated_models(void** state) {
    oracle_input list[64];
    const int quick = quick_mode();
    size_t n, k;
    const double t0 = now_seconds();
    (void)state;
    g_total_failures = 0;
    n = generated_inputs(list, quick);
    for (k = 0; k < n; ++k) {
        run_mip_input(&list[k], quick);
        model_free(&list[k].model);
    }
    printf("oracle mip: %zu generated models in %.1fs, %d failures\n", n, now_seconds() - t0, g_total_failures);
    assert_int_equal(g_total_failures, 0);
}

static void oracle_mip_shared_models(void** state) {
    char names[64][128];
    size_t n = shared_files(names, 64, 0), k;
    const double t0 = now_seconds();
    const int quick = quick_mode();
    (void)state;
    g_total_failures = 0;
    if (n == 0) {
        printf("oracle mip: %s has no meshes: shared models skipped\n", ISEAM_SHARED_GPP_DIR);
        skip();
    }
    for (k = 0; k < n; ++k) {
        oracle_input in;
        int f;
        if (quick && k % 3) continue;
        memset(&in, 0, sizeof in);
        snprintf(in.name, sizeof in.name, "%.*s", (int)(strlen(names[k]) - 4), names[k]);
        snprintf(in.path, sizeof in.path, "%s/%s", ISEAM_SHARED_GPP_DIR, names[k]);
        for (f = 0; f < 4; ++f) run_mip_config(&in, kFilters[f], 3, 1);
    }
    printf("oracle mip: shared models in %.1fs, %d failures\n", now_seconds() - t0, g_total_failures);
    assert_int_equal(g_total_failures, 0);
}

/* Options a MIP build cannot honour are refused with a message naming them. */
static void mip_build_refuses_bad_options(void** state) {
    model_mesh m;
    iseam_mesh_desc d;
    iseam_build_options o;
    iseam_atlas* atlas = NULL;
    (void)state;
    assert_int_equal(model_cube_sphere(2, &m), 0);
    d = model_desc(&m);
    iseam_build_options_init(&o);
    assert_int_equal(o.mip_levels, 1);
    o.mip_levels = 0;
    assert_int_equal(iseam_atlas_build(&d, &o, &atlas), ISEAM_STATUS_INVALID_ARGUMENT);
    assert_non_null(strstr(iseam_last_error(), "mip_levels 0"));
    o.mip_levels = ISEAM_MAX_STITCH_LEVELS + 1;
    assert_int_equal(iseam_atlas_build(&d, &o, &atlas), ISEAM_STATUS_INVALID_ARGUMENT);
    o.mip_levels = 12;
    o.max_size = 1024;
    assert_int_equal(iseam_atlas_build(&d, &o, &atlas), ISEAM_STATUS_INVALID_ARGUMENT);
    assert_non_null(strstr(iseam_last_error(), "max_size 1024"));
    o.max_size = 16384;
    o.mip_levels = 3;
    o.scale = 6;
    assert_int_equal(iseam_atlas_build(&d, &o, &atlas), ISEAM_STATUS_INVALID_ARGUMENT);
    assert_non_null(strstr(iseam_last_error(), "scale 6 is not a multiple of 4"));
    o.scale = 0;
    o.fixed_width = 256;
    o.fixed_height = 250;
    assert_int_equal(iseam_atlas_build(&d, &o, &atlas), ISEAM_STATUS_INVALID_ARGUMENT);
    assert_non_null(strstr(iseam_last_error(), "256x250"));
    assert_null(atlas);
    /* An explicit multiple and a fixed size that is one build. */
    o.fixed_width = o.fixed_height = 256;
    o.scale = 8;
    assert_int_equal(iseam_atlas_build(&d, &o, &atlas), ISEAM_STATUS_OK);
    assert_int_equal(iseam_atlas_width(atlas), 256);
    assert_int_equal(iseam_atlas_scale(atlas), 8);
    assert_int_equal(iseam_stitch_map_level_waves(iseam_atlas_stitch_map(atlas), 2), 1);
    {
        /* Each level's image has its own size. */
        uint8_t px[4];
        iseam_image wrong = {px, 1, 1, 4, ISEAM_FORMAT_UINT8, 0};
        wrong.data = calloc(128 * 128, 4);
        wrong.width = wrong.height = 128;
        assert_int_equal(iseam_stitch_map_apply(iseam_atlas_stitch_map(atlas), 0, &wrong, NULL),
                         ISEAM_STATUS_SIZE_MISMATCH);
        assert_int_equal(iseam_stitch_map_apply(iseam_atlas_stitch_map(atlas), 1, &wrong, NULL), ISEAM_STATUS_OK);
        assert_int_equal(iseam_stitch_map_apply(iseam_atlas_stitch_map(atlas), 3, &wrong, NULL),
                         ISEAM_STATUS_INVALID_ARGUMENT);
        free(wrong.data);
    }
    iseam_atlas_destroy(atlas);
    model_free(&m);
}

int main(int argc, char** argv) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(oracle_detects_overlap_and_non_grid_transitions),
        cmocka_unit_test(metric_is_zero_when_both_sides_read_the_same_texels),
        cmocka_unit_test(metric_measures_a_constant_offset_exactly),
        cmocka_unit_test(oracle_detects_an_incomplete_stitch_map),
        cmocka_unit_test(outputs_do_not_depend_on_threads),
        cmocka_unit_test(oracle_generated_models),
        cmocka_unit_test(oracle_shared_models),
    };
    const struct CMUnitTest levels_tests[] = {
        cmocka_unit_test(zero_levels_are_a_uniform_build),
        cmocka_unit_test(levels_bad_input_is_refused),
        cmocka_unit_test(oracle_levels_generated_models),
        cmocka_unit_test(oracle_levels_shared_models),
    };
    const struct CMUnitTest mip_tests[] = {
        cmocka_unit_test(mip_build_refuses_bad_options),
        cmocka_unit_test(oracle_mip_generated_models),
        cmocka_unit_test(oracle_mip_shared_models),
    };
    const struct CMUnitTest large_tests[] = {
        cmocka_unit_test(oracle_large_models),
    };
    /* ISEAM_ORACLE_TESTS=pattern runs only the matching tests (cmocka's filter). */
    if (getenv("ISEAM_ORACLE_TESTS")) cmocka_set_test_filter(getenv("ISEAM_ORACLE_TESTS"));
    if (argc > 1 && strcmp(argv[1], "--large") == 0) return cmocka_run_group_tests(large_tests, NULL, NULL);
    if (argc > 1 && strcmp(argv[1], "--mip") == 0) return cmocka_run_group_tests(mip_tests, NULL, NULL);
    if (argc > 1 && strcmp(argv[1], "--levels") == 0) return cmocka_run_group_tests(levels_tests, NULL, NULL);
    return cmocka_run_group_tests(tests, NULL, NULL);
}
