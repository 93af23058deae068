// Repair in the order each step needs the last: weld (so coincident corners
// are one vertex), drop degenerate and duplicate triangles (so every edge
// counts its real uses), orient each piece joined by two-triangle edges
// (breadth first from its lowest triangle; the smaller class is flipped), then
// turn closed, consistently oriented components of negative volume outward.
#include "core/repair.h"

#include <algorithm>
#include <array>
#include <numeric>
#include <span>

#include "core/mass.h"
#include "core/solid_check.h"
#include "core/topology.h"

namespace solidkit {
namespace {

struct Use {
    uint64_t key;  // (lo << 32) | hi
    uint32_t triangle;
    bool forward;  // the triangle runs lo -> hi
};

std::vector<Use> edgeUses(std::span<const Triangle> triangles) {
    std::vector<Use> uses;
    uses.reserve(triangles.size() * 3);
    for (size_t t = 0; t < triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) {
            const uint32_t a = triangles[t][k], b = triangles[t][(k + 1) % 3];
            const uint64_t lo = std::min(a, b), hi = std::max(a, b);
            uses.push_back({(lo << 32) | hi, static_cast<uint32_t>(t), a < b});
        }
    std::sort(uses.begin(), uses.end(), [](const Use& x, const Use& y) {
        return x.key != y.key ? x.key < y.key : x.triangle < y.triangle;
    });
    return uses;
}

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

    // Orientation across two-triangle edges: links (other triangle, same direction).
    const size_t n = kept.size();
    std::vector<std::vector<std::pair<uint32_t, bool>>> links(n);
    {
        const std::vector<Use> uses = edgeUses(kept);
        for (size_t i = 0; i < uses.size();) {
            size_t j = i;
            while (j < uses.size() && uses[j].key == uses[i].key) ++j;
            if (j - i == 2 && uses[i].triangle != uses[i + 1].triangle) {
                const bool same = uses[i].forward == uses[i + 1].forward;
                links[uses[i].triangle].push_back({uses[i + 1].triangle, same});
                links[uses[i + 1].triangle].push_back({uses[i].triangle, same});
            }
            i = j;
        }
    }
    std::vector<char> flipped(n, 0);
    auto flip = [&](uint32_t t) {
        reverse(kept[t]);
        flipped[t] ^= 1;
    };
    std::vector<int8_t> parity(n, -1);
    std::vector<uint32_t> piece;
    for (size_t seed = 0; seed < n; ++seed) {
        if (parity[seed] >= 0) continue;
        piece.clear();
        parity[seed] = 0;
        piece.push_back(static_cast<uint32_t>(seed));
        bool orientable = true;
        size_t ones = 0;
        for (size_t head = 0; head < piece.size(); ++head) {
            const uint32_t t = piece[head];
            ones += parity[t] == 1;
            for (const auto& [other, same] : links[t]) {
                const int8_t want = static_cast<int8_t>(same ? 1 - parity[t] : parity[t]);
                if (parity[other] < 0) {
                    parity[other] = want;
                    piece.push_back(other);
                } else if (parity[other] != want) {
                    orientable = false;
                }
            }
        }
        if (!orientable) {
            ++report.nonorientable_pieces;
            continue;
        }
        // Flip the smaller class; on a tie, the one without the seed.
        const int8_t flipped_class = ones * 2 <= piece.size() ? 1 : 0;
        for (uint32_t t : piece)
            if (parity[t] == flipped_class) flip(t);
    }

    // Closed, consistently oriented components facing inward: reversed.
    {
        Weld identity;
        identity.representative.resize(result.mesh.positions.size());
        std::iota(identity.representative.begin(), identity.representative.end(), 0u);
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
