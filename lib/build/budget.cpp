#include "build/budget.hpp"

#include "error.hpp"

#include <algorithm>
#include <cmath>
#if defined(_WIN32)
#ifndef NOMINMAX
#define NOMINMAX
#endif
#include <windows.h>
#else
#include <unistd.h>
#endif

namespace iseam {

MeshMeasure measure_mesh(const Mesh& mesh, const Gpp& gpp, const vector<uint8_t>& levels) {
    MeshMeasure m;
    m.facets = mesh.facet_count();
    m.corners = mesh.corner_count();
    const double unit = double(kFixedOne);
    for (size_t f = 0; f < mesh.facet_count(); ++f) {
        const uint32_t b = mesh.facet_offsets[f], e = mesh.facet_offsets[f + 1];
        const double scale = levels.empty() ? 1.0 : double(1u << levels[f]);
        i128 twice = 0;
        for (uint32_t c = b + 1; c + 1 < e; ++c) twice += orient(gpp.fixed_uv[b], gpp.fixed_uv[c], gpp.fixed_uv[c + 1]);
        m.area += std::fabs(double(twice)) / 2 / unit / unit * scale * scale;
        i64 lox = gpp.fixed_uv[b].x, hix = lox, loy = gpp.fixed_uv[b].y, hiy = loy;
        for (uint32_t c = b; c < e; ++c) {
            const P2 p = gpp.fixed_uv[c], q = gpp.fixed_uv[c + 1 < e ? c + 1 : b];
            lox = std::min(lox, p.x), hix = std::max(hix, p.x), loy = std::min(loy, p.y), hiy = std::max(hiy, p.y);
            const double l1 = (std::fabs(double(q.x - p.x)) + std::fabs(double(q.y - p.y))) / unit * scale;
            m.perimeter_l1 += l1;
            if (q.x == p.x || q.y == p.y) m.aligned_l1 += l1;
        }
        const double extent = double(std::max(hix - lox, hiy - loy)) / unit * scale;
        if (extent > m.max_extent) m.max_extent = extent, m.max_extent_facet = f;
    }
    return m;
}

// Border texels: those whose influence square (side s = 2 half-widths, in
// texels) meets a facet's boundary. They lie in the boundary swept by the
// square, whose area is at most s·k·(|du| + |dv|) summed over the edges at
// scale k, plus about (s + 1)² at the corners of a facet. An edge along a
// grid axis (every edge of a quad-derived GPP) lies on texel rows or cell
// boundaries, which adds a row: (s + 1)·k·|du + dv| there.
//
// Bytes: fitted to the peak memory of the command-line build of the shared
// GPP meshes (k = 4 to 64, nearest, bilinear and bicubic;
// benchmarks/memory_estimate.sh, docs/benchmarks.md) over that of a process
// that builds nothing: 250 bytes per corner (mesh, connectivity, GPP,
// charts), 8 per border texel (runs, edge bits, labels, classes), 4 per atlas
// texel (packer bitmaps, placement; the atlas taken as the facets' texel area
// plus the border texels), and 24 more per border texel of an axis-aligned
// edge (on a grid line, texels meet several facets at once: more class
// members, same-point sets and live texels while coalescing).
BuildEstimate estimate_build(const MeshMeasure& m, const FilterGeometry& g, uint32_t k) {
    const double s = 2.0 * double(g.half_width) / double(kTexelOne), kk = double(k);
    BuildEstimate e;
    e.required_texels = m.area * kk * kk;
    const double aligned = (s + 1) * kk * m.aligned_l1;
    e.border_texels = s * kk * (m.perimeter_l1 - m.aligned_l1) + aligned + (s + 1) * (s + 1) * double(m.facets);
    const double atlas_texels = e.required_texels + e.border_texels;
    e.bytes = 250.0 * double(m.corners) + 8.0 * e.border_texels + 4.0 * atlas_texels + 24.0 * aligned;
    return e;
}

uint64_t physical_memory() {
#if defined(_WIN32)
    MEMORYSTATUSEX status;
    status.dwLength = sizeof status;
    return GlobalMemoryStatusEx(&status) ? uint64_t(status.ullTotalPhys) : 0;
#else
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    return pages > 0 && page > 0 ? uint64_t(pages) * uint64_t(page) : 0;
#endif
}

uint64_t default_memory_budget() {
    const uint64_t total = physical_memory();
    return total ? total / 2 : UINT64_MAX;
}

uint32_t halve_scale(uint32_t k, uint32_t align) {
    const uint32_t coarse = k / align;
    return align * (coarse > 2 ? std::max(2u, (coarse / 2) & ~1u) : 1);
}

namespace {

string mebibytes(double bytes) {
    const double mib = bytes / 1048576.0;
    return mib < 10 ? format("%.2f MiB", mib) : format("%.0f MiB", std::ceil(mib));
}

}  // namespace

uint32_t fit_scale(const MeshMeasure& m, const FilterGeometry& g, uint32_t automatic, const BuildOptions& o) {
    // The footprints cover at least the facets' area (every point of a facet
    // lies in the cell of a texel it requires), so a scale whose texel area
    // exceeds the largest atlas cannot pack. With MIP levels, scale and sides
    // are multiples of align = 2^(L-1) (the API checks explicit ones).
    const uint32_t align = 1u << (o.mip_levels - 1);
    const bool fixed = o.fixed_width && o.fixed_height;
    uint32_t side = o.max_size / align * align;
    if (o.power_of_two)
        while (side & (side - 1)) side &= side - 1;
    const double atlas_limit = fixed ? double(o.fixed_width) * o.fixed_height : double(side) * side;
    const double budget = o.max_memory ? double(o.max_memory) : double(default_memory_budget());
    // A chart is at least as long as each of its facets: the longest facet
    // must fit the atlas's longer side (turned along it, if need be).
    const double side_limit = fixed ? double(std::max(o.fixed_width, o.fixed_height)) : double(side);
    auto facet_texels = [&](uint32_t k) { return std::floor(m.max_extent * double(k)); };
    auto fits = [&](uint32_t k) {
        const BuildEstimate e = estimate_build(m, g, k);
        return e.required_texels <= atlas_limit && e.bytes <= budget && facet_texels(k) <= side_limit;
    };
    uint32_t k = o.scale ? o.scale : automatic;
    if (o.scale == 0)
        while (k > align && !fits(k)) k = halve_scale(k, align);

    const BuildEstimate e = estimate_build(m, g, k);
    const double side_needed = std::ceil(std::sqrt(e.required_texels));
    if (fixed)
        ISEAM_CHECK(e.required_texels <= atlas_limit, ISEAM_STATUS_LIMIT_EXCEEDED,
                    "scale %u needs at least %.0f atlas texels (%.0f x %.0f if square), more than the fixed size "
                    "%u x %u holds; lower the scale or enlarge the atlas",
                    k, e.required_texels, side_needed, side_needed, o.fixed_width, o.fixed_height);
    ISEAM_CHECK(e.required_texels <= atlas_limit, ISEAM_STATUS_LIMIT_EXCEEDED,
                "scale %u needs at least %.0f atlas texels (%.0f x %.0f if square), more than the maximum size "
                "%u (%u x %u) holds; lower the scale or raise the maximum size",
                k, e.required_texels, side_needed, side_needed, side, side, side);
    ISEAM_CHECK(facet_texels(k) <= side_limit, ISEAM_STATUS_LIMIT_EXCEEDED,
                "facet %zu spans %.0f texels at scale %u, more than the atlas's %s side of %.0f; lower the scale or "
                "raise the maximum size",
                m.max_extent_facet, facet_texels(k), k, fixed ? "longer fixed" : "maximum", side_limit);
    ISEAM_CHECK(e.bytes <= budget || o.scale != 0 || k > align, ISEAM_STATUS_LIMIT_EXCEEDED,
                "the mesh needs about %s of memory even at scale %u (%.0f border texels, %zu corners), more than the "
                "memory budget of %s; raise the budget (max_memory, --max-memory)",
                mebibytes(e.bytes).c_str(), k, e.border_texels, m.corners, mebibytes(budget).c_str());
    ISEAM_CHECK(e.bytes <= budget, ISEAM_STATUS_LIMIT_EXCEEDED,
                "scale %u needs about %s of memory (%.0f border texels, %zu corners), more than the memory "
                "budget of %s; lower the scale or raise the budget (max_memory, --max-memory)",
                k, mebibytes(e.bytes).c_str(), e.border_texels, m.corners, mebibytes(budget).c_str());
    return k;
}

}  // namespace iseam
