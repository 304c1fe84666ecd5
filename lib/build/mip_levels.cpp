// Stage 9 (DESIGN §4.9): finer seamless MIP levels.
#include "build/mip_levels.hpp"

#include "build/build_stitch_map.hpp"

#include <algorithm>

namespace iseam {

vector<FinerLevel> finer_levels(const Mesh& mesh, const Connectivity& conn, const TexelFrame& coarse,
                                const FilterGeometry& g, unsigned count, unsigned threads, const Progress& progress) {
    vector<FinerLevel> out(count);
    for (unsigned k = 0; k < count; ++k) {
        FinerLevel& l = out[k];
        l.n = k + 1;
        l.frame = refine_frame(g, coarse, l.n);
        l.texels = border_texels(mesh, l.frame.corners, g, threads, progress);
        l.classes = compute_classes(mesh, conn, l.frame, l.texels, g, threads, progress);
    }
    return out;
}

vector<FinerTexels> finer_texels(const vector<FinerLevel>& levels) {
    vector<FinerTexels> out;
    for (const FinerLevel& l : levels) out.push_back({&l.frame, &l.texels, &l.classes, l.n});
    return out;
}

LevelSeams level_figures(const BorderTexels& texels, const Classes& classes, const ChartFootprints& footprints) {
    LevelSeams s;
    s.border_texels = texels.size();
    s.classes = classes.count;
    s.constrained_inner_classes = classes.constrained_inner_classes;
    s.constrained_inner_texels = classes.constrained_inner_texels;
    for (uint64_t n : footprints.facet_required) s.required_texels += n;
    // Footprints never share an atlas texel: their sum counts the distinct
    // atlas texels some facet requires.
    for (const SpanFootprint& fp : footprints.chart) {
        const size_t n = span_texels(fp);
        s.used_texels += n;
        s.largest_chart_texels = std::max(s.largest_chart_texels, n);
    }
    return s;
}

LevelSeams finer_level_seams(const Mesh& mesh, const FinerLevel& level, const Charts& coarse_charts,
                             const FilterGeometry& g, unsigned threads, const Progress& progress) {
    Charts charts;
    charts.count = coarse_charts.count;
    charts.facet_chart = coarse_charts.facet_chart;
    charts.facet_xform.resize(coarse_charts.facet_xform.size());
    for (size_t f = 0; f < charts.facet_xform.size(); ++f)
        charts.facet_xform[f] = refine_xform(g, coarse_charts.facet_xform[f], level.n);
    const ChartFootprints footprints = chart_footprints(g, mesh, level.frame.corners, level.texels, charts.facet_chart,
                                                        charts.facet_xform, charts.count, threads, progress);
    LevelSeams s = level_figures(level.texels, level.classes, footprints);
    s.seams = seam_classes(mesh, level.frame.corners, level.texels, level.classes, charts, footprints, g, threads);
    return s;
}

StitchLevel finer_stitch_level(iseam_filter filter, uint32_t width, uint32_t height, const SeamClasses& seams,
                               const vector<Xform>& coarse_chart_atlas, const FilterGeometry& g, unsigned n) {
    vector<Xform> chart_atlas(coarse_chart_atlas.size());
    for (size_t c = 0; c < chart_atlas.size(); ++c) chart_atlas[c] = refine_xform(g, coarse_chart_atlas[c], n);
    StitchMap map = build_uniform_stitch_map(filter, width, height, seams, chart_atlas, g);
    return std::move(map.levels[0]);
}

}  // namespace iseam
