// `crop` on a mesh in memory: cut a closed mesh by planes with closed caps
// (or subtract a convex as closed pieces), verify each piece of what is
// returned, and the report's fields (docs/crop.md). The command parses the
// planes and reads the convex; the Python module takes both as arrays.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/base/tolerance.h"
#include "core/mesh/mesh.h"
#include "ops/common.h"

namespace solidkit::ops {

// The six planes of the box lo-hi, kept inside (x_k <= hi_k, x_k >= lo_k).
// Throws Error{Usage} unless lo < hi on every axis.
std::vector<Plane> boxPlanes(Vec3 lo, Vec3 hi, Caller caller);

// The outward planes of a convex's hull (`convex`: its points, and its
// triangles where it has any); a warning names `subject` when the mesh is
// not convex (its hull is used).
std::vector<Plane> convexPlanes(const Mesh& convex, const std::string& subject, std::vector<std::string>& warnings);

struct CropRequest {
    std::vector<Plane> planes;     // keep n·x + d <= 0 for each
    std::string keep = "below";    // below, above (a piece per plane), both
    bool subtract = false;         // the planes are a convex's: remove it, the rest as closed pieces
    bool allow_open = false;       // cut a surface that is not closed, without caps
    double cap_uv = 1;             // cap texture coordinates: plane coordinates over this length
    double weld_rel = kDefaultRelTol;
    int quantize = 0;              // K > 0: plane normals rounded to integers in [-K, K] on one grid
    bool float32_output = false;   // the output stores float32: input and new points rounded as the writer would
    bool details = false;          // "parts" in the report
    int threads = 0;
    Caller caller = Caller::Cli;
};

struct CropResult {
    // Every piece, its parts named "<piece>" (or "<piece>.<input part>") and
    // "<piece>.cap": "below", "above" or "above.<k>", "piece.<k>" (subtract).
    Mesh output;
    // "keep", "input_volume", "input_triangles", "input_closed", "path",
    // "sliver_cuts", "vertices_welded", "vertices_moved_near_planes",
    // "volume_kept", "volume_removed", "closed", "watertight", "triangles",
    // "planes", "pieces", ("parts").
    io::Json report;
    std::vector<std::string> warnings;
};

// Throws Error{Usage} for no planes or a bad `keep`, Error{Geometry} for no
// triangles, a surface that is not a solid (unless allow_open) and nothing
// left, Error{Internal} for a piece of a closed input that is not watertight.
CropResult cropMesh(Mesh mesh, const CropRequest& request);

}  // namespace solidkit::ops
