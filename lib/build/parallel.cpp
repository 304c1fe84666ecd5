// The build's thread pool.
#include "build/parallel.hpp"
#include "function_ref.hpp"
#include "memory.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

namespace iseam {

unsigned thread_count(unsigned threads) {
    if (threads) return threads;
    const unsigned hw = std::thread::hardware_concurrency();
    return hw ? hw : 1;
}

size_t chunk_count(size_t n, size_t grain, unsigned threads) {
    if (n == 0) return 0;
    const size_t by_grain = (n + grain - 1) / std::max<size_t>(grain, 1);
    return std::min(n, std::max(by_grain, size_t(4) * threads));
}

void parallel_chunks(size_t n, size_t chunks, unsigned threads,
                     FunctionRef<void(size_t, size_t, size_t)> body,
                     FunctionRef<void(size_t, size_t)> tick) {
    if (n == 0 || chunks == 0) return;
    chunks = std::min(chunks, n);
    auto range = [&](size_t c, size_t& b, size_t& e) {
        b = n * c / chunks;
        e = n * (c + 1) / chunks;
    };
    std::atomic<size_t> next{0}, done{0};
    std::atomic<bool> stop{false};
    std::mutex error_mutex;
    std::exception_ptr error;
    size_t error_chunk = SIZE_MAX;
    auto fail = [&](size_t chunk) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (chunk < error_chunk) error_chunk = chunk, error = std::current_exception();
        stop = true;
    };
    auto work = [&](bool caller) {
        for (;;) {
            if (stop) return;
            const size_t c = next++;
            if (c >= chunks) return;
            size_t b, e;
            range(c, b, e);
            try {
                body(c, b, e);
            } catch (...) {
                fail(c);
                return;
            }
            const size_t d = ++done;
            if (caller && tick) {
                try {
                    tick(d, chunks);
                } catch (...) {
                    fail(c);
                    return;
                }
            }
        }
    };
    const unsigned extra = unsigned(std::min<size_t>(chunks, std::max(1u, threads))) - 1;
    vector<std::thread> pool;
    pool.reserve(extra);
    try {
        for (unsigned t = 0; t < extra; ++t) pool.emplace_back(work, false);
    } catch (...) {
        // No more threads to be had: the ones started and the caller finish the work.
    }
    work(true);
    for (std::thread& t : pool) t.join();
    if (error) std::rethrow_exception(error);
}

}  // namespace iseam
