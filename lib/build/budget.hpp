// What a build will need, known before any per-texel work (DESIGN §4.1,
// issue 14): the atlas area, the border texels and the memory a scale k
// costs, so that a scale the atlas or the machine cannot hold fails at once,
// naming the figure, instead of after minutes of allocation.
#pragma once

#include "build/atlas.hpp"
#include "build/texel_space.hpp"

#include <cstdint>

namespace iseam {

// The scale-free sizes of a mesh and its GPP, from which every estimate at
// scale k follows in O(1).
struct MeshMeasure {
    double area = 0;          // sum of |facet area|, grid units squared
    double perimeter_l1 = 0;  // sum over facet edges of |du| + |dv|, grid units
    double aligned_l1 = 0;    // the part of it on edges along a grid axis (du = 0 or dv = 0)
    double max_extent = 0;    // the largest side of a facet's bounding box, grid units
    size_t max_extent_facet = 0;
    size_t facets = 0, corners = 0;
};
// levels (non-empty): facet f counts as sampled 2^levels[f] times finer
// (adaptive resolution): its area times 4^r, its lengths times 2^r.
MeshMeasure measure_mesh(const Mesh& mesh, const Gpp& gpp, const vector<uint8_t>& levels = vector<uint8_t>());

struct BuildEstimate {
    double required_texels = 0;  // a lower bound on the footprints' area (the facets' texel area)
    double border_texels = 0;    // close to the count of the texels stage (an upper estimate)
    double bytes = 0;            // the build's peak memory, from the coefficients in budget.cpp
};
BuildEstimate estimate_build(const MeshMeasure& m, const FilterGeometry& g, uint32_t k);

// Physical memory of this machine in bytes (0 if unknown) and the default
// memory budget: half of it, or unlimited where it is unknown.
uint64_t physical_memory();
uint64_t default_memory_budget();

// The scale the build runs at: an explicit o.scale is kept if the atlas
// (max_size, or the fixed size) can hold its texels and its estimated memory
// fits o.max_memory, else LIMIT_EXCEEDED names what it needs; an automatic
// one, `automatic`, is halved (halve_scale) until both fit, as the pack
// retry would. Scales and sides are those of MIP level 0.
// The next smaller automatic scale: the coarsest level's scale k / align
// halved, staying even, down to 1 (align = 2^(mip_levels-1)).
uint32_t halve_scale(uint32_t k, uint32_t align);

uint32_t fit_scale(const MeshMeasure& m, const FilterGeometry& g, uint32_t automatic, const BuildOptions& o);

}  // namespace iseam
