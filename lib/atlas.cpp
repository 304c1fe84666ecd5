// The build pipeline (DESIGN §4): stages in order, timings and the report.
#include "atlas.hpp"

#include "build_stitch_map.hpp"
#include "coalesce.hpp"
#include "error.hpp"
#include "pack.hpp"
#include "segment.hpp"
#include <algorithm>

#include <chrono>
#include <cmath>

namespace iseam {

void Progress::operator()(const char* stage, double fraction) const {
    if (fn_ && fn_(user_, stage, fraction) != 0)
        fail(ISEAM_STATUS_CANCELLED, format("build cancelled by the progress callback (stage '%s')", stage));
}

namespace {

class StageClock {
public:
    explicit StageClock(Report& r) : report_(r), start_(now()), stage_start_(start_) {}
    void lap(const char* stage) {
        auto t = now();
        report_.seconds.emplace_back(stage, seconds(stage_start_, t));
        stage_start_ = t;
    }
    void total() { report_.seconds.emplace_back("total", seconds(start_, now())); }

private:
    using Clock = std::chrono::steady_clock;
    static Clock::time_point now() { return Clock::now(); }
    static double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }
    Report& report_;
    Clock::time_point start_, stage_start_;
};

// Sum of |facet area| in grid units squared (fan of the welded corners).
double gpp_area(const Mesh& m, const Gpp& gpp) {
    double total = 0;
    for (size_t f = 0; f < m.facet_count(); ++f) {
        const uint32_t b = m.facet_offsets[f], e = m.facet_offsets[f + 1];
        i128 twice = 0;
        for (uint32_t c = b + 1; c + 1 < e; ++c) twice += orient(gpp.fixed_uv[b], gpp.fixed_uv[c], gpp.fixed_uv[c + 1]);
        total += std::fabs(double(twice)) / 2 / double(kFixedOne) / double(kFixedOne);
    }
    return total;
}

// Default scale (documented in iseam.h and README): the even k in [2, 64]
// nearest to the k whose atlas side would be min(1024, max_size) texels at a
// fill ratio of 0.65 (what firewalls and the packer typically reach). Even k
// keeps inner texels unconstrained around singularities for bilinear (a
// half-turn singularity sits on a half-integer grid point, DESIGN §2). If the
// atlas then exceeds max_size, build_atlas halves k and retries.
uint32_t automatic_scale(double area, uint32_t side) {
    if (area <= 0) return 2;
    const double k = double(side) * std::sqrt(0.65 / area);
    const uint32_t even = 2 * uint32_t(std::lround(k / 2));
    return std::min(64u, std::max(2u, even));
}

}  // namespace

