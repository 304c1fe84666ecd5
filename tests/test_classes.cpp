// Stages 3-4 (lib/build/texels.*, lib/build/spans.*, lib/build/classes.*): border and required
// texels, classes, value positions. DESIGN §2, §4.3-4.4.
#include "build/classes.hpp"
#include "build/pack.hpp"
#include "stage_test.hpp"

#include <random>

using namespace iseam;

struct Stages {
    Mesh mesh;
    Connectivity conn;
    Gpp gpp;
    FilterGeometry g;
    TexelFrame frame;
    BorderTexels texels;
    Classes classes;
};

static Stages run(Mesh mesh, iseam_filter filter, uint32_t k, PointSets point_sets = PointSets::automatic) {
    Stages s;
    s.mesh = std::move(mesh);
    if (!s.mesh.has_uvs()) assign_quad_uvs(s.mesh);
    s.conn = build_connectivity(s.mesh);
    s.gpp = compute_gpp(s.mesh, s.conn, 1e-4);
    s.g = filter_geometry(filter);
    s.frame = texel_frame(s.mesh, s.gpp, k);
    Progress none(nullptr, nullptr);
    s.texels = border_texels(s.mesh, s.frame.corners, s.g, 2, none);
    s.classes = compute_classes(s.mesh, s.conn, s.frame, s.texels, s.g, 2, none, point_sets);
    return s;
}

// (i, j) of every border texel, by id.
static iseam::vector<P2> positions(const BorderTexels& tx) {
    iseam::vector<P2> out(tx.size());
    for (uint32_t f = 0; f + 1 < tx.first.size(); ++f) tx.for_each(f, [&](uint32_t t, P2 ij) { out[t] = ij; });
    return out;
}

// Is each border texel inner (centre inside its facet)?
static iseam::vector<uint8_t> inner_texels(const Stages& s) {
    iseam::vector<uint8_t> out(s.texels.size());
    for (uint32_t f = 0; f < s.mesh.facet_count(); ++f)
        s.texels.for_each(f, [&](uint32_t t, P2 ij) { out[t] = centre_in_facet(s.g, s.mesh, s.frame.corners, f, ij); });
    return out;
}

static Mesh unit_cell() {
    Mesh m;
    m.positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    m.set_facet_sizes({4});
    m.corners = {0, 1, 2, 3};
    return m;  // no UVs: the quad is one grid cell
}

static void required_texels_of_a_grid_cell_follow_the_influence_width(void** state) {
    (void)state;
    // Cell [0,2]^2 at k = 2. Bilinear: texels 0..2 (open squares of half-width 1).
    // Nearest: closed cells [i, i+1] touching [0, 2]: i = -1..2. Biquadratic:
    // (i-1, i+2) meets [0, 2]: i = -1..2. Bicubic: (i-2, i+2): i = -1..3.
    const iseam_filter filters[4] = {ISEAM_FILTER_NEAREST, ISEAM_FILTER_BILINEAR, ISEAM_FILTER_BIQUADRATIC,
                                     ISEAM_FILTER_BICUBIC};
    // Border texels: all of them but bilinear's (1, 1), whose open square
    // (0, 2)^2 misses the cell's boundary.
    const size_t required[4] = {16, 9, 16, 25}, border[4] = {16, 8, 16, 25};
    const size_t inner[4] = {4, 8, 4, 9};
    for (int f = 0; f < 4; ++f) {
        Stages s = run(unit_cell(), filters[f], 2);
        iseam::vector<Span> spans;
        facet_required_spans(s.g, s.mesh, s.frame.corners, 0, Xform{}, spans);
        assert_int_equal(span_texels(spans), required[f]);
        assert_int_equal(s.texels.size(), border[f]);
        size_t n = 0;
        for (uint8_t x : inner_texels(s)) n += x;
        assert_int_equal(n, inner[f]);
    }
}

