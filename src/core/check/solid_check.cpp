// The solid checks over sorted edge uses: each triangle contributes its three
// corner pairs (after welding), grouped by undirected edge (a counting sort by
// the lower vertex), so each edge's uses are adjacent and every count is one
// pass. Fans around a vertex come from a
// union-find over triangle corners: two corners at a vertex are joined when
// their triangles share an edge at that vertex.
#include "core/check/solid_check.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <span>

#include "core/spatial/triangle_tree.h"
#include "core/mass/mass.h"
#include "core/base/small_stack.h"

namespace solidkit {
namespace {

class UnionFind {
public:
    explicit UnionFind(size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }
    uint32_t find(uint32_t x) {
        while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
        return x;
    }
    void unite(uint32_t a, uint32_t b) {
        a = find(a);
        b = find(b);
        if (a != b) parent_[std::max(a, b)] = std::min(a, b);
    }

private:
    std::vector<uint32_t> parent_;
};

// `items` sorted by key(item) (below `buckets`), then by `less` within a key,
// stably: a counting sort on the key, then each key's short run sorted on its
// own. O(n + buckets) for the per-vertex groupings here, whose runs are a
// vertex's few edges.
template <class T, class Key, class Less>
std::vector<T> bucketSorted(const std::vector<T>& items, size_t buckets, Key key, Less less) {
    std::vector<size_t> start(buckets + 1, 0);
    for (const T& x : items) ++start[key(x) + 1];
    for (size_t b = 0; b < buckets; ++b) start[b + 1] += start[b];
    std::vector<T> out(items.size());
    std::vector<size_t> fill(start.begin(), start.end() - 1);
    for (const T& x : items) out[fill[key(x)]++] = x;
    for (size_t b = 0; b < buckets; ++b) {
        const auto first = out.begin() + static_cast<std::ptrdiff_t>(start[b]);
        const auto last = out.begin() + static_cast<std::ptrdiff_t>(start[b + 1]);
        if (last - first > 32) {
            std::stable_sort(first, last, less);
        } else {
            for (auto i = first + (first != last); i < last; ++i)  // insertion sort: stable, no allocation
                for (auto j = i; j != first && less(*j, *(j - 1)); --j) std::iter_swap(j, j - 1);
        }
    }
    return out;
}

template <class Example>
void note(Finding<Example>& finding, const Example& example, size_t max_examples) {
    if (finding.examples.size() < max_examples) finding.examples.push_back(example);
    ++finding.count;
}

// One use of an edge by a triangle: the edge's welded ends (lo < hi), whether
// the triangle runs lo -> hi, and which corners of the triangle are lo and hi.
struct Use {
    uint32_t lo, hi;
    uint32_t triangle;
    uint8_t lo_corner, hi_corner;
    bool forward;
};

// T-junctions among the boundary edges: the tree over the edges' boxes grown
// by the tolerance, queried with every boundary vertex.
Finding<TJunction> findTJunctions(const Mesh& mesh, std::span<const EdgeRef> edges, double tol, size_t max_examples) {
    Finding<TJunction> out;
    if (edges.empty()) return out;
    const Vec3 grow{tol, tol, tol};
    std::vector<Aabb> boxes(edges.size());
    std::vector<uint32_t> vertices;
    for (size_t e = 0; e < edges.size(); ++e) {
        boxes[e].grow(mesh.positions[edges[e][0]] - grow), boxes[e].grow(mesh.positions[edges[e][0]] + grow);
        boxes[e].grow(mesh.positions[edges[e][1]] - grow), boxes[e].grow(mesh.positions[edges[e][1]] + grow);
        vertices.push_back(edges[e][0]), vertices.push_back(edges[e][1]);
    }
    std::sort(vertices.begin(), vertices.end());
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    const TriangleTree tree(boxes);
    std::vector<TJunction> found;
    for (uint32_t v : vertices) {
        const Vec3 p = mesh.positions[v];
        tree.overlapping(Aabb{p, p}, [&](uint32_t slot) {
            const EdgeRef& e = edges[tree.primitive(slot)];
            if (e[0] == v || e[1] == v) return;
            const Vec3 a = mesh.positions[e[0]], b = mesh.positions[e[1]];
            if (length(p - a) <= tol || length(p - b) <= tol) return;
            const Vec3 d = b - a;
            const double s = dot(p - a, d) / dot(d, d);
            if (s <= 0 || s >= 1) return;
            if (length(p - (a + d * s)) <= tol) found.push_back({v, e[0], e[1]});
        });
    }
    std::sort(found.begin(), found.end());
    out.count = found.size();
    out.examples.assign(found.begin(), found.begin() + static_cast<std::ptrdiff_t>(std::min(max_examples, found.size())));
    return out;
}

}  // namespace

bool degenerateTriangle(Vec3 a, Vec3 b, Vec3 c, double tol) {
    const double longest = std::max({length(b - a), length(c - b), length(a - c)});
    return longest == 0 || length(cross(b - a, c - a)) <= tol * longest;
}

SolidCheck checkSolid(const Mesh& mesh, const SolidCheckOptions& options) {
    const std::vector<Triangle>& triangles = mesh.triangles;
    const size_t k_max = options.max_examples;
    SolidCheck out;
    out.weld_tolerance = options.weld_tolerance;
    const Weld weld = weldPositions(mesh.positions, options.weld_tolerance);
    out.welded_vertices = weld.merged;
    auto welded = [&](size_t t) {
        const Triangle& tr = triangles[t];
        return Triangle{weld.representative[tr[0]], weld.representative[tr[1]], weld.representative[tr[2]]};
    };

    // Degenerate triangles: two corners welded, or the height over the longest
    // edge (twice the area over its length) within the tolerance.
    for (size_t t = 0; t < triangles.size(); ++t) {
        const Triangle v = welded(t);
        bool degenerate = v[0] == v[1] || v[1] == v[2] || v[2] == v[0];
        degenerate = degenerate || degenerateTriangle(mesh.positions[triangles[t][0]], mesh.positions[triangles[t][1]],
                                                      mesh.positions[triangles[t][2]], options.weld_tolerance);
        if (degenerate) note(out.degenerate_triangles, static_cast<uint32_t>(t), k_max);
    }

    std::vector<Use> uses;
    uses.reserve(triangles.size() * 3);
    for (size_t t = 0; t < triangles.size(); ++t) {
        const Triangle v = welded(t);
        for (uint8_t k = 0; k < 3; ++k) {
            const auto n = static_cast<uint8_t>((k + 1) % 3);
            if (v[k] == v[n]) continue;  // between welded corners: not an edge
            const bool forward = v[k] < v[n];
            uses.push_back({std::min(v[k], v[n]), std::max(v[k], v[n]), static_cast<uint32_t>(t), forward ? k : n,
                            forward ? n : k, forward});
        }
    }
    // By edge, and in triangle order within one (the order they were made in).
    uses = bucketSorted(uses, mesh.positions.size(), [](const Use& u) { return u.lo; },
                        [](const Use& a, const Use& b) { return a.hi < b.hi; });

    const Components components = connectedComponents(triangles, weld);
    out.components.resize(components.count);
    std::vector<char> open(components.count, 0), misoriented(components.count, 0);
    UnionFind corners(triangles.size() * 3);
    UnionFind boundary(mesh.positions.size());
    std::vector<EdgeRef> boundary_list;
    for (size_t i = 0; i < uses.size();) {
        size_t j = i;
        size_t forward = 0;
        for (; j < uses.size() && uses[j].lo == uses[i].lo && uses[j].hi == uses[i].hi; ++j) forward += uses[j].forward;
        const size_t count = j - i, backward = count - forward;
        const EdgeRef edge{uses[i].lo, uses[i].hi};
        const uint32_t component = components.triangle_component[uses[i].triangle];
        ++out.components[component].edges;
        if (count == 1) {
            note(out.boundary_edges, edge, k_max);
            boundary.unite(edge[0], edge[1]);
            boundary_list.push_back(edge);
        }
        if (count >= 3) note(out.nonmanifold_edges, edge, k_max);
        if (count != 2) open[component] = 1;
        if (forward > 1 || backward > 1) {
            note(out.misoriented_edges, edge, k_max);
            misoriented[component] = 1;
        }
        for (size_t u = i + 1; u < j; ++u) {
            corners.unite(3 * uses[i].triangle + uses[i].lo_corner, 3 * uses[u].triangle + uses[u].lo_corner);
            corners.unite(3 * uses[i].triangle + uses[i].hi_corner, 3 * uses[u].triangle + uses[u].hi_corner);
        }
        i = j;
    }

    // Holes: connected pieces of the boundary edges.
    {
        std::vector<char> on_boundary(mesh.positions.size(), 0);
        for (size_t i = 0; i < uses.size();) {
            size_t j = i;
            while (j < uses.size() && uses[j].lo == uses[i].lo && uses[j].hi == uses[i].hi) ++j;
            if (j - i == 1) on_boundary[uses[i].lo] = 1;
            i = j;
        }
        std::vector<uint32_t> holes;
        for (size_t v = 0; v < on_boundary.size(); ++v)
            if (on_boundary[v]) holes.push_back(boundary.find(static_cast<uint32_t>(v)));
        std::sort(holes.begin(), holes.end());
        out.holes = static_cast<size_t>(std::unique(holes.begin(), holes.end()) - holes.begin());
    }

    // Fans: the corner classes at each welded vertex (a degenerate triangle's
    // corners at one vertex are one corner). Every class lies at one vertex,
    // so a vertex's fans are the class roots among its corners.
    for (size_t t = 0; t < triangles.size(); ++t) {
        const Triangle v = welded(t);
        for (int k = 0; k < 3; ++k)
            for (int m = 0; m < k; ++m)
                if (v[k] == v[m]) corners.unite(static_cast<uint32_t>(3 * t + k), static_cast<uint32_t>(3 * t + m));
    }
    {
        std::vector<uint32_t> fans(mesh.positions.size(), 0);
        for (size_t t = 0; t < triangles.size(); ++t) {
            const Triangle v = welded(t);
            for (int k = 0; k < 3; ++k) {
                const auto c = static_cast<uint32_t>(3 * t + k);
                fans[v[k]] += corners.find(c) == c;
            }
        }
        for (size_t v = 0; v < fans.size(); ++v)
            if (fans[v] > 1) note(out.nonmanifold_vertices, static_cast<uint32_t>(v), k_max);
    }

    // Duplicates: the same three welded vertices, in either winding.
    {
        struct Key {
            Triangle sorted;
            uint32_t triangle;
        };
        std::vector<Key> keys;
        keys.reserve(triangles.size());
        for (size_t t = 0; t < triangles.size(); ++t) {
            Triangle v = welded(t);
            if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0]) continue;  // degenerate: counted as such
            std::sort(v.begin(), v.end());
            keys.push_back({v, static_cast<uint32_t>(t)});
        }
        keys = bucketSorted(keys, mesh.positions.size(), [](const Key& k) { return k.sorted[0]; }, [](const Key& a, const Key& b) {
            return a.sorted[1] != b.sorted[1] ? a.sorted[1] < b.sorted[1] : a.sorted[2] < b.sorted[2];
        });
        for (size_t i = 0; i < keys.size();) {
            size_t j = i + 1;
            for (; j < keys.size() && keys[j].sorted == keys[i].sorted; ++j)
                note(out.duplicate_triangles, TrianglePair{keys[j].triangle, keys[i].triangle}, k_max);
            i = j;
        }
        std::sort(out.duplicate_triangles.examples.begin(), out.duplicate_triangles.examples.end());
    }

    // Per component: counts, closedness, orientation, volume, Euler characteristic.
    std::vector<std::vector<Triangle>> members(components.count);
    for (size_t t = 0; t < triangles.size(); ++t) members[components.triangle_component[t]].push_back(triangles[t]);
    {
        // Components meet in no vertex, so each used vertex counts for the one it is in.
        std::vector<char> counted(mesh.positions.size(), 0);
        for (size_t t = 0; t < triangles.size(); ++t)
            for (uint32_t v : welded(t))
                if (!counted[v]) counted[v] = 1, ++out.components[components.triangle_component[t]].vertices;
    }
    for (size_t c = 0; c < components.count; ++c) {
        ComponentCheck& k = out.components[c];
        k.triangles = members[c].size();
        k.closed = !open[c];
        k.oriented = !misoriented[c];
        k.volume = integrateVolume(mesh.positions, members[c]).volume;
        k.euler = static_cast<long>(k.vertices) - static_cast<long>(k.edges) + static_cast<long>(k.triangles);
        if (k.closed && k.oriented) {
            k.genus = (2 - k.euler) / 2;
            if (k.volume < 0) note(out.inward_components, static_cast<uint32_t>(c), k_max);
        }
    }

    out.t_junctions = findTJunctions(mesh, boundary_list, options.weld_tolerance, k_max);

    if (options.self_intersections) {
        out.self_intersections = findSelfIntersections(mesh, weld, k_max, options.threads);
        out.self_intersections_checked = true;
    }

    // Boundary edges that only the weld closed.
    // (Nothing to count when the weld only joined exactly equal positions.)
    bool inexact = false;
    for (size_t v = 0; v < mesh.positions.size() && !inexact; ++v)
        inexact = mesh.positions[weld.representative[v]] != mesh.positions[v];
    if (inexact) {
        const Weld exact = weldPositions(mesh.positions, 0);
        const size_t exact_boundary = analyzeEdges(triangles, exact).boundary_edges;
        out.edges_closed_by_weld = exact_boundary > out.boundary_edges.count ? exact_boundary - out.boundary_edges.count : 0;
    }
    return out;
}

}  // namespace solidkit
