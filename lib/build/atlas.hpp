// The build pipeline (DESIGN §1, §4): mesh + GPP + options -> atlas UVs, size,
// stitch map and report. A pure function: no global state, deterministic.
#pragma once

#include "build/progress.hpp"
#include "build/transitions.hpp"
#include "types.hpp"

#include "memory.hpp"

namespace iseam {

struct BuildOptions {
    iseam_filter filter = ISEAM_FILTER_BILINEAR;
    uint32_t scale = 0;  // 0 = automatic
    uint32_t max_size = 16384;
    bool coalesce = true;
    bool firewalls = true;
    uint32_t region_facets = 0;  // 0 = automatic
    bool rotate_charts = true;
    bool power_of_two = false, square = false;
    uint32_t fixed_width = 0, fixed_height = 0;
    double gpp_tolerance = 1e-4;
    uint64_t max_memory = 0;  // bytes the build may estimate to need; 0 = default_memory_budget()
    unsigned threads = 0;  // 0 = all hardware threads; the result is the same for any count
    uint32_t mip_levels = 1;  // seamless MIP levels (DESIGN §4.9); sizes and scale checked by the API
    // Adaptive resolution (DESIGN §4.5): levels per input facet (empty: all 0,
    // unless texel_density > 0 or == ISEAM_TEXEL_DENSITY_AUTO sets them).
    vector<uint8_t> facet_levels;
    uint32_t max_level = ISEAM_MAX_FACET_LEVEL;
    double texel_density = 0;
    iseam_progress_fn progress = nullptr;
    void* progress_user_data = nullptr;
};

struct Report {
    bool quad_split = false;  // a UV-less polygon mesh was split into quads (split_into_quads)
    size_t facets = 0, vertices = 0, corners = 0;
    size_t interior_edges = 0, boundary_edges = 0, seam_edges = 0;
    GppStats gpp_stats;
    size_t required_texels = 0, border_texels = 0, classes = 0, constrained_texels = 0;
    size_t constrained_inner_classes = 0, constrained_inner_texels = 0;
    size_t regions = 0, non_disk_regions = 0, firewall_edges = 0;
    size_t charts = 0, largest_chart_facets = 0, largest_chart_texels = 0;
    double fill_ratio = 0, texel_utilisation = 0;
    double memory_estimate = 0;  // bytes, the up-front estimate at the final scale (lib/build/budget.hpp)
    vector<std::pair<string, double>> seconds;  // per stage, in order
    struct Level {
        uint32_t width = 0, height = 0;
        size_t rows = 0, waves = 0;
    };
    vector<Level> levels;  // per seamless MIP level, 0 the finest
    size_t facets_per_level[ISEAM_MAX_FACET_LEVEL + 1] = {};
    size_t weighted_rows = 0, weighted_terms = 0;
};

struct Atlas {
    Mesh mesh;                         // input positions and facets, final UVs
    vector<double> texel_coords;  // 2 per corner, exact atlas texel space
    vector<uint32_t> facet_chart; // #F
    vector<uint8_t> facet_levels; // #F (DESIGN §4.5)
    iseam_filter filter = ISEAM_FILTER_BILINEAR;
    uint32_t scale = 0, width = 0, height = 0;
    StitchMap stitch_map;
    Report report;
};

Atlas build_atlas(Mesh mesh, const BuildOptions& options);

// The report of the C API (iseam_atlas_get_report), and report.json made from it.
iseam_report make_report(const Atlas& atlas);
string report_json(const Atlas& atlas);

}  // namespace iseam
