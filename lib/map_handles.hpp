// The stitch map's C handle and the image check at the ABI barrier: what both
// halves of the API need (lib/api.cpp, lib/runtime/runtime_api.cpp), without
// anything of the build.
#pragma once

#include "iseam/iseam.h"

#include "stitch_map.hpp"
#include "types.hpp"

struct iseam_stitch_map {
    iseam::StitchMap map;
};

// An iseam_image as a checked ImageView (row_pitch 0: tightly packed); what
// names the argument in messages.
iseam::ImageView view_of(const iseam_image* image, const char* what = "image");
