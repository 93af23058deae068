// Welding and edge incidence.
//
// Weld: positions are bucketed in a hash grid (open addressing, hash.h) whose
// cells are a few tolerances wide; a vertex looks in its cell (and in a
// neighbour only when it lies within the tolerance of that side) for what is
// within the tolerance. The rule runs in index order (each vertex joins the
// lowest-indexed representative in reach, or becomes one), but it needs the
// order only where different positions are in reach of one another: a vertex
// with nothing in reach, or only copies of its own position, is decided on
// its own, on every thread, and the ordered pass visits the rest (few, at a
// weld tolerance: the points of near-misses). Cell coordinates are taken
// relative to the box corner so they stay small whatever the origin.
//
// Edges, components and orientation classes read the edge index
// (edge_index.h); components are a union-find over welded vertices, and the
// orientation classes a walk over the index's manifold links.
#include "core/mesh/topology.h"

#include <algorithm>
#include <cmath>

#include "core/base/hash.h"
#include "core/base/parallel.h"
#include "core/base/union_find.h"
#include "core/mesh/edge_index.h"

namespace solidkit {
namespace {

// Exactly equal positions onto their first occurrence: an open-addressing
// table of representatives, probed linearly (a node-based map spent most of
// a crop's time in allocation). On several threads the positions are split
// by their hash's high bits into one part per thread, each part welded in
// index order in a table of its own: equal positions hash alike and fall in
// one part, where the first of them is met first, so the weld is the same on
// any number of threads.
Weld weldExact(std::span<const Vec3> positions, int threads) {
    constexpr uint32_t kEmpty = UINT32_MAX;
    const size_t n = positions.size();
    // note: a part below 2^16 positions is not worth a thread.
    const size_t parts = std::clamp<size_t>(n >> 16, 1, static_cast<size_t>(resolveThreads(threads)));
    std::vector<uint64_t> hash(n);
    parallelChunks(n, 1 << 16, threads, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) hash[i] = PositionHash{}(PositionKey{positions[i]});
    });
    Weld weld;
    weld.representative.resize(n);
    std::vector<size_t> merged(parts, 0);
    parallelChunks(parts, 1, threads, [&](size_t part, size_t) {
        auto mine = [&](size_t i) { return parts == 1 || (hash[i] >> 32) % parts == part; };
        size_t count = 0;
        for (size_t i = 0; i < n; ++i) count += mine(i);
        size_t capacity = 16;
        while (capacity < 2 * count) capacity *= 2;
        std::vector<uint32_t> table(capacity, kEmpty);
        for (size_t i = 0; i < n; ++i) {
            if (!mine(i)) continue;
            const Vec3 p = positions[i];
            size_t h = hash[i] & (capacity - 1);
            while (table[h] != kEmpty && !(positions[table[h]] == p)) h = (h + 1) & (capacity - 1);
            if (table[h] == kEmpty) {
                table[h] = static_cast<uint32_t>(i);
            } else {
                ++merged[part];
            }
            weld.representative[i] = table[h];
        }
    });
    for (const size_t m : merged) weld.merged += m;
    return weld;
}

}  // namespace

