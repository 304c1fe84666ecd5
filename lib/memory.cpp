#include "memory.hpp"

#include "error.hpp"

#include <atomic>
#include <cstdlib>

namespace iseam {
namespace {

alignas(64) std::atomic<iseam_allocate_fn> g_allocate{nullptr};      // NULL: std::malloc
std::atomic<iseam_deallocate_fn> g_deallocate{nullptr};  // NULL: std::free
// Blocks allocated and not yet freed: the hook may change only at zero, so
// that no block is freed by another allocator than the one that made it.
// Counted in stripes, each on a cache line of its own and taken by threads in
// turn, because one shared counter (on the hooks' line, too) made every
// allocation of the parallel stages wait on the others' (9% of a build with
// many small charts). Only the sum means anything: a block may be freed by
// another thread than the one that allocated it.
constexpr unsigned kStripes = 64;
struct alignas(64) Stripe {
    std::atomic<long long> n{0};
};
Stripe g_live[kStripes];
std::atomic<unsigned> g_next_stripe{0};

std::atomic<long long>& my_stripe() {
    thread_local const unsigned k = g_next_stripe.fetch_add(1, std::memory_order_relaxed) % kStripes;
    return g_live[k].n;
}

long long live_blocks() {
    long long n = 0;
    for (const Stripe& s : g_live) n += s.n.load();
    return n;
}

}  // namespace

void* allocate(size_t bytes) {
    if (bytes == 0) bytes = 1;  // malloc(0) may return NULL
    const iseam_allocate_fn hook = g_allocate.load(std::memory_order_acquire);
    void* p = hook ? hook(bytes) : std::malloc(bytes);
    if (!p) throw std::bad_alloc();
    my_stripe().fetch_add(1, std::memory_order_relaxed);
    return p;
}

void deallocate(void* p) noexcept {
    if (!p) return;
    my_stripe().fetch_sub(1, std::memory_order_relaxed);
    const iseam_deallocate_fn hook = g_deallocate.load(std::memory_order_acquire);
    if (hook)
        hook(p);
    else
        std::free(p);
}

}  // namespace iseam

using namespace iseam;

extern "C" iseam_status iseam_set_allocator(iseam_allocate_fn allocate_fn, iseam_deallocate_fn deallocate_fn) {
    return guarded([&] {
        ISEAM_CHECK((allocate_fn == nullptr) == (deallocate_fn == nullptr), ISEAM_STATUS_INVALID_ARGUMENT,
                    "iseam_set_allocator: give both functions, or both NULL for malloc and free");
        const long long live = live_blocks();
        ISEAM_CHECK(live == 0, ISEAM_STATUS_INVALID_ARGUMENT,
                    "iseam_set_allocator: %lld blocks of the current allocator are still in use (destroy every "
                    "handle and free every blob first, or set the allocator before the first other call)",
                    live);
        g_allocate.store(allocate_fn, std::memory_order_release);
        g_deallocate.store(deallocate_fn, std::memory_order_release);
    });
}
