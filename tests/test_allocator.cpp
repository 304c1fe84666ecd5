// The allocator hook (iseam_set_allocator, iseam.h §7). A counting allocator
// whose blocks carry a header (size and a magic word, checked on free: a
// block freed by the hook that the hook did not make aborts) must see every
// allocation balanced by a free after a build, a report, a save and load, a
// reference stitch, the seam metric, and an OpenCL upload and stitch. This
// executable also replaces the global operator new: with one build thread,
// the library's calls must not reach it at all (everything it owns goes
// through the hook; worker threads' start-up blocks and the OpenCL driver's
// memory are the documented exceptions). A hook that fails at the n-th
// allocation must give ISEAM_STATUS_OUT_OF_MEMORY and leak nothing.
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <vector>

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>

#include "models.h"
}

#include "iseam/iseam.h"

namespace {

// ------------------------------------------------------------ the counting hook

constexpr uint64_t kMagic = 0x15ea4a110c000001ull;
struct alignas(16) Header {
    uint64_t magic;
    uint64_t size;
};

std::atomic<long long> g_allocs{0}, g_frees{0}, g_live_bytes{0};
std::atomic<long long> g_fail_at{-1};  // the allocation (0-based) that returns NULL; -1: none

void* counting_allocate(size_t size) {
    const long long n = g_allocs.fetch_add(1);
    if (n == g_fail_at.load()) {
        g_allocs.fetch_sub(1);
        return nullptr;
    }
    Header* h = static_cast<Header*>(std::malloc(sizeof(Header) + size));
    if (!h) return nullptr;
    h->magic = kMagic;
    h->size = size;
    g_live_bytes += (long long)size;
    return h + 1;
}

void counting_deallocate(void* p) {
    Header* h = static_cast<Header*>(p) - 1;
    if (h->magic != kMagic) {
        std::fprintf(stderr, "test_allocator: the hook was asked to free a block it did not allocate\n");
        std::abort();
    }
    h->magic = 0;
    g_live_bytes -= (long long)h->size;
    g_frees.fetch_add(1);
    std::free(h);
}

long long live_blocks() { return g_allocs.load() - g_frees.load(); }

// ------------------------------------------------------------ global new, watched

std::atomic<bool> g_watch{false};
std::atomic<long long> g_global_news{0};

}  // namespace

void* operator new(size_t size) {
    if (g_watch.load(std::memory_order_relaxed)) g_global_news.fetch_add(1);
    if (void* p = std::malloc(size ? size : 1)) return p;
    throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }
void* operator new(size_t size, const std::nothrow_t&) noexcept {
    if (g_watch.load(std::memory_order_relaxed)) g_global_news.fetch_add(1);
    return std::malloc(size ? size : 1);
}
void* operator new[](size_t size, const std::nothrow_t& tag) noexcept { return operator new(size, tag); }
void* operator new[](size_t size) { return operator new(size); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, size_t) noexcept { std::free(p); }