// The constrained counts against a plain recount: every same-point pair
// (texel centres coinciding on an edge) in one disjoint-set forest over all
// texels, then the distinct points among each class's inner members; with
// the sets kept either way.
static void constrained_counts_match_a_plain_recount(void** state) {
    (void)state;
    model_mesh cube, rr;
    assert_int_equal(model_cube_sphere(4, &cube), 0);
    assert_int_equal(model_rerandomize(&cube, 11, 40, &rr), 0);
    size_t with_pairs = 0, constrained = 0;
    for (const model_mesh* mm : {&cube, &rr})
        for (iseam_filter filter : {ISEAM_FILTER_NEAREST, ISEAM_FILTER_BILINEAR, ISEAM_FILTER_BICUBIC})
            for (uint32_t k : {2u, 3u})
                for (PointSets sets : {PointSets::sparse, PointSets::dense}) {
                    Stages s = run(mesh_of(*mm), filter, k, sets);
                    const size_t n = s.texels.size();
                    const iseam::vector<P2> at = positions(s.texels);
                    DisjointSets points(n);
                    size_t pairs = 0;
                    for (uint32_t c = 0; c < s.mesh.corner_count(); ++c) {
                        const int32_t o = s.conn.opposite[c];
                        if (o < 0) continue;
                        const uint32_t p = s.conn.corner_facet[c], q = s.conn.corner_facet[uint32_t(o)];
                        const P2 a = s.frame.corners[c], b = s.frame.corners[s.conn.next[c]];
                        for (uint32_t t = s.texels.first[p]; t < s.texels.first[p + 1]; ++t) {
                            const P2 centre = texel_centre(s.g, at[t].x, at[t].y);
                            if (!point_on_segment(centre, a, b)) continue;
                            const P2 image = apply_index(s.g, s.frame.transition[c], at[t]);
                            const int32_t u = s.texels.find(q, image.x, image.y);
                            assert_true(u >= 0);
                            points.unite(t, uint32_t(u)), ++pairs;
                        }
                    }
                    with_pairs += pairs > 0;
                    const iseam::vector<uint8_t> inner = inner_texels(s);
                    iseam::vector<iseam::vector<uint32_t>> class_points(s.classes.count);
                    for (uint32_t t = 0; t < n; ++t)
                        if (inner[t]) class_points[s.classes.of[t]].push_back(points.find(t));
                    size_t classes = 0, texels = 0;
                    for (auto& v : class_points) {
                        const size_t members = v.size();
                        std::sort(v.begin(), v.end());
                        if (std::unique(v.begin(), v.end()) - v.begin() >= 2) ++classes, texels += members;
                    }
                    assert_int_equal(s.classes.constrained_inner_classes, classes);
                    assert_int_equal(s.classes.constrained_inner_texels, texels);
                    constrained += classes;
                }
    assert_true(with_pairs >= 4 && constrained > 0);
    model_free(&cube), model_free(&rr);
}

static void bilinear_even_scale_leaves_inner_texels_unconstrained(void** state) {
    (void)state;
    model_mesh m;
    assert_int_equal(model_cube_sphere(3, &m), 0);
    for (uint32_t k : {2u, 4u}) {
        Stages s = run(mesh_of(m), ISEAM_FILTER_BILINEAR, k);
        assert_int_equal(s.classes.constrained_inner_texels, 0);
    }
    // Bicubic reaches two texels across each edge: around the valence-3
    // vertices some inner texels must share values.
    Stages s = run(mesh_of(m), ISEAM_FILTER_BICUBIC, 2);
    assert_true(s.classes.constrained_inner_texels > 0);
    model_free(&m);
}

