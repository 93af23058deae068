// The solid precondition: the edge facts after the weld (analyzeEdges), the
// flipped triangles when the winding is inconsistent (countFlippedTriangles),
// and for a solid the welded triangles, turned when their signed volume
// (signedVolume) is negative.
#include "core/check/solid_surface.h"

#include <utility>

#include "core/mass/mass.h"

namespace solidkit {

SolidSurface solidSurface(std::span<const Vec3> positions, std::span<const Triangle> triangles, const Weld& weld,
                          int threads) {
    SolidSurface s;
    s.edges = analyzeEdges(triangles, weld, threads);
    // Flipped triangles are counted only for a message: a consistent surface has none.
    s.flipped_triangles = s.edges.consistently_oriented ? 0 : countFlippedTriangles(triangles, weld);
    s.solid = !triangles.empty() && s.edges.closed && s.edges.consistently_oriented;
    if (!s.solid) return s;
    s.welded.reserve(triangles.size());
    for (const Triangle& t : triangles) {
        const Triangle w{weld.representative[t[0]], weld.representative[t[1]], weld.representative[t[2]]};
        if (w[0] != w[1] && w[1] != w[2] && w[2] != w[0]) s.welded.push_back(w);
    }
    // note: a closed, consistent surface facing inward has winding number -1
    // inside and a negative signed volume; turned, it bounds the same solid.
    s.inward = signedVolume(positions, s.welded, threads) < 0;
    if (s.inward)
        for (Triangle& t : s.welded) std::swap(t[1], t[2]);
    return s;
}

SolidSurface solidSurface(const Mesh& mesh, double weld_tolerance, int threads) {
    return solidSurface(mesh.positions, mesh.triangles, weldPositions(mesh.positions, weld_tolerance, threads), threads);
}

}  // namespace solidkit
