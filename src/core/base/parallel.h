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

// parallelChunks in rounds, for a progress display: with `after` given, [0, n)
// runs in `rounds` consecutive ranges, each split as parallelChunks splits
// it, and after(done) is called on the calling thread once each range has
// run (`done` the items run so far); without it, in one range. `body` gets
// indices of [0, n) as parallelChunks gives them.
void parallelRounds(size_t n, size_t chunk, int threads, const std::function<void(size_t begin, size_t end)>& body,
                    const std::function<void(size_t done)>& after, size_t rounds = 16);

// The lowest index of [0, n) that fails a check, or n when none does:
// first_in(begin, end) returns the first failing index of [begin, end), or
// end; [0, n) goes to it in chunks of `chunk` on up to `threads` threads
// (chunks after a failure found are skipped). The same answer on any count.
size_t parallelFindFirst(size_t n, size_t chunk, int threads, const std::function<size_t(size_t begin, size_t end)>& first_in);

// The number of threads `threads` stands for (0: one per core, or what
// setDefaultThreads gave; always >= 1).
int resolveThreads(int threads);

// What a thread count of 0 stands for from now on: `threads` (>= 1), or one
// per core again (0). For the front end, once at start-up (solidkit batch
// gives each job its share of the cores this way); not thread-safe.
void setDefaultThreads(int threads);

}  // namespace solidkit
