// Firewall segmentation (lib/build/segment.*): compact, connected, disk-like regions.
// DESIGN §4.6. The disk test here is independent of the library's: it traces
// boundary loops instead of counting fans.
#include "build/segment.hpp"
#include "stage_test.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

using namespace iseam;

namespace {

const Progress no_progress(nullptr, nullptr);

struct Surface {
    Mesh mesh;
    Connectivity conn;
};

Surface surface_of(Mesh mesh) {
    Surface s;
    s.mesh = std::move(mesh);
    s.conn = build_connectivity(s.mesh);
    return s;
}

// Takes ownership of m's arrays (frees them).
Surface surface_of(model_mesh& m) {
    Surface s = surface_of(mesh_of(m));
    model_free(&m);
    return s;
}

Segmentation segment(const Surface& s, uint32_t regions, uint32_t facets_per_region = 0) {
    SegmentOptions o;
    o.regions = regions;
    o.facets_per_region = facets_per_region;
    return segment_surface(s.mesh, s.conn, o, no_progress);
}

// b's facets appended to a's (a second connected component).
Mesh join(const Mesh& a, const Mesh& b) {
    Mesh m;
    m.positions = a.positions;
    m.positions.insert(m.positions.end(), b.positions.begin(), b.positions.end());
    iseam::vector<uint32_t> sizes = a.facet_sizes;
    sizes.insert(sizes.end(), b.facet_sizes.begin(), b.facet_sizes.end());
    m.set_facet_sizes(sizes);
    m.corners = a.corners;
    for (uint32_t v : b.corners) m.corners.push_back(uint32_t(v + a.vertex_count()));
    return m;
}

// Number of connected pieces of region r (edge adjacency).
size_t pieces(const Surface& s, const Segmentation& seg, uint32_t r) {
    const size_t nf = s.mesh.facet_count();
    iseam::vector<uint8_t> seen(nf, 0);
    size_t count = 0;
    iseam::vector<uint32_t> stack;
    for (uint32_t f0 = 0; f0 < nf; ++f0) {
        if (seg.facet_region[f0] != r || seen[f0]) continue;
        ++count;
        seen[f0] = 1;
        stack.assign(1, f0);
        while (!stack.empty()) {
            uint32_t f = stack.back();
            stack.pop_back();
            for (uint32_t c = s.mesh.facet_offsets[f]; c < s.mesh.facet_offsets[f + 1]; ++c) {
                if (s.conn.opposite[c] < 0) continue;
                uint32_t g = s.conn.corner_facet[uint32_t(s.conn.opposite[c])];
                if (seg.facet_region[g] == r && !seen[g]) seen[g] = 1, stack.push_back(g);
            }
        }
    }
    return count;
}

// Region r is one piece, V - E + F = 1, and its boundary half-edges form one
// simple loop (every boundary vertex starts exactly one of them).
bool is_disk(const Surface& s, const Segmentation& seg, uint32_t r) {
    if (pieces(s, seg, r) != 1) return false;
    const Mesh& m = s.mesh;
    iseam::vector<uint32_t> vertices;
    iseam::vector<std::pair<uint32_t, uint32_t>> edges;
    iseam::vector<std::pair<uint32_t, uint32_t>> boundary;  // (from, to) vertex
    size_t faces = 0;
    for (uint32_t f = 0; f < m.facet_count(); ++f) {
        if (seg.facet_region[f] != r) continue;
        ++faces;
        for (uint32_t c = m.facet_offsets[f]; c < m.facet_offsets[f + 1]; ++c) {
            uint32_t a = m.corners[c], b = m.corners[s.conn.next[c]];
            vertices.push_back(a);
            edges.emplace_back(std::min(a, b), std::max(a, b));
            int32_t o = s.conn.opposite[c];
            if (o < 0 || seg.facet_region[s.conn.corner_facet[uint32_t(o)]] != r) boundary.emplace_back(a, b);
        }
    }
    std::sort(vertices.begin(), vertices.end());
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    long chi = long(vertices.size()) - long(edges.size()) + long(faces);
    if (chi != 1 || boundary.empty()) return false;
    std::sort(boundary.begin(), boundary.end());
    for (size_t i = 1; i < boundary.size(); ++i)
        if (boundary[i].first == boundary[i - 1].first) return false;  // pinched boundary
    // Walk the loop from the first boundary half-edge; it must visit them all.
    size_t steps = 0;
    uint32_t v = boundary[0].second;
    while (v != boundary[0].first && steps <= boundary.size()) {
        auto it = std::lower_bound(boundary.begin(), boundary.end(), std::make_pair(v, 0u));
        if (it == boundary.end() || it->first != v) return false;
        v = it->second;
        ++steps;
    }
    return steps + 1 == boundary.size();
}

void assert_all_disks(const Surface& s, const Segmentation& seg) {
    assert_int_equal(seg.facet_region.size(), s.mesh.facet_count());
    assert_int_equal(seg.non_disk_regions, 0);
    for (uint32_t r : seg.facet_region) assert_true(r < seg.regions);
    for (uint32_t r = 0; r < seg.regions; ++r)
        if (!is_disk(s, seg, r)) fail_msg("region %u of %zu is not a disk", r, seg.regions);
}

// firewall[c] is set exactly on interior half-edges between two regions.
void assert_firewalls_match_regions(const Surface& s, const Segmentation& seg) {
    assert_int_equal(seg.firewall.size(), s.mesh.corner_count());
    size_t walls = 0;
    for (uint32_t c = 0; c < s.mesh.corner_count(); ++c) {
        int32_t o = s.conn.opposite[c];
        if (o < 0) {
            assert_int_equal(seg.firewall[c], 0);
            continue;
        }
        bool between = seg.facet_region[s.conn.corner_facet[c]] != seg.facet_region[s.conn.corner_facet[uint32_t(o)]];
        assert_int_equal(seg.firewall[c], between);
        assert_int_equal(seg.firewall[c], seg.firewall[uint32_t(o)]);
        walls += seg.firewall[c];
    }
    if (seg.regions > 1) assert_true(walls > 0);
}

iseam::vector<size_t> region_sizes(const Segmentation& seg) {
    iseam::vector<size_t> n(seg.regions, 0);
    for (uint32_t r : seg.facet_region) ++n[r];
    return n;
}

}  // namespace

