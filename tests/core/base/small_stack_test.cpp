// SmallStack: last in, first out across the inline part and the heap spill,
// including pushes after pops at the boundary between them.
#include "core/base/small_stack.h"

#include <gtest/gtest.h>

#include <vector>

namespace solidkit {
namespace {

TEST(SmallStack, LastInFirstOutAcrossTheSpill) {
    SmallStack<int, 4> stack;
    int v = -1;
    EXPECT_FALSE(stack.pop(v));
    for (int i = 0; i < 10; ++i) stack.push(i);  // 4 inline, 6 spilled
    for (int i = 9; i >= 0; --i) {
        ASSERT_TRUE(stack.pop(v));
        EXPECT_EQ(v, i);
    }
    EXPECT_FALSE(stack.pop(v));
}

TEST(SmallStack, MixedPushesAndPopsMatchAVector) {
    SmallStack<int, 3> stack;
    std::vector<int> reference;
    int next = 0;
    // A fixed pattern that crosses the inline capacity in both directions.
    for (int step = 0; step < 200; ++step) {
        const bool push = (step * 7 % 11) < 6 || reference.empty();
        if (push) {
            stack.push(next);
            reference.push_back(next++);
        } else {
            int v = -1;
            ASSERT_TRUE(stack.pop(v));
            EXPECT_EQ(v, reference.back());
            reference.pop_back();
        }
    }
    stack.clear();
    int v = -1;
    EXPECT_FALSE(stack.pop(v));
}

}  // namespace
}  // namespace solidkit
