#include "run/cl_loader.hpp"

#include "error.hpp"
#include "memory.hpp"

#include <cstdlib>
#include <mutex>
#if defined(_WIN32)
#ifndef NOMINMAX
#define NOMINMAX
#endif
#include <windows.h>
#else
#include <dlfcn.h>
#endif

namespace iseam {
namespace opencl {

namespace {

struct Loaded {
    Api api;
    bool ok = false;
    string why;
};

void* open_library(const char* name, string& error) {
#if defined(_WIN32)
    HMODULE h = LoadLibraryA(name);
    if (!h) error = format("error %lu", (unsigned long)GetLastError());
    return reinterpret_cast<void*>(h);
#else
    void* h = dlopen(name, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        const char* e = dlerror();
        error = e ? e : "dlopen failed";
    }
    return h;
#endif
}

void* symbol(void* library, const char* name) {
#if defined(_WIN32)
    return reinterpret_cast<void*>(GetProcAddress(reinterpret_cast<HMODULE>(library), name));
#else
    return dlsym(library, name);
#endif
}

Loaded load() {
    Loaded out;
    vector<string> names;
    if (const char* env = std::getenv("ISEAM_OPENCL_LIBRARY"); env && *env) {
        names.push_back(env);
    } else {
#if defined(_WIN32)
        names = {"OpenCL.dll"};
#elif defined(__APPLE__)
        names = {"/System/Library/Frameworks/OpenCL.framework/OpenCL"};
#else
        names = {"libOpenCL.so.1", "libOpenCL.so"};
#endif
    }
    void* library = nullptr;
    string tried;
    for (const string& name : names) {
        string error;
        library = open_library(name.c_str(), error);
        if (library) break;
        tried += format("%s%s (%s)", tried.empty() ? "" : ", ", name.c_str(), error.c_str());
    }
    if (!library) {
        out.why = "no OpenCL loader found: " + tried;
        return out;
    }
    // Kept loaded for the process's lifetime: handles from it may live as long.
#define ISEAM_CL_LOAD(name)                                                                          \
    out.api.name = reinterpret_cast<decltype(out.api.name)>(symbol(library, #name));                  \
    if (!out.api.name) {                                                                               \
        out.why = "the OpenCL loader lacks " #name;                                                    \
        return out;                                                                                    \
    }
    ISEAM_CL_FUNCTIONS(ISEAM_CL_LOAD)
#undef ISEAM_CL_LOAD
    out.ok = true;
    return out;
}

}  // namespace

const Api* load_api(string* why) {
    static std::once_flag once;
    static Loaded loaded;
    std::call_once(once, [] { loaded = load(); });
    if (!loaded.ok && why) *why = loaded.why;
    return loaded.ok ? &loaded.api : nullptr;
}

const Api& cl() {
    string why;
    const Api* api = load_api(&why);
    ISEAM_CHECK(api != nullptr, ISEAM_STATUS_NO_DEVICE,
                "no OpenCL device: %s; install an OpenCL driver and its loader (e.g. pocl-opencl-icd and "
                "ocl-icd-libopencl1) or use the reference path (iseam_stitch_map_apply)",
                why.c_str());
    return *api;
}

}  // namespace opencl
}  // namespace iseam
