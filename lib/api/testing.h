/* Test-only entry points of the OpenCL runtime, not part of the public API
 * and not in the shipped library (static iseam_testing, lib/api/testing.cpp):
 * tests/test_opencl.c uses them to hand the kernels maps nobody validated and
 * to check that a failed program build reports its log. */
#ifndef ISEAM_RUNTIME_TESTING_H
#define ISEAM_RUNTIME_TESTING_H

#include "iseam/iseam.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Uploads a one-level map of width x height from `wave_count` waves WITHOUT
 * validating it: indices may be out of range, offsets inconsistent (each
 * view must still hold rows dst, rows + 1 offsets and `terms` src and
 * weights). */
iseam_status iseam_testing_upload_unvalidated(iseam_runtime* runtime, uint32_t width, uint32_t height,
                                                        uint32_t wave_count, const iseam_wave_view* waves,
                                                        iseam_device_map** out_map);

/* Builds an OpenCL C program from `source` on the runtime's context and
 * device; a failure gives ISEAM_STATUS_DEVICE_ERROR with the build log. */
iseam_status iseam_testing_build_program(iseam_runtime* runtime, const char* source);

/* Launch the stitch kernels with `rows_per_item` consecutive rows per
 * work-item and work-groups of `local_size` (defaults: 1 and 256 on GPUs, 32
 * and 64 on CPUs), so tests can run the GPU split on a CPU. */
iseam_status iseam_testing_set_launch_shape(iseam_runtime* runtime, uint32_t rows_per_item,
                                                      size_t local_size);

#ifdef __cplusplus
}
#endif

#endif
