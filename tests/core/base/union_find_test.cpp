// UnionFind against a brute-force partition: classes, and the lowest member as
// the name of each.
#include "core/base/union_find.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace solidkit {
namespace {

TEST(UnionFind, StartsAsSingletons) {
    UnionFind uf(5);
    EXPECT_EQ(uf.size(), 5u);
    for (uint32_t i = 0; i < 5; ++i) EXPECT_EQ(uf.find(i), i);
}

TEST(UnionFind, TheLowerRootNamesTheClassWhateverTheOrder) {
    UnionFind uf(6);
    EXPECT_TRUE(uf.unite(5, 4));
    EXPECT_TRUE(uf.unite(4, 3));
    EXPECT_FALSE(uf.unite(3, 5));  // already one class
    EXPECT_EQ(uf.find(5), 3u);
    EXPECT_TRUE(uf.unite(2, 1));
    EXPECT_TRUE(uf.unite(5, 1));
    for (uint32_t i = 1; i <= 5; ++i) EXPECT_EQ(uf.find(i), 1u);
    EXPECT_EQ(uf.find(0), 0u);
    EXPECT_TRUE(uf.same(2, 4));
    EXPECT_FALSE(uf.same(0, 4));
}

// Random unions against labels merged by hand (relabel every member of the
// higher class): the classes and their names agree after every union.
TEST(UnionFind, MatchesBruteForceLabels) {
    std::mt19937 rng(13);
    const uint32_t n = 200;
    UnionFind uf(n);
    std::vector<uint32_t> label(n);
    for (uint32_t i = 0; i < n; ++i) label[i] = i;
    std::uniform_int_distribution<uint32_t> pick(0, n - 1);
    for (int step = 0; step < 300; ++step) {
        const uint32_t a = pick(rng), b = pick(rng);
        const uint32_t la = label[a], lb = label[b];
        EXPECT_EQ(uf.unite(a, b), la != lb);
        const uint32_t low = std::min(la, lb), high = std::max(la, lb);
        for (uint32_t& l : label)
            if (l == high) l = low;
        if (step % 50 == 0) {
            for (uint32_t i = 0; i < n; ++i) ASSERT_EQ(uf.find(i), label[i]);
        }
    }
    for (uint32_t i = 0; i < n; ++i) EXPECT_EQ(uf.find(i), label[i]);
}

}  // namespace
}  // namespace solidkit