Atlas build_atlas(Mesh mesh, const BuildOptions& o) {
    Atlas a;
    Report& r = a.report;
    StageClock clock(r);
    Progress progress(o.progress, o.progress_user_data);

    progress("input", 0);
    validate_mesh(mesh);
    if (!mesh.has_uvs()) assign_quad_uvs(mesh);
    const Connectivity conn = build_connectivity(mesh);
    r.facets = mesh.facet_count();
    r.vertices = mesh.vertex_count();
    r.corners = mesh.corner_count();
    r.interior_edges = conn.interior_edges;
    r.boundary_edges = conn.boundary_edges;
    clock.lap("input");

    progress("transitions", 0);
    const Gpp gpp = compute_gpp(mesh, conn, o.gpp_tolerance);
    r.gpp_stats = gpp.stats;
    const double area = gpp_area(mesh, gpp);
    uint32_t k = o.scale ? o.scale : automatic_scale(area, std::min(1024u, o.max_size));
    clock.lap("transitions");

    progress("segment", 0);
    SegmentOptions so;
    so.enabled = o.firewalls && o.coalesce;
    so.facets_per_region = o.region_facets;
    const Segmentation regions = segment_surface(mesh, conn, so, progress);
    r.regions = regions.regions;
    r.firewall_edges = 0;
    for (uint32_t c = 0; c < regions.firewall.size(); ++c)
        if (regions.firewall[c] && uint32_t(conn.opposite[c]) > c) ++r.firewall_edges;
    clock.lap("segment");

    // Texels to packing depend on the scale. An automatic scale that makes the
    // atlas exceed max_size is halved and the stages rerun.
    const FilterGeometry g = filter_geometry(o.filter);
    const size_t laps_before = r.seconds.size();
    std::vector<P2> corners;
    TexelGrid texels;
    Classes classes;
    Charts charts;
    FootprintPacking packing;
    std::vector<Footprint> footprints;
    for (;;) {
        try {
            progress("texels", 0);
            corners = texel_space_corners(mesh, gpp, k);
            texels = required_texels(mesh, corners, g, progress);
            clock.lap("texels");

            progress("classes", 0);
            classes = compute_classes(mesh, conn, gpp, corners, texels, g, k, progress);
            clock.lap("classes");

            progress("coalesce", 0);
            charts = coalesce_charts(mesh, conn, gpp, corners, texels, classes, g, k, regions.firewall, o.coalesce,
                                     progress);
            clock.lap("coalesce");

            progress("pack", 0);
            // Footprint of every chart: the distinct chart-frame indices of its texels.
            footprints.assign(charts.count, {});
            for (uint32_t t = 0; t < texels.size(); ++t) {
                const uint32_t f = texels.facet[t];
                const P2 ij = apply_index(g, charts.facet_xform[f], texels.index[t]);
                footprints[charts.facet_chart[f]].push_back({int32_t(ij.x), int32_t(ij.y)});
            }
            for (Footprint& fp : footprints) {
                std::sort(fp.begin(), fp.end());
                fp.erase(std::unique(fp.begin(), fp.end()), fp.end());
            }
            PackOptions po;
            po.max_size = o.max_size;
            po.power_of_two = o.power_of_two;
            po.square = o.square;
            po.fixed_width = o.fixed_width;
            po.fixed_height = o.fixed_height;
            po.rotate = o.rotate_charts;
            packing = pack_footprints(footprints, po, progress);
            clock.lap("pack");
            break;
        } catch (const Error& e) {
            if (o.scale != 0 || e.status() != ISEAM_STATUS_LIMIT_EXCEEDED || k == 1) throw;
            k = k > 2 ? std::max(2u, (k / 2) & ~1u) : 1;
            r.seconds.resize(laps_before);
        }
    }
    r.required_texels = texels.size();
    r.classes = classes.count;
    r.constrained_inner_classes = classes.constrained_inner_classes;
    r.constrained_inner_texels = classes.constrained_inner_texels;
    r.charts = charts.count;
    {
        std::vector<size_t> chart_facets(charts.count, 0);
        for (uint32_t f = 0; f < mesh.facet_count(); ++f) ++chart_facets[charts.facet_chart[f]];
        for (size_t n : chart_facets) r.largest_chart_facets = std::max(r.largest_chart_facets, n);
        for (const Footprint& fp : footprints) r.largest_chart_texels = std::max(r.largest_chart_texels, fp.size());
    }
    a.width = packing.width;
    a.height = packing.height;
    // Facet frame -> atlas texel space: the chart's placement after the
    // facet's chart transform. The packer speaks texel indices
    // (R^r ij + d); for centred texels the index shift of a turn is c_r.
    std::vector<Xform> facet_atlas(mesh.facet_count());
    for (uint32_t f = 0; f < mesh.facet_count(); ++f) {
        const ChartPlacement& p = packing.placed[charts.facet_chart[f]];
        Xform place{p.r & 3, p.dx, p.dy};
        const P2 c_r = apply_index(g, Xform{p.r & 3, 0, 0}, P2{0, 0});  // index image of (0, 0)
        place.tx -= c_r.x;
        place.ty -= c_r.y;
        facet_atlas[f] = compose(place, charts.facet_xform[f]);
    }

    progress("stitch map", 0);
    std::vector<uint32_t> memory(texels.size());
    for (uint32_t t = 0; t < texels.size(); ++t) {
        const P2 ij = apply_index(g, facet_atlas[texels.facet[t]], texels.index[t]);
        ISEAM_CHECK(ij.x >= 0 && ij.y >= 0 && ij.x < a.width && ij.y < a.height, ISEAM_STATUS_INTERNAL_ERROR,
                    "texel of facet %u placed outside the atlas at (%lld, %lld)", texels.facet[t], (long long)ij.x,
                    (long long)ij.y);
        memory[t] = uint32_t((int64_t(a.height) - 1 - ij.y) * a.width + ij.x);  // row 0 = top row
    }
    a.stitch_map = build_uniform_stitch_map(o.filter, a.width, a.height, classes, memory);
    r.constrained_texels = a.stitch_map.levels[0].waves.empty() ? 0 : a.stitch_map.levels[0].waves[0].dst.size();
    clock.lap("stitch map");

    // Final UVs: hardware convention (DESIGN §2).
    const size_t nc = mesh.corner_count();
    a.texel_coords.resize(2 * nc);
    mesh.uvs.resize(2 * nc);
    const double half = g.centred ? 0.0 : 0.5;
    for (uint32_t f = 0; f < mesh.facet_count(); ++f) {
        const Xform& x = facet_atlas[f];
        for (uint32_t c = mesh.facet_offsets[f]; c < mesh.facet_offsets[f + 1]; ++c) {
            const P2 p = apply(x, corners[c]);
            const double px = double(p.x) / double(kTexelOne), py = double(p.y) / double(kTexelOne);
            a.texel_coords[2 * c] = px;
            a.texel_coords[2 * c + 1] = py;
            mesh.uvs[2 * c] = (px + half) / double(a.width);
            mesh.uvs[2 * c + 1] = (py + half) / double(a.height);
        }
    }
    for (uint32_t c = 0; c < nc; ++c) {
        const int32_t o2 = conn.opposite[c];
        if (o2 < 0 || uint32_t(o2) < c) continue;
        const uint32_t oc = uint32_t(o2);
        // Same atlas position for both endpoints on both sides: no seam.
        const bool same = a.texel_coords[2 * c] == a.texel_coords[2 * conn.next[oc]] &&
                          a.texel_coords[2 * c + 1] == a.texel_coords[2 * conn.next[oc] + 1] &&
                          a.texel_coords[2 * conn.next[c]] == a.texel_coords[2 * oc] &&
                          a.texel_coords[2 * conn.next[c] + 1] == a.texel_coords[2 * oc + 1];
        if (!same) ++r.seam_edges;
    }
    a.facet_chart = charts.facet_chart;
    a.filter = o.filter;
    a.scale = k;
    a.stitch_map.filter = o.filter;
    const double atlas_area = double(a.width) * double(a.height);
    r.fill_ratio = area * double(k) * double(k) / atlas_area;
    // Distinct atlas texels that some facet requires.
    {
        std::vector<uint32_t> used(memory);
        std::sort(used.begin(), used.end());
        r.texel_utilisation = double(std::unique(used.begin(), used.end()) - used.begin()) / atlas_area;
    }
    a.mesh = std::move(mesh);
    progress("stitch map", 1.0);
    clock.total();
    return a;
}

