// Internal to src/io: turns the faces of a file (polygons of any size) into
// triangles, counting what had to change for the read report.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/mesh/mesh.h"
#include "io/mesh_io.h"

namespace solidkit::io::detail {

// Faces as one flat corner list with offsets: face f is
// corners[offsets[f] .. offsets[f+1]). Vertex indices are already validated.
struct PolygonSoup {
    std::vector<uint32_t> corners;
    std::vector<size_t> offsets{0};

    size_t faces() const { return offsets.size() - 1; }
    void addCorner(uint32_t v) { corners.push_back(v); }
    void endFace() { offsets.push_back(corners.size()); }
};

// Appends the triangles of every face of `soup` to mesh.triangles (and, when
// `face_parts` is not empty, the face's part id to mesh.triangle_parts).
// Triangles stay triangles; larger polygons go through triangulatePolygon.
// Counts polygons, triangulated polygons, non-convex and bad ones in `report`.
void triangulateInto(const PolygonSoup& soup, std::span<const uint32_t> face_parts, Mesh& mesh, ReadReport& report);

}  // namespace solidkit::io::detail