static void cube_sphere_regions_are_disks(void** state) {
    (void)state;
    model_mesh m;
    assert_int_equal(model_cube_sphere(8, &m), 0);
    Surface s = surface_of(m);
    Segmentation seg = segment(s, 12);
    assert_true(seg.regions >= 12 && seg.regions <= 15);
    assert_all_disks(s, seg);
    assert_firewalls_match_regions(s, seg);
}

static void torus_regions_do_not_wrap_the_handle(void** state) {
    (void)state;
    model_mesh m;
    assert_int_equal(model_torus(32, 12, &m), 0);
    Surface s = surface_of(m);
    // Two or three Voronoi tiles on a torus are annuli: the fix-up must split them.
    for (uint32_t k : {2u, 3u, 8u, 20u}) {
        Segmentation seg = segment(s, k);
        assert_true(seg.regions >= k);
        assert_all_disks(s, seg);
        assert_firewalls_match_regions(s, seg);
    }
    assert_true(segment(s, 2).fixup_rounds > 0);
}

static void open_cylinder_regions_are_disks(void** state) {
    (void)state;
    model_mesh m;
    assert_int_equal(model_cylinder(24, 8, &m), 0);
    Surface s = surface_of(m);
    // One region would be an annulus (two boundary loops).
    for (uint32_t k : {1u, 2u, 6u}) {
        Segmentation seg = segment(s, k);
        assert_true(seg.regions >= 2);
        assert_all_disks(s, seg);
        assert_firewalls_match_regions(s, seg);
    }
}

static void grid_patch_regions_are_disks(void** state) {
    (void)state;
    model_mesh m;
    assert_int_equal(model_grid(30, 30, &m), 0);
    Surface s = surface_of(m);
    Segmentation seg = segment(s, 9);
    assert_true(seg.regions >= 9 && seg.regions <= 11);
    assert_all_disks(s, seg);
    assert_firewalls_match_regions(s, seg);
    // A disk needs no split: one region asked, one region given.
    Segmentation one = segment(s, 1);
    assert_int_equal(one.regions, 1);
    assert_all_disks(s, one);
}

