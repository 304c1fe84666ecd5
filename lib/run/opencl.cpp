// OpenCL runtime (DESIGN §6). Programs are cached per (context, device) like
// CLBlast's cache.hpp: the cache entry lives while a runtime uses it, so a
// second runtime on the same context and device reuses the built program,
// and an application's context is not kept alive after its last runtime.
#include "run/opencl.hpp"

#include "run/cl_loader.hpp"

#include "error.hpp"
#include "run/cl_sources.hpp"
#include "run/tables.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <utility>

namespace iseam {
namespace opencl {

const char* error_name(cl_int e) {
    switch (e) {
#define ISEAM_CL_ERROR(x) \
    case x: return #x;
        ISEAM_CL_ERROR(CL_SUCCESS)
        ISEAM_CL_ERROR(CL_DEVICE_NOT_FOUND)
        ISEAM_CL_ERROR(CL_DEVICE_NOT_AVAILABLE)
        ISEAM_CL_ERROR(CL_COMPILER_NOT_AVAILABLE)
        ISEAM_CL_ERROR(CL_MEM_OBJECT_ALLOCATION_FAILURE)
        ISEAM_CL_ERROR(CL_OUT_OF_RESOURCES)
        ISEAM_CL_ERROR(CL_OUT_OF_HOST_MEMORY)
        ISEAM_CL_ERROR(CL_BUILD_PROGRAM_FAILURE)
        ISEAM_CL_ERROR(CL_MAP_FAILURE)
        ISEAM_CL_ERROR(CL_MISALIGNED_SUB_BUFFER_OFFSET)
        ISEAM_CL_ERROR(CL_INVALID_VALUE)
        ISEAM_CL_ERROR(CL_INVALID_DEVICE_TYPE)
        ISEAM_CL_ERROR(CL_INVALID_PLATFORM)
        ISEAM_CL_ERROR(CL_INVALID_DEVICE)
        ISEAM_CL_ERROR(CL_INVALID_CONTEXT)
        ISEAM_CL_ERROR(CL_INVALID_QUEUE_PROPERTIES)
        ISEAM_CL_ERROR(CL_INVALID_COMMAND_QUEUE)
        ISEAM_CL_ERROR(CL_INVALID_HOST_PTR)
        ISEAM_CL_ERROR(CL_INVALID_MEM_OBJECT)
        ISEAM_CL_ERROR(CL_INVALID_BUILD_OPTIONS)
        ISEAM_CL_ERROR(CL_INVALID_PROGRAM)
        ISEAM_CL_ERROR(CL_INVALID_PROGRAM_EXECUTABLE)
        ISEAM_CL_ERROR(CL_INVALID_KERNEL_NAME)
        ISEAM_CL_ERROR(CL_INVALID_KERNEL)
        ISEAM_CL_ERROR(CL_INVALID_ARG_INDEX)
        ISEAM_CL_ERROR(CL_INVALID_ARG_VALUE)
        ISEAM_CL_ERROR(CL_INVALID_ARG_SIZE)
        ISEAM_CL_ERROR(CL_INVALID_KERNEL_ARGS)
        ISEAM_CL_ERROR(CL_INVALID_WORK_DIMENSION)
        ISEAM_CL_ERROR(CL_INVALID_WORK_GROUP_SIZE)
        ISEAM_CL_ERROR(CL_INVALID_WORK_ITEM_SIZE)
        ISEAM_CL_ERROR(CL_INVALID_GLOBAL_OFFSET)
        ISEAM_CL_ERROR(CL_INVALID_EVENT_WAIT_LIST)
        ISEAM_CL_ERROR(CL_INVALID_OPERATION)
        ISEAM_CL_ERROR(CL_INVALID_BUFFER_SIZE)
        ISEAM_CL_ERROR(CL_INVALID_GLOBAL_WORK_SIZE)
#undef ISEAM_CL_ERROR
        case -1001: return "CL_PLATFORM_NOT_FOUND_KHR";
        default: return "unknown OpenCL error";
    }
}

namespace {

// A buffer of one call, released when the call returns, whatever happens,
// after the queue has finished with it (so host memory it wraps is ours again).
struct FinishThenRelease {
    cl_command_queue queue;
    cl_mem buffer;
    ~FinishThenRelease() {
        cl().clFinish(queue);
        cl().clReleaseMemObject(buffer);
    }
};

// Throws ISEAM_STATUS_DEVICE_ERROR naming the call and the OpenCL error, or
// ISEAM_STATUS_OUT_OF_MEMORY where host or device memory ran out.
void check(cl_int e, const char* what) {
    const bool memory = e == CL_OUT_OF_HOST_MEMORY || e == CL_MEM_OBJECT_ALLOCATION_FAILURE;
    ISEAM_CHECK(e == CL_SUCCESS, memory ? ISEAM_STATUS_OUT_OF_MEMORY : ISEAM_STATUS_DEVICE_ERROR,
                "OpenCL error %d (%s) in %s", int(e), error_name(e), what);
}

string device_string(cl_device_id d, cl_device_info what) {
    size_t n = 0;
    if (cl().clGetDeviceInfo(d, what, 0, nullptr, &n) != CL_SUCCESS || n == 0) return "";
    string s(n, '\0');
    if (cl().clGetDeviceInfo(d, what, n, &s[0], nullptr) != CL_SUCCESS) return "";
    s.resize(std::strlen(s.c_str()));
    return s;
}

string platform_string(cl_platform_id p, cl_platform_info what) {
    size_t n = 0;
    if (cl().clGetPlatformInfo(p, what, 0, nullptr, &n) != CL_SUCCESS || n == 0) return "";
    string s(n, '\0');
    if (cl().clGetPlatformInfo(p, what, n, &s[0], nullptr) != CL_SUCCESS) return "";
    s.resize(std::strlen(s.c_str()));
    return s;
}

string lower(string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

const char* type_name(iseam_device_type t) {
    switch (t) {
        case ISEAM_DEVICE_GPU: return "gpu";
        case ISEAM_DEVICE_CPU: return "cpu";
        case ISEAM_DEVICE_ACCELERATOR: return "accelerator";
        case ISEAM_DEVICE_ANY: return "any";
        default: return "default";
    }
}

// ------------------------------------------------------------ program cache

struct CacheEntry {
    cl_program program = nullptr;
    cl_mem lut = nullptr;
    int users = 0;
};

std::mutex g_cache_mutex;
using CacheKey = std::pair<cl_context, cl_device_id>;
std::map<CacheKey, CacheEntry, std::less<CacheKey>, Allocator<std::pair<const CacheKey, CacheEntry>>> g_cache;
std::atomic<uint64_t> g_builds{0};

string program_source() {
    string s;
    for (size_t i = 0; i < kClSourceCount; ++i) {
        s += "/* ---- ";
        s += kClSources[i].name;
        s += " ---- */\n";
        s.append(kClSources[i].text, kClSources[i].size);
        s += "\n";
    }
    return s;
}

// The constants the kernels share with the host, as -D options (cl/common.cl
// has no copies of them: the format numbers of iseam.h, the conversion
// table's offsets of tables.hpp); then "-cl-std=CL1.2" where the device's
// OpenCL C is 1.2 or later (1.1 devices compile the kernels without it: they
// use nothing newer).
string build_options(cl_device_id device) {
    string options = format(
        "-DISEAM_UINT8=%d -DISEAM_UINT16=%d -DISEAM_HALF=%d -DISEAM_FLOAT32=%d -DLUT_UNORM8=%zuu "
        "-DLUT_SRGB_DECODE=%zuu -DLUT_SRGB_ENCODE=%zuu -DLUT_UNORM16=%zuu -DLUT_SRGB_BUCKETS=%zuu "
        "-DSRGB_BUCKET_SHIFT=%uu -DSRGB_BUCKET_CUT_SHIFT=%uu -DSRGB_BUCKET_FIRST=%uu -DSRGB_BUCKET_COUNT=%uu",
        int(ISEAM_FORMAT_UINT8), int(ISEAM_FORMAT_UINT16), int(ISEAM_FORMAT_HALF), int(ISEAM_FORMAT_FLOAT32),
        kLutUnorm8, kLutSrgbDecode, kLutSrgbEncode, kLutUnorm16, kLutSrgbBuckets, kSrgbBucketShift,
        kSrgbBucketCutShift, kSrgbBucketFirst, kSrgbBucketCount);
    const string v = device_string(device, CL_DEVICE_OPENCL_C_VERSION);  // "OpenCL C 1.2 ..."
    int major = 1, minor = 0;
    if (std::sscanf(v.c_str(), "OpenCL C %d.%d", &major, &minor) == 2 && (major > 1 || minor >= 2))
        options += " -cl-std=CL1.2";
    return options;
}

// Builds source for one device; on failure throws with the build log.
cl_program build_program(cl_context context, cl_device_id device, const string& source,
                         const string& device_name) {
    const char* text = source.c_str();
    const size_t size = source.size();
    cl_int e = CL_SUCCESS;
    cl_program program = cl().clCreateProgramWithSource(context, 1, &text, &size, &e);
    check(e, "clCreateProgramWithSource");
    const string options = build_options(device);
    e = cl().clBuildProgram(program, 1, &device, options.c_str(), nullptr, nullptr);
    g_builds.fetch_add(1);
    if (e != CL_SUCCESS) {
        size_t n = 0;
        string log;
        if (cl().clGetProgramBuildInfo(program, device, CL_PROGRAM_BUILD_LOG, 0, nullptr, &n) == CL_SUCCESS && n > 0) {
            log.resize(n);
            cl().clGetProgramBuildInfo(program, device, CL_PROGRAM_BUILD_LOG, n, &log[0], nullptr);
            log.resize(std::strlen(log.c_str()));
        }
        cl().clReleaseProgram(program);
        fail(ISEAM_STATUS_DEVICE_ERROR, format("OpenCL program build failed on %s: error %d (%s); build log:\n%s",
                                               device_name.c_str(), int(e), error_name(e), log.c_str()));
    }
    return program;
}

// The program and conversion table for (context, device), built on first use.
CacheEntry acquire_program(cl_context context, cl_device_id device, const string& device_name, bool* reused) {
    std::lock_guard<std::mutex> lock(g_cache_mutex);
    CacheEntry& entry = g_cache[{context, device}];
    *reused = entry.program != nullptr;
    if (!entry.program) {
        try {
            entry.program = build_program(context, device, program_source(), device_name);
            cl_int e = CL_SUCCESS;
            entry.lut = cl().clCreateBuffer(context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, kLutSize * sizeof(float),
                                       const_cast<float*>(conversion_table()), &e);
            check(e, "clCreateBuffer(conversion table)");
        } catch (...) {
            if (entry.program) cl().clReleaseProgram(entry.program);
            g_cache.erase({context, device});
            throw;
        }
    }
    ++entry.users;
    return entry;
}

void release_program(cl_context context, cl_device_id device) {
    std::lock_guard<std::mutex> lock(g_cache_mutex);
    auto it = g_cache.find({context, device});
    if (it == g_cache.end()) return;
    if (--it->second.users > 0) return;
    cl().clReleaseMemObject(it->second.lut);
    cl().clReleaseProgram(it->second.program);
    g_cache.erase(it);
}

template <class T>
void set_arg(cl_kernel k, cl_uint i, const T& value) {
    check(cl().clSetKernelArg(k, i, sizeof(T), &value), "clSetKernelArg");
}

}  // namespace

uint64_t program_build_count() { return g_builds.load(); }

// ------------------------------------------------------------------ devices

Device describe_device(cl_device_id d) {
    Device dev;
    dev.device = d;
    cl().clGetDeviceInfo(d, CL_DEVICE_PLATFORM, sizeof dev.platform, &dev.platform, nullptr);
    cl_device_type t = 0;
    cl().clGetDeviceInfo(d, CL_DEVICE_TYPE, sizeof t, &t, nullptr);
    dev.type = (t & CL_DEVICE_TYPE_GPU)           ? ISEAM_DEVICE_GPU
               : (t & CL_DEVICE_TYPE_CPU)         ? ISEAM_DEVICE_CPU
               : (t & CL_DEVICE_TYPE_ACCELERATOR) ? ISEAM_DEVICE_ACCELERATOR
                                                  : ISEAM_DEVICE_ANY;
    dev.name = device_string(d, CL_DEVICE_NAME);
    dev.version = device_string(d, CL_DEVICE_VERSION);
    dev.platform_name = dev.platform ? platform_string(dev.platform, CL_PLATFORM_NAME) : "";
    cl_uint units = 0;
    cl().clGetDeviceInfo(d, CL_DEVICE_MAX_COMPUTE_UNITS, sizeof units, &units, nullptr);
    dev.compute_units = units;
    cl_ulong mem = 0;
    cl().clGetDeviceInfo(d, CL_DEVICE_GLOBAL_MEM_SIZE, sizeof mem, &mem, nullptr);
    dev.global_memory = mem;
    return dev;
}

vector<Device> list_devices(cl_int* platform_error) {
    vector<Device> out;
    if (!load_api()) {  // no loader: no platform
        if (platform_error) *platform_error = CL_INVALID_PLATFORM;
        return out;
    }
    cl_uint np = 0;
    cl_int e = cl().clGetPlatformIDs(0, nullptr, &np);
    if (platform_error) *platform_error = e;
    if (e != CL_SUCCESS || np == 0) return out;
    vector<cl_platform_id> platforms(np);
    if (cl().clGetPlatformIDs(np, platforms.data(), nullptr) != CL_SUCCESS) return out;
    for (cl_platform_id p : platforms) {
        cl_uint nd = 0;
        if (cl().clGetDeviceIDs(p, CL_DEVICE_TYPE_ALL, 0, nullptr, &nd) != CL_SUCCESS || nd == 0) continue;
        vector<cl_device_id> devices(nd);
        if (cl().clGetDeviceIDs(p, CL_DEVICE_TYPE_ALL, nd, devices.data(), nullptr) != CL_SUCCESS) continue;
        for (cl_device_id d : devices) {
            Device dev = describe_device(d);
            dev.platform = p;
            dev.index = uint32_t(out.size());
            out.push_back(std::move(dev));
        }
    }
    return out;
}

Device select_device(const Selection& sel) {
    cl();  // NO_DEVICE naming the loader when there is none
    cl_int platform_error = CL_SUCCESS;
    const vector<Device> all = list_devices(&platform_error);
    ISEAM_CHECK(!all.empty(), ISEAM_STATUS_NO_DEVICE,
                "no OpenCL device: no platform or device found (clGetPlatformIDs: %d, %s); install an OpenCL "
                "driver (e.g. pocl-opencl-icd) or use the reference path (iseam_stitch_map_apply)",
                int(platform_error), error_name(platform_error));
    string found;
    for (const Device& d : all)
        found += format("%s[%u] %s (%s, %s)", found.empty() ? "" : "; ", d.index, d.name.c_str(),
                        d.platform_name.c_str(), type_name(d.type));
    if (sel.index >= 0) {
        ISEAM_CHECK(size_t(sel.index) < all.size(), ISEAM_STATUS_NO_DEVICE,
                    "no OpenCL device with index %d; %zu found: %s", int(sel.index), all.size(), found.c_str());
        return all[size_t(sel.index)];
    }
    vector<const Device*> named;
    const string want = lower(sel.name);
    for (const Device& d : all)
        if (want.empty() || lower(d.name).find(want) != string::npos ||
            lower(d.platform_name).find(want) != string::npos)
            named.push_back(&d);
    auto first_of = [&](iseam_device_type t) -> const Device* {
        for (const Device* d : named)
            if (t == ISEAM_DEVICE_ANY || d->type == t) return d;
        return nullptr;
    };
    const Device* pick = nullptr;
    if (sel.type == ISEAM_DEVICE_DEFAULT) {
        pick = first_of(ISEAM_DEVICE_GPU);
        if (!pick) pick = first_of(ISEAM_DEVICE_CPU);
        if (!pick) pick = first_of(ISEAM_DEVICE_ANY);
    } else {
        pick = first_of(sel.type);
    }
    ISEAM_CHECK(pick != nullptr, ISEAM_STATUS_NO_DEVICE, "no OpenCL device of type %s%s%s%s; found: %s",
                type_name(sel.type), want.empty() ? "" : " whose name contains \"", sel.name.c_str(),
                want.empty() ? "" : "\"", found.c_str());
    return *pick;
}

// ------------------------------------------------------------------ geometry

size_t ImageGeometry::pixel() const { return size_t(channels) * format_bytes(format); }
size_t ImageGeometry::span() const { return size_t(height - 1) * row_pitch + size_t(width) * pixel(); }

DeviceMap::~DeviceMap() {
    for (DeviceLevel& l : levels)
        if (l.buffer) cl().clReleaseMemObject(l.buffer);
    if (context) cl().clReleaseContext(context);
}

// ------------------------------------------------------------------ runtime

Runtime::Runtime(const Selection& selection) {
    device_ = select_device(selection);
    const cl_context_properties props[] = {CL_CONTEXT_PLATFORM, cl_context_properties(device_.platform), 0};
    cl_int e = CL_SUCCESS;
    context_ = cl().clCreateContext(props, 1, &device_.device, nullptr, nullptr, &e);
    check(e, "clCreateContext");
    owns_context_ = true;
    try {
        queue_ = cl().clCreateCommandQueue(context_, device_.device, 0, &e);
        check(e, "clCreateCommandQueue");
        init_program();
    } catch (...) {
        if (queue_) cl().clReleaseCommandQueue(queue_);
        cl().clReleaseContext(context_);
        throw;
    }
}

Runtime::Runtime(cl_context context, cl_command_queue queue) {
    ISEAM_CHECK(context && queue, ISEAM_STATUS_INVALID_ARGUMENT, "iseam_runtime_create_from_cl: NULL %s",
                context ? "cl_command_queue" : "cl_context");
    cl_context queue_context = nullptr;
    check(cl().clGetCommandQueueInfo(queue, CL_QUEUE_CONTEXT, sizeof queue_context, &queue_context, nullptr),
          "clGetCommandQueueInfo(CL_QUEUE_CONTEXT)");
    ISEAM_CHECK(queue_context == context, ISEAM_STATUS_INVALID_ARGUMENT,
                "iseam_runtime_create_from_cl: the command queue belongs to another context");
    cl_command_queue_properties qp = 0;
    check(cl().clGetCommandQueueInfo(queue, CL_QUEUE_PROPERTIES, sizeof qp, &qp, nullptr),
          "clGetCommandQueueInfo(CL_QUEUE_PROPERTIES)");
    ISEAM_CHECK(!(qp & CL_QUEUE_OUT_OF_ORDER_EXEC_MODE_ENABLE), ISEAM_STATUS_INVALID_ARGUMENT,
                "iseam_runtime_create_from_cl: the command queue is out-of-order; waves must run in order "
                "(DESIGN §6), pass an in-order queue");
    cl_device_id device = nullptr;
    check(cl().clGetCommandQueueInfo(queue, CL_QUEUE_DEVICE, sizeof device, &device, nullptr),
          "clGetCommandQueueInfo(CL_QUEUE_DEVICE)");
    device_ = describe_device(device);
    for (const Device& d : list_devices())
        if (d.device == device) device_.index = d.index;
    check(cl().clRetainContext(context), "clRetainContext");
    context_ = context;
    if (cl().clRetainCommandQueue(queue) != CL_SUCCESS) {
        cl().clReleaseContext(context_);
        fail(ISEAM_STATUS_DEVICE_ERROR, "OpenCL error in clRetainCommandQueue");
    }
    queue_ = queue;
    try {
        init_program();
    } catch (...) {
        cl().clReleaseCommandQueue(queue_);
        cl().clReleaseContext(context_);
        throw;
    }
}

void Runtime::init_program() {
    CacheEntry entry = acquire_program(context_, device_.device, device_.name, &program_reused_);
    program_ = entry.program;
    lut_ = entry.lut;
    try {
        static const char* const copy_names[3] = {"stitch_copy_1", "stitch_copy_2", "stitch_copy_4"};
        static const char* const copy_tight_names[3] = {"stitch_copy_tight_1", "stitch_copy_tight_2",
                                                        "stitch_copy_tight_4"};
        static const char* const weighted_names[4] = {"stitch_weighted_u8", "stitch_weighted_u16",
                                                      "stitch_weighted_f16", "stitch_weighted_f32"};
        cl_int e = CL_SUCCESS;
        // GPUs: 256 work-items of one row each (coalesced). CPUs (PoCL): a
        // work-group is a loop on one thread; 64 items of 32 rows give a tight
        // loop and still enough groups to share among threads.
        const bool gpu = device_.type == ISEAM_DEVICE_GPU;
        size_t local = gpu ? 256 : 64, limit = 1 << 20;
        auto make = [&](const char* name) {
            cl_kernel k = cl().clCreateKernel(program_, name, &e);
            check(e, name);
            size_t wg = 0;
            if (cl().clGetKernelWorkGroupInfo(k, device_.device, CL_KERNEL_WORK_GROUP_SIZE, sizeof wg, &wg, nullptr) ==
                    CL_SUCCESS &&
                wg > 0) {
                local = std::min(local, wg);
                limit = std::min(limit, wg);
            }
            return k;
        };
        for (int i = 0; i < 3; ++i) copy_[i] = make(copy_names[i]);
        for (int i = 0; i < 3; ++i) copy_tight_[i] = make(copy_tight_names[i]);
        for (int i = 0; i < 4; ++i) weighted_[i] = make(weighted_names[i]);
        weighted_rgba8_tight_ = make("stitch_weighted_rgba8_tight");
        static const char* const downsample_names[4] = {"downsample_u8", "downsample_u16", "downsample_f16",
                                                        "downsample_f32"};
        for (int i = 0; i < 4; ++i) downsample_[i] = make(downsample_names[i]);
        // a power of two no larger than every kernel's limit
        local_size_ = 1;
        while (local_size_ * 2 <= local) local_size_ *= 2;
        rows_per_item_ = gpu ? 1 : 32;
        local_size_max_ = limit;
    } catch (...) {
        for (cl_kernel& k : copy_)
            if (k) cl().clReleaseKernel(k);
        for (cl_kernel& k : copy_tight_)
            if (k) cl().clReleaseKernel(k);
        for (cl_kernel& k : weighted_)
            if (k) cl().clReleaseKernel(k);
        if (weighted_rgba8_tight_) cl().clReleaseKernel(weighted_rgba8_tight_);
        for (cl_kernel& k : downsample_)
            if (k) cl().clReleaseKernel(k);
        release_program(context_, device_.device);
        throw;
    }
}

Runtime::~Runtime() {
    if (queue_) cl().clFinish(queue_);
    if (pick_written_) cl().clReleaseEvent(pick_written_);
    if (pick_) cl().clReleaseMemObject(pick_);
    for (cl_kernel k : copy_)
        if (k) cl().clReleaseKernel(k);
    for (cl_kernel k : copy_tight_)
        if (k) cl().clReleaseKernel(k);
    for (cl_kernel k : weighted_)
        if (k) cl().clReleaseKernel(k);
    if (weighted_rgba8_tight_) cl().clReleaseKernel(weighted_rgba8_tight_);
    for (cl_kernel k : downsample_)
        if (k) cl().clReleaseKernel(k);
    release_program(context_, device_.device);
    if (queue_) cl().clReleaseCommandQueue(queue_);
    if (context_) cl().clReleaseContext(context_);
}

namespace {

// A weighted wave's rows grouped by term count, fewest first, in their order
// within a group (a counting sort): neighbouring work-items then run loops
// of one length (GPUs: no divergence within a group of lanes; CPUs: the
// loop's branch predicted). The rows of a wave are independent of one
// another, so the order changes no bit of the result.
// A wave whose offsets are not a valid CSR (an unvalidated map, where the
// kernels' range checks are what keeps the image safe) is left as it is.
StitchWave by_term_count(const StitchWave& w) {
    const size_t rows = w.dst.size();
    bool csr = w.offsets.size() == rows + 1 && w.offsets[0] == 0 && w.offsets[rows] == w.src.size() &&
               w.weights.size() == w.src.size();
    for (size_t r = 0; csr && r < rows; ++r) csr = w.offsets[r] <= w.offsets[r + 1];
    if (!csr) return w;
    uint32_t most = 0;
    for (size_t r = 0; r < rows; ++r) most = std::max(most, w.offsets[r + 1] - w.offsets[r]);
    vector<uint32_t> start(size_t(most) + 2, 0);
    for (size_t r = 0; r < rows; ++r) ++start[w.offsets[r + 1] - w.offsets[r] + 1];
    for (size_t c = 0; c + 1 < start.size(); ++c) start[c + 1] += start[c];
    vector<uint32_t> order(rows);
    for (size_t r = 0; r < rows; ++r) order[start[w.offsets[r + 1] - w.offsets[r]]++] = uint32_t(r);
    StitchWave out;
    out.dst.reserve(rows);
    out.offsets.reserve(rows + 1);
    out.src.reserve(w.src.size());
    out.weights.reserve(w.weights.size());
    out.offsets.push_back(0);
    for (uint32_t r : order) {
        out.dst.push_back(w.dst[r]);
        out.src.insert(out.src.end(), w.src.begin() + w.offsets[r], w.src.begin() + w.offsets[r + 1]);
        out.weights.insert(out.weights.end(), w.weights.begin() + w.offsets[r], w.weights.begin() + w.offsets[r + 1]);
        out.offsets.push_back(uint32_t(out.src.size()));
    }
    return out;
}

}  // namespace

DeviceMap* Runtime::upload(const StitchMap& map) const {
    auto out = std::make_unique<DeviceMap>();
    check(cl().clRetainContext(context_), "clRetainContext");
    out->context = context_;
    for (size_t l = 0; l < map.levels.size(); ++l) {
        const StitchLevel& level = map.levels[l];
        DeviceLevel dl;
        dl.width = level.width;
        dl.height = level.height;
        vector<uint32_t> words;
        auto append = [&](const vector<uint32_t>& v) {
            const size_t base = words.size();
            words.insert(words.end(), v.begin(), v.end());
            return base;
        };
        uint64_t total = 0;
        for (const StitchWave& w : level.waves) total += w.dst.size() * 2 + w.offsets.size() + w.src.size() * 2;
        ISEAM_CHECK(total < (uint64_t(1) << 32), ISEAM_STATUS_LIMIT_EXCEEDED,
                    "stitch map level %zu has %llu words, more than a device map holds (2^32)", l,
                    (unsigned long long)total);
        words.reserve(size_t(total));
        for (const StitchWave& wave : level.waves) {
            DeviceWave dw;
            dw.rows = uint32_t(wave.dst.size());
            dw.terms = uint32_t(wave.src.size());
            dw.copies = wave.copies_only() && wave.src.size() == wave.dst.size();
            const StitchWave grouped = dw.copies ? StitchWave() : by_term_count(wave);
            const StitchWave& w = dw.copies ? wave : grouped;
            dw.dst_base = uint32_t(append(w.dst));
            if (dw.copies) {
                // one term per row: src[r] is the row's source
                dw.src_base = uint32_t(append(w.src));
            } else {
                dw.off_base = uint32_t(append(w.offsets));
                dw.src_base = uint32_t(append(w.src));
                dw.weight_base = uint32_t(words.size());
                for (float f : w.weights) {
                    uint32_t bits;
                    std::memcpy(&bits, &f, 4);
                    words.push_back(bits);
                }
            }
            dl.waves.push_back(dw);
        }
        dl.words = uint32_t(words.size());
        if (!words.empty()) {
            cl_int e = CL_SUCCESS;
            dl.buffer = cl().clCreateBuffer(context_, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, words.size() * 4,
                                       words.data(), &e);
            check(e, "clCreateBuffer(stitch map)");
        }
        out->levels.push_back(std::move(dl));
    }
    return out.release();
}

const HostRows& Runtime::host_rows(const DeviceMap& map, uint32_t level) const {
    ISEAM_CHECK(map.context == context_, ISEAM_STATUS_INVALID_ARGUMENT,
                "the device map was uploaded to another OpenCL context than this runtime's");
    std::lock_guard<std::mutex> lock(map.host_mutex);
    if (map.host_rows.size() < map.levels.size()) map.host_rows.resize(map.levels.size());
    std::unique_ptr<HostRows>& slot = map.host_rows[level];
    if (slot) return *slot;
    // The inverse of upload()'s layout.
    const DeviceLevel& dl = map.levels[level];
    vector<uint32_t> words(dl.words);
    if (dl.buffer && !words.empty())
        check(cl().clEnqueueReadBuffer(queue_, dl.buffer, CL_TRUE, 0, words.size() * 4, words.data(), 0, nullptr,
                                       nullptr),
              "clEnqueueReadBuffer(stitch map)");
    auto rows = std::make_unique<HostRows>();
    rows->level.width = dl.width;
    rows->level.height = dl.height;
    for (const DeviceWave& dw : dl.waves) {
        StitchWave w;
        const uint32_t* at = words.data();
        w.dst.assign(at + dw.dst_base, at + dw.dst_base + dw.rows);
        w.src.assign(at + dw.src_base, at + dw.src_base + dw.terms);
        if (dw.copies) {
            w.offsets.resize(size_t(dw.rows) + 1);
            for (uint32_t r = 0; r <= dw.rows; ++r) w.offsets[r] = r;
            w.weights.assign(dw.terms, 1.0f);
        } else {
            w.offsets.assign(at + dw.off_base, at + dw.off_base + dw.rows + 1);
            w.weights.resize(dw.terms);
            std::memcpy(w.weights.data(), at + dw.weight_base, size_t(dw.terms) * 4);
        }
        rows->level.waves.push_back(std::move(w));
    }
    rows->index.reset(new RegionIndex(rows->level));
    slot = std::move(rows);
    return *slot;
}

void Runtime::check_level(const DeviceMap& map, uint32_t level, const ImageGeometry& g) const {
    ISEAM_CHECK(map.context == context_, ISEAM_STATUS_INVALID_ARGUMENT,
                "the device map was uploaded to another OpenCL context than this runtime's");
    ISEAM_CHECK(level < map.levels.size(), ISEAM_STATUS_INVALID_ARGUMENT, "level %u: the stitch map has %zu levels",
                level, map.levels.size());
    const DeviceLevel& l = map.levels[level];
    ISEAM_CHECK(g.width == l.width && g.height == l.height, ISEAM_STATUS_SIZE_MISMATCH,
                "image is %ux%u but level %u of the stitch map is %ux%u", g.width, g.height, level, l.width,
                l.height);
    // The image's layout was checked at the barrier (api/map_handles.hpp check_image_layout).
}

void Runtime::write_pick(RowSelection& rows) {
    if (pick_written_) {  // the previous write has long run; its host copy is free again
        const cl_int e = cl().clWaitForEvents(1, &pick_written_);
        cl().clReleaseEvent(pick_written_);
        pick_written_ = nullptr;
        check(e, "clWaitForEvents(partial re-stitch rows)");
    }
    // rows by wave, or the direct copies as a copy wave's two arrays
    pick_host_.clear();
    pick_host_.swap(rows.direct ? rows.copy_list : rows.rows);
    if (pick_host_.empty()) return;
    if (pick_host_.size() > pick_capacity_) {
        if (pick_) cl().clReleaseMemObject(pick_);  // kept by OpenCL until the launches using it have run
        pick_ = nullptr;
        pick_capacity_ = 0;
        const size_t capacity = std::max<size_t>(4096, pick_host_.size() + pick_host_.size() / 2);
        cl_int e = CL_SUCCESS;
        pick_ = cl().clCreateBuffer(context_, CL_MEM_READ_ONLY, capacity * 4, nullptr, &e);
        check(e, "clCreateBuffer(partial re-stitch rows)");
        pick_capacity_ = capacity;
    }
    check(cl().clEnqueueWriteBuffer(queue_, pick_, CL_FALSE, 0, pick_host_.size() * 4, pick_host_.data(), 0,
                                    nullptr, &pick_written_),
          "clEnqueueWriteBuffer(partial re-stitch rows)");
}

void Runtime::launch(const DeviceMap& map, uint32_t level, cl_mem image, size_t offset, const ImageGeometry& g,
                     size_t alignment_hint, bool srgb, RowSelection* rows) {
    const DeviceLevel& l = map.levels[level];
    const cl_ulong base = offset, limit = g.span(), pitch = g.row_pitch;
    const cl_ulong texels = cl_ulong(g.width) * g.height;
    const cl_uint width = g.width, pixel = cl_uint(g.pixel());
    const cl_uint channels = g.channels, words = l.words;
    const cl_int srgb_flag = srgb && g.format == ISEAM_FORMAT_UINT8;
    // Copy unit: the widest of 4, 2, 1 bytes that divides every address.
    int unit = 2;  // index into copy_: bytes 1 << unit
    while (unit > 0 && (pixel % (1u << unit) || pitch % (1u << unit) || base % (1u << unit) ||
                        alignment_hint % (1u << unit)))
        --unit;
    // Tightly packed rows: texel i is at i * pixel, so the copy kernels index
    // words directly (limit then covers exactly texels * pixel bytes).
    const bool tight = pitch == cl_ulong(width) * pixel && limit == texels * pixel;
    const cl_uint per_item = rows_per_item_;
    // Direct copies (RowSelection::direct, a level of one copy wave) run as
    // a copy wave of their own, laid out in pick_ as dst[n], src[n].
    const bool direct = rows && rows->direct;
    ISEAM_CHECK(!direct || (l.waves.size() == 1 && l.waves[0].copies), ISEAM_STATUS_INTERNAL_ERROR,
                "partial re-stitch: direct copies for a level that is not one copy wave");
    const cl_uint direct_rows = direct ? cl_uint(rows->copy_count()) : 0;
    if (rows) write_pick(*rows);
    const cl_mem map_buffer = direct ? pick_ : l.buffer;
    for (size_t wave = 0; wave < l.waves.size(); ++wave) {
        DeviceWave w = l.waves[wave];
        if (direct) {
            w.rows = w.terms = direct_rows;
            w.dst_base = 0;
            w.src_base = direct_rows;
        }
        const bool listed = rows && !direct;  // kernels take pick_ as their row list
        const size_t launched = listed ? rows->wave_size(wave) : w.rows;
        if (launched == 0) continue;
        // The kernels trust the bases and counts (they check the map's values):
        // upload() laid the buffer out, so this holds by construction.
        const uint64_t end = w.copies ? uint64_t(w.src_base) + w.rows : uint64_t(w.weight_base) + w.terms;
        ISEAM_CHECK(direct || (uint64_t(w.dst_base) + w.rows <= words && end <= words &&
                               (w.copies || uint64_t(w.off_base) + w.rows + 1 <= words)),
                    ISEAM_STATUS_INTERNAL_ERROR, "device map wave layout exceeds its buffer (%u words)", words);
        // RGBA8 in whole 4-byte words: the packed weighted kernel.
        const bool rgba8_words = g.format == ISEAM_FORMAT_UINT8 && pixel == 4 && tight && unit == 2;
        cl_kernel k = w.copies        ? (tight ? copy_tight_[unit] : copy_[unit])
                      : rgba8_words ? weighted_rgba8_tight_
                                    : weighted_[g.format];
        cl_uint i = 0;
        // the image's geometry, as cl/common.cl iseam_texel_offset takes it
        auto set_geometry = [&] {
            set_arg(k, i++, base);
            set_arg(k, i++, limit);
            set_arg(k, i++, width);
            set_arg(k, i++, texels);
            set_arg(k, i++, pitch);
            set_arg(k, i++, pixel);
        };
        // cl/stitch.cl ISEAM_PICK_PARAMS: NULL, or this wave's part of pick_
        auto set_pick = [&] {
            check(cl().clSetKernelArg(k, i++, sizeof(cl_mem), listed ? &pick_ : nullptr), "clSetKernelArg(pick)");
            set_arg(k, i++, cl_uint(listed ? rows->wave_begin[wave] : 0));
            set_arg(k, i++, cl_uint(launched));
            set_arg(k, i++, cl_uint(rows != nullptr));
        };
        set_arg(k, i++, image);
        if (w.copies) {
            if (tight) {
                set_arg(k, i++, cl_ulong(base >> unit));
                set_arg(k, i++, texels);
            } else {
                set_geometry();
            }
            set_arg(k, i++, cl_uint(pixel >> unit));
            set_arg(k, i++, map_buffer);
            set_arg(k, i++, cl_uint(w.dst_base));
            set_arg(k, i++, cl_uint(w.src_base));
            set_arg(k, i++, cl_uint(w.rows));
            set_arg(k, i++, per_item);
            set_pick();
        } else {
            if (rgba8_words) {  // the image as 4-byte words: no geometry beyond the texel count
                set_arg(k, i++, cl_ulong(base >> 2));
                set_arg(k, i++, texels);
            } else {
                set_geometry();
                set_arg(k, i++, channels);
            }
            set_arg(k, i++, srgb_flag);
            set_arg(k, i++, map_buffer);
            set_arg(k, i++, cl_uint(w.dst_base));
            set_arg(k, i++, cl_uint(w.off_base));
            set_arg(k, i++, cl_uint(w.src_base));
            set_arg(k, i++, cl_uint(w.weight_base));
            set_arg(k, i++, cl_uint(w.rows));
            set_arg(k, i++, cl_uint(w.terms));
            set_arg(k, i++, lut_);
            set_arg(k, i++, per_item);
            set_pick();
        }
        const size_t local = local_size_;
        const size_t items = (launched + per_item - 1) / per_item;
        const size_t global = (items + local - 1) / local * local;
        check(cl().clEnqueueNDRangeKernel(queue_, k, 1, nullptr, &global, &local, 0, nullptr, nullptr),
              w.copies ? "clEnqueueNDRangeKernel(stitch copy)" : "clEnqueueNDRangeKernel(stitch weighted)");
    }
}

void Runtime::apply_host(const DeviceMap& map, uint32_t level, const ImageView& image, bool srgb) {
    ImageGeometry g;
    g.width = image.width;
    g.height = image.height;
    g.channels = image.channels;
    g.format = image.format;
    g.row_pitch = image.row_pitch ? image.row_pitch : size_t(image.width) * g.pixel();
    check_level(map, level, g);
    if (map.levels[level].waves.empty()) return;
    cl_int e = CL_SUCCESS;
    // The host memory itself backs the buffer: CPU devices work on it in
    // place, GPUs copy it in and out.
    cl_mem buffer = cl().clCreateBuffer(context_, CL_MEM_READ_WRITE | CL_MEM_USE_HOST_PTR, g.span(), image.data, &e);
    check(e, "clCreateBuffer(CL_MEM_USE_HOST_PTR image)");
    // Whatever happens, the host memory is ours again before we return.
    const FinishThenRelease guard{queue_, buffer};
    launch(map, level, buffer, 0, g, reinterpret_cast<uintptr_t>(image.data), srgb);
    void* p = cl().clEnqueueMapBuffer(queue_, buffer, CL_TRUE, CL_MAP_READ, 0, g.span(), 0, nullptr, nullptr, &e);
    check(e, "clEnqueueMapBuffer(image)");
    check(cl().clEnqueueUnmapMemObject(queue_, buffer, p, 0, nullptr, nullptr), "clEnqueueUnmapMemObject(image)");
    check(cl().clFinish(queue_), "clFinish");
}

void Runtime::check_buffer(cl_mem buffer, size_t offset, const ImageGeometry& g) const {
    ISEAM_CHECK(buffer != nullptr, ISEAM_STATUS_INVALID_ARGUMENT, "iseam_cl_image.buffer is NULL");
    cl_context buffer_context = nullptr;
    check(cl().clGetMemObjectInfo(buffer, CL_MEM_CONTEXT, sizeof buffer_context, &buffer_context, nullptr),
          "clGetMemObjectInfo(CL_MEM_CONTEXT)");
    ISEAM_CHECK(buffer_context == context_, ISEAM_STATUS_INVALID_ARGUMENT,
                "the cl_mem buffer belongs to another OpenCL context than this runtime's");
    size_t size = 0;
    check(cl().clGetMemObjectInfo(buffer, CL_MEM_SIZE, sizeof size, &size, nullptr), "clGetMemObjectInfo(CL_MEM_SIZE)");
    ISEAM_CHECK(offset <= size && g.span() <= size - offset, ISEAM_STATUS_INVALID_ARGUMENT,
                "the cl_mem buffer holds %zu bytes, the image needs %zu from offset %zu", size, g.span(), offset);
    cl_mem_flags flags = 0;
    check(cl().clGetMemObjectInfo(buffer, CL_MEM_FLAGS, sizeof flags, &flags, nullptr), "clGetMemObjectInfo(CL_MEM_FLAGS)");
    ISEAM_CHECK(!(flags & CL_MEM_READ_ONLY), ISEAM_STATUS_INVALID_ARGUMENT,
                "the cl_mem buffer is CL_MEM_READ_ONLY; stitching writes to it");
}

void Runtime::apply_buffer(const DeviceMap& map, uint32_t level, cl_mem buffer, size_t offset,
                           const ImageGeometry& g, bool srgb, RowSelection* rows) {
    ISEAM_CHECK(buffer != nullptr, ISEAM_STATUS_INVALID_ARGUMENT, "iseam_cl_image.buffer is NULL");
    check_level(map, level, g);
    check_buffer(buffer, offset, g);
    launch(map, level, buffer, offset, g, 0, srgb, rows);
    check(cl().clFlush(queue_), "clFlush");
}

void Runtime::downsample(const ChainImage& src, const ChainImage& dst, bool srgb) {
    const ImageGeometry& s = src.geometry;
    const ImageGeometry& d = dst.geometry;
    cl_kernel k = downsample_[s.format];
    cl_uint i = 0;
    set_arg(k, i++, src.buffer);
    set_arg(k, i++, cl_ulong(src.offset));
    set_arg(k, i++, cl_ulong(s.row_pitch));
    set_arg(k, i++, cl_uint(s.width));
    set_arg(k, i++, cl_uint(s.height));
    set_arg(k, i++, dst.buffer);
    set_arg(k, i++, cl_ulong(dst.offset));
    set_arg(k, i++, cl_ulong(d.row_pitch));
    set_arg(k, i++, cl_uint(d.width));
    set_arg(k, i++, cl_uint(d.height));
    set_arg(k, i++, cl_uint(s.pixel()));
    set_arg(k, i++, cl_uint(s.channels));
    set_arg(k, i++, cl_int(srgb && s.format == ISEAM_FORMAT_UINT8));
    set_arg(k, i++, lut_);
    const size_t global[2] = {d.width, d.height};
    check(cl().clEnqueueNDRangeKernel(queue_, k, 2, nullptr, global, nullptr, 0, nullptr, nullptr),
          "clEnqueueNDRangeKernel(downsample)");
}

void Runtime::enqueue_chain(const DeviceMap& map, const ChainImage* levels, uint32_t count, uint32_t stitched,
                            bool srgb) {
    for (uint32_t l = 0; l < count; ++l) {
        if (l > 0) downsample(levels[l - 1], levels[l], srgb);
        if (l < stitched) launch(map, l, levels[l].buffer, levels[l].offset, levels[l].geometry, 0, srgb);
    }
}

void Runtime::apply_mip_chain_buffers(const DeviceMap& map, const ChainImage* levels, uint32_t count,
                                      uint32_t stitched, bool srgb) {
    for (uint32_t l = 0; l < count; ++l) {
        try {
            if (l < stitched) check_level(map, l, levels[l].geometry);
            check_buffer(levels[l].buffer, levels[l].offset, levels[l].geometry);
        } catch (const Error& error) {  // the same message, naming the level
            fail(error.status(), format("levels[%u]: %s", l, error.what()));
        }
    }
    enqueue_chain(map, levels, count, stitched, srgb);
    check(cl().clFlush(queue_), "clFlush");
}

void Runtime::apply_mip_chain_host(const DeviceMap& map, const ImageView* levels, uint32_t count, uint32_t stitched,
                                   bool srgb) {
    // The chain in one device buffer, each level's rows tightly packed from
    // an offset of a multiple of 64 bytes (whole words for the copy kernels).
    vector<ChainImage> chain(count);
    size_t total = 0;
    for (uint32_t l = 0; l < count; ++l) {
        ImageGeometry& g = chain[l].geometry;
        g.width = levels[l].width;
        g.height = levels[l].height;
        g.channels = levels[l].channels;
        g.format = levels[l].format;
        g.row_pitch = size_t(g.width) * g.pixel();
        chain[l].offset = total;
        total += (g.span() + 63) / 64 * 64;
        if (l < stitched) check_level(map, l, g);
    }
    cl_int e = CL_SUCCESS;
    cl_mem buffer = cl().clCreateBuffer(context_, CL_MEM_READ_WRITE, total, nullptr, &e);
    check(e, "clCreateBuffer(MIP chain)");
    // Whatever happens, nothing of ours is in flight when we return.
    const FinishThenRelease guard{queue_, buffer};
    for (ChainImage& c : chain) c.buffer = buffer;
    // Host rows have the image's pitch, device rows none: rectangle copies
    // where they differ (the padding of host rows is never written).
    auto transfer = [&](uint32_t l, bool write) {
        const ImageView& v = levels[l];
        const ImageGeometry& g = chain[l].geometry;
        const size_t row = g.row_pitch;
        if (v.row_pitch == row) {
            e = write ? cl().clEnqueueWriteBuffer(queue_, buffer, CL_FALSE, chain[l].offset, g.span(), v.data, 0,
                                                  nullptr, nullptr)
                      : cl().clEnqueueReadBuffer(queue_, buffer, CL_FALSE, chain[l].offset, g.span(), v.data, 0,
                                                 nullptr, nullptr);
        } else {
            const size_t buffer_origin[3] = {chain[l].offset, 0, 0}, host_origin[3] = {0, 0, 0};
            const size_t region[3] = {row, g.height, 1};
            e = write ? cl().clEnqueueWriteBufferRect(queue_, buffer, CL_FALSE, buffer_origin, host_origin, region,
                                                      row, 0, v.row_pitch, 0, v.data, 0, nullptr, nullptr)
                      : cl().clEnqueueReadBufferRect(queue_, buffer, CL_FALSE, buffer_origin, host_origin, region, row,
                                                     0, v.row_pitch, 0, v.data, 0, nullptr, nullptr);
        }
        check(e, write ? "clEnqueueWriteBuffer(MIP level 0)" : "clEnqueueReadBuffer(MIP level)");
    };
    transfer(0, true);
    enqueue_chain(map, chain.data(), count, stitched, srgb);
    for (uint32_t l = 0; l < count; ++l) transfer(l, false);
    check(cl().clFinish(queue_), "clFinish");
}

void Runtime::finish() { check(cl().clFinish(queue_), "clFinish"); }

void Runtime::set_launch_shape(uint32_t rows_per_item, size_t local_size) {
    ISEAM_CHECK(rows_per_item >= 1 && local_size >= 1 && local_size <= local_size_max_, ISEAM_STATUS_INVALID_ARGUMENT,
                "launch shape: %u rows per item, local size %zu (at most %zu)", rows_per_item, local_size,
                local_size_max_);
    rows_per_item_ = rows_per_item;
    local_size_ = local_size;
}

void Runtime::build_for_test(const string& source) const {
    cl_program p = build_program(context_, device_.device, source, device_.name);
    cl().clReleaseProgram(p);
}

}  // namespace opencl
}  // namespace iseam