Weld weldPositions(std::span<const Vec3> positions, double abs_tol, int threads) {
    if (!(abs_tol > 0)) return weldExact(positions, threads);
    Aabb box;
    for (const Vec3& p : positions) box.grow(p);
    // Beyond ~1e15 cells per axis the grid coordinates lose integer precision;
    // such a tolerance is below the spacing of doubles anyway.
    if (box.empty() || box.diagonal() / abs_tol > 1e15) return weldExact(positions, threads);

    const size_t n = positions.size();
    // note: cells are up to 64 tolerances wide, so that a point needs to look into a
    // neighbouring cell only when it lies within the tolerance of that side
    // (rarely); they never grow past the mesh's own spacing, so a large tolerance
    // cannot pile every point into one cell.
    const double spacing = box.diagonal() / (8 * std::sqrt(static_cast<double>(n)));
    const double cell = std::max(abs_tol, std::min(64 * abs_tol, spacing));
    const double inv = 1.0 / cell;
    const double tol2 = abs_tol * abs_tol;
    constexpr uint32_t kNone = UINT32_MAX;

    // A position's cell, and the neighbours along each axis it lies within
    // the tolerance of (from = -1, to = +1; a small margin covers the rounding
    // of `offset`). A function of the position alone.
    struct Place {
        CellKey key;
        int from[3], to[3];
    };
    const auto place = [&](const Vec3& p) {
        Place out;
        int64_t c[3];
        for (int k = 0; k < 3; ++k) {
            const double t = (p[k] - box.lo[k]) * inv;
            c[k] = static_cast<int64_t>(std::floor(t));
            const double offset = (t - static_cast<double>(c[k])) * cell;  // distance from the cell's low side
            out.from[k] = offset < abs_tol * (1 + 1e-6) ? -1 : 0;
            out.to[k] = cell - offset < abs_tol * (1 + 1e-6) ? 1 : 0;
        }
        out.key = {c[0], c[1], c[2]};
        return out;
    };

    // 1. Every vertex's cell hash.
    std::vector<uint64_t> hash(n);
    parallelChunks(n, 1 << 16, threads, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) hash[i] = CellHash{}(place(positions[i]).key);
    });

    // 2. Every vertex in a table of cells: one open-addressing table per part
    // (the cells split by their hash's high bits, a part per thread), each
    // slot the last vertex of its cell, `next` chaining the earlier ones. A
    // slot holds a vertex index only (4 bytes): its cell is that vertex's.
    // note: a part below 2^16 vertices is not worth a thread.
    const size_t parts = std::clamp<size_t>(n >> 16, 1, static_cast<size_t>(resolveThreads(threads)));
    const auto partOf = [&](uint64_t h) { return parts == 1 ? 0 : static_cast<size_t>((h >> 32) % parts); };
    std::vector<std::vector<uint32_t>> tables(parts);
    std::vector<uint32_t> next(n, kNone);
    const auto slotOf = [&](const std::vector<uint32_t>& table, uint64_t h, const CellKey& key) {
        const size_t mask = table.size() - 1;
        size_t s = h & mask;
        while (table[s] != kNone && !(hash[table[s]] == h && place(positions[table[s]]).key == key)) s = (s + 1) & mask;
        return s;
    };
    parallelChunks(parts, 1, threads, [&](size_t part, size_t) {
        size_t count = 0;
        for (size_t i = 0; i < n; ++i) count += partOf(hash[i]) == part;
        size_t capacity = 16;
        while (capacity < 2 * count) capacity *= 2;
        std::vector<uint32_t>& table = tables[part];
        table.assign(capacity, kNone);
        for (size_t i = 0; i < n; ++i) {
            if (partOf(hash[i]) != part) continue;
            const size_t s = slotOf(table, hash[i], place(positions[i]).key);
            next[i] = table[s];
            table[s] = static_cast<uint32_t>(i);
        }
    });
    // Calls visit(j) for every vertex j in the cells a point at `where` looks into.
    const auto forEachNear = [&](const Place& where, auto&& visit) {
        const CellKey& c = where.key;
        for (int64_t dx = where.from[0]; dx <= where.to[0]; ++dx)
            for (int64_t dy = where.from[1]; dy <= where.to[1]; ++dy)
                for (int64_t dz = where.from[2]; dz <= where.to[2]; ++dz) {
                    const CellKey key{c.x + dx, c.y + dy, c.z + dz};
                    const uint64_t h = CellHash{}(key);
                    const std::vector<uint32_t>& table = tables[partOf(h)];
                    for (uint32_t j = table[slotOf(table, h, key)]; j != kNone; j = next[j]) visit(j);
                }
    };

    // 3. What each vertex has within the tolerance, on every thread: nothing
    // (it is a representative), only positions equal to its own (it joins the
    // first of them: none of those can have joined an earlier vertex, which
    // would be in reach of this one too), or others (decided in step 4).
    // Either way its decision depends only on vertices in its reach, which
    // are of the same kind, so the kinds split the rule's one order cleanly.
    Weld weld;
    weld.representative.resize(n);
    std::vector<char> general(n, 0);
    parallelChunks(n, 1 << 14, threads, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            const Vec3 p = positions[i];
            uint32_t first_equal = static_cast<uint32_t>(i);
            bool apart = false;
            forEachNear(place(p), [&](uint32_t j) {
                const Vec3 q = positions[j];
                if (q == p)
                    first_equal = std::min(first_equal, j);
                else if (lengthSquared(q - p) < tol2)
                    apart = true;
            });
            weld.representative[i] = first_equal;
            general[i] = apart;
        }
    });

    // 4. The rule itself, in index order, for the vertices with others in
    // reach: the lowest-indexed earlier representative in reach, or itself.
    // (Its earlier general neighbours are decided by now; step 3 decided the
    // rest.)
    std::vector<char> representative(n, 0);
    for (size_t i = 0; i < n; ++i) {
        if (general[i]) {
            const Vec3 p = positions[i];
            uint32_t best = static_cast<uint32_t>(i);
            forEachNear(place(p), [&](uint32_t j) {
                if (j < best && representative[j] && lengthSquared(positions[j] - p) < tol2) best = j;
            });
            weld.representative[i] = best;
        }
        representative[i] = weld.representative[i] == i;
        weld.merged += weld.representative[i] != i;
    }
    return weld;
}

