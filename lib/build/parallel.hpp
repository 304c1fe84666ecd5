// The build's thread pool (DESIGN §1: deterministic whatever the thread count).
// Work is split into contiguous chunks of an index range; each chunk writes
// only its own outputs, and callers combine chunk results in chunk order, so
// the result does not depend on which thread ran which chunk. A chunk builds
// its output in a local and moves it into its slot once, at the end: slots of
// neighbouring chunks share cache lines, and the threads run neighbouring
// chunks, so growing a vector or a count in place in its slot makes the cores
// fight over those lines at every write (false sharing; on 2 cores the term
// expansion of the adaptive stitch map ran slower than on one).
#pragma once

#include "function_ref.hpp"

#include <cstddef>

namespace iseam {

// Threads to use for a request of `threads` (0: all hardware threads).
unsigned thread_count(unsigned threads);

// Calls body(chunk, begin, end) for the chunks [begin, end) of [0, n): `chunks`
// of them, about equal, in any order, on up to `threads` threads (the calling
// thread included). After each chunk the calling thread runs tick(done, chunks)
// (progress and cancellation: it may throw). The first exception, of the
// lowest chunk that threw (tick's counts as the caller's), is rethrown after
// every thread has stopped; chunks not started by then are skipped.
void parallel_chunks(size_t n, size_t chunks, unsigned threads,
                     FunctionRef<void(size_t chunk, size_t begin, size_t end)> body,
                     FunctionRef<void(size_t done, size_t chunks)> tick = {});

// Chunks for n items of about `grain` items each, at least 4 per thread so
// that uneven chunks even out, and at most n.
size_t chunk_count(size_t n, size_t grain, unsigned threads);

}  // namespace iseam
