// A software renderer for pictures (issue 6): z-buffer, perspective camera,
// perspective-correct UVs, and the library's sampler (lib/tools/sampler.hpp), so a
// picture shows exactly what a GPU with that filter would.
#pragma once

#include "tools/bake.hpp"
#include "types.hpp"

#include "memory.hpp"

namespace iseam {

struct RenderOptions {
    iseam_filter filter = ISEAM_FILTER_BILINEAR;
    double azimuth = 30, elevation = 20;  // degrees, camera direction seen from the centre
    double fov = 40;                      // vertical field of view, degrees
    bool zoom_on_seams = false;           // look closely at the longest seam edge instead
    const Pattern* diff = nullptr;        // colour |texture - pattern| x diff_gain instead
    double diff_gain = 8;
    bool shading = true;                  // Lambert with a head light (never in diff mode)
    bool output_uvs = false;              // (u, v, 1) per covered pixel instead of a colour
};

// Texture coordinate of a hardware UV in the sampler's texel space (DESIGN §2):
// x = u*W - ½ for BILINEAR / BICUBIC, x = u*W for NEAREST / BIQUADRATIC.
double texel_space(double u, uint32_t size, iseam_filter filter);

// Renders mesh (hardware-convention UVs into texture) into RGB floats, W*H*3,
// memory order (row 0 at the top). Background 0.2 grey.
vector<float> render(const Mesh& mesh, const ImageView& texture, const RenderOptions& options, uint32_t width,
                          uint32_t height);

}  // namespace iseam
