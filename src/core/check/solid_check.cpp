// The solid checks, each a pass over the edge index (edge_index.h): the
// welded triangles' edge uses grouped by edge, so every per-edge count is one
// pass. In order: degenerate triangles, the edges (boundary, non-manifold,
// misoriented, per component), holes (connected pieces of the boundary),
// bow-tie vertices (corner fans), duplicate triangles, the components
// (volume, Euler characteristic), T-junctions, self-intersections, and the
// boundary edges only the weld closed. The criteria are those of the talk
// Interaction With 3D Geometry, slides 16-18.
#include "core/check/solid_check.h"

#include <algorithm>
#include <cmath>
#include <span>

#include "core/spatial/triangle_tree.h"
#include "core/mass/mass.h"

namespace solidkit {
namespace {

template <class Example>
void note(Finding<Example>& finding, const Example& example, size_t max_examples) {
    if (finding.examples.size() < max_examples) finding.examples.push_back(example);
    ++finding.count;
}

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

std::vector<char> degenerateTriangles(const Mesh& mesh, const EdgeIndex& index, double tol) {
    std::vector<char> out(index.triangleCount(), 0);
    for (size_t t = 0; t < out.size(); ++t) {
        const Triangle& w = index.welded(t);
        out[t] = index.degenerate(t) ||
                 degenerateTriangle(mesh.positions[w[0]], mesh.positions[w[1]], mesh.positions[w[2]], tol);
    }
    return out;
}

namespace {

void findDegenerate(const Mesh& mesh, const EdgeIndex& index, double tol, size_t k_max, SolidCheck& out) {
    const std::vector<char> degenerate = degenerateTriangles(mesh, index, tol);
    for (size_t t = 0; t < degenerate.size(); ++t)
        if (degenerate[t]) note(out.degenerate_triangles, static_cast<uint32_t>(t), k_max);
}

// What the edge pass leaves for later passes: per component, whether some
// edge is not used exactly twice and whether some edge is misoriented; and
// the boundary edges, in edge order.
struct EdgeScan {
    std::vector<char> open, misoriented;
    std::vector<EdgeRef> boundary;
};

EdgeScan scanEdges(const EdgeIndex& index, const Components& components, size_t k_max, SolidCheck& out) {
    EdgeScan scan;
    scan.open.assign(components.count, 0);
    scan.misoriented.assign(components.count, 0);
    for (size_t e = 0; e < index.edges().size(); ++e) {
        const IndexedEdge& edge = index.edges()[e];
        const EdgeRef ref{edge.lo, edge.hi};
        const uint32_t component = components.triangle_component[index.uses(e)[0].triangle];
        ++out.components[component].edges;
        if (edge.boundary()) {
            note(out.boundary_edges, ref, k_max);
            scan.boundary.push_back(ref);
        }
        if (edge.nonmanifold()) note(out.nonmanifold_edges, ref, k_max);
        if (edge.uses != 2) scan.open[component] = 1;
        if (edge.misoriented()) {
            note(out.misoriented_edges, ref, k_max);
            scan.misoriented[component] = 1;
        }
    }
    return scan;
}

void findNonmanifoldVertices(const EdgeIndex& index, size_t k_max, SolidCheck& out) {
    const std::vector<uint32_t> fans = index.fanCounts();
    for (size_t v = 0; v < fans.size(); ++v)
        if (fans[v] > 1) note(out.nonmanifold_vertices, static_cast<uint32_t>(v), k_max);
}

// The first examples in the order duplicatePairs gives them, then sorted.
void findDuplicates(const EdgeIndex& index, size_t k_max, SolidCheck& out) {
    for (const std::array<uint32_t, 2>& pair : index.duplicatePairs()) note(out.duplicate_triangles, TrianglePair{pair[0], pair[1]}, k_max);
    std::sort(out.duplicate_triangles.examples.begin(), out.duplicate_triangles.examples.end());
}

// Per component: counts, closedness, orientation, volume, Euler characteristic.
void summarizeComponents(const Mesh& mesh, const EdgeIndex& index, const Components& components, const EdgeScan& scan,
                         size_t k_max, SolidCheck& out) {
    const std::vector<Triangle>& triangles = mesh.triangles;
    std::vector<std::vector<Triangle>> members(components.count);
    for (size_t t = 0; t < triangles.size(); ++t) members[components.triangle_component[t]].push_back(triangles[t]);
    {
        // Components meet in no vertex, so each used vertex counts for the one it is in.
        std::vector<char> counted(mesh.positions.size(), 0);
        for (size_t t = 0; t < triangles.size(); ++t)
            for (uint32_t v : index.welded(t))
                if (!counted[v]) counted[v] = 1, ++out.components[components.triangle_component[t]].vertices;
    }
    for (size_t c = 0; c < components.count; ++c) {
        ComponentCheck& k = out.components[c];
        k.triangles = members[c].size();
        k.closed = !scan.open[c];
        k.oriented = !scan.misoriented[c];
        k.volume = integrateVolume(mesh.positions, members[c]).volume;
        k.euler = static_cast<long>(k.vertices) - static_cast<long>(k.edges) + static_cast<long>(k.triangles);
        if (k.closed && k.oriented) {
            k.genus = (2 - k.euler) / 2;
            if (k.volume < 0) note(out.inward_components, static_cast<uint32_t>(c), k_max);
        }
    }
}

// Boundary edges that only the weld closed: those used once when only
// exactly equal positions are joined, less those still boundary. Nothing to
// count when the weld only joined exactly equal positions.
size_t edgesClosedByWeld(const Mesh& mesh, const Weld& weld, size_t boundary_edges) {
    bool inexact = false;
    for (size_t v = 0; v < mesh.positions.size() && !inexact; ++v)
        inexact = mesh.positions[weld.representative[v]] != mesh.positions[v];
    if (!inexact) return 0;
    const Weld exact = weldPositions(mesh.positions, 0);
    const size_t exact_boundary = analyzeEdges(mesh.triangles, exact).boundary_edges;
    return exact_boundary > boundary_edges ? exact_boundary - boundary_edges : 0;
}

}  // namespace

SolidCheck checkSolid(const Mesh& mesh, const SolidCheckOptions& options) {
    const size_t k_max = options.max_examples;
    SolidCheck out;
    out.weld_tolerance = options.weld_tolerance;
    // The passes' shares of a typical run (spot_loop4: weld 0.1, topology 0.3, self-intersections 0.6).
    auto pass = [&](std::string_view name, double done) {
        if (options.progress) options.progress(name, done);
    };
    pass("weld", 0.0);
    const Weld weld = weldPositions(mesh.positions, options.weld_tolerance, options.threads);
    out.welded_vertices = weld.merged;
    {
        // The topology passes, in a scope of their own: the edge index and
        // the components' tables are freed before the self-intersection pass
        // builds its tree, which is check's peak.
        pass("topology", 0.1);
        const EdgeIndex index(mesh.triangles, weld.representative);
        findDegenerate(mesh, index, options.weld_tolerance, k_max, out);
        const Components components = connectedComponents(mesh.triangles, weld);
        out.components.resize(components.count);
        const EdgeScan scan = scanEdges(index, components, k_max, out);
        out.holes = index.boundaryPieces().count;
        findNonmanifoldVertices(index, k_max, out);
        findDuplicates(index, k_max, out);
        summarizeComponents(mesh, index, components, scan, k_max, out);
        out.t_junctions = findTJunctions(mesh, scan.boundary, options.weld_tolerance, k_max);
    }
    if (options.self_intersections) {
        pass("self-intersections", 0.4);
        std::function<void(double)> within;
        if (options.progress) within = [&](double done) { pass("self-intersections", 0.4 + 0.6 * done); };
        out.self_intersections = findSelfIntersections(mesh, weld, k_max, options.threads, within);
        out.self_intersections_checked = true;
    }
    out.edges_closed_by_weld = edgesClosedByWeld(mesh, weld, out.boundary_edges.count);
    return out;
}

}  // namespace solidkit
