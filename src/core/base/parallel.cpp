// Chunked parallel loop over OpenMP.
//
// An exception must not leave an OpenMP region (it calls std::terminate), so
// every chunk runs inside a try block. The exception of the lowest-numbered
// chunk that threw is kept and rethrown once the loop is done; chunks numbered
// above it are skipped, chunks below it still run. Chunks are handed out in
// increasing order, so which exception arrives does not depend on the thread
// count or the schedule.
#include "core/base/parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace solidkit {

namespace {
int g_default_threads = 0;  // 0: one per core
}  // namespace

void setDefaultThreads(int threads) { g_default_threads = std::max(0, threads); }

int resolveThreads(int threads) {
    if (threads > 0) return threads;
    if (g_default_threads > 0) return g_default_threads;
#ifdef _OPENMP
    return std::max(1, omp_get_num_procs());
#else
    return std::max(1u, std::thread::hardware_concurrency());
#endif
}

void parallelChunks(size_t n, size_t chunk, int threads, const std::function<void(size_t, size_t)>& body) {
    chunk = std::max<size_t>(1, chunk);
    const auto chunks = static_cast<long long>((n + chunk - 1) / chunk);
    const int t = resolveThreads(threads);
    std::atomic<long long> first_failed{chunks};  // lowest chunk that threw so far
    std::exception_ptr failure;
    std::mutex failure_mutex;
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 1) num_threads(t) if (t > 1 && chunks > 1)
#endif
    for (long long c = 0; c < chunks; ++c) {
        if (c > first_failed.load(std::memory_order_relaxed)) continue;
        const size_t begin = static_cast<size_t>(c) * chunk;
        try {
            body(begin, std::min(n, begin + chunk));
        } catch (...) {
            const std::lock_guard<std::mutex> lock(failure_mutex);
            if (c < first_failed.load(std::memory_order_relaxed)) {
                first_failed.store(c, std::memory_order_relaxed);
                failure = std::current_exception();
            }
        }
    }
    (void)t;
    if (failure) std::rethrow_exception(failure);
}

size_t parallelFindFirst(size_t n, size_t chunk, int threads, const std::function<size_t(size_t, size_t)>& first_in) {
    std::atomic<size_t> first{n};
    parallelChunks(n, chunk, threads, [&](size_t begin, size_t end) {
        if (begin > first.load(std::memory_order_relaxed)) return;  // no index here can be lower
        const size_t found = first_in(begin, end);
        if (found >= end) return;
        for (size_t seen = first.load(std::memory_order_relaxed); found < seen && !first.compare_exchange_weak(seen, found);) {
        }
    });
    return first.load();
}

void parallelRounds(size_t n, size_t chunk, int threads, const std::function<void(size_t, size_t)>& body,
                    const std::function<void(size_t)>& after, size_t rounds) {
    const size_t round = after ? std::max<size_t>(1, (n + rounds - 1) / std::max<size_t>(1, rounds)) : std::max<size_t>(1, n);
    for (size_t first = 0; first < n; first += round) {
        const size_t last = std::min(n, first + round);
        parallelChunks(last - first, chunk, threads, [&](size_t begin, size_t end) { body(first + begin, first + end); });
        if (after) after(last);
    }
}

}  // namespace solidkit
