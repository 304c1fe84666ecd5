// The build pipeline (DESIGN §4): stages in order, timings and the report.
#include "build/atlas.hpp"

#include "build/budget.hpp"
#include "build/build_stitch_map.hpp"
#include "build/levels.hpp"
#include "build/mip_levels.hpp"
#include "build/parallel.hpp"
#include "build/place.hpp"
#include "build/segment.hpp"
#include "error.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace iseam {

void Progress::operator()(const char* stage, double fraction) const {
    stage_ = stage;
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

// Coalescing grows and frees many small maps on several threads; the C
// library keeps their pages for reuse, but the next stages allocate a few
// large arrays instead, so the pages are handed back (glibc only; other C
// libraries return large frees on their own or need no help).
void release_free_memory() {
#ifdef __GLIBC__
    malloc_trim(0);
#endif
}

// One try of the scale-dependent stages (texels to packing) at base scale k
// (of the coarsest seamless MIP level, DESIGN §4.9: level 0 has k 2^(L-1)).
// The border texels and their classes are dropped once the charts' seam
// classes and footprints are known: packing needs neither.
struct ScaledStages {
    TexelFrame frame;
    Classes classes;  // counts only, by then
    Charts charts;
    ChartFootprints footprints;
    SeamClasses seams;
    FootprintPacking packing;
    vector<LevelSeams> levels;  // per MIP level, 0 the finest; the packed one's seams are `seams`
    bool adaptive = false;      // facet levels not all 0 (DESIGN §4.5)
    AdaptiveTexels at;          // then: the real texels, classes and refinements
};

// Cross-level edges separate charts: a chart has one level, one frame.
Segmentation with_level_firewalls(const Segmentation& regions, const Connectivity& conn,
                                  const vector<uint8_t>& levels) {
    Segmentation out = regions;
    if (out.firewall.empty()) out.firewall.assign(conn.opposite.size(), 0);
    for (uint32_t c = 0; c < conn.opposite.size(); ++c) {
        const int32_t o = conn.opposite[c];
        if (o >= 0 && levels[conn.corner_facet[c]] != levels[conn.corner_facet[uint32_t(o)]]) out.firewall[c] = 1;
    }
    return out;
}

// The same stages for facets of several levels (lib/build/levels.hpp).
ScaledStages run_adaptive_stages(const Mesh& mesh, const Connectivity& conn, const Gpp& gpp,
                                 const Segmentation& regions, const FilterGeometry& g, uint32_t k,
                                 const vector<uint8_t>& levels, const BuildOptions& o, unsigned threads,
                                 const Progress& progress, StageClock& clock) {
    ScaledStages s;
    s.adaptive = true;
    progress("texels", 0);
    s.frame = texel_frame(mesh, gpp, k);
    s.at = adaptive_texels(mesh, conn, s.frame, levels, g, threads, progress);
    s.frame = s.at.frame;
    clock.lap("levels");

    progress("coalesce", 0);
    s.charts = coalesce_charts(mesh, conn, s.at.frame, s.at.texels, s.at.classes, g,
                               with_level_firewalls(regions, conn, levels), o.coalesce, threads, progress);
    release_free_memory();
    clock.lap("coalesce");

    progress("footprints", 0);
    s.footprints = chart_footprints(g, mesh, s.at.frame.corners, s.at.texels, s.charts.facet_chart,
                                    s.charts.facet_xform, s.charts.count, threads, progress);
    clock.lap("footprints");

    progress("seams", 0);
    s.levels.resize(1);
    s.levels[0] = level_figures(s.at.texels, s.at.classes, s.footprints);
    s.seams = seam_classes(mesh, s.at.frame.corners, s.at.texels, s.at.classes, s.charts, s.footprints, g, threads,
                           false, s.at.determined);
    clock.lap("seams");

    progress("pack", 0);
    PackOptions po;
    po.max_size = o.max_size;
    po.power_of_two = o.power_of_two;
    po.square = o.square;
    po.fixed_width = o.fixed_width;
    po.fixed_height = o.fixed_height;
    po.rotate = o.rotate_charts;
    po.threads = threads;
    s.packing = pack_footprints(s.footprints.chart, po, progress);
    clock.lap("pack");
    return s;
}

ScaledStages run_scaled_stages(const Mesh& mesh, const Connectivity& conn, const Gpp& gpp,
                               const Segmentation& regions, const FilterGeometry& g, uint32_t k,
                               const vector<uint8_t>& levels, const BuildOptions& o, unsigned threads,
                               const Progress& progress, StageClock& clock) {
    if (*std::max_element(levels.begin(), levels.end()) > 0)
        return run_adaptive_stages(mesh, conn, gpp, regions, g, k, levels, o, threads, progress, clock);
    ScaledStages s;
    const unsigned coarser = o.mip_levels - 1;
    progress("texels", 0);
    s.frame = texel_frame(mesh, gpp, k);
    BorderTexels texels = border_texels(mesh, s.frame.corners, g, threads, progress);
    clock.lap("texels");

    progress("classes", 0);
    s.classes = compute_classes(mesh, conn, s.frame, texels, g, threads, progress);
    clock.lap("classes");

    // The finer MIP levels' texels and classes, so that charts hold at each.
    vector<FinerLevel> finer;
    if (coarser > 0) {
        progress("mip texels", 0);
        finer = finer_levels(mesh, conn, s.frame, g, coarser, threads, progress);
        clock.lap("mip texels");
    }

    progress("coalesce", 0);
    s.charts = coalesce_charts(mesh, conn, s.frame, texels, s.classes, g, regions, o.coalesce, threads, progress,
                               finer_texels(finer));
    release_free_memory();
    clock.lap("coalesce");

    progress("footprints", 0);
    s.footprints = chart_footprints(g, mesh, s.frame.corners, texels, s.charts.facet_chart, s.charts.facet_xform,
                                    s.charts.count, threads, progress);
    clock.lap("footprints");

    progress("seams", 0);
    s.levels.resize(o.mip_levels);
    s.levels[coarser] = level_figures(texels, s.classes, s.footprints);
    s.seams = seam_classes(mesh, s.frame.corners, texels, s.classes, s.charts, s.footprints, g, threads);
    s.classes.of.clear();
    texels = BorderTexels();
    for (FinerLevel& l : finer) {
        s.levels[coarser - l.n] = finer_level_seams(mesh, l, s.charts, g, threads, progress);
        l = FinerLevel();
    }
    clock.lap("seams");

    progress("pack", 0);
    // Every size of the coarsest level, 2^(L-1) times smaller.
    PackOptions po;
    po.max_size = o.max_size >> coarser;
    po.power_of_two = o.power_of_two;
    po.square = o.square;
    po.fixed_width = o.fixed_width >> coarser;
    po.fixed_height = o.fixed_height >> coarser;
    po.rotate = o.rotate_charts;
    po.threads = threads;
    s.packing = pack_footprints(s.footprints.chart, po, progress);
    clock.lap("pack");
    return s;
}

Atlas build_stages(Mesh mesh, const BuildOptions& o, const Progress& progress) {
    Atlas a;
    Report& r = a.report;
    StageClock clock(r);
    const unsigned threads = thread_count(o.threads);

    progress("input", 0);
    validate_mesh(mesh);
    const size_t input_facets = mesh.facet_count();
    vector<uint32_t> input_offsets;  // of a quad split's input, whose levels its quads take
    if (!mesh.has_uvs()) {
        const vector<uint32_t> before = mesh.facet_offsets;
        r.quad_split = split_into_quads(mesh);
        if (r.quad_split) input_offsets = before;
        assign_quad_uvs(mesh);
    }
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
    // Fail fast, before any per-texel work (lib/build/budget.hpp): a scale the
    // atlas or the memory budget cannot hold is an error naming what it needs.
    const FilterGeometry g = filter_geometry(o.filter);
    // k is level 0's scale; the stages up to packing run at the coarsest
    // level's, k / align (DESIGN §4.9).
    const unsigned coarser = o.mip_levels - 1;
    const uint32_t align = 1u << coarser;
    // Facet levels (DESIGN §4.5), which the measure counts: an automatic
    // scale then aims the levelled atlas at the usual side. Levels from a
    // density follow the scale, so halving it would not shrink the atlas:
    // that scale is kept (and a size it cannot hold is an error).
    BuildOptions fit = o;
    vector<uint8_t> levels;
    uint32_t k = 0;
    if (o.texel_density > 0) {
        k = o.scale ? o.scale : automatic_scale(measure_mesh(mesh, gpp).area, std::min(1024u, o.max_size));
        levels = facet_levels(mesh, gpp, input_offsets, input_facets, o, k);
        fit.scale = k;
    } else if (o.texel_density == ISEAM_TEXEL_DENSITY_AUTO) {
        levels = automatic_density_levels(mesh, gpp, o);
    } else {
        levels = facet_levels(mesh, gpp, input_offsets, input_facets, o, 0);
    }
    const bool adaptive = *std::max_element(levels.begin(), levels.end()) > 0;
    ISEAM_CHECK(!adaptive || o.mip_levels == 1, ISEAM_STATUS_INVALID_ARGUMENT,
                "facet levels other than 0 and mip_levels %u: seamless MIP levels need one resolution "
                "(refinement and MIP alignment disagree, DESIGN §4.9)",
                o.mip_levels);
    const MeshMeasure measure = measure_mesh(mesh, gpp, adaptive ? levels : vector<uint8_t>());
    const double area = measure.area;
    k = fit_scale(measure, g, align * automatic_scale(area, std::min(1024u, o.max_size) >> coarser), fit);
    clock.lap("transitions");

    progress("segment", 0);
    SegmentOptions so;
    so.enabled = o.firewalls && o.coalesce;
    so.facets_per_region = o.region_facets;
    const Segmentation regions = segment_surface(mesh, conn, so, progress);
    r.regions = regions.regions;
    r.non_disk_regions = regions.non_disk_regions;
    r.firewall_edges = 0;
    for (uint32_t c = 0; c < regions.firewall.size(); ++c)
        if (regions.firewall[c] && uint32_t(conn.opposite[c]) > c) ++r.firewall_edges;
    clock.lap("segment");

    // Texels to packing depend on the scale. An automatic scale that makes the
    // atlas exceed max_size is halved and the stages rerun.
    const size_t laps_before = r.seconds.size();
    ScaledStages s;
    for (;;) {
        try {
            s = run_scaled_stages(mesh, conn, gpp, regions, g, k / align, levels, o, threads, progress, clock);
            break;
        } catch (const Error& e) {
            if (fit.scale != 0 || e.status() != ISEAM_STATUS_LIMIT_EXCEEDED || k == align) throw;
            k = halve_scale(k, align);
            r.seconds.resize(laps_before);
        }
    }

    progress("stitch map", 0);
    // One stitch level per seamless MIP level: the packed one's, then the
    // finer ones over the same placement, refined.
    Placement place = place_charts(mesh, conn, s.frame, s.charts, s.packing, g);
    vector<StitchLevel> map_levels(o.mip_levels);
    if (s.adaptive) {
        AdaptiveRows rows;
        map_levels[0] = std::move(adaptive_stitch_map(o.filter, s.packing.width, s.packing.height, mesh, s.at,
                                                      s.seams, place, g, threads, rows).levels[0]);
        r.weighted_rows = rows.weighted_rows;
        r.weighted_terms = rows.weighted_terms;
        s.at = AdaptiveTexels();
    } else {
        map_levels[coarser] = std::move(build_uniform_stitch_map(o.filter, s.packing.width, s.packing.height, s.seams,
                                                                 place.chart_atlas, g).levels[0]);
    }
    for (unsigned n = 1; n <= coarser; ++n)
        map_levels[coarser - n] = finer_stitch_level(o.filter, s.packing.width << n, s.packing.height << n,
                                                     s.levels[coarser - n].seams, place.chart_atlas, g, n);
    clock.lap("stitch map");
    a.width = map_levels[0].width;
    a.height = map_levels[0].height;
    a.stitch_map.width = a.width;
    a.stitch_map.height = a.height;
    a.stitch_map.levels = std::move(map_levels);
    for (uint8_t l : levels) ++r.facets_per_level[l];
    a.facet_levels = std::move(levels);

    // Texel figures are level 0's.
    const LevelSeams& finest = s.levels[0];
    r.border_texels = finest.border_texels;
    r.required_texels = finest.required_texels;
    r.classes = finest.classes;
    r.constrained_inner_classes = finest.constrained_inner_classes;
    r.constrained_inner_texels = finest.constrained_inner_texels;
    for (const StitchLevel& level : a.stitch_map.levels) {
        Report::Level l;
        l.width = level.width;
        l.height = level.height;
        l.waves = level.waves.size();
        for (const StitchWave& wave : level.waves) l.rows += wave.dst.size();
        r.levels.push_back(l);
    }
    r.constrained_texels = r.levels[0].rows;
    r.charts = s.charts.count;
    vector<size_t> chart_facets(s.charts.count, 0);
    for (uint32_t f = 0; f < mesh.facet_count(); ++f) ++chart_facets[s.charts.facet_chart[f]];
    for (size_t n : chart_facets) r.largest_chart_facets = std::max(r.largest_chart_facets, n);
    const uint64_t used = finest.used_texels;
    r.largest_chart_texels = finest.largest_chart_texels;
    r.seam_edges = place.seam_edges;
    const double atlas_area = double(a.width) * double(a.height);
    r.fill_ratio = area * double(k) * double(k) / atlas_area;
    r.memory_estimate = estimate_build(measure, g, k).bytes;
    r.texel_utilisation = double(used) / atlas_area;

    a.texel_coords = std::move(place.texel_coords);
    // Level 0's coordinates: x_0 = 2^n x + h_n (lib/build/mip_levels.hpp), exact in double.
    const double h0 = g.centred ? 0.0 : double(align - 1) / 2;
    if (coarser > 0)
        for (double& x : a.texel_coords) x = x * align + h0;
    mesh.uvs = std::move(place.uvs);
    a.facet_chart = s.charts.facet_chart;
    a.filter = o.filter;
    a.scale = k;
    a.stitch_map.filter = o.filter;
    a.mesh = std::move(mesh);
    progress("stitch map", 1.0);
    clock.total();
    return a;
}

}  // namespace

