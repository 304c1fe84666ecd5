// The OpenCL runtime (DESIGN §6): device choice, the program cache, stitch
// map upload and wave launches. The one header that includes CL/cl.h; only
// the runtime's files include it (STYLE.md: stages talk in plain structs,
// never in cl_mem).
#pragma once

#ifndef CL_TARGET_OPENCL_VERSION
#define CL_TARGET_OPENCL_VERSION 120
#endif
#include <CL/cl.h>

#include "memory.hpp"
#include "run/regions.hpp"
#include "types.hpp"

#include <cstdint>

namespace iseam {
namespace opencl {

struct Device {
    cl_platform_id platform = nullptr;
    cl_device_id device = nullptr;
    uint32_t index = 0;  // in list_devices() order
    iseam_device_type type = ISEAM_DEVICE_ANY;
    string name, platform_name, version;
    uint32_t compute_units = 0;
    uint64_t global_memory = 0;
};

// Every device of every platform, platform order then device order. Empty
// when there is no platform; *platform_error (if given) then gets the error
// clGetPlatformIDs returned (e.g. -1001, CL_PLATFORM_NOT_FOUND_KHR).
vector<Device> list_devices(cl_int* platform_error = nullptr);

// Info of one device handle (index left 0; callers fill it when known).
Device describe_device(cl_device_id device);

struct Selection {
    iseam_device_type type = ISEAM_DEVICE_DEFAULT;
    int32_t index = -1;
    string name;  // substring, case-insensitive; empty = any
};

// The chosen device; throws ISEAM_STATUS_NO_DEVICE naming what was found.
Device select_device(const Selection& selection);

// "CL_OUT_OF_RESOURCES" etc., or "unknown OpenCL error".
const char* error_name(cl_int error);

// A stitch map in device buffers: per level one uint buffer holding every
// wave's arrays (see cl/stitch.cl for the layout) and each wave's bases. A
// weighted wave's rows are grouped by term count (upload()), so a device
// wave's row r need not be row r of the map's wave: code that names device
// rows (partial re-stitch) reads them back (Runtime::host_rows).
struct DeviceWave {
    bool copies = false;
    uint32_t rows = 0, terms = 0;
    uint32_t dst_base = 0, off_base = 0, src_base = 0, weight_base = 0;
};
struct DeviceLevel {
    uint32_t width = 0, height = 0;
    cl_mem buffer = nullptr;  // null when the level has no rows
    uint32_t words = 0;
    vector<DeviceWave> waves;
};
// A level's rows back on the host, with their region index: what a partial
// re-stitch selects from. Read from the device on the first region call for
// the level (Runtime::host_rows), so a device map keeps no host copy otherwise.
struct HostRows : Allocated {
    StitchLevel level;
    std::unique_ptr<RegionIndex> index;
};

struct DeviceMap : Allocated {
    cl_context context = nullptr;  // retained
    vector<DeviceLevel> levels;
    mutable std::mutex host_mutex;  // guards host_rows (a device map may serve several runtimes)
    mutable vector<std::unique_ptr<HostRows>> host_rows;  // per level; null until a region call needs it
    DeviceMap() = default;
    DeviceMap(const DeviceMap&) = delete;
    DeviceMap& operator=(const DeviceMap&) = delete;
    ~DeviceMap();
};

// Where an image lives for a launch: a buffer, the byte offset of row 0 and
// the geometry (row_pitch resolved).
struct ImageGeometry {
    uint32_t width = 0, height = 0, channels = 0;
    iseam_format format = ISEAM_FORMAT_UINT8;
    size_t row_pitch = 0;
    size_t pixel() const;
    size_t span() const;  // bytes from row 0 to the end of the last pixel
};

// One level of a MIP chain in a buffer (iseam_cl_image, row_pitch resolved).
struct ChainImage {
    cl_mem buffer = nullptr;
    size_t offset = 0;
    ImageGeometry geometry;
};

class Runtime : public Allocated {
public:
    // On the device `selection` picks, with our own context and queue.
    explicit Runtime(const Selection& selection);
    // On the application's context and queue (retained).
    Runtime(cl_context context, cl_command_queue queue);
    ~Runtime();
    Runtime(const Runtime&) = delete;
    Runtime& operator=(const Runtime&) = delete;

    // Uploads every level. The map is not validated here (maps from the C API
    // already are); the kernels range-check every index anyway. Owned by the
    // caller.
    DeviceMap* upload(const StitchMap& map) const;
    // Level `level` of map read back from the device, with its region index
    // (built on first use, then kept by the device map). The level must exist.
    const HostRows& host_rows(const DeviceMap& map, uint32_t level) const;

