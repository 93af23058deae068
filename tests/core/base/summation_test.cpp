// CompensatedSum against sums whose exact value is known: cancellation that a
// plain double sum loses entirely, and many small terms beside a large one.
#include "core/base/summation.h"

#include <gtest/gtest.h>

#include <vector>

namespace solidkit {
namespace {

TEST(CompensatedSum, KeepsWhatCancellationLoses) {
    // 1e16 + 1 rounds to 1e16 in double, so a plain sum gives 0; the exact sum is 2.
    const std::vector<double> terms{1e16, 1.0, -1e16, 1.0};
    double plain = 0;
    CompensatedSum sum;
    for (double x : terms) plain += x, sum.add(x);
    EXPECT_EQ(plain, 1.0);
    EXPECT_EQ(sum.value(), 2.0);
}

TEST(CompensatedSum, ManySmallTermsBesideALargeOne) {
    // 1 + 10^6 × 2^-60: every small term is below half an ulp of 1 and vanishes
    // from a plain sum; their total 10^6 · 2^-60 is exactly representable.
    CompensatedSum sum;
    double plain = 1.0;
    sum.add(1.0);
    for (int i = 0; i < 1000000; ++i) plain += 0x1p-60, sum.add(0x1p-60);
    EXPECT_EQ(plain, 1.0);
    EXPECT_EQ(sum.value(), 1.0 + 1000000 * 0x1p-60);
}

}  // namespace
}  // namespace solidkit
