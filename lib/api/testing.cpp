// Test-only entry points of the OpenCL runtime (testing.h). Built
// into the static library iseam_testing, which tests/test_opencl.c links
// with the library's objects: the shipped libiseam does not contain them.
#include "api/testing.h"

#include "api/runtime_handles.hpp"
#include "error.hpp"
#include "map/stitch_map.hpp"

using namespace iseam;

extern "C" {

iseam_status iseam_testing_upload_unvalidated(iseam_runtime* runtime, uint32_t width, uint32_t height,
                                              uint32_t wave_count, const iseam_wave_view* waves,
                                              iseam_device_map** out_map) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(runtime != nullptr && out_map != nullptr && (wave_count == 0 || waves != nullptr));
        StitchMap m;
        m.width = width;
        m.height = height;
        StitchLevel level;
        level.width = width;
        level.height = height;
        for (uint32_t k = 0; k < wave_count; ++k) {
            const iseam_wave_view& v = waves[k];
            ISEAM_REQUIRE_ARG(v.rows == 0 || (v.dst && v.offsets));
            ISEAM_REQUIRE_ARG(v.terms == 0 || (v.src && v.weights));
            StitchWave w;
            w.dst.assign(v.dst, v.dst + v.rows);
            if (v.offsets) w.offsets.assign(v.offsets, v.offsets + v.rows + 1);
            else w.offsets.assign(1, 0);
            w.src.assign(v.src, v.src + v.terms);
            w.weights.assign(v.weights, v.weights + v.terms);
            level.waves.push_back(std::move(w));
        }
        m.levels.push_back(std::move(level));
        auto handle = std::make_unique<iseam_device_map>();
        handle->map.reset(runtime->rt->upload(m));
        *out_map = handle.release();
    });
}

iseam_status iseam_testing_build_program(iseam_runtime* runtime, const char* source) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(runtime != nullptr && source != nullptr);
        runtime->rt->build_for_test(source);
    });
}

iseam_status iseam_testing_set_launch_shape(iseam_runtime* runtime, uint32_t rows_per_item, size_t local_size) {
    return guarded([&] {
        ISEAM_REQUIRE_ARG(runtime != nullptr);
        runtime->rt->set_launch_shape(rows_per_item, local_size);
    });
}

}  // extern "C"
