// Repair in the order each step needs the last: weld (so coincident corners
// are one vertex), drop degenerate and duplicate triangles (so every edge
// counts its real uses), orient each piece joined by two-triangle edges (the
// smaller orientation class is flipped), then turn closed, consistently
// oriented components of negative volume outward.
#include "core/check/repair.h"

#include <algorithm>
#include <array>
#include <numeric>
#include <span>

#include "core/mass/mass.h"
#include "core/check/solid_check.h"
#include "core/mesh/topology.h"

namespace solidkit {
namespace {

void reverse(Triangle& t) { std::swap(t[1], t[2]); }

}  // namespace

RepairResult repairMesh(const Mesh& mesh, double weld_tolerance) {
    RepairResult result;
    RepairReport& report = result.report;
    const Weld weld = weldPositions(mesh.positions, weld_tolerance);

    // Weld, then keep the triangles that are neither degenerate nor a later duplicate.
    std::vector<Triangle> kept;
    {
        struct Key {
            Triangle sorted;
            uint32_t triangle;
        };
        std::vector<Key> keys;
        std::vector<Triangle> welded(mesh.triangles.size());
        std::vector<char> keep(mesh.triangles.size(), 1);
        for (size_t t = 0; t < mesh.triangles.size(); ++t) {
            Triangle& w = welded[t];
            for (int k = 0; k < 3; ++k) w[k] = weld.representative[mesh.triangles[t][k]];
            if (w[0] == w[1] || w[1] == w[2] || w[2] == w[0] ||
                degenerateTriangle(mesh.positions[w[0]], mesh.positions[w[1]], mesh.positions[w[2]], weld_tolerance)) {
                keep[t] = 0;
                ++report.degenerate_dropped;
                continue;
            }
            Triangle s = w;
            std::sort(s.begin(), s.end());
            keys.push_back({s, static_cast<uint32_t>(t)});
        }
        std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
            return a.sorted != b.sorted ? a.sorted < b.sorted : a.triangle < b.triangle;
        });
        for (size_t i = 1; i < keys.size(); ++i)
            if (keys[i].sorted == keys[i - 1].sorted) keep[keys[i].triangle] = 0, ++report.duplicates_dropped;
        for (size_t t = 0; t < welded.size(); ++t)
            if (keep[t]) kept.push_back(welded[t]);
    }

    // The vertices still used, renumbered in input order.
    {
        std::vector<uint32_t> index(mesh.positions.size(), UINT32_MAX);
        for (const Triangle& t : kept)
            for (uint32_t v : t) index[v] = 0;
        for (size_t v = 0; v < index.size(); ++v)
            if (index[v] == 0) {
                index[v] = static_cast<uint32_t>(result.mesh.positions.size());
                result.mesh.positions.push_back(mesh.positions[v]);
            }
        for (Triangle& t : kept)
            for (uint32_t& v : t) v = index[v];
    }
    for (size_t v = 0; v < mesh.positions.size(); ++v) report.vertices_welded += weld.representative[v] != v;

    // Orientation across two-triangle edges (orientationClasses): in each
    // orientable piece the smaller class is flipped; on a tie, the one without
    // the piece's lowest triangle.
    const size_t n = kept.size();
    Weld identity;
    identity.representative.resize(result.mesh.positions.size());
    std::iota(identity.representative.begin(), identity.representative.end(), 0u);
    std::vector<char> flipped(n, 0);
    auto flip = [&](size_t t) {
        reverse(kept[t]);
        flipped[t] ^= 1;
    };
    {
        const OrientationClasses classes = orientationClasses(kept, identity);
        for (const OrientationClasses::Piece& p : classes.pieces) report.nonorientable_pieces += !p.orientable;
        for (size_t t = 0; t < n; ++t) {
            const OrientationClasses::Piece& p = classes.pieces[classes.piece[t]];
            const int8_t flipped_class = p.flipped * 2 <= p.triangles ? 1 : 0;
            if (p.orientable && classes.parity[t] == flipped_class) flip(t);
        }
    }

    // Closed, consistently oriented components facing inward: reversed.
    {
        const Components components = connectedComponents(kept, identity);
        std::vector<std::vector<Triangle>> members(components.count);
        std::vector<std::vector<uint32_t>> member_index(components.count);
        for (size_t t = 0; t < n; ++t) {
            members[components.triangle_component[t]].push_back(kept[t]);
            member_index[components.triangle_component[t]].push_back(static_cast<uint32_t>(t));
        }
        for (size_t c = 0; c < components.count; ++c) {
            const EdgeFacts facts = analyzeEdges(members[c], identity);
            if (!facts.closed || !facts.consistently_oriented) continue;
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
