// The filters' conventions (DESIGN §2), defined once for the build's exact
// texel space (build/texel_space.cpp), the sampler, the seam metric, baking
// and rendering.
#pragma once

#include "iseam/iseam.h"

namespace iseam {

struct FilterTraits {
    // Texel (i, j) sits at the cell centre (i + ½, j + ½) of texel space
    // (nearest, biquadratic), else on the integer point (i, j).
    bool centred;
    // Half-width of a texel's influence square, in half texels: 1, 2, 3, 4
    // (½, 1, 3/2, 2 texels); 0 for a value outside the enum.
    int half_width_halves;
    // The influence square is closed (nearest: a point on a cell boundary is
    // influenced by the texels on both sides), else open.
    bool closed;
};

constexpr FilterTraits filter_traits(iseam_filter filter) {
    return filter == ISEAM_FILTER_NEAREST       ? FilterTraits{true, 1, true}
           : filter == ISEAM_FILTER_BILINEAR    ? FilterTraits{false, 2, false}
           : filter == ISEAM_FILTER_BIQUADRATIC ? FilterTraits{true, 3, false}
           : filter == ISEAM_FILTER_BICUBIC     ? FilterTraits{false, 4, false}
                                                : FilterTraits{false, 0, false};
}

// In texels: ½, 1, 3/2, 2 (0 outside the enum).
constexpr double influence_half_width(iseam_filter filter) { return filter_traits(filter).half_width_halves / 2.0; }
// Whether texels sit on integer points (bilinear, bicubic) or cell centres.
constexpr bool texels_on_integers(iseam_filter filter) {
    return filter_traits(filter).half_width_halves > 0 && !filter_traits(filter).centred;
}

}  // namespace iseam
