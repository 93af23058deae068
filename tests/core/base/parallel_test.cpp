// The chunked parallel loop: every index visited once, in chunks whose
// boundaries do not depend on the thread count; an exception thrown by the body
// (as a failed allocation would) reaches the caller instead of terminating the
// process from inside the OpenMP region; and the thread count 0 stands for.
#include "core/base/parallel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <new>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace solidkit {
namespace {

TEST(ParallelChunks, VisitsEveryIndexOnce) {
    std::vector<std::atomic<int>> seen(10007);
    parallelChunks(seen.size(), 64, 4, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) seen[i].fetch_add(1);
    });
    for (size_t i = 0; i < seen.size(); ++i) ASSERT_EQ(seen[i].load(), 1) << "index " << i;
}

TEST(ParallelChunks, ExceptionInOneChunkReachesTheCaller) {
    for (int threads : {1, 2, 4, 8}) {
        try {
            parallelChunks(1000, 10, threads, [](size_t begin, size_t) {
                if (begin == 570) throw std::runtime_error("chunk 57 failed");
            });
            ADD_FAILURE() << "no exception with " << threads << " threads";
        } catch (const std::runtime_error& e) {
            EXPECT_STREQ(e.what(), "chunk 57 failed") << threads << " threads";
        }
    }
}

TEST(ParallelChunks, BadAllocArrivesAsItself) {
    EXPECT_THROW(parallelChunks(100, 1, 4, [](size_t begin, size_t) {
                     if (begin % 7 == 3) throw std::bad_alloc();
                 }),
                 std::bad_alloc);
}

// Several chunks throw: the lowest-numbered one's exception arrives, whatever
// the thread count, so the message a user sees does not depend on the schedule.
TEST(ParallelChunks, LowestFailingChunkWinsWhateverTheThreads) {
    for (int threads : {1, 3, 8}) {
        for (int run = 0; run < 20; ++run) {
            try {
                parallelChunks(400, 1, threads, [](size_t begin, size_t) {
                    if (begin >= 123 && begin % 2 == 1) throw std::runtime_error("chunk " + std::to_string(begin));
                });
                ADD_FAILURE() << "no exception with " << threads << " threads";
            } catch (const std::runtime_error& e) {
                ASSERT_STREQ(e.what(), "chunk 123") << threads << " threads, run " << run;
            }
        }
    }
}

// Every chunk before the failing one has run completely.
TEST(ParallelChunks, ChunksBeforeTheFailureRun) {
    std::vector<std::atomic<int>> done(200);
    EXPECT_THROW(parallelChunks(done.size(), 1, 4, [&](size_t begin, size_t) {
                     if (begin == 150) throw std::runtime_error("stop");
                     done[begin].store(1);
                 }),
                 std::runtime_error);
    for (size_t i = 0; i < 150; ++i) ASSERT_EQ(done[i].load(), 1) << "chunk " << i;
}

// The chunks of [0, n) for `chunk`, by definition: [k·chunk, min(n, (k+1)·chunk)).
std::vector<std::pair<size_t, size_t>> expectedChunks(size_t n, size_t chunk) {
    std::vector<std::pair<size_t, size_t>> out;
    for (size_t begin = 0; begin < n; begin += chunk) out.emplace_back(begin, std::min(n, begin + chunk));
    return out;
}

// The chunks parallelChunks hands out, in index order (one slot per chunk, so
// the record does not depend on the schedule).
std::vector<std::pair<size_t, size_t>> chunksSeen(size_t n, size_t chunk, int threads) {
    std::mutex mutex;
    std::vector<std::pair<size_t, size_t>> seen;
    parallelChunks(n, chunk, threads, [&](size_t begin, size_t end) {
        const std::lock_guard<std::mutex> lock(mutex);
        seen.emplace_back(begin, end);
    });
    std::sort(seen.begin(), seen.end());
    return seen;
}

TEST(ParallelChunks, EmptyRangeCallsNothing) {
    for (int threads : {1, 4}) {
        std::atomic<int> calls{0};
        parallelChunks(0, 16, threads, [&](size_t, size_t) { calls.fetch_add(1); });
        EXPECT_EQ(calls.load(), 0) << threads << " threads";
    }
}

