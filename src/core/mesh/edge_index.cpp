// The edge index as sorted edge uses: each triangle contributes its three
// corner pairs (after welding), pairs of equal corners dropped. Sorting them
// stably by (lo, hi) puts every edge's uses side by side in triangle order:
// for a weld's ids, a counting sort by lo and then each vertex's short run by
// hi; for any other uint32 ids, an LSD radix sort, 16 bits a pass. One pass
// over the sorted uses makes the edges. Everything asked of the index afterwards (links, pieces, loops,
// fans) is one more pass over the edges. Deterministic.
#include "core/mesh/edge_index.h"

#include <algorithm>
#include <cassert>

#include "core/base/error.h"
#include "core/base/union_find.h"

namespace solidkit {
namespace {

// A use with its edge's ends.
struct Pending {
    uint32_t lo, hi;
    EdgeUse use;
};

// Stable LSD radix sort of `items` by (lo, hi).
void radixSort(std::vector<Pending>& items) {
    std::vector<Pending> buffer(items.size());
    std::vector<size_t> count(size_t{1} << 16);
    for (int pass = 0; pass < 4; ++pass) {
        const int shift = (pass % 2) * 16;
        auto digit = [&](const Pending& p) { return static_cast<size_t>(((pass < 2 ? p.hi : p.lo) >> shift) & 0xFFFF); };
        std::fill(count.begin(), count.end(), 0);
        for (const Pending& p : items) ++count[digit(p)];
        if (!items.empty() && count[digit(items[0])] == items.size()) continue;  // one digit: nothing moves
        size_t sum = 0;
        for (size_t& c : count) {
            const size_t here = c;
            c = sum;
            sum += here;
        }
        for (const Pending& p : items) buffer[count[digit(p)]++] = p;
        items.swap(buffer);
    }
}

// Stable sort of one vertex's run: insertion sort for the few items at most
// vertices (no allocation), stable_sort for the rare long run.
template <class T, class Less>
void sortRun(std::span<T> row, Less less) {
    if (row.size() > 32) {
        std::stable_sort(row.begin(), row.end(), less);
        return;
    }
    for (size_t i = 1; i < row.size(); ++i)
        for (size_t j = i; j > 0 && less(row[j], row[j - 1]); --j) std::swap(row[j], row[j - 1]);
}

}  // namespace

void EdgeIndex::requireVertexIds() const {
    if (!ids_below_count_)
        throw Error(Errc::Internal, "edge index: a welded id is not below the vertex count; per-vertex facts need a weld's ids");
}

EdgeIndex::EdgeIndex(std::span<const Triangle> triangles, std::span<const uint32_t> representative)
    : vertex_count_(representative.size()) {
    welded_.resize(triangles.size());
    for (size_t t = 0; t < triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) {
            welded_[t][k] = representative[triangles[t][k]];
            ids_below_count_ = ids_below_count_ && welded_[t][k] < vertex_count_;
        }

    // Every corner pair of distinct welded ids, emitted in triangle order.
    const auto forEachUse = [&](auto&& emit) {
        for (size_t t = 0; t < welded_.size(); ++t) {
            const Triangle& v = welded_[t];
            for (uint8_t k = 0; k < 3; ++k) {
                const auto n = static_cast<uint8_t>((k + 1) % 3);
                if (v[k] == v[n]) continue;  // between welded corners: not an edge
                const bool forward = v[k] < v[n];
                const uint32_t lo = forward ? v[k] : v[n], hi = forward ? v[n] : v[k];
                emit(lo, Pending{lo, hi, EdgeUse{static_cast<uint32_t>(t), forward ? k : n, forward ? n : k, forward}});
            }
        }
    };
    std::vector<Pending> pending;
    if (ids_below_count_) {
        // note: the uses go straight into their rows by lo (no list of them first).
        Csr<Pending> rows = buildCsr<Pending>(vertex_count_, forEachUse);
        for (size_t v = 0; v < vertex_count_; ++v)
            sortRun(rows.row(v), [](const Pending& a, const Pending& b) { return a.hi < b.hi; });
        pending.swap(rows.items);
    } else {
        pending.reserve(3 * welded_.size());
        forEachUse([&](uint32_t, const Pending& p) { pending.push_back(p); });
        radixSort(pending);
    }

    uses_.offsets.reserve(pending.size() / 2 + 2);
    uses_.offsets.assign(1, 0);
    uses_.items.reserve(pending.size());
    edges_.reserve(pending.size() / 2 + 1);
    for (size_t i = 0; i < pending.size();) {
        IndexedEdge e;
        e.lo = pending[i].lo;
        e.hi = pending[i].hi;
        for (; i < pending.size() && pending[i].lo == e.lo && pending[i].hi == e.hi; ++i) {
            uses_.items.push_back(pending[i].use);
            ++e.uses;
            e.forward += pending[i].use.forward;
        }
        edges_.push_back(e);
        uses_.offsets.push_back(uses_.items.size());
    }
}

size_t EdgeIndex::find(uint32_t a, uint32_t b) const {
    const uint32_t lo = std::min(a, b), hi = std::max(a, b);
    const auto it = std::lower_bound(edges_.begin(), edges_.end(), std::pair(lo, hi),
                                     [](const IndexedEdge& e, std::pair<uint32_t, uint32_t> key) { return std::pair(e.lo, e.hi) < key; });
    return it != edges_.end() && it->lo == lo && it->hi == hi ? static_cast<size_t>(it - edges_.begin()) : SIZE_MAX;
}

Csr<TriangleLink> EdgeIndex::manifoldLinks() const {
    return buildCsr<TriangleLink>(welded_.size(), [&](auto&& emit) {
        for (size_t e = 0; e < edges_.size(); ++e) {
            if (edges_[e].uses != 2) continue;
            const EdgeUse& a = uses_.row(e)[0];
            const EdgeUse& b = uses_.row(e)[1];
            if (a.triangle == b.triangle) continue;
            const bool same = a.forward == b.forward;
            emit(a.triangle, TriangleLink{b.triangle, same});
            emit(b.triangle, TriangleLink{a.triangle, same});
        }
    });
}

EdgeIndex::BoundaryPieces EdgeIndex::boundaryPieces() const {
    requireVertexIds();
    BoundaryPieces out;
    UnionFind joined(vertex_count_);
    for (size_t e = 0; e < edges_.size(); ++e)
        if (edges_[e].boundary()) {
            out.edges.push_back(static_cast<uint32_t>(e));
            joined.unite(edges_[e].lo, edges_[e].hi);
        }
    // Pieces numbered by first appearance: `label` maps a root to its piece.
    std::vector<uint32_t> label(vertex_count_, UINT32_MAX);
    out.piece.reserve(out.edges.size());
    for (uint32_t e : out.edges) {
        uint32_t& l = label[joined.find(edges_[e].lo)];
        if (l == UINT32_MAX) l = static_cast<uint32_t>(out.count++);
        out.piece.push_back(l);
    }
    return out;
}

std::vector<BoundaryLoop> EdgeIndex::boundaryLoops() const {
    requireVertexIds();
    // Each boundary edge as its triangle runs it: from -> to.
    auto from = [&](uint32_t e) { return uses_.row(e)[0].forward ? edges_[e].lo : edges_[e].hi; };
    auto to = [&](uint32_t e) { return uses_.row(e)[0].forward ? edges_[e].hi : edges_[e].lo; };
    const Csr<uint32_t> leaving = buildCsr<uint32_t>(vertex_count_, [&](auto&& emit) {
        for (size_t e = 0; e < edges_.size(); ++e)
            if (edges_[e].boundary()) emit(from(static_cast<uint32_t>(e)), static_cast<uint32_t>(e));
    });
    std::vector<char> walked(edges_.size(), 0);
    std::vector<size_t> cursor(leaving.offsets.begin(), leaving.offsets.end() - 1);  // first edge not yet walked, per vertex
    auto next = [&](uint32_t v) -> uint32_t {
        while (cursor[v] < leaving.offsets[v + 1] && walked[leaving.items[cursor[v]]]) ++cursor[v];
        return cursor[v] < leaving.offsets[v + 1] ? leaving.items[cursor[v]] : UINT32_MAX;
    };
    std::vector<BoundaryLoop> loops;
    for (size_t s = 0; s < edges_.size(); ++s) {
        if (!edges_[s].boundary() || walked[s]) continue;
        BoundaryLoop loop;
        const uint32_t start = from(static_cast<uint32_t>(s));
        uint32_t e = static_cast<uint32_t>(s);
        while (true) {
            walked[e] = 1;
            loop.vertices.push_back(from(e));
            loop.edges.push_back(e);
            const uint32_t v = to(e);
            if (v == start) break;
            e = next(v);
            if (e == UINT32_MAX) {
                loop.vertices.push_back(v);
                loop.closed = false;
                break;
            }
        }
        loops.push_back(std::move(loop));
    }
    return loops;
}

std::vector<uint32_t> EdgeIndex::fanCounts() const {
    requireVertexIds();
    // Corner 3t + k; joined across every edge at both its ends.
    UnionFind corners(welded_.size() * 3);
    for (size_t e = 0; e < edges_.size(); ++e) {
        const std::span<const EdgeUse> u = uses_.row(e);
        for (size_t i = 1; i < u.size(); ++i) {
            corners.unite(3 * u[0].triangle + u[0].lo_corner, 3 * u[i].triangle + u[i].lo_corner);
            corners.unite(3 * u[0].triangle + u[0].hi_corner, 3 * u[i].triangle + u[i].hi_corner);
        }
    }
    for (size_t t = 0; t < welded_.size(); ++t) {
        const Triangle& v = welded_[t];
        for (uint32_t k = 0; k < 3; ++k)
            for (uint32_t m = 0; m < k; ++m)
                if (v[k] == v[m]) corners.unite(static_cast<uint32_t>(3 * t + k), static_cast<uint32_t>(3 * t + m));
    }
    // Every class lies at one vertex, so a vertex's fans are the class roots among its corners.
    std::vector<uint32_t> fans(vertex_count_, 0);
    for (size_t t = 0; t < welded_.size(); ++t)
        for (uint32_t k = 0; k < 3; ++k) {
            const auto c = static_cast<uint32_t>(3 * t + k);
            fans[welded_[t][k]] += corners.find(c) == c;
        }
    return fans;
}

}  // namespace solidkit

