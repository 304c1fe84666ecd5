// The build pipeline (DESIGN §4): stages in order, timings and the report.
#include "atlas.hpp"

#include "build_stitch_map.hpp"
#include "coalesce.hpp"
#include "error.hpp"
#include "pack.hpp"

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

// Default scale (documented in iseam.h and README): the largest even k in
// [2, 64] such that an atlas of twice the facets' texel area (a fill ratio of
// one half) has a side of at most 1024 texels. Even k keeps inner texels
// unconstrained around singularities for bilinear (DESIGN §2).
uint32_t automatic_scale(double area) {
    if (area <= 0) return 2;
    double k = 1024.0 / std::sqrt(2.0 * area);
    uint32_t even = uint32_t(std::floor(k / 2)) * 2;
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
    const uint32_t k = o.scale ? o.scale : automatic_scale(area);
    clock.lap("transitions");

    progress("texels", 0);
    const FilterGeometry g = filter_geometry(o.filter);
    const std::vector<P2> corners = texel_space_corners(mesh, gpp, k);
    const TexelGrid texels = required_texels(mesh, corners, g, progress);
    r.required_texels = texels.size();
    clock.lap("texels");

    progress("classes", 0);
    const Classes classes = compute_classes(mesh, conn, gpp, corners, texels, g, k, progress);
    r.classes = classes.count;
    r.constrained_inner_classes = classes.constrained_inner_classes;
    r.constrained_inner_texels = classes.constrained_inner_texels;
    clock.lap("classes");

    progress("coalesce", 0);
    const Charts charts = coalesce_charts(mesh, conn, gpp, corners, texels, classes, g, k, o.coalesce, progress);
    r.charts = charts.count;
    clock.lap("coalesce");

    progress("pack", 0);
    // Footprint box of every chart: its texels' indices in the chart frame.
    std::vector<Rect> boxes(charts.count);
    std::vector<P2> lo(charts.count, P2{INT64_MAX, INT64_MAX}), hi(charts.count, P2{INT64_MIN, INT64_MIN});
    std::vector<P2> chart_index(texels.size());
    std::vector<size_t> chart_facets(charts.count, 0);
    for (uint32_t t = 0; t < texels.size(); ++t) {
        const uint32_t f = texels.facet[t], ch = charts.facet_chart[f];
        const P2 ij = apply_index(g, charts.facet_xform[f], texels.index[t]);
        chart_index[t] = ij;
        lo[ch].x = std::min(lo[ch].x, ij.x), lo[ch].y = std::min(lo[ch].y, ij.y);
        hi[ch].x = std::max(hi[ch].x, ij.x), hi[ch].y = std::max(hi[ch].y, ij.y);
    }
    for (size_t ch = 0; ch < charts.count; ++ch) boxes[ch] = {lo[ch].x, lo[ch].y, hi[ch].x - lo[ch].x + 1, hi[ch].y - lo[ch].y + 1};
    for (uint32_t f = 0; f < mesh.facet_count(); ++f) ++chart_facets[charts.facet_chart[f]];
    for (size_t n : chart_facets) r.largest_chart_facets = std::max(r.largest_chart_facets, n);
    const Packing packing = pack_boxes(boxes, o.max_size);
    a.width = packing.width;
    a.height = packing.height;
    // Chart frame -> atlas texel space: a translation by whole texels.
    std::vector<P2> shift(charts.count);
    for (size_t ch = 0; ch < charts.count; ++ch)
        shift[ch] = {packing.placed[ch].x - boxes[ch].x, packing.placed[ch].y - boxes[ch].y};
    clock.lap("pack");

    progress("stitch map", 0);
    std::vector<uint32_t> memory(texels.size());
    for (uint32_t t = 0; t < texels.size(); ++t) {
        const P2 s = shift[charts.facet_chart[texels.facet[t]]];
        const i64 i = chart_index[t].x + s.x, j = chart_index[t].y + s.y;
        ISEAM_CHECK(i >= 0 && j >= 0 && i < a.width && j < a.height, ISEAM_STATUS_INTERNAL_ERROR,
                    "texel of facet %u placed outside the atlas at (%lld, %lld)", texels.facet[t], (long long)i,
                    (long long)j);
        memory[t] = uint32_t((int64_t(a.height) - 1 - j) * a.width + i);  // row 0 = top row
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
        const Xform x = {charts.facet_xform[f].r, charts.facet_xform[f].sx + shift[charts.facet_chart[f]].x,
                         charts.facet_xform[f].sy + shift[charts.facet_chart[f]].y};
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
    count("charts", r.charts);
    count("largest_chart_facets", r.largest_chart_facets);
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