// Fewer items than a chunk, or exactly one chunk's worth: a single call over all of them.
TEST(ParallelChunks, AtMostOneChunkIsOneCall) {
    for (int threads : {1, 4}) {
        EXPECT_EQ(chunksSeen(5, 64, threads), (std::vector<std::pair<size_t, size_t>>{{0, 5}})) << threads;
        EXPECT_EQ(chunksSeen(64, 64, threads), (std::vector<std::pair<size_t, size_t>>{{0, 64}})) << threads;
        EXPECT_EQ(chunksSeen(1, 1, threads), (std::vector<std::pair<size_t, size_t>>{{0, 1}})) << threads;
    }
}

// The chunk boundaries are those of the definition (consecutive, `chunk` items
// each, the last one shorter), whatever the thread count.
TEST(ParallelChunks, ChunkBoundariesDoNotDependOnTheThreads) {
    for (const auto& [n, chunk] : std::vector<std::pair<size_t, size_t>>{{1000, 1}, {1000, 7}, {1001, 10}, {65, 64}}) {
        const auto expected = expectedChunks(n, chunk);
        for (int threads : {1, 2, 3, 8})
            EXPECT_EQ(chunksSeen(n, chunk, threads), expected) << "n " << n << ", chunk " << chunk << ", " << threads
                                                               << " threads";
    }
}

// A chunk size of 0 still covers every index exactly once.
TEST(ParallelChunks, ChunkZeroStillVisitsEveryIndexOnce) {
    std::vector<std::atomic<int>> seen(100);
    parallelChunks(seen.size(), 0, 4, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) seen[i].fetch_add(1);
    });
    for (size_t i = 0; i < seen.size(); ++i) ASSERT_EQ(seen[i].load(), 1) << "index " << i;
}

TEST(ResolveThreads, PositiveCountsAreKept) {
    for (int threads : {1, 2, 3, 64, 1000}) EXPECT_EQ(resolveThreads(threads), threads);
}

// 0 is one thread per core: at least one, and no more than the machine has.
TEST(ResolveThreads, ZeroIsOnePerCore) {
    const int cores = resolveThreads(0);
    EXPECT_GE(cores, 1);
    const unsigned hardware = std::thread::hardware_concurrency();
    if (hardware > 0) {
        EXPECT_LE(cores, static_cast<int>(hardware));
    }
    EXPECT_EQ(resolveThreads(0), cores);
}


// In rounds: every index once, the rounds' counts rising to n on the calling
// thread; without `after`, one pass and no call.
TEST(ParallelRounds, VisitsEveryIndexOnceAndCountsTheRounds) {
    for (int threads : {1, 2}) {
        std::vector<int> seen(1000, 0);
        std::vector<size_t> done;
        parallelRounds(seen.size(), 7, threads, [&](size_t b, size_t e) {
            for (size_t i = b; i < e; ++i) ++seen[i];
        }, [&done](size_t d) { done.push_back(d); });
        EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), 1000) << threads;
        EXPECT_EQ(done.size(), 16u);
        EXPECT_TRUE(std::is_sorted(done.begin(), done.end()));
        EXPECT_EQ(done.back(), 1000u);
    }
    std::vector<int> seen(10, 0);
    parallelRounds(seen.size(), 1, 2, [&](size_t b, size_t e) {
        for (size_t i = b; i < e; ++i) ++seen[i];
    }, {});
    EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), 10);
}

// The lowest failing index, whatever the threads and the chunks, against a
// plain scan of the same seeded sets; none at all gives n.
TEST(ParallelFindFirst, TheLowestFailingIndexOnAnyThreadCount) {
    std::mt19937 rng(3);
    for (int trial = 0; trial < 200; ++trial) {
        const size_t n = rng() % 5000;
        std::vector<char> bad(n, 0);
        const size_t failures = rng() % 4;
        for (size_t k = 0; k < failures && n > 0; ++k) bad[rng() % n] = 1;
        const size_t expected = static_cast<size_t>(std::find(bad.begin(), bad.end(), 1) - bad.begin());
        for (const int threads : {1, 2, 5})
            for (const size_t chunk : {1, 7, 64, 100000}) {
                const size_t got = parallelFindFirst(n, chunk, threads, [&](size_t b, size_t e) {
                    while (b < e && !bad[b]) ++b;
                    return b;
                });
                ASSERT_EQ(got, expected) << "n " << n << ", " << threads << " threads, chunks of " << chunk;
            }
    }
}

}  // namespace
}  // namespace solidkit