static void triangulated_model_regions_are_disks(void** state) {
    (void)state;
    model_mesh oct, cc, tri;
    assert_int_equal(model_octahedron(&oct), 0);
    assert_int_equal(model_catmull_clark(&oct, 0, &cc), 0);
    model_mesh cur = cc, next;
    for (int i = 0; i < 3; ++i) {  // 8 * 3 * 4^3 quads
        assert_int_equal(model_catmull_clark(&cur, 0, &next), 0);
        model_free(&cur);
        cur = next;
    }
    assert_int_equal(model_triangulate(&cur, &tri), 0);
    model_free(&oct), model_free(&cur);
    Surface s = surface_of(tri);
    assert_int_equal(s.mesh.facet_count(), 3072);
    Segmentation seg = segment(s, 24);
    assert_true(seg.regions >= 24 && seg.regions <= 30);
    assert_all_disks(s, seg);
    assert_firewalls_match_regions(s, seg);
}

static void region_count_is_close_to_the_request(void** state) {
    (void)state;
    model_mesh m;
    assert_int_equal(model_cube_sphere(16, &m), 0);
    Surface s = surface_of(m);  // 1536 quads
    for (uint32_t k : {2u, 10u, 40u, 100u}) {
        Segmentation seg = segment(s, k);
        assert_true(seg.regions >= k);
        assert_true(seg.regions <= k + k / 4 + 1);
    }
    // Through facets_per_region: ceil(1536 / 100) = 16.
    Segmentation seg = segment(s, 0, 100);
    assert_true(seg.regions >= 16 && seg.regions <= 20);
    // Automatic: max(64, round(2 sqrt(1536))) = 78 facets per region, 20 regions.
    Segmentation automatic = segment(s, 0, 0);
    assert_true(automatic.regions >= 20 && automatic.regions <= 25);
    assert_all_disks(s, automatic);
}

static void regions_are_compact(void** state) {
    (void)state;
    model_mesh m;
    assert_int_equal(model_grid(48, 48, &m), 0);
    Surface s = surface_of(m);
    Segmentation seg = segment(s, 16);
    iseam::vector<size_t> n = region_sizes(seg);
    double mean = double(s.mesh.facet_count()) / double(seg.regions);
    assert_true(double(*std::max_element(n.begin(), n.end())) <= 2.5 * mean);
    assert_true(double(*std::min_element(n.begin(), n.end())) >= 0.25 * mean);
    // Not strips: every region's bounding box has an aspect ratio of at most 3.
    for (uint32_t r = 0; r < seg.regions; ++r) {
        double lo[2] = {1e9, 1e9}, hi[2] = {-1e9, -1e9};
        for (uint32_t f = 0; f < s.mesh.facet_count(); ++f) {
            if (seg.facet_region[f] != r) continue;
            for (uint32_t c = s.mesh.facet_offsets[f]; c < s.mesh.facet_offsets[f + 1]; ++c)
                for (int k = 0; k < 2; ++k) {
                    double x = s.mesh.positions[3 * size_t(s.mesh.corners[c]) + k];
                    lo[k] = std::min(lo[k], x), hi[k] = std::max(hi[k], x);
                }
        }
        double w = hi[0] - lo[0], h = hi[1] - lo[1];
        assert_true(std::max(w, h) <= 3 * std::min(w, h));
    }
    // The same on a curved closed surface, by facet counts.
    model_mesh cs;
    assert_int_equal(model_cube_sphere(12, &cs), 0);
    Surface sphere = surface_of(cs);
    Segmentation ss = segment(sphere, 30);
    n = region_sizes(ss);
    mean = double(sphere.mesh.facet_count()) / double(ss.regions);
    assert_true(double(*std::max_element(n.begin(), n.end())) <= 2.5 * mean);
}

static void segmentation_is_deterministic(void** state) {
    (void)state;
    model_mesh m;
    assert_int_equal(model_torus(40, 18, &m), 0);
    Surface s = surface_of(m);  // 720 facets: seeds on the dual graph (12 regions), on clusters (2)
    for (uint32_t k : {12u, 2u}) {
        Segmentation a = segment(s, k), b = segment(s, k);
        assert_int_equal(a.regions, b.regions);
        assert_true(a.facet_region == b.facet_region);
        assert_true(a.firewall == b.firewall);
    }
}

static void disabled_gives_one_region_without_firewalls(void** state) {
    (void)state;
    model_mesh m;
    assert_int_equal(model_cube_sphere(4, &m), 0);
    Surface s = surface_of(m);
    SegmentOptions o;
    o.enabled = false;
    o.regions = 10;
    Segmentation seg = segment_surface(s.mesh, s.conn, o, no_progress);
    assert_int_equal(seg.regions, 1);
    assert_int_equal(seg.facet_region.size(), s.mesh.facet_count());
    for (uint32_t r : seg.facet_region) assert_int_equal(r, 0);
    assert_int_equal(seg.firewall.size(), s.mesh.corner_count());
    for (uint8_t w : seg.firewall) assert_int_equal(w, 0);
}

