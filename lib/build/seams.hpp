// Stage 6b (DESIGN §4.4, §4.8): the seam classes — the classes whose members
// land on two or more chart texels once the charts are known. Everything the
// stitch map needs from the texels and their classes, so both can be dropped
// before packing; placement then only maps chart texels to atlas texels.
#pragma once

#include "build/classes.hpp"
#include "build/coalesce.hpp"
#include "build/pack.hpp"

namespace iseam {

struct ChartTexel {
    uint32_t chart;
    int32_t i, j;  // texel index in the chart's frame
};

struct SeamClasses {
    // Per seam class (in class id order): its distinct chart texels, the
    // value texel's first (DESIGN §4.4), the others in (chart, j, i) order.
    vector<uint32_t> start;    // count + 1
    vector<ChartTexel> texel;
    vector<uint32_t> cls;      // per seam class: its class id
    size_t count() const { return start.size() - 1; }
};

// footprints: the charts' footprints (chart_footprints), which bound every
// chart texel. Runs on `threads` threads; the result does not depend on it.
// Chart texels are told apart by 32-bit keys while the charts' bounding boxes
// cover fewer than 2^31 texels, else by 64-bit ones (wide_keys: always; for
// tests). skip (non-empty): classes with skip[class] set are left out (the
// determined classes of an adaptive build, which get weighted rows).
SeamClasses seam_classes(const Mesh& mesh, const vector<P2>& corners, const BorderTexels& texels,
                         const Classes& classes, const Charts& charts, const ChartFootprints& footprints,
                         const FilterGeometry& g, unsigned threads, bool wide_keys = false,
                         const vector<uint8_t>& skip = vector<uint8_t>());

}  // namespace iseam
