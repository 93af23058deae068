#include "core/parallel.h"

#include <algorithm>
#include <thread>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace solidkit {

int resolveThreads(int threads) {
    if (threads > 0) return threads;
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
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 1) num_threads(t) if (t > 1 && chunks > 1)
#endif
    for (long long c = 0; c < chunks; ++c) {
        const size_t begin = static_cast<size_t>(c) * chunk;
        body(begin, std::min(n, begin + chunk));
    }
    (void)t;
}

}  // namespace solidkit