Atlas build_atlas(Mesh mesh, const BuildOptions& o) {
    Progress progress(o.progress, o.progress_user_data);
    try {
        return build_stages(std::move(mesh), o, progress);
    } catch (const std::bad_alloc&) {
        // The up-front estimate (lib/build/budget.cpp) passed, but the machine had less.
        fail(ISEAM_STATUS_OUT_OF_MEMORY,
             format("out of memory in the '%s' stage: an allocation failed (the memory budget, max_memory, was "
                    "not reached by the build's estimate); lower the scale or free memory",
                    progress.stage()));
    }
}

iseam_report make_report(const Atlas& a) {
    const Report& r = a.report;
    iseam_report o{};
    o.struct_size = sizeof o;
    o.version = iseam_version_string();
    o.filter = a.filter;
    o.scale = a.scale;
    o.width = a.width;
    o.height = a.height;
    o.quad_split = r.quad_split;
    o.facets = r.facets;
    o.vertices = r.vertices;
    o.corners = r.corners;
    o.interior_edges = r.interior_edges;
    o.boundary_edges = r.boundary_edges;
    o.seam_edges = r.seam_edges;
    o.singular_vertices = r.gpp_stats.singular_vertices;
    o.singular_plus_quarter = r.gpp_stats.plus_quarter;
    o.singular_minus_quarter = r.gpp_stats.minus_quarter;
    o.singular_half = r.gpp_stats.half;
    o.degenerate_edges = r.gpp_stats.degenerate_edges;
    o.flipped_facets = r.gpp_stats.flipped_facets;
    o.degenerate_facets = r.gpp_stats.degenerate_facets;
    o.gpp_max_residual = r.gpp_stats.max_residual;
    o.required_texels = r.required_texels;
    o.border_texels = r.border_texels;
    o.classes = r.classes;
    o.constrained_texels = r.constrained_texels;
    o.constrained_inner_classes = r.constrained_inner_classes;
    o.constrained_inner_texels = r.constrained_inner_texels;
    o.regions = r.regions;
    o.non_disk_regions = r.non_disk_regions;
    o.firewall_edges = r.firewall_edges;
    o.charts = r.charts;
    o.largest_chart_facets = r.largest_chart_facets;
    o.largest_chart_texels = r.largest_chart_texels;
    o.fill_ratio = r.fill_ratio;
    o.texel_utilisation = r.texel_utilisation;
    o.memory_estimate_bytes = uint64_t(std::ceil(r.memory_estimate));
    o.stitch_waves = a.stitch_map.levels.empty() ? 0 : uint32_t(a.stitch_map.levels[0].waves.size());
    for (uint32_t l = 0; l <= ISEAM_MAX_FACET_LEVEL; ++l) o.facets_per_level[l] = r.facets_per_level[l];
    o.weighted_rows = r.weighted_rows;
    o.weighted_terms = r.weighted_terms;
    o.mip_levels = uint32_t(r.levels.size());
    for (size_t l = 0; l < r.levels.size() && l < ISEAM_MAX_STITCH_LEVELS; ++l) {
        o.level_width[l] = r.levels[l].width;
        o.level_height[l] = r.levels[l].height;
        o.level_rows[l] = r.levels[l].rows;
        o.level_waves[l] = uint32_t(r.levels[l].waves);
    }
    ISEAM_CHECK(r.seconds.size() <= ISEAM_REPORT_MAX_STAGES, ISEAM_STATUS_INTERNAL_ERROR,
                "%zu build stages, more than ISEAM_REPORT_MAX_STAGES", r.seconds.size());
    o.stage_count = uint32_t(r.seconds.size());
    for (size_t i = 0; i < r.seconds.size(); ++i) {
        o.stage_names[i] = r.seconds[i].first.c_str();
        o.stage_seconds[i] = r.seconds[i].second;
    }
    return o;
}