    // Host memory: wraps it in a CL_MEM_USE_HOST_PTR buffer (no copy on CPU
    // devices), runs the waves and waits until the image holds the result.
    void apply_host(const DeviceMap& map, uint32_t level, const ImageView& image, bool srgb);
    // Application buffer: enqueues and returns. rows: only these rows of each
    // wave (partial re-stitch; the map stays on the device, the indices are
    // written to a buffer the runtime keeps, taken from *rows without a
    // copy: its rows or copy_list are left empty), NULL for all.
    void apply_buffer(const DeviceMap& map, uint32_t level, cl_mem buffer, size_t offset,
                      const ImageGeometry& image, bool srgb, RowSelection* rows = nullptr);
    // MIP chains (iseam.h "MIP chains"): level 0 stitched, then level l
    // (0 < l < count) downsampled from level l - 1 (cl/mip.cl) and, while
    // l < stitched, stitched with level l of map. The levels' sizes, formats
    // and disjointness were checked at the barrier (api/mip_checks.hpp);
    // buffers and map levels are checked here, all before anything is
    // enqueued. Buffers: enqueues and returns.
    void apply_mip_chain_buffers(const DeviceMap& map, const ChainImage* levels, uint32_t count, uint32_t stitched,
                                 bool srgb);
    // Host images: level 0 is uploaded into one device buffer that holds the
    // whole chain, and every level is read back before this returns.
    void apply_mip_chain_host(const DeviceMap& map, const ImageView* levels, uint32_t count, uint32_t stitched,
                              bool srgb);
    void finish();
    // Tests: run the kernels with another work split (e.g. the GPU one on a CPU).
    void set_launch_shape(uint32_t rows_per_item, size_t local_size);

    // Builds `source` on this runtime's context and device and throws with
    // the build log on failure (for tests of the error path).
    void build_for_test(const string& source) const;

    const Device& device() const { return device_; }
    cl_context context() const { return context_; }
    cl_command_queue queue() const { return queue_; }
    bool owns_context() const { return owns_context_; }
    bool program_reused() const { return program_reused_; }

private:
    void init_program();
    void check_level(const DeviceMap& map, uint32_t level, const ImageGeometry& image) const;
    // An application's buffer for an image: this context's, large enough, writable.
    void check_buffer(cl_mem buffer, size_t offset, const ImageGeometry& image) const;
    // The launches of a chain, levels checked (apply_mip_chain_*).
    void enqueue_chain(const DeviceMap& map, const ChainImage* levels, uint32_t count, uint32_t stitched, bool srgb);
    void downsample(const ChainImage& src, const ChainImage& dst, bool srgb);
    void launch(const DeviceMap& map, uint32_t level, cl_mem image, size_t offset, const ImageGeometry& g,
                size_t alignment_hint, bool srgb, RowSelection* rows = nullptr);
    // rows.rows or rows.copy_list into pick_ (grown as needed), without
    // waiting: the array moves to pick_host_, which the write reads until
    // pick_written_ completes; the queue is in-order, so it runs after the
    // launches that read the previous selection.
    void write_pick(RowSelection& rows);

    Device device_;
    cl_context context_ = nullptr;
    cl_command_queue queue_ = nullptr;
    bool owns_context_ = false;
    bool program_reused_ = false;
    cl_program program_ = nullptr;  // owned by the cache
    cl_mem lut_ = nullptr;          // owned by the cache
    cl_kernel copy_[3] = {nullptr, nullptr, nullptr};        // any pitch; units of 1, 2, 4 bytes
    cl_kernel copy_tight_[3] = {nullptr, nullptr, nullptr};  // pitch = width * pixel
    cl_kernel weighted_[4] = {nullptr, nullptr, nullptr, nullptr};  // by iseam_format
    cl_kernel weighted_rgba8_tight_ = nullptr;  // RGBA8, pitch = width * 4, 4-byte aligned
    cl_kernel downsample_[4] = {nullptr, nullptr, nullptr, nullptr};  // cl/mip.cl, by iseam_format
    cl_mem pick_ = nullptr;  // the last partial re-stitch's row indices (cl/stitch.cl "pick")
    size_t pick_capacity_ = 0;  // in uints
    vector<uint32_t> pick_host_;
    cl_event pick_written_ = nullptr;
    size_t local_size_ = 64;
    cl_uint rows_per_item_ = 1;  // consecutive rows per work-item (cl/stitch.cl)
    size_t local_size_max_ = 1;  // CL_KERNEL_WORK_GROUP_SIZE over the kernels
};

// Programs this process has built (cache misses), all contexts.
uint64_t program_build_count();

}  // namespace opencl
}  // namespace iseam
