// OpenCL loaded at run time (issue 17): libiseam has no link dependency on
// an OpenCL loader, only the Khronos headers at build time. The loader is
// looked up on first use — $ISEAM_OPENCL_LIBRARY if set (a path or a name),
// else libOpenCL.so.1 / libOpenCL.so, OpenCL.dll, or the macOS framework —
// and every entry point the runtime calls is taken from it. Without one, the
// runtime answers ISEAM_STATUS_NO_DEVICE like a machine without a platform.
#pragma once

#include "run/opencl.hpp"

#include "memory.hpp"

namespace iseam {
namespace opencl {

#define ISEAM_CL_FUNCTIONS(X)                                                                          \
    X(clBuildProgram) X(clCreateBuffer) X(clCreateCommandQueue) X(clCreateContext) X(clCreateKernel)     \
    X(clCreateProgramWithSource) X(clEnqueueMapBuffer) X(clEnqueueNDRangeKernel) X(clEnqueueReadBuffer)  \
    X(clEnqueueReadBufferRect) X(clEnqueueWriteBuffer) X(clEnqueueWriteBufferRect)                    \
    X(clEnqueueUnmapMemObject) X(clFinish) X(clFlush) X(clGetCommandQueueInfo) X(clGetDeviceIDs)         \
    X(clGetDeviceInfo) X(clGetKernelWorkGroupInfo) X(clGetMemObjectInfo) X(clGetPlatformIDs)              \
    X(clGetPlatformInfo) X(clGetProgramBuildInfo) X(clReleaseCommandQueue) X(clReleaseContext)           \
    X(clReleaseKernel) X(clReleaseMemObject) X(clReleaseProgram) X(clRetainCommandQueue)                 \
    X(clRetainContext) X(clSetKernelArg) X(clWaitForEvents) X(clReleaseEvent)

// The entry points, named as the functions they point to.
struct Api {
#define ISEAM_CL_POINTER(name) decltype(&::name) name = nullptr;
    ISEAM_CL_FUNCTIONS(ISEAM_CL_POINTER)
#undef ISEAM_CL_POINTER
};

// The loaded API (loaded once, thread-safe), or nullptr when no loader was
// found or one lacks an entry point: *why then says which and where it looked.
const Api* load_api(string* why = nullptr);

// load_api(), or ISEAM_STATUS_NO_DEVICE with that message.
const Api& cl();

}  // namespace opencl
}  // namespace iseam
