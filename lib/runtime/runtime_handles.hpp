// The runtime's C handles, shared by runtime_api.cpp and the test-only
// entry points (runtime/testing.cpp), which are not in the shipped library.
#pragma once

#include "runtime/opencl.hpp"

#include <memory>

struct iseam_runtime {
    std::unique_ptr<iseam::opencl::Runtime> rt;
};
struct iseam_device_map {
    std::unique_ptr<iseam::opencl::DeviceMap> map;
};