static void texels_meeting_an_edge_share_a_class_with_their_image(void** state) {
    (void)state;
    model_mesh m, r;
    assert_int_equal(model_cube_sphere(2, &m), 0);
    assert_int_equal(model_rerandomize(&m, 5, 30, &r), 0);
    Stages s = run(mesh_of(r), ISEAM_FILTER_BICUBIC, 3);
    size_t checked = 0;
    for (uint32_t c = 0; c < s.mesh.corner_count(); ++c) {
        int32_t o = s.conn.opposite[c];
        if (o < 0) continue;
        const uint32_t p = s.conn.corner_facet[c], q = s.conn.corner_facet[uint32_t(o)];
        const Xform tau = s.frame.transition[c];
        for (uint32_t t = s.texels.first[p]; t < s.texels.first[p + 1]; ++t) {
            P2 ij = s.texels.at(p, t);
            if (!square_meets_segment(texel_centre(s.g, ij.x, ij.y), s.g.half_width, false, s.frame.corners[c],
                                      s.frame.corners[s.conn.next[c]]))
                continue;
            P2 image = apply_index(s.g, tau, ij);
            int32_t u = s.texels.find(q, image.x, image.y);
            assert_true(u >= 0);
            assert_int_equal(s.classes.of[t], s.classes.of[uint32_t(u)]);
            ++checked;
        }
    }
    assert_true(checked > 100);
    model_free(&m), model_free(&r);
}

static void only_texels_meeting_an_edge_are_stored(void** state) {
    (void)state;
    model_mesh m;
    assert_int_equal(model_torus(4, 4, &m), 0);
    Stages s = run(mesh_of(m), ISEAM_FILTER_BILINEAR, 8);
    iseam::vector<size_t> size(s.classes.count, 0);
    for (uint32_t t = 0; t < s.texels.size(); ++t) ++size[s.classes.of[t]];
    // Cells are [8a, 8a+8]: a texel strictly inside a cell meets no edge and
    // is not stored; every stored one lies on a cell line and, on a closed
    // surface, shares its class with its images.
    const iseam::vector<P2> at = positions(s.texels);
    for (uint32_t t = 0; t < s.texels.size(); ++t) {
        P2 ij = at[t];
        assert_true(ij.x % 8 == 0 || ij.y % 8 == 0);
        assert_true(size[s.classes.of[t]] >= 2);
    }
    // Per 8x8 cell: the 9x9 required texels less the 7x7 inside.
    assert_int_equal(s.texels.size(), s.mesh.facet_count() * (81 - 49));
    model_free(&m);
}

// Texel space polygons that stress the rasteriser: corners on the texel grid,
// on half texels and anywhere; convex and dart-shaped quads, flipped ones,
// slivers, collinear ones, pentagons and a self-overlapping fan.
static Mesh random_polygons(uint64_t seed, iseam::vector<P2>& corners) {
    std::mt19937_64 rng(seed);
    Mesh m;
    iseam::vector<uint32_t> sizes;
    auto coord = [&](i64 centre) {
        const i64 step = (rng() % 3 == 0) ? kTexelOne : (rng() % 2 ? kTexelOne / 2 : 1);
        return centre + i64(rng() % uint64_t(8 * kTexelOne / step)) * step - 4 * kTexelOne;
    };
    for (int f = 0; f < 400; ++f) {
        const i64 cx = i64(rng() % 64) * kTexelOne - 32 * kTexelOne, cy = i64(rng() % 64) * kTexelOne;
        const int kind = int(rng() % 6);
        iseam::vector<P2> p;
        if (kind == 0) {  // dart: reflex corner first or second
            p = {{cx, cy}, {cx + 4 * kTexelOne, cy - 3 * kTexelOne}, {cx + kTexelOne, cy}, {cx + 4 * kTexelOne, cy + 3 * kTexelOne}};
            if (rng() % 2) std::rotate(p.begin(), p.begin() + 1, p.end());
        } else if (kind == 1) {  // collinear
            p = {{cx, cy}, {cx + 2 * kTexelOne, cy + kTexelOne}, {cx + 6 * kTexelOne, cy + 3 * kTexelOne}};
        } else if (kind == 2) {  // a fan turning more than a full turn
            p = {{cx, cy}};
            for (int k = 0; k < 7; ++k) {
                const double a = 0.3 + k * 1.2;
                p.push_back({cx + i64(std::cos(a) * 5 * double(kTexelOne)), cy + i64(std::sin(a) * 5 * double(kTexelOne))});
            }
        } else {
            const int n = kind == 3 ? 3 : kind == 4 ? 4 : 5;
            for (int k = 0; k < n; ++k) p.push_back({coord(cx), coord(cy)});
        }
        if (rng() % 4 == 0) std::reverse(p.begin(), p.end());
        for (P2 q : p) corners.push_back(q), m.corners.push_back(uint32_t(m.corners.size()));
        sizes.push_back(uint32_t(p.size()));
    }
    m.set_facet_sizes(sizes);
    m.positions.assign(3 * m.corners.size(), 0.0);
    return m;
}

