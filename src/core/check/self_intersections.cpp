// Self-intersections: the triangle tree over the triangles' boxes is walked
// against itself for pairs of overlapping boxes (each pair of subtrees once),
// and every candidate pair whose own boxes overlap goes to the exact test
// (trianglesIntersect, intersect.h) on the welded corners. The top of the walk
// is cut into independent tasks that run in parallel; the pairs found are
// sorted, so the result does not depend on the thread count.
#include <algorithm>
#include <cstdint>

#include "core/base/parallel.h"
#include "core/check/solid_check.h"
#include "core/exact/intersect.h"
#include "core/exact/predicates.h"
#include "core/mesh/mesh.h"
#include "core/query/raycast.h"
#include "core/spatial/triangle_tree.h"

namespace solidkit {
namespace {

// Exactly collinear corners: every axis-aligned projection is a segment.
bool collinear(Vec3 a, Vec3 b, Vec3 c) {
    return orient2d(a.x, a.y, b.x, b.y, c.x, c.y) == 0 && orient2d(a.y, a.z, b.y, b.z, c.y, c.z) == 0 &&
           orient2d(a.z, a.x, b.z, b.x, c.z, c.x) == 0;
}

// The welded triangles (indices into the mesh's positions), the tree over
// them, and each slot's box in float, rounded outward, in slot order: the walk
// culls a candidate pair by those boxes, read in sequence, and reads the
// corners only for the pairs left. A pair whose double boxes are apart may
// meet in float; the exact test then finds no crossing, so what is found is
// the same. 37 bytes a triangle besides the tree, where the corners and
// double boxes kept 133.
class WeldedTriangles {
public:
    WeldedTriangles(const Mesh& mesh, const Weld& weld, int threads) : positions_(mesh.positions) {
        const size_t n = mesh.triangles.size();
        ids_.resize(n);
        usable_.resize(n);
        for (size_t t = 0; t < n; ++t) {
            for (int k = 0; k < 3; ++k) ids_[t][k] = weld.representative[mesh.triangles[t][k]];
            const auto& v = ids_[t];
            usable_[t] = v[0] != v[1] && v[1] != v[2] && v[2] != v[0] &&
                         !collinear(positions_[v[0]], positions_[v[1]], positions_[v[2]]);
        }
        BvhOptions options;
        options.bins = 8;  // a coarser build than for rays: pair culling needs tight boxes less
        options.threads = threads;  // the build's threads too: on one thread, one
        tree_ = TriangleTree(positions_, ids_, options);
        boxes_.resize(tree_.slotCount());
        for (uint32_t slot = 0; slot < boxes_.size(); ++slot) {
            Aabb b;
            for (uint32_t v : ids_[tree_.primitive(slot)]) b.grow(positions_[v]);
            boxes_[slot] = FloatBox::around(b);
        }
    }

    const TriangleTree& tree() const { return tree_; }

    // Every intersecting triangle pair under `start`, (lower, higher) index.
    void walk(TriangleTree::NodePair start, std::vector<TrianglePair>& found) const {
        tree_.selfPairs(start, [&](uint32_t i, uint32_t j) {
            if (!boxes_[i].meets(boxes_[j])) return;
            const uint32_t s = tree_.primitive(i), t = tree_.primitive(j);
            if (!usable_[s] || !usable_[t]) return;
            if (trianglesIntersect(corners(s), ids_[s], corners(t), ids_[t])) found.push_back({std::min(s, t), std::max(s, t)});
        });
    }

private:
    std::array<Vec3, 3> corners(uint32_t t) const {
        return {positions_[ids_[t][0]], positions_[ids_[t][1]], positions_[ids_[t][2]]};
    }

