// `massprops` on a mesh in memory: the surface facts the integrals rest on
// (closed, consistently oriented, after the weld), the integrals of the whole
// mesh or of each part and their parallel-axis combination, the warnings
// about bodies that cross one another, and the report's fields
// (docs/massprops.md). The TetGen cross-check stays with the command.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/base/tolerance.h"
#include "core/mass/mass.h"
#include "core/mesh/mesh.h"
#include "ops/common.h"

namespace solidkit::ops {

struct MassRequest {
    std::optional<double> density;  // default 1
    std::optional<double> mass;     // total; the density follows from the volume (not with density)
    bool per_part = false;          // each part a body, combined by the parallel-axis sums
    bool allow_open = false;        // compute on a surface that is not a solid (a warning says so)
    double weld_rel = kDefaultRelTol;
    int threads = 0;
    std::string subject = "mesh";  // what warnings and refusals name: the input's path
    Caller caller = Caller::Cli;
};

struct MassResult {
    MassProperties properties;  // of the whole body, at the density
    Aabb box;
    double weld_tolerance = 0;  // mesh units
    // "units", ("parts"), "volume", "area", "density", "mass", "center_of_mass",
    // "inertia", "covariance", "principal_moments", "principal_axes", the
    // surface facts ("closed", "consistently_oriented", "boundary_edges",
    // "nonmanifold_edges", "flipped_triangles", "outward").
    io::Json report;
    std::vector<std::string> warnings;
};

// Throws Error{Usage} for density and mass both given or not positive,
// Error{Geometry} for no triangles and, unless allow_open, for a surface (or
// a part) that is not closed and consistently oriented.
MassResult massPropertiesOf(const Mesh& mesh, const MassRequest& request);

// The report's fields of one body's properties: "volume" to "principal_axes".
io::Json propertiesJson(const MassProperties& p);

}  // namespace solidkit::ops
