// The chunked parallel loop: every index visited once, and an exception thrown
// by the body (as a failed allocation would) reaches the caller instead of
// terminating the process from inside the OpenMP region.
#include "core/base/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <new>
#include <stdexcept>
#include <string>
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

}  // namespace
}  // namespace solidkit
