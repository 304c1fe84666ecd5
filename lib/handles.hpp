// The opaque handles of include/iseam/iseam.h, shared by lib/api.cpp and
// lib/runtime/runtime_api.cpp.
#pragma once

#include "iseam/iseam.h"

#include "atlas.hpp"
#include "error.hpp"

struct iseam_mesh {
    iseam::Mesh mesh;
};
struct iseam_stitch_map {
    iseam::StitchMap map;
};
struct iseam_atlas {
    iseam::Atlas atlas;
    iseam_stitch_map* map_handle = nullptr;
};

// An iseam_image as a checked ImageView (row_pitch 0: tightly packed); what
// names the argument in messages.
iseam::ImageView view_of(const iseam_image* image, const char* what = "image");

