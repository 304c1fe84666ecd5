// The opaque handles of the build half of include/iseam/iseam.h, shared by
// api.cpp and bake_api.cpp (the stitch map's, which the run half needs too,
// are in map_handles.hpp).
#pragma once

#include "iseam/iseam.h"

#include "api/map_handles.hpp"
#include "build/atlas.hpp"
#include "error.hpp"

// Handles derive from Allocated: new and delete go through the allocator hook.
struct iseam_mesh : iseam::Allocated {
    iseam::Mesh mesh;
};
struct iseam_atlas : iseam::Allocated {
    iseam::Atlas atlas;
    iseam_stitch_map* map_handle = nullptr;
};
