// Compressed rows (CSR): n rows of items stored back to back, row r being
// items[offsets[r] .. offsets[r + 1]). Built in the usual three steps: count
// each row's items, turn the counts into offsets by a prefix sum, then place
// every item at its row's next free slot.
//
// buildCsr takes the items as a generator, a function that calls emit(row,
// item) for each item; it is called twice (once to count, once to fill) and
// must emit the same items in the same order both times. Within a row the
// items keep the order they were emitted in, so the result is deterministic
// and a stable counting sort by row.
#pragma once

#include <cassert>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace solidkit {

template <class T, class Offset = size_t>
struct Csr {
    std::vector<Offset> offsets{0};  // rows() + 1 entries, offsets[0] == 0
    std::vector<T> items;

    size_t rows() const { return offsets.size() - 1; }
    size_t rowSize(size_t r) const { return offsets[r + 1] - offsets[r]; }
    std::span<const T> row(size_t r) const { return {items.data() + offsets[r], rowSize(r)}; }
    std::span<T> row(size_t r) { return {items.data() + offsets[r], rowSize(r)}; }
};

// Rows 0..rows-1 of what `generate(emit)` emits; every row given to emit must
// be below `rows`.
template <class T, class Offset = size_t, class Generate>
Csr<T, Offset> buildCsr(size_t rows, Generate&& generate) {
    Csr<T, Offset> out;
    out.offsets.assign(rows + 1, 0);
    generate([&](size_t row, const T&) {
        assert(row < rows);
        ++out.offsets[row + 1];
    });
    for (size_t r = 0; r < rows; ++r) out.offsets[r + 1] += out.offsets[r];
    out.items.resize(out.offsets[rows]);
    std::vector<Offset> fill(out.offsets.begin(), out.offsets.end() - 1);
    generate([&](size_t row, const T& item) { out.items[fill[row]++] = item; });
    return out;
}

}  // namespace solidkit