static void small_components_get_one_region_each_and_closed_ones_two(void** state) {
    (void)state;
    model_mesh g, c;
    assert_int_equal(model_grid(3, 3, &g), 0);
    assert_int_equal(model_cube_sphere(2, &c), 0);
    Mesh grid = mesh_of(g), sphere = mesh_of(c);
    model_free(&g), model_free(&c);
    Surface s = surface_of(join(grid, sphere));  // 9 + 24 facets, far below one region
    Segmentation seg = segment(s, 1);
    assert_int_equal(seg.regions, 3);
    for (uint32_t f = 0; f < 9; ++f) assert_int_equal(seg.facet_region[f], seg.facet_region[0]);
    for (uint32_t f = 9; f < 33; ++f) assert_true(seg.facet_region[f] != seg.facet_region[0]);
    assert_all_disks(s, seg);
    assert_firewalls_match_regions(s, seg);
    // With more regions asked, both components still get disks only.
    Segmentation more = segment(s, 8);
    assert_true(more.regions >= 8);
    assert_all_disks(s, more);
    // Large enough for seeding on clusters: a closed component of 6 facets
    // still gets two regions, and no region spans two components.
    model_mesh big, tiny;
    assert_int_equal(model_grid(40, 40, &g), 0);
    assert_int_equal(model_cube_sphere(12, &big), 0);
    assert_int_equal(model_cube_sphere(1, &tiny), 0);
    Mesh three = join(join(mesh_of(g), mesh_of(big)), mesh_of(tiny));
    model_free(&g), model_free(&big), model_free(&tiny);
    Surface t3 = surface_of(three);
    Segmentation s3 = segment(t3, 4);
    assert_true(s3.regions >= 4 && s3.regions <= 6);
    assert_all_disks(t3, s3);
    assert_firewalls_match_regions(t3, s3);
    const size_t grid_end = 1600, big_end = 1600 + 864;
    iseam::vector<int> component_of(s3.regions, -1);
    for (uint32_t f = 0; f < t3.mesh.facet_count(); ++f) {
        int k = f < grid_end ? 0 : f < big_end ? 1 : 2;
        int& seen = component_of[s3.facet_region[f]];
        assert_true(seen == -1 || seen == k);
        seen = k;
    }
    assert_int_equal(std::count(component_of.begin(), component_of.end(), 2), 2);
    assert_true(std::count(component_of.begin(), component_of.end(), 1) >= 2);
    assert_true(std::count(component_of.begin(), component_of.end(), 0) >= 1);
    // A lone triangle is one region.
    Mesh tri;
    tri.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    tri.set_facet_sizes({3});
    tri.corners = {0, 1, 2};
    Surface t = surface_of(tri);
    Segmentation ts = segment(t, 5);
    assert_int_equal(ts.regions, 1);
    assert_int_equal(ts.facet_region[0], 0);
}

static int cancel_at_once(void* user, const char* stage, double fraction) {
    (void)fraction;
    *static_cast<bool*>(user) = iseam::string(stage) == "segment";
    return 1;
}

static void progress_callback_can_cancel(void** state) {
    (void)state;
    model_mesh m;
    assert_int_equal(model_cube_sphere(4, &m), 0);
    Surface s = surface_of(m);
    bool named = false;
    Progress cancel(cancel_at_once, &named);
    Error e = expect_error([&] { segment_surface(s.mesh, s.conn, SegmentOptions(), cancel); });
    assert_int_equal(e.status(), ISEAM_STATUS_CANCELLED);
    assert_true(named);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(cube_sphere_regions_are_disks),
        cmocka_unit_test(torus_regions_do_not_wrap_the_handle),
        cmocka_unit_test(open_cylinder_regions_are_disks),
        cmocka_unit_test(grid_patch_regions_are_disks),
        cmocka_unit_test(triangulated_model_regions_are_disks),
        cmocka_unit_test(region_count_is_close_to_the_request),
        cmocka_unit_test(regions_are_compact),
        cmocka_unit_test(segmentation_is_deterministic),
        cmocka_unit_test(disabled_gives_one_region_without_firewalls),
        cmocka_unit_test(small_components_get_one_region_each_and_closed_ones_two),
        cmocka_unit_test(progress_callback_can_cancel),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
