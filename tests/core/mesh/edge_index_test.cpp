// The edge index on meshes whose edges, loops and fans are known by hand, and
// against brute force on random triangle soups over few vertices.
#include "core/mesh/edge_index.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <random>
#include <set>

namespace solidkit {
namespace {

std::vector<uint32_t> identity(size_t n) {
    std::vector<uint32_t> r(n);
    std::iota(r.begin(), r.end(), 0u);
    return r;
}

// A unit cube's 12 outward triangles over corners 0..7.
const std::vector<Triangle> kCube = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                     {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};

// True when some triangle runs a -> b.
bool runs(const std::vector<Triangle>& triangles, uint32_t a, uint32_t b) {
    for (const Triangle& t : triangles)
        for (int k = 0; k < 3; ++k)
            if (t[k] == a && t[(k + 1) % 3] == b) return true;
    return false;
}

TEST(EdgeIndex, ClosedCube) {
    const EdgeIndex index(kCube, identity(8));
    ASSERT_EQ(index.edges().size(), 18u);  // V - E + F = 2
    for (size_t e = 0; e < index.edges().size(); ++e) {
        const IndexedEdge& edge = index.edges()[e];
        EXPECT_LT(edge.lo, edge.hi);
        EXPECT_EQ(edge.uses, 2u);
        EXPECT_EQ(edge.forward, 1u);  // once each way
        EXPECT_FALSE(edge.boundary() || edge.nonmanifold() || edge.misoriented());
        EXPECT_EQ(index.find(edge.hi, edge.lo), e);
        if (e > 0) {
            EXPECT_TRUE(std::pair(index.edges()[e - 1].lo, index.edges()[e - 1].hi) < std::pair(edge.lo, edge.hi));
        }
    }
    EXPECT_EQ(index.find(0, 7), SIZE_MAX);  // the long diagonal is no edge
    EXPECT_EQ(index.find(3, 3), SIZE_MAX);
    EXPECT_TRUE(index.boundaryLoops().empty());
    EXPECT_EQ(index.boundaryPieces().count, 0u);
    EXPECT_EQ(index.fanCounts(), std::vector<uint32_t>(8, 1));
    EXPECT_TRUE(index.duplicatePairs().empty());
    const Csr<TriangleLink> links = index.manifoldLinks();
    for (size_t t = 0; t < kCube.size(); ++t) {
        ASSERT_EQ(links.rowSize(t), 3u);
        for (const TriangleLink& l : links.row(t)) EXPECT_FALSE(l.same);
    }
}

// The cube without its top (z = 1: corners 4..7): one hole, a loop of four
// edges, each run the way its triangle runs it.
TEST(EdgeIndex, OpenBoxHasOneBoundaryLoop) {
    std::vector<Triangle> box = kCube;
    box.erase(box.begin() + 2, box.begin() + 4);
    const EdgeIndex index(box, identity(8));
    const std::vector<BoundaryLoop> loops = index.boundaryLoops();
    ASSERT_EQ(loops.size(), 1u);
    const BoundaryLoop& loop = loops[0];
    EXPECT_TRUE(loop.closed);
    ASSERT_EQ(loop.vertices.size(), 4u);
    ASSERT_EQ(loop.edges.size(), 4u);
    EXPECT_EQ(std::set<uint32_t>(loop.vertices.begin(), loop.vertices.end()), (std::set<uint32_t>{4, 5, 6, 7}));
    for (size_t i = 0; i < 4; ++i) {
        const uint32_t a = loop.vertices[i], b = loop.vertices[(i + 1) % 4];
        EXPECT_TRUE(runs(box, a, b)) << a << " -> " << b;
        EXPECT_EQ(index.find(a, b), loop.edges[i]);
        EXPECT_TRUE(index.edges()[loop.edges[i]].boundary());
    }
    // From the lowest boundary edge, 4-5, which triangle (1, 5, 4) runs 5 -> 4.
    EXPECT_EQ(loop.vertices, (std::vector<uint32_t>{5, 4, 6, 7}));
    const EdgeIndex::BoundaryPieces pieces = index.boundaryPieces();
    EXPECT_EQ(pieces.count, 1u);
    EXPECT_EQ(pieces.edges.size(), 4u);
}

// Two triangles meeting in one vertex: two fans there, two loops through it,
// one connected boundary piece.
TEST(EdgeIndex, BowTie) {
    const std::vector<Triangle> tris = {{0, 1, 2}, {0, 3, 4}};
    const EdgeIndex index(tris, identity(5));
    const std::vector<uint32_t> fans = index.fanCounts();
    EXPECT_EQ(fans, (std::vector<uint32_t>{2, 1, 1, 1, 1}));
    const std::vector<BoundaryLoop> loops = index.boundaryLoops();
    ASSERT_EQ(loops.size(), 2u);
    EXPECT_EQ(loops[0].vertices, (std::vector<uint32_t>{0, 1, 2}));
    EXPECT_EQ(loops[1].vertices, (std::vector<uint32_t>{0, 3, 4}));
    EXPECT_TRUE(loops[0].closed && loops[1].closed);
    EXPECT_EQ(index.boundaryPieces().count, 1u);
}

// Two separate triangles: two pieces, numbered in edge order.
TEST(EdgeIndex, SeparateHolesAreSeparatePieces) {
    const std::vector<Triangle> tris = {{3, 4, 5}, {0, 1, 2}};
    const EdgeIndex index(tris, identity(6));
    const EdgeIndex::BoundaryPieces pieces = index.boundaryPieces();
    EXPECT_EQ(pieces.count, 2u);
    EXPECT_EQ(pieces.piece, (std::vector<uint32_t>{0, 0, 0, 1, 1, 1}));
}

// Welded corners: ids are replaced first; a triangle with two corners welded
// is degenerate and keeps only its edge between distinct corners (used twice).
TEST(EdgeIndex, WeldedCornersAndDegenerateTriangles) {
    const std::vector<Triangle> tris = {{0, 1, 2}, {3, 1, 4}};
    const std::vector<uint32_t> rep = {0, 1, 2, 0, 0};  // 3 and 4 welded onto 0
    const EdgeIndex index(tris, rep);
    EXPECT_FALSE(index.degenerate(0));
    EXPECT_TRUE(index.degenerate(1));
    EXPECT_EQ(index.welded(1), (Triangle{0, 1, 0}));
    const size_t e01 = index.find(0, 1);
    ASSERT_NE(e01, SIZE_MAX);
    EXPECT_EQ(index.edges()[e01].uses, 3u);  // triangle 0 once, the degenerate one twice
    EXPECT_EQ(index.edges()[e01].forward, 2u);
    ASSERT_EQ(index.uses(e01).size(), 3u);
    EXPECT_EQ(index.uses(e01)[0].triangle, 0u);
    EXPECT_EQ(index.uses(e01)[1].triangle, 1u);
    EXPECT_EQ(index.uses(e01)[2].triangle, 1u);
    EXPECT_EQ(index.edges().size(), 3u);
    // The degenerate triangle's two corners at 0 are one corner: one fan there.
    EXPECT_EQ(index.fanCounts()[0], 1u);
}

TEST(EdgeIndex, DuplicatesInEitherWinding) {
    const std::vector<Triangle> tris = {{0, 1, 2}, {2, 1, 0}, {1, 2, 3}, {1, 2, 0}, {0, 0, 1}, {0, 0, 1}};
    const EdgeIndex index(tris, identity(4));
    EXPECT_EQ(index.duplicatePairs(), (std::vector<std::array<uint32_t, 2>>{{1, 0}, {3, 0}}));
    const std::vector<char> skip = {1, 0, 0, 0, 0, 0};
    EXPECT_EQ(index.duplicatePairs(skip), (std::vector<std::array<uint32_t, 2>>{{3, 1}}));
}

// Random soups over eight vertices (so edges repeat, and fans split and
// join), against counts made pair by pair.
TEST(EdgeIndex, MatchesBruteForce) {
    std::mt19937 rng(5);
    std::uniform_int_distribution<uint32_t> vertex(0, 9);
    for (int round = 0; round < 200; ++round) {
        std::vector<Triangle> tris(1 + round % 17);
        for (Triangle& t : tris) t = {vertex(rng), vertex(rng), vertex(rng)};
        std::vector<uint32_t> rep = identity(10);
        rep[9] = 8;  // one weld
        const EdgeIndex index(tris, rep);
        std::vector<Triangle> w = tris;
        for (Triangle& t : w)
            for (uint32_t& v : t) v = rep[v];

        // Edges: (lo, hi) -> (uses, forward).
        std::map<std::pair<uint32_t, uint32_t>, std::pair<uint32_t, uint32_t>> edges;
        for (const Triangle& t : w)
            for (int k = 0; k < 3; ++k) {
                const uint32_t a = t[k], b = t[(k + 1) % 3];
                if (a == b) continue;
                auto& e = edges[{std::min(a, b), std::max(a, b)}];
                ++e.first;
                e.second += a < b;
            }
        ASSERT_EQ(index.edges().size(), edges.size());
        size_t e = 0;
        for (const auto& [key, count] : edges) {
            const IndexedEdge& got = index.edges()[e];
            EXPECT_EQ(std::pair(got.lo, got.hi), key);
            EXPECT_EQ(got.uses, count.first);
            EXPECT_EQ(got.forward, count.second);
            ++e;
        }

        // Fans: corners at v joined when their triangles share an edge at v.
        auto hasEdge = [&](size_t t, uint32_t a, uint32_t b) {
            for (int k = 0; k < 3; ++k) {
                const uint32_t x = w[t][k], y = w[t][(k + 1) % 3];
                if (x != y && ((x == a && y == b) || (x == b && y == a))) return true;
            }
            return false;
        };
        const std::vector<uint32_t> fans = index.fanCounts();
        for (uint32_t v = 0; v < 10; ++v) {
            std::vector<size_t> at;  // triangles with a corner at v (one entry each: their corners there are one)
            for (size_t t = 0; t < w.size(); ++t)
                if (w[t][0] == v || w[t][1] == v || w[t][2] == v) at.push_back(t);
            std::vector<int> comp(at.size(), -1);
            uint32_t count = 0;
            for (size_t s = 0; s < at.size(); ++s) {
                if (comp[s] >= 0) continue;
                comp[s] = static_cast<int>(count);
                std::vector<size_t> stack{s};
                while (!stack.empty()) {
                    const size_t i = stack.back();
                    stack.pop_back();
                    for (size_t j = 0; j < at.size(); ++j) {
                        if (comp[j] >= 0) continue;
                        bool shared = false;
                        for (uint32_t u = 0; u < 10 && !shared; ++u) shared = u != v && hasEdge(at[i], v, u) && hasEdge(at[j], v, u);
                        if (shared) comp[j] = static_cast<int>(count), stack.push_back(j);
                    }
                }
                ++count;
            }
            EXPECT_EQ(fans[v], count) << "round " << round << " vertex " << v;
        }

        // Duplicates: each non-degenerate triangle after the first on its vertex set.
        std::set<std::pair<uint32_t, uint32_t>> want;
        for (size_t t = 0; t < w.size(); ++t) {
            if (index.degenerate(t)) continue;
            Triangle a = w[t];
            std::sort(a.begin(), a.end());
            for (size_t u = 0; u < t; ++u) {
                Triangle b = w[u];
                std::sort(b.begin(), b.end());
                if (!index.degenerate(u) && a == b) {
                    want.insert({static_cast<uint32_t>(t), static_cast<uint32_t>(u)});
                    break;
                }
            }
        }
        std::set<std::pair<uint32_t, uint32_t>> got;
        for (const auto& p : index.duplicatePairs()) got.insert({p[0], p[1]});
        EXPECT_EQ(got, want);

        // Loops: every boundary edge in exactly one, each step run by its triangle.
        std::vector<int> in_loop(index.edges().size(), 0);
        for (const BoundaryLoop& loop : index.boundaryLoops()) {
            ASSERT_EQ(loop.vertices.size(), loop.edges.size() + (loop.closed ? 0 : 1));
            for (size_t i = 0; i < loop.edges.size(); ++i) {
                ++in_loop[loop.edges[i]];
                const uint32_t a = loop.vertices[i], b = loop.vertices[(i + 1) % loop.vertices.size()];
                EXPECT_TRUE(runs(w, a, b));
                EXPECT_EQ(index.find(a, b), loop.edges[i]);
            }
        }
        for (size_t k = 0; k < index.edges().size(); ++k) EXPECT_EQ(in_loop[k], index.edges()[k].boundary() ? 1 : 0);
    }
}

}  // namespace
}  // namespace solidkit