static void spans_match_a_texel_by_texel_scan(void** state) {
    (void)state;
    const iseam_filter filters[4] = {ISEAM_FILTER_NEAREST, ISEAM_FILTER_BILINEAR, ISEAM_FILTER_BIQUADRATIC,
                                     ISEAM_FILTER_BICUBIC};
    Progress none(nullptr, nullptr);
    size_t simple = 0, not_simple = 0;
    for (uint64_t seed = 1; seed <= 3; ++seed) {
        iseam::vector<P2> corners;
        const Mesh m = random_polygons(seed, corners);
        for (iseam_filter filter : filters) {
            const FilterGeometry g = filter_geometry(filter);
            const BorderTexels bt = border_texels(m, corners, g, 3, none);
            iseam::vector<Span> spans;
            for (uint32_t f = 0; f < m.facet_count(); ++f) {
                const uint32_t b = m.facet_offsets[f], e = m.facet_offsets[f + 1];
                const bool is_simple = facet_is_simple(m, corners, f);
                assert_int_equal(bt.simple[f], is_simple);
                (is_simple ? simple : not_simple) += 1;
                // Brute force over a box a texel wider than the facet's reach.
                iseam::vector<P2> required, border;
                iseam::vector<uint8_t> border_edges;
                P2 lo = corners[b], hi = corners[b];
                for (uint32_t c = b; c < e; ++c)
                    lo.x = std::min(lo.x, corners[c].x), lo.y = std::min(lo.y, corners[c].y),
                    hi.x = std::max(hi.x, corners[c].x), hi.y = std::max(hi.y, corners[c].y);
                for (i64 j = floor_div(lo.y, kTexelOne) - 4; j <= floor_div(hi.y, kTexelOne) + 4; ++j)
                    for (i64 i = floor_div(lo.x, kTexelOne) - 4; i <= floor_div(hi.x, kTexelOne) + 4; ++i) {
                        if (!texel_meets_facet(g, m, corners, f, {i, j})) continue;
                        required.push_back({i, j});
                        uint8_t bits = 0;
                        for (uint32_t c = b; c < e; ++c)
                            if (square_meets_segment(texel_centre(g, i, j), g.half_width, g.closed, corners[c],
                                                     corners[c + 1 < e ? c + 1 : b]))
                                bits |= edge_bit(c - b);
                        if (bits || !is_simple) border.push_back({i, j}), border_edges.push_back(is_simple ? bits : 0);
                    }
                facet_required_spans(g, m, corners, f, Xform{}, spans);
                iseam::vector<P2> from_spans;
                for (const Span& s : spans)
                    for (i64 i = s.a; i <= s.b; ++i) from_spans.push_back({i, s.j});
                assert_int_equal(from_spans.size(), required.size());
                for (size_t k = 0; k < required.size(); ++k) assert_true(from_spans[k] == required[k]);
                assert_int_equal(bt.first[f + 1] - bt.first[f], border.size());
                for (size_t k = 0; k < border.size(); ++k) {
                    assert_true(bt.at(f, bt.first[f] + k) == border[k]);
                    assert_int_equal(bt.edges[bt.first[f] + k], border_edges[k]);
                    assert_int_equal(bt.facet_of(bt.first[f] + k), f);
                    assert_int_equal(bt.find(f, border[k].x, border[k].y), int32_t(bt.first[f] + k));
                }
                // A facet turned by a quarter turn and shifted rasterises to
                // the turned texels.
                const Xform x{int(f % 4), i64(f % 7) - 3, 5};
                facet_required_spans(g, m, corners, f, x, spans);
                iseam::vector<P2> turned;
                for (P2 p : required) turned.push_back(apply_index(g, x, p));
                std::sort(turned.begin(), turned.end(), [](P2 a, P2 c) { return a.y < c.y || (a.y == c.y && a.x < c.x); });
                from_spans.clear();
                for (const Span& s : spans)
                    for (i64 i = s.a; i <= s.b; ++i) from_spans.push_back({i, s.j});
                assert_int_equal(from_spans.size(), turned.size());
                for (size_t k = 0; k < turned.size(); ++k) assert_true(from_spans[k] == turned[k]);
            }
        }
    }
    assert_true(simple > 100 && not_simple > 100);
}

