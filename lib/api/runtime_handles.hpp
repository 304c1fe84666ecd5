// The runtime's C handles, shared by runtime_api.cpp and the test-only
// entry points (testing.cpp), which are not in the shipped library.
#pragma once

#include "run/opencl.hpp"

#include <memory>

// Handles and what they own derive from Allocated (the allocator hook).
struct iseam_runtime : iseam::Allocated {
    std::unique_ptr<iseam::opencl::Runtime> rt;
};
struct iseam_device_map : iseam::Allocated {
    std::unique_ptr<iseam::opencl::DeviceMap> map;
};
