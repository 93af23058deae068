// buildCsr: offsets from the counts, rows in the order their items were emitted.
#include "core/base/csr.h"

#include <gtest/gtest.h>

#include <random>
#include <utility>

namespace solidkit {
namespace {

TEST(Csr, RowsKeepTheEmittedOrder) {
    const std::vector<std::pair<size_t, int>> items = {{2, 10}, {0, 11}, {2, 12}, {3, 13}, {0, 14}, {2, 15}};
    const Csr<int> csr = buildCsr<int>(5, [&](auto&& emit) {
        for (const auto& [row, item] : items) emit(row, item);
    });
    ASSERT_EQ(csr.rows(), 5u);
    EXPECT_EQ(csr.offsets, (std::vector<size_t>{0, 2, 2, 5, 6, 6}));
    EXPECT_EQ(csr.items, (std::vector<int>{11, 14, 10, 12, 15, 13}));
    EXPECT_EQ(csr.rowSize(1), 0u);
    EXPECT_EQ(std::vector<int>(csr.row(2).begin(), csr.row(2).end()), (std::vector<int>{10, 12, 15}));
    EXPECT_TRUE(csr.row(4).empty());
}

TEST(Csr, EmptyInputs) {
    const Csr<int> none = buildCsr<int>(0, [](auto&&) {});
    EXPECT_EQ(none.rows(), 0u);
    EXPECT_EQ(none.offsets, (std::vector<size_t>{0}));
    const Csr<int> empty_rows = buildCsr<int>(3, [](auto&&) {});
    EXPECT_EQ(empty_rows.offsets, (std::vector<size_t>{0, 0, 0, 0}));
    EXPECT_TRUE(empty_rows.items.empty());
}

// Against a vector of rows filled one push_back at a time.
TEST(Csr, MatchesRowsOfVectors) {
    std::mt19937 rng(7);
    std::uniform_int_distribution<size_t> row_of(0, 49);
    std::vector<std::pair<size_t, uint32_t>> items;
    for (uint32_t i = 0; i < 1000; ++i) items.push_back({row_of(rng), i});
    std::vector<std::vector<uint32_t>> rows(50);
    for (const auto& [r, i] : items) rows[r].push_back(i);
    const Csr<uint32_t> csr = buildCsr<uint32_t>(50, [&](auto&& emit) {
        for (const auto& [r, i] : items) emit(r, i);
    });
    for (size_t r = 0; r < 50; ++r) EXPECT_EQ(std::vector<uint32_t>(csr.row(r).begin(), csr.row(r).end()), rows[r]) << r;
}

}  // namespace
}  // namespace solidkit