size_t countDistinctReferencedPositions(std::span<const Vec3> positions, std::span<const Triangle> triangles) {
    std::vector<char> used(positions.size(), 0);
    for (const Triangle& t : triangles)
        for (uint32_t v : t) used[v] = 1;
    std::vector<Vec3> referenced;
    for (size_t i = 0; i < positions.size(); ++i)
        if (used[i]) referenced.push_back(positions[i]);
    const Weld exact = weldPositions(referenced, 0.0);
    return referenced.size() - exact.merged;
}

// The facts need per edge only its uses and how many run lo -> hi, so the
// uses go straight into rows by their lo vertex as hi << 1 | forward (no
// index of them); a row sorted puts each edge's uses side by side. The rows
// are split into one range of vertices per thread, each range scanning every
// welded triangle for the uses it holds: the counts are sums of integers,
// the same on any number of threads. Ids at or above the vertex count (or
// past 31 bits) take the edge index, which sorts any uint32 ids.
EdgeFacts analyzeEdges(std::span<const Triangle> triangles, const Weld& weld, int threads) {
    const std::span<const uint32_t> rep = weld.representative;
    const size_t nv = rep.size(), nt = triangles.size();
    if (nv > (size_t{1} << 31)) return analyzeEdges(EdgeIndex(triangles, rep));
    std::vector<Triangle> welded(nt);
    constexpr size_t kChunk = 1 << 16;
    std::vector<size_t> degenerate((nt + kChunk - 1) / kChunk, 0);
    std::vector<char> outside(degenerate.size(), 0);
    parallelChunks(nt, kChunk, threads, [&](size_t begin, size_t end) {
        size_t count = 0;
        bool out = false;
        for (size_t t = begin; t < end; ++t) {
            Triangle& v = welded[t];
            for (int k = 0; k < 3; ++k) {
                const uint32_t c = triangles[t][k];
                v[k] = c < nv ? rep[c] : UINT32_MAX;
                out = out || v[k] >= nv;
            }
            count += v[0] == v[1] || v[1] == v[2] || v[2] == v[0];
        }
        degenerate[begin / kChunk] = count;
        outside[begin / kChunk] = out;
    });
    if (std::find(outside.begin(), outside.end(), 1) != outside.end()) return analyzeEdges(EdgeIndex(triangles, rep));

    // note: a range below 2^16 vertices is not worth a thread.
    const size_t ranges = std::clamp<size_t>(nv >> 16, 1, static_cast<size_t>(resolveThreads(threads)));
    std::vector<EdgeFacts> partial(ranges);
    parallelChunks(ranges, 1, threads, [&](size_t r, size_t) {
        const size_t lo = nv * r / ranges, hi = nv * (r + 1) / ranges;
        const auto forEachUse = [&](auto&& use) {
            for (const Triangle& v : welded)
                for (int k = 0; k < 3; ++k) {
                    const uint32_t a = v[k], b = v[(k + 1) % 3];
                    if (a == b) continue;  // between welded corners: not an edge
                    const uint32_t first = std::min(a, b);
                    if (first >= lo && first < hi) use(first - lo, (std::max(a, b) << 1) | uint32_t{a < b});
                }
        };
        std::vector<uint32_t> start(hi - lo + 1, 0);
        forEachUse([&](size_t row, uint32_t) { ++start[row + 1]; });
        for (size_t i = 0; i + 1 < start.size(); ++i) start[i + 1] += start[i];
        std::vector<uint32_t> items(start.back());
        {
            std::vector<uint32_t> fill(start.begin(), start.end() - 1);
            forEachUse([&](size_t row, uint32_t item) { items[fill[row]++] = item; });
        }
        EdgeFacts& f = partial[r];
        for (size_t row = 0; row + 1 < start.size(); ++row) {
            const auto b = items.begin() + start[row], e = items.begin() + start[row + 1];
            std::sort(b, e);
            for (auto i = b; i != e;) {
                size_t uses = 0, forward = 0;
                const uint32_t other = *i >> 1;
                for (; i != e && (*i >> 1) == other; ++i) ++uses, forward += *i & 1;
                const size_t backward = uses - forward;
                ++f.edges;
                f.boundary_edges += uses == 1;
                f.nonmanifold_edges += uses >= 3;
                f.misoriented_edges += forward > 1 || backward > 1;
                f.unbalanced_edges += forward != backward;
            }
        }
    });
    EdgeFacts facts;
    for (const size_t d : degenerate) facts.degenerate_triangles += d;
    for (const EdgeFacts& f : partial) {
        facts.edges += f.edges;
        facts.boundary_edges += f.boundary_edges;
        facts.nonmanifold_edges += f.nonmanifold_edges;
        facts.misoriented_edges += f.misoriented_edges;
        facts.unbalanced_edges += f.unbalanced_edges;
    }
    facts.watertight = nt > 0 && facts.edges > 0 && facts.unbalanced_edges == 0;
    facts.closed = nt > 0 && facts.edges > 0 && facts.boundary_edges == 0 && facts.nonmanifold_edges == 0;
    facts.consistently_oriented = facts.misoriented_edges == 0;
    return facts;
}

