// Welding and edge incidence.
//
// Weld: positions are bucketed in a hash grid (open addressing) whose cells are a
// few tolerances wide; each vertex, in index order, looks in its cell (and in a
// neighbour only when it lies within the tolerance of that side) for an earlier
// representative within tolerance and joins the lowest-indexed one it finds,
// or becomes a representative itself. Cell coordinates are taken relative to the
// box corner so they stay small whatever the origin.
//
// Edges: each triangle contributes its three corner pairs (after welding); pairs
// of equal corners are dropped. Undirected edges are counted by sorting one
// 64-bit key per corner pair: the rank of the pair (min, max) among all pairs of
// distinct uint32 ids in lexicographic order (fewer than 2^63 of them), shifted
// left once to carry the direction. Deterministic, cache friendly, and exact for
// every uint32 id.
#include "core/mesh/topology.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace solidkit {
namespace {

struct CellKey {
    int64_t x, y, z;
    bool operator==(const CellKey&) const = default;
};
struct CellHash {
    size_t operator()(const CellKey& k) const noexcept {
        uint64_t h = static_cast<uint64_t>(k.x) * 0x9E3779B97F4A7C15ull;
        h ^= static_cast<uint64_t>(k.y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
        h ^= static_cast<uint64_t>(k.z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
        // Final avalanche, so the low bits an open-addressing table uses depend on every input bit.
        h ^= h >> 32;
        h *= 0xD6E8FEB86659FD93ull;
        h ^= h >> 32;
        return static_cast<size_t>(h);
    }
};

// Exact position key: +0 and -0 compare equal.
struct ExactKey {
    double x, y, z;
    bool operator==(const ExactKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct ExactHash {
    size_t operator()(const ExactKey& k) const noexcept {
        auto bits = [](double v) {
            v = v == 0 ? 0.0 : v;
            uint64_t b;
            static_assert(sizeof b == sizeof v);
            __builtin_memcpy(&b, &v, sizeof b);
            return b;
        };
        return CellHash{}({static_cast<int64_t>(bits(k.x)), static_cast<int64_t>(bits(k.y)),
                           static_cast<int64_t>(bits(k.z))});
    }
};

Weld weldExact(std::span<const Vec3> positions) {
    Weld weld;
    weld.representative.resize(positions.size());
    std::unordered_map<ExactKey, uint32_t, ExactHash> seen;
    seen.reserve(positions.size());
    for (size_t i = 0; i < positions.size(); ++i) {
        const Vec3 p = positions[i];
        auto [it, inserted] = seen.emplace(ExactKey{p.x, p.y, p.z}, static_cast<uint32_t>(i));
        weld.representative[i] = it->second;
        if (!inserted) ++weld.merged;
    }
    return weld;
}

// Sort key of the corner pair a -> b (a != b): edgeKey(a, b) >> 1 is the rank of
// (min, max) in lexicographic order among all pairs lo < hi of uint32 values, so
// keys sort by min, then max; the low bit is 1 when a < b.
// note: the rank is sum_{k<lo} (2^32 - 1 - k) + (hi - lo - 1)
//   = lo * (2^33 - 1 - lo) / 2 + hi - lo - 1; one of the two factors is even
// (they add up to an odd number), so halving it first keeps the product, which
// is below 2^63, exact in 64 bits.
uint64_t edgeKey(uint32_t a, uint32_t b) {
    const uint64_t lo = std::min(a, b), hi = std::max(a, b);
    const uint64_t other = (uint64_t{1} << 33) - 1 - lo;
    const uint64_t before = (lo % 2 == 0) ? (lo / 2) * other : lo * (other / 2);
    return ((before + (hi - lo - 1)) << 1) | (a < b ? 1u : 0u);
}

}  // namespace

Weld weldPositions(std::span<const Vec3> positions, double abs_tol) {
    Aabb box;
    for (const Vec3& p : positions) box.grow(p);
    // Beyond ~1e15 cells per axis the grid coordinates lose integer precision;
    // such a tolerance is below the spacing of doubles anyway.
    if (!(abs_tol > 0) || box.empty() || box.diagonal() / abs_tol > 1e15) return weldExact(positions);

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

    // Open-addressing table: cell -> most recent representative in it; `next`
    // chains the earlier representatives of the same cell.
    size_t capacity = 16;
    while (capacity < 2 * n) capacity *= 2;
    struct Slot {
        CellKey key;
        uint32_t head = kNone;
    };
    std::vector<Slot> table(capacity);
    std::vector<uint32_t> next(n, kNone);
    const auto slotOf = [&](const CellKey& key) -> Slot& {
        size_t h = CellHash{}(key) & (capacity - 1);
        while (table[h].head != kNone && !(table[h].key == key)) h = (h + 1) & (capacity - 1);
        return table[h];
    };

    Weld weld;
    weld.representative.resize(n);
    for (size_t i = 0; i < n; ++i) {
        const Vec3 p = positions[i];
        int64_t c[3], from[3], to[3];
        for (int k = 0; k < 3; ++k) {
            const double t = (p[k] - box.lo[k]) * inv;
            c[k] = static_cast<int64_t>(std::floor(t));
            const double offset = (t - static_cast<double>(c[k])) * cell;  // distance from the cell's low side
            // A small margin covers the rounding of `offset`.
            from[k] = offset < abs_tol * (1 + 1e-6) ? -1 : 0;
            to[k] = cell - offset < abs_tol * (1 + 1e-6) ? 1 : 0;
        }
        uint32_t best = static_cast<uint32_t>(i);
        for (int64_t dx = from[0]; dx <= to[0]; ++dx)
            for (int64_t dy = from[1]; dy <= to[1]; ++dy)
                for (int64_t dz = from[2]; dz <= to[2]; ++dz)
                    for (uint32_t r = slotOf({c[0] + dx, c[1] + dy, c[2] + dz}).head; r != kNone; r = next[r])
                        if (r < best && lengthSquared(positions[r] - p) < tol2) best = r;
        weld.representative[i] = best;
        if (best != i) {
            ++weld.merged;
        } else {
            Slot& slot = slotOf({c[0], c[1], c[2]});
            slot.key = {c[0], c[1], c[2]};
            next[i] = slot.head;
            slot.head = static_cast<uint32_t>(i);
        }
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

EdgeFacts analyzeEdges(std::span<const Triangle> triangles, const Weld& weld) {
    EdgeFacts facts;
    // key: edgeKey, forward meaning min -> max.
    std::vector<uint64_t> keys;
    keys.reserve(triangles.size() * 3);
    for (const Triangle& t : triangles) {
        const uint32_t v[3] = {weld.representative[t[0]], weld.representative[t[1]], weld.representative[t[2]]};
        if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0]) ++facts.degenerate_triangles;
        for (int k = 0; k < 3; ++k) {
            const uint32_t a = v[k], b = v[(k + 1) % 3];
            if (a == b) continue;
            keys.push_back(edgeKey(a, b));
        }
    }
    std::sort(keys.begin(), keys.end());
    for (size_t i = 0; i < keys.size();) {
        const uint64_t edge = keys[i] >> 1;
        size_t forward = 0, backward = 0;
        for (; i < keys.size() && (keys[i] >> 1) == edge; ++i) ((keys[i] & 1) ? forward : backward) += 1;
        const size_t uses = forward + backward;
        ++facts.edges;
        if (uses == 1) ++facts.boundary_edges;
        if (uses >= 3) ++facts.nonmanifold_edges;
        if (forward > 1 || backward > 1) ++facts.misoriented_edges;
    }
    facts.closed = !triangles.empty() && facts.edges > 0 && facts.boundary_edges == 0 && facts.nonmanifold_edges == 0;
    facts.consistently_oriented = facts.misoriented_edges == 0;
    return facts;
}

Components connectedComponents(std::span<const Triangle> triangles, const Weld& weld) {
    std::vector<uint32_t> parent(weld.representative.size());
    std::iota(parent.begin(), parent.end(), 0u);
    auto find = [&parent](uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    auto unite = [&](uint32_t a, uint32_t b) {
        a = find(a);
        b = find(b);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
    };
    for (const Triangle& t : triangles) {
        unite(weld.representative[t[0]], weld.representative[t[1]]);
        unite(weld.representative[t[1]], weld.representative[t[2]]);
    }
    Components out;
    out.triangle_component.resize(triangles.size());
    std::unordered_map<uint32_t, uint32_t> label;
    for (size_t i = 0; i < triangles.size(); ++i) {
        const uint32_t root = find(weld.representative[triangles[i][0]]);
        auto [it, inserted] = label.emplace(root, static_cast<uint32_t>(label.size()));
        out.triangle_component[i] = it->second;
    }
    out.count = label.size();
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
    // key = edgeKey (the pair's rank, then the direction), then the triangle index.
    struct Use {
        uint64_t key;
        uint32_t triangle;
    };
    std::vector<Use> uses;
    uses.reserve(triangles.size() * 3);
    for (size_t t = 0; t < triangles.size(); ++t) {
        const uint32_t v[3] = {weld.representative[triangles[t][0]], weld.representative[triangles[t][1]],
                               weld.representative[triangles[t][2]]};
        for (int k = 0; k < 3; ++k) {
            const uint32_t a = v[k], b = v[(k + 1) % 3];
            if (a == b) continue;
            uses.push_back({edgeKey(a, b), static_cast<uint32_t>(t)});
        }
    }
    std::sort(uses.begin(), uses.end(), [](const Use& x, const Use& y) {
        return x.key != y.key ? x.key < y.key : x.triangle < y.triangle;
    });
    // Neighbours across manifold edges; `same` when both use the edge in one direction.
    struct Link {
        uint32_t other;
        bool same;
    };
    // Adjacency in compressed rows: links of triangle t are links[first[t] .. first[t+1]).
    std::vector<std::array<Link, 2>> pairs;
    std::vector<uint32_t> first(triangles.size() + 1, 0);
    for (size_t i = 0; i < uses.size();) {
        size_t j = i;
        while (j < uses.size() && (uses[j].key >> 1) == (uses[i].key >> 1)) ++j;
        if (j - i == 2 && uses[i].triangle != uses[i + 1].triangle) {
            const bool same = (uses[i].key & 1) == (uses[i + 1].key & 1);
            pairs.push_back({Link{uses[i].triangle, same}, Link{uses[i + 1].triangle, same}});
            ++first[uses[i].triangle + 1];
            ++first[uses[i + 1].triangle + 1];
        }
        i = j;
    }
    for (size_t t = 0; t < triangles.size(); ++t) first[t + 1] += first[t];
    std::vector<Link> links(first.back());
    std::vector<uint32_t> fill(first.begin(), first.end() - 1);
    for (const auto& [a, b] : pairs) {
        links[fill[a.other]++] = {b.other, a.same};
        links[fill[b.other]++] = {a.other, a.same};
    }
    OrientationClasses out;
    out.parity.assign(triangles.size(), -1);
    out.piece.assign(triangles.size(), 0);
    std::vector<uint32_t> stack;
    for (size_t seed = 0; seed < triangles.size(); ++seed) {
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
            for (uint32_t k = first[t]; k < first[t + 1]; ++k) {
                const Link& l = links[k];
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