namespace solidkit {

std::vector<std::array<uint32_t, 2>> EdgeIndex::duplicatePairs(std::span<const char> skip) const {
    requireVertexIds();
    // The sorted triples, in rows by their lowest vertex, each row sorted by the other two.
    struct Key {
        uint32_t mid, high;
        uint32_t triangle;
    };
    Csr<Key> keys = buildCsr<Key>(vertex_count_, [&](auto&& emit) {
        for (size_t t = 0; t < welded_.size(); ++t) {
            if (degenerate(t) || (!skip.empty() && skip[t])) continue;
            Triangle v = welded_[t];
            std::sort(v.begin(), v.end());
            emit(v[0], Key{v[1], v[2], static_cast<uint32_t>(t)});
        }
    });
    std::vector<std::array<uint32_t, 2>> out;
    for (size_t lo = 0; lo < keys.rows(); ++lo) {
        const std::span<Key> row = keys.row(lo);
        sortRun(row, [](const Key& a, const Key& b) { return a.mid != b.mid ? a.mid < b.mid : a.high < b.high; });
        for (size_t i = 0; i < row.size();) {
            size_t j = i + 1;
            for (; j < row.size() && row[j].mid == row[i].mid && row[j].high == row[i].high; ++j)
                out.push_back({row[j].triangle, row[i].triangle});
            i = j;
        }
    }
    return out;
}

}  // namespace solidkit
