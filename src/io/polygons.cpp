#include "io/polygons.h"

#include <string>

#include "core/mesh/triangulate.h"

namespace solidkit::io::detail {

void triangulateInto(const PolygonSoup& soup, std::span<const uint32_t> face_parts, Mesh& mesh, ReadReport& report) {
    const size_t faces = soup.faces();
    // note: every face has three or more corners (the readers check), so this cannot underflow.
    mesh.triangles.reserve(mesh.triangles.size() + soup.corners.size() - 2 * faces);
    std::vector<Vec3> corners;
    report.polygons += faces;
    size_t bad = 0;
    for (size_t f = 0; f < faces; ++f) {
        const uint32_t* c = soup.corners.data() + soup.offsets[f];
        const size_t k = soup.offsets[f + 1] - soup.offsets[f];
        const size_t before = mesh.triangles.size();
        if (k == 3) {
            mesh.triangles.push_back({c[0], c[1], c[2]});
        } else {
            corners.resize(k);
            for (size_t i = 0; i < k; ++i) corners[i] = mesh.positions[c[i]];
            const PolygonTriangulation tri = triangulatePolygon(corners);
            ++report.polygons_triangulated;
            if (!tri.convex) ++report.nonconvex_polygons;
            if (tri.fallback_fan) ++bad;
            for (const Triangle& t : tri.triangles) mesh.triangles.push_back({c[t[0]], c[t[1]], c[t[2]]});
        }
        if (!face_parts.empty()) mesh.triangle_parts.insert(mesh.triangle_parts.end(), mesh.triangles.size() - before, face_parts[f]);
    }
    report.bad_polygons += bad;
    if (bad > 0)
        report.warnings.push_back("fanned " + std::to_string(bad) + " self-intersecting or zero-area polygon" +
                                  (bad == 1 ? "" : "s") +
                                  " into triangles that overlap or have no area (bad_polygons); fix " +
                                  (bad == 1 ? "that face" : "those faces") + " in the source");
}

}  // namespace solidkit::io::detail
