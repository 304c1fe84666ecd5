// Firewalls (DESIGN §4.6): a segmentation of the surface into compact,
// disk-like regions; coalescing never merges charts across a region boundary,
// so charts stay compact and pack well.
#pragma once

#include "build/input.hpp"
#include "build/progress.hpp"

namespace iseam {

struct SegmentOptions {
    bool enabled = true;             // false: one region, no firewall
    uint32_t regions = 0;            // target region count; 0: derive from facets_per_region
    uint32_t facets_per_region = 0;  // 0: automatic, max(64, round(2 sqrt(#F))) (see segment.cpp)
};

struct Segmentation {
    vector<uint32_t> facet_region;  // #F, region ids in [0, regions)
    // #corners (one per half-edge): 1 iff the half-edge is interior and its two
    // facets lie in different regions; symmetric: firewall[c] == firewall[opposite[c]].
    // Boundary half-edges are 0.
    vector<uint8_t> firewall;
    size_t regions = 0;
    // Regions that are still not topological disks when the fix-up cap is hit
    // (0 in every case we have met; a count for the report, not an error).
    size_t non_disk_regions = 0;
    size_t fixup_rounds = 0;  // rounds of "add a seed in each non-disk region, regrow"
};

// Region growing on the dual graph (facets as nodes, interior edges as arcs,
// weighted by the 3D path centroid - edge midpoint - centroid), in the spirit
// of Eck et al. 1995: seeds by farthest-point sampling and Lloyd steps, all
// regions grown at once by a multi-source Dijkstra, then regions that are not
// disks get a new seed and regrow, then ragged boundaries are smoothed. The
// rules are written at the top of segment.cpp. Every region is edge-connected
// and, unless non_disk_regions says otherwise, a topological disk; every
// closed connected component gets at least two regions, every component at
// least one; regions never span two components. The count is close to the
// target (more only where components or fix-ups need it). Deterministic:
// same mesh and options give the same output. With options.enabled == false:
// one region (0) for all facets, no firewall. Thread-safe (no shared state).
// Calls progress("segment", fraction); the callback may cancel (throws).
Segmentation segment_surface(const Mesh& mesh, const Connectivity& conn, const SegmentOptions& options,
                             const Progress& progress);

}  // namespace iseam
