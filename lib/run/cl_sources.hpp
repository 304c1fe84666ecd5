// The OpenCL C sources of cl/, embedded at build time by cmake/EmbedCL.cmake
// (generated file cl_sources.cpp in the build tree), in program order:
// common.cl first.
#pragma once

#include <cstddef>

namespace iseam {

struct ClSource {
    const char* name;  // file name, e.g. "stitch.cl"
    const char* text;  // NUL-terminated
    size_t size;       // bytes, without the NUL
};

extern const ClSource kClSources[];
extern const size_t kClSourceCount;

}  // namespace iseam
