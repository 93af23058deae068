// A LIFO stack that holds its first N entries inline (no allocation for the
// shallow stacks of tree traversals) and spills deeper ones to the heap, so a
// degenerate, very deep tree is slower, never wrong.
#pragma once

#include <cstddef>
#include <vector>

namespace solidkit {

template <class T, size_t N>
class SmallStack {
public:
    void push(const T& value) {
        if (top_ < N) {
            local_[top_++] = value;
        } else {
            spill_.push_back(value);
        }
    }
    // Takes the last entry pushed into `value`; false when empty.
    bool pop(T& value) {
        if (!spill_.empty()) {
            value = spill_.back();
            spill_.pop_back();
            return true;
        }
        if (top_ == 0) return false;
        value = local_[--top_];
        return true;
    }

    void clear() {
        top_ = 0;
        spill_.clear();
    }

private:
    T local_[N];
    size_t top_ = 0;
    std::vector<T> spill_;
};

}  // namespace solidkit