namespace {

struct Watch {  // counts global operator new calls made in its scope
    long long start;
    Watch() : start(g_global_news.load()) { g_watch = true; }
    long long stop() {
        g_watch = false;
        return g_global_news.load() - start;
    }
};

int g_have_device;

// One full round through the library; returns the global operator new calls
// made inside the library (threads = 1) or -1 where threads > 1 (not counted).
long long round_trip(unsigned threads, bool opencl) {
    model_mesh model;
    assert_int_equal(model_cube_sphere(4, &model), 0);
    iseam_mesh_desc d = model_desc(&model);
    iseam_build_options o;
    iseam_build_options_init(&o);
    o.filter = ISEAM_FILTER_BICUBIC;
    o.threads = threads;

    Watch watch;
    iseam_atlas* atlas = nullptr;
    assert_int_equal(iseam_atlas_build(&d, &o, &atlas), ISEAM_STATUS_OK);
    char* report = iseam_atlas_report_json(atlas);
    assert_non_null(report);
    void* bytes = nullptr;
    size_t size = 0;
    assert_int_equal(iseam_stitch_map_save_memory(iseam_atlas_stitch_map(atlas), &bytes, &size), ISEAM_STATUS_OK);
    iseam_stitch_map* loaded = nullptr;
    assert_int_equal(iseam_stitch_map_load_memory(bytes, size, &loaded), ISEAM_STATUS_OK);
    const long long news = watch.stop();

    // Random texels (the test's own memory, not watched).
    const uint32_t w = iseam_atlas_width(atlas), h = iseam_atlas_height(atlas);
    std::vector<float> pixels(size_t(w) * h * 3);
    uint64_t s = 7;
    for (float& v : pixels) v = float((s = s * 6364136223846793005ull + 1442695040888963407ull) >> 40) / float(1 << 24);
    std::vector<float> copy = pixels;
    iseam_image image = {};
    image.data = pixels.data();
    image.width = w;
    image.height = h;
    image.channels = 3;
    image.format = ISEAM_FORMAT_FLOAT32;
    // A MIP chain of it (its levels' memory is the test's, made before the watch).
    const uint32_t levels = iseam_mip_level_count(w, h) < 4 ? iseam_mip_level_count(w, h) : 4;
    std::vector<std::vector<float>> level_pixels(levels);
    std::vector<iseam_image> chain(levels);
    for (uint32_t l = 0; l < levels; ++l) {
        chain[l] = image;
        chain[l].width = w >> l ? w >> l : 1;
        chain[l].height = h >> l ? h >> l : 1;
        level_pixels[l] = l == 0 ? pixels : std::vector<float>(size_t(chain[l].width) * chain[l].height * 3);
        chain[l].data = level_pixels[l].data();
    }

    Watch watch2;
    assert_int_equal(iseam_stitch_map_apply_mip_chain(loaded, chain.data(), levels, nullptr), ISEAM_STATUS_OK);
    assert_int_equal(iseam_stitch_map_apply(loaded, 0, &image, nullptr), ISEAM_STATUS_OK);
    iseam_mesh_desc atlas_mesh;
    assert_int_equal(iseam_atlas_get_mesh(atlas, &atlas_mesh), ISEAM_STATUS_OK);
    iseam_seam_error_result err;
    assert_int_equal(iseam_seam_error(&atlas_mesh, &image, o.filter, nullptr, &err), ISEAM_STATUS_OK);
    const long long news2 = watch2.stop();
    assert_true(err.max_error == 0.0);

    if (opencl && g_have_device) {
        // The driver allocates as it likes: only the hook's balance is checked.
        iseam_runtime* rt = nullptr;
        iseam_device_map* dmap = nullptr;
        image.data = copy.data();
        assert_int_equal(iseam_runtime_create(nullptr, &rt), ISEAM_STATUS_OK);
        assert_int_equal(iseam_runtime_upload(rt, loaded, &dmap), ISEAM_STATUS_OK);
        assert_int_equal(iseam_runtime_apply(rt, dmap, 0, &image, nullptr), ISEAM_STATUS_OK);
        assert_memory_equal(copy.data(), pixels.data(), pixels.size() * sizeof(float));
        assert_int_equal(iseam_runtime_apply_mip_chain(rt, dmap, chain.data(), levels, nullptr), ISEAM_STATUS_OK);
        iseam_device_map_destroy(dmap);
        iseam_runtime_destroy(rt);
    }

    Watch watch3;
    iseam_stitch_map_destroy(loaded);
    iseam_atlas_destroy(atlas);
    // The two blobs are the hook's memory too, freed by iseam_free().
    assert_int_equal(live_blocks(), 2);
    iseam_free(bytes);
    iseam_free(report);
    assert_int_equal(live_blocks(), 0);
    const long long news3 = watch3.stop();
    model_free(&model);
    return threads == 1 ? news + news2 + news3 : -1;
}

void everything_balances_and_nothing_bypasses_the_hook(void**) {
    const long long before = g_allocs.load();
    const long long news = round_trip(1, true);
    std::printf("one build thread: %lld allocations through the hook, %lld global operator new calls\n",
                g_allocs.load() - before, news);
    assert_true(g_allocs.load() - before > 100);
    assert_int_equal(news, 0);
    assert_int_equal(live_blocks(), 0);
    assert_int_equal(g_live_bytes.load(), 0);

    round_trip(2, false);
    assert_int_equal(live_blocks(), 0);
    assert_int_equal(g_live_bytes.load(), 0);
}

void the_hook_changes_only_when_nothing_is_live(void**) {
    model_mesh model;
    assert_int_equal(model_torus(6, 4, &model), 0);
    iseam_mesh_desc d = model_desc(&model);
    iseam_atlas* atlas = nullptr;
    assert_int_equal(iseam_atlas_build(&d, nullptr, &atlas), ISEAM_STATUS_OK);
    assert_int_equal(iseam_set_allocator(nullptr, nullptr), ISEAM_STATUS_INVALID_ARGUMENT);
    assert_non_null(std::strstr(iseam_last_error(), "still in use"));
    assert_int_equal(iseam_set_allocator(counting_allocate, nullptr), ISEAM_STATUS_INVALID_ARGUMENT);
    iseam_atlas_destroy(atlas);
    model_free(&model);
    assert_int_equal(live_blocks(), 0);
    // Back to malloc/free and again to the hook: both allowed now.
    assert_int_equal(iseam_set_allocator(nullptr, nullptr), ISEAM_STATUS_OK);
    assert_int_equal(iseam_set_allocator(counting_allocate, counting_deallocate), ISEAM_STATUS_OK);
}

void a_failing_hook_gives_out_of_memory_and_leaks_nothing(void**) {
    model_mesh model;
    assert_int_equal(model_cube_sphere(2, &model), 0);
    iseam_mesh_desc d = model_desc(&model);
    iseam_build_options o;
    iseam_build_options_init(&o);
    o.threads = 1;
    // How many allocations a whole build makes, then fail at points across it.
    const long long start = g_allocs.load();
    iseam_atlas* atlas = nullptr;
    assert_int_equal(iseam_atlas_build(&d, &o, &atlas), ISEAM_STATUS_OK);
    const long long total = g_allocs.load() - start;
    iseam_atlas_destroy(atlas);
    int failures = 0;
    for (long long k = 0; k < total; k += 1 + k / 4) {
        atlas = nullptr;
        g_fail_at = g_allocs.load() + k;
        const iseam_status st = iseam_atlas_build(&d, &o, &atlas);
        g_fail_at = -1;
        if (st == ISEAM_STATUS_OK) {
            iseam_atlas_destroy(atlas);
            continue;
        }
        ++failures;
        assert_int_equal(st, ISEAM_STATUS_OUT_OF_MEMORY);
        assert_null(atlas);
        assert_int_equal(live_blocks(), 0);
    }
    std::printf("%lld allocations in a build; %d builds failed at one of them, each cleanly\n", total, failures);
    assert_true(failures > 10);
    model_free(&model);
}

}  // namespace

int main(void) {
    // First call into the library: the hook from the start.
    if (iseam_set_allocator(counting_allocate, counting_deallocate) != ISEAM_STATUS_OK) {
        std::fprintf(stderr, "iseam_set_allocator: %s\n", iseam_last_error());
        return 1;
    }
    size_t devices = 0;
    g_have_device = iseam_device_count(&devices) == ISEAM_STATUS_OK && devices > 0;
    if (!g_have_device) std::printf("no OpenCL device: the runtime round is skipped\n");
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(everything_balances_and_nothing_bypasses_the_hook),
        cmocka_unit_test(the_hook_changes_only_when_nothing_is_live),
        cmocka_unit_test(a_failing_hook_gives_out_of_memory_and_leaks_nothing),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