string report_json(const Atlas& a) {
    const iseam_report r = make_report(a);
    string s = "{\n";
    auto field = [&](const char* name, const string& value) { s += format("  \"%s\": %s,\n", name, value.c_str()); };
    auto num = [&](const char* name, double v) { field(name, format("%.17g", v)); };
    auto count = [&](const char* name, uint64_t v) { field(name, format("%llu", (unsigned long long)v)); };
    field("version", format("\"%s\"", r.version));
    field("filter", format("\"%s\"", iseam_filter_name(r.filter)));
    count("scale", r.scale);
    count("width", r.width);
    count("height", r.height);
    field("quad_split", r.quad_split ? "true" : "false");
    count("facets", r.facets);
    count("vertices", r.vertices);
    count("corners", r.corners);
    count("interior_edges", r.interior_edges);
    count("boundary_edges", r.boundary_edges);
    count("seam_edges", r.seam_edges);
    count("singular_vertices", r.singular_vertices);
    count("singular_plus_quarter", r.singular_plus_quarter);
    count("singular_minus_quarter", r.singular_minus_quarter);
    count("singular_half", r.singular_half);
    count("degenerate_edges", r.degenerate_edges);
    count("flipped_facets", r.flipped_facets);
    count("degenerate_facets", r.degenerate_facets);
    num("gpp_max_residual", r.gpp_max_residual);
    count("required_texels", r.required_texels);
    count("border_texels", r.border_texels);
    count("classes", r.classes);
    count("constrained_texels", r.constrained_texels);
    count("constrained_inner_classes", r.constrained_inner_classes);
    count("constrained_inner_texels", r.constrained_inner_texels);
    count("regions", r.regions);
    count("non_disk_regions", r.non_disk_regions);
    count("firewall_edges", r.firewall_edges);
    count("charts", r.charts);
    count("largest_chart_facets", r.largest_chart_facets);
    count("largest_chart_texels", r.largest_chart_texels);
    num("fill_ratio", r.fill_ratio);
    num("texel_utilisation", r.texel_utilisation);
    count("memory_estimate_bytes", r.memory_estimate_bytes);
    count("stitch_waves", r.stitch_waves);
    s += "  \"facets_per_level\": [";
    for (uint32_t l = 0; l <= ISEAM_MAX_FACET_LEVEL; ++l)
        s += format("%s%llu", l ? ", " : "", (unsigned long long)r.facets_per_level[l]);
    s += "],\n";
    count("weighted_rows", r.weighted_rows);
    count("weighted_terms", r.weighted_terms);
    count("mip_levels", r.mip_levels);
    s += "  \"levels\": [";
    for (uint32_t l = 0; l < r.mip_levels; ++l)
        s += format("%s{\"width\": %u, \"height\": %u, \"rows\": %llu, \"waves\": %u}", l ? ", " : "",
                    r.level_width[l], r.level_height[l], (unsigned long long)r.level_rows[l], r.level_waves[l]);
    s += "],\n";
    s += "  \"seconds\": {";
    for (uint32_t i = 0; i < r.stage_count; ++i)
        s += format("%s\"%s\": %.6f", i ? ", " : "", r.stage_names[i], r.stage_seconds[i]);
    s += "}\n}\n";
    return s;
}

}  // namespace iseam