EdgeFacts analyzeEdges(const EdgeIndex& index) {
    EdgeFacts facts;
    for (size_t t = 0; t < index.triangleCount(); ++t) facts.degenerate_triangles += index.degenerate(t);
    for (const IndexedEdge& e : index.edges()) {
        ++facts.edges;
        facts.boundary_edges += e.boundary();
        facts.nonmanifold_edges += e.nonmanifold();
        facts.misoriented_edges += e.misoriented();
        facts.unbalanced_edges += e.forward != e.backward();
    }
    facts.watertight = index.triangleCount() > 0 && facts.edges > 0 && facts.unbalanced_edges == 0;
    facts.closed = index.triangleCount() > 0 && facts.edges > 0 && facts.boundary_edges == 0 && facts.nonmanifold_edges == 0;
    facts.consistently_oriented = facts.misoriented_edges == 0;
    return facts;
}

Components connectedComponents(std::span<const Triangle> triangles, const Weld& weld) {
    UnionFind joined(weld.representative.size());
    for (const Triangle& t : triangles) {
        joined.unite(weld.representative[t[0]], weld.representative[t[1]]);
        joined.unite(weld.representative[t[1]], weld.representative[t[2]]);
    }
    // Numbered by first appearance: `label` maps a root to its component.
    Components out;
    out.triangle_component.resize(triangles.size());
    std::vector<uint32_t> label(weld.representative.size(), UINT32_MAX);
    for (size_t i = 0; i < triangles.size(); ++i) {
        uint32_t& l = label[joined.find(weld.representative[triangles[i][0]])];
        if (l == UINT32_MAX) l = static_cast<uint32_t>(out.count++);
        out.triangle_component[i] = l;
    }
    return out;
}

}  // namespace solidkit

