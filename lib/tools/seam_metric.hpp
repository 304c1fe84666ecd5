// The seam metric of DESIGN §8 over any textured mesh, as exposed by
// iseam_seam_error().
#pragma once

#include "types.hpp"

namespace iseam {

// mesh.uvs are hardware-convention UVs into image. See iseam.h for the rules.
iseam_seam_error_result seam_error(const Mesh& mesh, const ImageView& image, iseam_filter filter,
                                   uint32_t samples_per_edge, uint64_t seed);

}  // namespace iseam