std::string report_json(const Atlas& a) {
    const Report& r = a.report;
    std::string s = "{\n";
    auto field = [&](const char* name, const std::string& value) { s += format("  \"%s\": %s,\n", name, value.c_str()); };
    auto num = [&](const char* name, double v) { field(name, format("%.17g", v)); };
    auto count = [&](const char* name, size_t v) { field(name, format("%zu", v)); };
    field("version", format("\"%s\"", iseam_version_string()));
    field("filter", format("\"%s\"", iseam_filter_name(a.filter)));
    count("scale", a.scale);
    count("width", a.width);
    count("height", a.height);
    count("facets", r.facets);
    count("vertices", r.vertices);
    count("corners", r.corners);
    count("interior_edges", r.interior_edges);
    count("boundary_edges", r.boundary_edges);
    count("seam_edges", r.seam_edges);
    count("singular_vertices", r.gpp_stats.singular_vertices);
    count("singular_plus_quarter", r.gpp_stats.plus_quarter);
    count("singular_minus_quarter", r.gpp_stats.minus_quarter);
    count("singular_half", r.gpp_stats.half);
    count("degenerate_edges", r.gpp_stats.degenerate_edges);
    count("flipped_facets", r.gpp_stats.flipped_facets);
    count("degenerate_facets", r.gpp_stats.degenerate_facets);
    num("gpp_max_residual", r.gpp_stats.max_residual);
    count("required_texels", r.required_texels);
    count("classes", r.classes);
    count("constrained_texels", r.constrained_texels);
    count("constrained_inner_classes", r.constrained_inner_classes);
    count("constrained_inner_texels", r.constrained_inner_texels);
    count("regions", r.regions);
    count("firewall_edges", r.firewall_edges);
    count("charts", r.charts);
    count("largest_chart_facets", r.largest_chart_facets);
    count("largest_chart_texels", r.largest_chart_texels);
    num("fill_ratio", r.fill_ratio);
    num("texel_utilisation", r.texel_utilisation);
    count("stitch_waves", a.stitch_map.levels.empty() ? 0 : a.stitch_map.levels[0].waves.size());
    s += "  \"seconds\": {";
    for (size_t i = 0; i < r.seconds.size(); ++i)
        s += format("%s\"%s\": %.6f", i ? ", " : "", r.seconds[i].first.c_str(), r.seconds[i].second);
    s += "}\n}\n";
    return s;
}

}  // namespace iseam
