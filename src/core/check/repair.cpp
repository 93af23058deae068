// Repair in the order each step needs the last: weld (so coincident corners
// are one vertex), drop degenerate and duplicate triangles (so every edge
// counts its real uses), orient each piece joined by two-triangle edges (the
// smaller orientation class is flipped), then turn closed, consistently
// oriented components of negative volume outward.
#include "core/check/repair.h"

#include <algorithm>
#include <numeric>
#include <span>

#include "core/check/solid_check.h"
#include "core/mass/mass.h"
#include "core/mesh/edge_index.h"
#include "core/mesh/topology.h"

namespace solidkit {
namespace {

void reverse(Triangle& t) { std::swap(t[1], t[2]); }

// The welded triangles that are neither degenerate (degenerateTriangles, the
// check's own judgement) nor a later duplicate of another kept one.
std::vector<Triangle> keptTriangles(const Mesh& mesh, const Weld& weld, double weld_tolerance, RepairReport& report) {
    const EdgeIndex index(mesh.triangles, weld.representative);
    const std::vector<char> degenerate = degenerateTriangles(mesh, index, weld_tolerance);
    std::vector<char> keep(mesh.triangles.size(), 1);
    for (size_t t = 0; t < keep.size(); ++t)
        if (degenerate[t]) keep[t] = 0, ++report.degenerate_dropped;
    for (const std::array<uint32_t, 2>& pair : index.duplicatePairs(degenerate)) keep[pair[0]] = 0, ++report.duplicates_dropped;
    std::vector<Triangle> kept;
    for (size_t t = 0; t < keep.size(); ++t)
        if (keep[t]) kept.push_back(index.welded(t));
    return kept;
}

// The vertices `kept` still uses, renumbered in input order; `kept` is rewritten onto them.
std::vector<Vec3> usedPositions(std::span<const Vec3> positions, std::vector<Triangle>& kept) {
    std::vector<Vec3> out;
    std::vector<uint32_t> index(positions.size(), UINT32_MAX);
    for (const Triangle& t : kept)
        for (uint32_t v : t) index[v] = 0;
    for (size_t v = 0; v < index.size(); ++v)
        if (index[v] == 0) {
            index[v] = static_cast<uint32_t>(out.size());
            out.push_back(positions[v]);
        }
    for (Triangle& t : kept)
        for (uint32_t& v : t) v = index[v];
    return out;
}

}  // namespace

RepairResult repairMesh(const Mesh& mesh, double weld_tolerance) {
    RepairResult result;
    RepairReport& report = result.report;
    const Weld weld = weldPositions(mesh.positions, weld_tolerance);
    std::vector<Triangle> kept = keptTriangles(mesh, weld, weld_tolerance, report);
    result.mesh.positions = usedPositions(mesh.positions, kept);
    for (size_t v = 0; v < mesh.positions.size(); ++v) report.vertices_welded += weld.representative[v] != v;

    // Orientation across two-triangle edges (orientationClasses): in each
    // orientable piece the smaller class is flipped; on a tie, the one without
    // the piece's lowest triangle.
    const size_t n = kept.size();
    std::vector<uint32_t> identity(result.mesh.positions.size());
    std::iota(identity.begin(), identity.end(), 0u);
    std::vector<char> flipped(n, 0);
    auto flip = [&](size_t t) {
        reverse(kept[t]);
        flipped[t] ^= 1;
    };
    {
        const OrientationClasses classes = orientationClasses(EdgeIndex(kept, identity));
        for (const OrientationClasses::Piece& p : classes.pieces) report.nonorientable_pieces += !p.orientable;
        for (size_t t = 0; t < n; ++t) {
            const OrientationClasses::Piece& p = classes.pieces[classes.piece[t]];
            const int8_t flipped_class = p.flipped * 2 <= p.triangles ? 1 : 0;
            if (p.orientable && classes.parity[t] == flipped_class) flip(t);
        }
    }

    // Closed, consistently oriented components facing inward: reversed. One
    // index of the oriented triangles gives every component's edge facts
    // (all uses of an edge lie in one component).
    {
        Weld same;
        same.representative = identity;
        const Components components = connectedComponents(kept, same);
        const EdgeIndex index(kept, identity);
        std::vector<char> closed_oriented(components.count, 1);
        for (size_t e = 0; e < index.edges().size(); ++e) {
            const IndexedEdge& edge = index.edges()[e];
            if (edge.uses != 2 || edge.misoriented())
                closed_oriented[components.triangle_component[index.uses(e)[0].triangle]] = 0;
        }
        std::vector<std::vector<Triangle>> members(components.count);
        std::vector<std::vector<uint32_t>> member_index(components.count);
        for (size_t t = 0; t < n; ++t) {
            members[components.triangle_component[t]].push_back(kept[t]);
            member_index[components.triangle_component[t]].push_back(static_cast<uint32_t>(t));
        }
        for (size_t c = 0; c < components.count; ++c) {
            if (!closed_oriented[c]) continue;
            if (integrateVolume(result.mesh.positions, members[c]).volume >= 0) continue;
            for (uint32_t t : member_index[c]) flip(t);
            ++report.components_reversed;
        }
    }
    report.triangles_flipped = static_cast<size_t>(std::count(flipped.begin(), flipped.end(), 1));
    result.mesh.triangles = std::move(kept);
    return result;
}

}  // namespace solidkit