namespace solidkit {

TopologySummary summarizeTopology(const Mesh& mesh, double rel_tol) {
    const double tol = absoluteTolerance(bounds(mesh), rel_tol);
    const Weld weld = weldPositions(mesh.positions, tol);
    TopologySummary s;
    s.weld_tolerance = tol;
    s.welded_vertices = weld.merged;
    s.positions_unique = countDistinctReferencedPositions(mesh.positions, mesh.triangles);
    s.edges = analyzeEdges(mesh.triangles, weld);
    s.components = connectedComponents(mesh.triangles, weld).count;
    return s;
}

TopologySummary summarizeTopology(const Mesh& mesh, const Weld& weld, double weld_tolerance,
                                  std::span<const uint32_t> subset) {
    std::vector<Triangle> triangles;
    triangles.reserve(subset.size());
    for (uint32_t t : subset) triangles.push_back(mesh.triangles[t]);
    return summarizeTriangles(mesh, weld, weld_tolerance, triangles);
}

TopologySummary summarizeTriangles(const Mesh& mesh, const Weld& weld, double weld_tolerance,
                                   std::span<const Triangle> triangles) {
    TopologySummary s;
    s.weld_tolerance = weld_tolerance;
    std::vector<char> used(mesh.positions.size(), 0);
    for (const Triangle& t : triangles)
        for (uint32_t v : t) used[v] = 1;
    for (size_t i = 0; i < used.size(); ++i)
        if (used[i] && weld.representative[i] != i) ++s.welded_vertices;
    s.positions_unique = countDistinctReferencedPositions(mesh.positions, triangles);
    s.edges = analyzeEdges(triangles, weld);
    s.components = connectedComponents(triangles, weld).count;
    return s;
}

}  // namespace solidkit

namespace solidkit {

OrientationClasses orientationClasses(std::span<const Triangle> triangles, const Weld& weld) {
    return orientationClasses(EdgeIndex(triangles, weld.representative));
}

OrientationClasses orientationClasses(const EdgeIndex& index) {
    const size_t n = index.triangleCount();
    const Csr<TriangleLink> links = index.manifoldLinks();
    OrientationClasses out;
    out.parity.assign(n, -1);
    out.piece.assign(n, 0);
    std::vector<uint32_t> stack;
    for (size_t seed = 0; seed < n; ++seed) {
        if (out.parity[seed] >= 0) continue;
        const auto piece = static_cast<uint32_t>(out.pieces.size());
        OrientationClasses::Piece facts;
        out.parity[seed] = 0;
        stack.push_back(static_cast<uint32_t>(seed));
        while (!stack.empty()) {
            const uint32_t t = stack.back();
            stack.pop_back();
            out.piece[t] = piece;
            ++facts.triangles;
            facts.flipped += out.parity[t] == 1;
            for (const TriangleLink& l : links.row(t)) {
                const auto want = static_cast<int8_t>(l.same ? 1 - out.parity[t] : out.parity[t]);
                if (out.parity[l.other] >= 0) {
                    facts.orientable = facts.orientable && out.parity[l.other] == want;  // a Möbius cycle keeps the first label
                    continue;
                }
                out.parity[l.other] = want;
                stack.push_back(l.other);
            }
        }
        out.pieces.push_back(facts);
    }
    return out;
}

size_t countFlippedTriangles(std::span<const Triangle> triangles, const Weld& weld) {
    size_t flipped = 0;
    for (const OrientationClasses::Piece& p : orientationClasses(triangles, weld).pieces) flipped += std::min(p.flipped, p.triangles - p.flipped);
    return flipped;
}

}  // namespace solidkit
