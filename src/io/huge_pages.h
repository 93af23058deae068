// Internal to src/io: large buffers a reader fills once (a file's bytes, the
// arrays it parses them into) asked to be backed by transparent huge pages.
// Filling 100 MB in 4 KiB pages takes 25,000 page faults, a quarter of an OBJ
// read by perf; in 2 MiB pages it takes 50. Advice only: the kernel may say
// no (THP off, or no huge page free) and nothing changes but the time.
#pragma once

#include <cstddef>
#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace solidkit::io::detail {

// Advises the whole pages inside [p, p + bytes) to be huge; buffers below a
// few MiB are left alone (a huge page is 2 MiB).
inline void adviseHugePages(const void* p, size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    constexpr size_t kPage = 4096, kWorth = size_t{4} << 20;
    if (bytes < kWorth) return;
    const auto begin = (reinterpret_cast<uintptr_t>(p) + kPage - 1) & ~uintptr_t{kPage - 1};
    const auto end = (reinterpret_cast<uintptr_t>(p) + bytes) & ~uintptr_t{kPage - 1};
    if (end > begin) (void)madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
    (void)p;
    (void)bytes;
#endif
}

// Reserves `n` elements in `v` and advises them huge.
template <class Vector>
void reserveHuge(Vector& v, size_t n) {
    v.reserve(n);
    adviseHugePages(v.data(), v.capacity() * sizeof(typename Vector::value_type));
}

}  // namespace solidkit::io::detail
