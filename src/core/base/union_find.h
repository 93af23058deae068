// Union-find (disjoint sets) over 0..n-1, for the groupings the checks make:
// connected components, fans of corners around a vertex, corners of a solid
// that are one point.
//
// find() halves paths (every node on the way is pointed at its grandparent);
// unite() makes the lower of the two roots the root of both, so a class is
// always named by its lowest member, whatever order the unions came in. That
// keeps every numbering derived from the roots deterministic. Without union by
// rank a find is O(log n) amortised, which the meshes here never notice.
#pragma once

#include <cstddef>
#include <cstdint>
#include <numeric>
#include <vector>

namespace solidkit {

class UnionFind {
public:
    explicit UnionFind(size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), uint32_t{0}); }

    // The lowest member of x's class.
    uint32_t find(uint32_t x) {
        while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
        return x;
    }
    // Joins the classes of a and b; true when they were apart.
    bool unite(uint32_t a, uint32_t b) {
        a = find(a);
        b = find(b);
        if (a == b) return false;
        if (a < b) {
            parent_[b] = a;
        } else {
            parent_[a] = b;
        }
        return true;
    }
    bool same(uint32_t a, uint32_t b) { return find(a) == find(b); }
    size_t size() const { return parent_.size(); }

private:
    std::vector<uint32_t> parent_;
};

}  // namespace solidkit