    std::span<const Vec3> positions_;
    TriangleTree tree_;
    std::vector<std::array<uint32_t, 3>> ids_;
    std::vector<FloatBox> boxes_;  // by slot
    std::vector<char> usable_;     // by triangle
};

}  // namespace

Finding<TrianglePair> findSelfIntersections(const Mesh& mesh, const Weld& weld, size_t max_examples, int threads,
                                            const std::function<void(double done)>& progress) {
    Finding<TrianglePair> out;
    const WeldedTriangles welded(mesh, weld, threads);
    if (welded.tree().empty()) return out;
    const std::vector<TriangleTree::NodePair> tasks = welded.tree().selfPairTasks(64);
    std::vector<std::vector<TrianglePair>> found(tasks.size());
    std::function<void(size_t)> after;
    if (progress) after = [&](size_t done) { progress(static_cast<double>(done) / static_cast<double>(tasks.size())); };
    parallelRounds(tasks.size(), 1, threads, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) welded.walk(tasks[i], found[i]);
    }, after);
    std::vector<TrianglePair> all;
    for (const auto& f : found) all.insert(all.end(), f.begin(), f.end());
    std::sort(all.begin(), all.end());
    out.count = all.size();
    out.examples.assign(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(std::min(max_examples, all.size())));
    return out;
}

CrossingBodies crossingBodies(const Mesh& mesh, const Weld& weld, int threads, bool within) {
    CrossingBodies out;
    const Components parts = connectedComponents(mesh.triangles, weld);
    out.bodies = parts.count;
    if (parts.count < 2 && !within) return out;
    std::vector<uint32_t> crossing_itself;  // triangles of the pairs within one body
    std::vector<uint8_t> crosses_another(parts.count, 0);
    for (const TrianglePair& pair : findSelfIntersections(mesh, weld, SIZE_MAX, threads).examples) {
        if (parts.triangle_component[pair[0]] != parts.triangle_component[pair[1]]) {
            ++out.pairs;
            crosses_another[parts.triangle_component[pair[0]]] = crosses_another[parts.triangle_component[pair[1]]] = 1;
        } else {
            ++out.pairs_within;
            crossing_itself.insert(crossing_itself.end(), {pair[0], pair[1]});
        }
    }
    // One probe per body that crosses no other, beside its largest
    // triangle: a body inside another that faces the same way crosses
    // nothing.
    std::vector<uint32_t> body_probe(parts.count, UINT32_MAX);
    if (parts.count >= 2) {
        std::vector<double> largest(parts.count, 0);
        for (uint32_t t = 0; t < mesh.triangles.size(); ++t) {
            const Triangle& tri = mesh.triangles[t];
            const Vec3 a = mesh.positions[weld.representative[tri[0]]], b = mesh.positions[weld.representative[tri[1]]],
                       c = mesh.positions[weld.representative[tri[2]]];
            const double area = length(cross(b - a, c - a));
            const uint32_t body = parts.triangle_component[t];
            if (!crosses_another[body] && area > largest[body]) largest[body] = area, body_probe[body] = t;
        }
    }
    if (!within) crossing_itself.clear();
    std::sort(crossing_itself.begin(), crossing_itself.end());
    crossing_itself.erase(std::unique(crossing_itself.begin(), crossing_itself.end()), crossing_itself.end());
    std::vector<uint32_t> probes = crossing_itself;
    for (uint32_t t : body_probe)
        if (t != UINT32_MAX) probes.push_back(t);
    if (probes.empty()) return out;
    std::vector<Vec3> welded(mesh.positions.size());
    for (size_t i = 0; i < welded.size(); ++i) welded[i] = mesh.positions[weld.representative[i]];
    const double step = kOverlapProbe * bounds(mesh).diagonal();
    const RayTracer tracer(welded, mesh.triangles);
    std::vector<uint8_t> twice(probes.size(), 0);
    parallelChunks(probes.size(), 16, threads, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            const Triangle& t = mesh.triangles[probes[i]];
            const Vec3 a = welded[t[0]], b = welded[t[1]], c = welded[t[2]];
            const Vec3 n = cross(b - a, c - a);
            if (!(length(n) > 0)) continue;
            const Vec3 probe = (a + b + c) / 3.0 - normalized(n) * step;
            const long w = containsByRay(tracer, probe).winding;
            twice[i] = w >= 2 || w <= -2;
        }
    });
    out.probes = crossing_itself.size();
    for (size_t i = 0; i < probes.size(); ++i) {
        if (i < crossing_itself.size()) out.wound_twice += twice[i];
        else out.nested += twice[i];
    }
    return out;
}

}  // namespace solidkit