// The packer's footprints take convex facets' required texels from the
// hull of their border runs: each facet as its own chart, under every
// quarter turn, they must equal the rasterised polygon.
static void footprints_from_border_runs_match_the_rasterised_polygons(void** state) {
    (void)state;
    const iseam_filter filters[4] = {ISEAM_FILTER_NEAREST, ISEAM_FILTER_BILINEAR, ISEAM_FILTER_BIQUADRATIC,
                                     ISEAM_FILTER_BICUBIC};
    Progress none(nullptr, nullptr);
    for (uint64_t seed = 1; seed <= 2; ++seed) {
        iseam::vector<P2> corners;
        const Mesh m = random_polygons(seed, corners);
        const size_t nf = m.facet_count();
        iseam::vector<uint32_t> chart(nf);
        iseam::vector<Xform> xform(nf);
        for (uint32_t f = 0; f < nf; ++f) chart[f] = f, xform[f] = Xform{int((f + seed) % 4), i64(f % 5) - 2, i64(f % 3)};
        for (iseam_filter filter : filters) {
            const FilterGeometry g = filter_geometry(filter);
            const BorderTexels bt = border_texels(m, corners, g, 2, none);
            const ChartFootprints fp = chart_footprints(g, m, corners, bt, chart, xform, nf, 2, none);
            iseam::vector<Span> spans;
            for (uint32_t f = 0; f < nf; ++f) {
                facet_required_spans(g, m, corners, f, xform[f], spans);
                assert_true(fp.chart[f] == spans);
                assert_int_equal(fp.facet_required[f], span_texels(spans));
            }
        }
    }
}

static void simple_facets_are_fans_bounded_by_their_edges(void** state) {
    (void)state;
    const i64 u = kTexelOne;
    auto check = [](iseam::vector<P2> p, bool expected) {
        Mesh m;
        for (size_t k = 0; k < p.size(); ++k) m.corners.push_back(uint32_t(k));
        m.set_facet_sizes({uint32_t(p.size())});
        assert_int_equal(facet_is_simple(m, p, 0), expected);
    };
    check({{0, 0}, {u, 0}, {0, u}}, true);
    check({{0, 0}, {0, u}, {u, 0}}, true);                      // flipped
    check({{0, 0}, {u, 0}, {2 * u, 0}}, false);                 // collinear
    check({{0, 0}, {4 * u, -3 * u}, {u, 0}, {4 * u, 3 * u}}, true);   // dart, fan from the reflex corner
    check({{4 * u, -3 * u}, {u, 0}, {4 * u, 3 * u}, {0, 0}}, false);  // the same dart from a convex corner
    check({{0, 0}, {2 * u, 0}, {2 * u, 2 * u}, {u, 3 * u}, {0, 2 * u}}, true);  // pentagon
    // A fan of seven corners a little more than a full turn around the first.
    iseam::vector<P2> wrap{{0, 0}};
    for (int k = 0; k < 7; ++k)
        wrap.push_back({i64(std::cos(0.3 + k * 1.2) * 5 * double(u)), i64(std::sin(0.3 + k * 1.2) * 5 * double(u))});
    check(wrap, false);
}

