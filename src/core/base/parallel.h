// Data parallelism for the core: the one place that knows about threads
// (OpenMP inside parallel.cpp; docs/conventions.md, "Layers", allows the
// threading library to the core, never in a header).
#pragma once

#include <cstddef>
#include <functional>

namespace solidkit {

// Calls body(begin, end) on consecutive chunks of [0, n), at most `chunk` items
// each, on up to `threads` threads (0: one per core). Every index is in exactly
// one chunk. Results must go to per-index slots, so that they never depend on
// the thread count or the schedule.
// Throws: when body throws, the exception of the lowest-numbered chunk that
// threw is rethrown here after the loop (whatever the thread count); chunks
// after that one may or may not have run, every chunk before it has run fully.
void parallelChunks(size_t n, size_t chunk, int threads, const std::function<void(size_t begin, size_t end)>& body);

// The number of threads `threads` stands for (0: one per core, or what
// setDefaultThreads gave; always >= 1).
int resolveThreads(int threads);

// What a thread count of 0 stands for from now on: `threads` (>= 1), or one
// per core again (0). For the front end, once at start-up (solidkit batch
// gives each job its share of the cores this way); not thread-safe.
void setDefaultThreads(int threads);

}  // namespace solidkit