static void border_texels_and_classes_do_not_depend_on_threads(void** state) {
    (void)state;
    model_mesh m, r;
    assert_int_equal(model_cube_sphere(6, &m), 0);
    assert_int_equal(model_rerandomize(&m, 3, 50, &r), 0);
    Mesh mesh = mesh_of(r);
    Connectivity conn = build_connectivity(mesh);
    Gpp gpp = compute_gpp(mesh, conn, 1e-4);
    TexelFrame frame = texel_frame(mesh, gpp, 5);
    const FilterGeometry g = filter_geometry(ISEAM_FILTER_BICUBIC);
    Progress none(nullptr, nullptr);
    const BorderTexels one = border_texels(mesh, frame.corners, g, 1, none);
    const Classes c1 = compute_classes(mesh, conn, frame, one, g, 1, none);
    for (unsigned threads : {2u, 8u}) {
        const BorderTexels t = border_texels(mesh, frame.corners, g, threads, none);
        assert_true(t.edges == one.edges && t.first == one.first && t.run_first == one.run_first &&
                    t.simple == one.simple);
        assert_true(positions(t) == positions(one));
        Classes c = compute_classes(mesh, conn, frame, t, g, threads, none);
        assert_int_equal(c.count, c1.count);
        for (size_t k = 0; k < t.size(); ++k) assert_int_equal(c.of[k], c1.of[k]);
        assert_int_equal(c.constrained_inner_texels, c1.constrained_inner_texels);
        assert_int_equal(c.constrained_inner_classes, c1.constrained_inner_classes);
    }
    model_free(&m), model_free(&r);
}

static void value_texel_is_an_inner_member_when_the_class_has_one(void** state) {
    (void)state;
    model_mesh m;
    assert_int_equal(model_cube_sphere(2, &m), 0);
    Stages s = run(mesh_of(m), ISEAM_FILTER_BIQUADRATIC, 2);
    const iseam::vector<uint8_t> inner = inner_texels(s);
    iseam::vector<iseam::vector<ClassMember>> members(s.classes.count);
    for (uint32_t f = 0; f < s.mesh.facet_count(); ++f)
        s.texels.for_each(f, [&](uint32_t t, P2) { members[s.classes.of[t]].push_back({t, f}); });
    size_t with_inner = 0;
    for (size_t cl = 0; cl < s.classes.count; ++cl) {
        const iseam::vector<ClassMember>& list = members[cl];
        const size_t v = class_value_texel(s.mesh, s.frame.corners, s.texels, s.g, list.data(), list.size());
        assert_true(v < list.size());
        bool has_inner = false;
        for (const ClassMember& x : list) has_inner = has_inner || inner[x.texel];
        if (has_inner) assert_true(inner[list[v].texel]), ++with_inner;
    }
    assert_true(with_inner > 0);
    model_free(&m);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(required_texels_of_a_grid_cell_follow_the_influence_width),
        cmocka_unit_test(constrained_counts_match_a_plain_recount),
        cmocka_unit_test(bilinear_even_scale_leaves_inner_texels_unconstrained),
        cmocka_unit_test(texels_meeting_an_edge_share_a_class_with_their_image),
        cmocka_unit_test(only_texels_meeting_an_edge_are_stored),
        cmocka_unit_test(spans_match_a_texel_by_texel_scan),
        cmocka_unit_test(footprints_from_border_runs_match_the_rasterised_polygons),
        cmocka_unit_test(simple_facets_are_fans_bounded_by_their_edges),
        cmocka_unit_test(border_texels_and_classes_do_not_depend_on_threads),
        cmocka_unit_test(value_texel_is_an_inner_member_when_the_class_has_one),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
