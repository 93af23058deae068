// The closed solid that `decompose` splits and `score` measures against, made
// in one place so that a mesh is scored as it was decomposed
// (docs/decompose.md, "Preprocessing"): the input as it is when it is a
// closed, consistently oriented surface, otherwise (or always, with `on`) the
// closed surface that the winding number says it encloses, rebuilt on a grid.
#pragma once

#include <string>
#include <vector>

#include "core/mesh/mesh.h"
#include "io/json.h"

namespace solidkit::ops {

// The rebuild's grid step as a fraction of the concavity threshold (mesh
// units): see "Preprocessing" in docs/decompose.md for the measurements behind it.
inline constexpr double kPreprocessCellFraction = 0.5;

struct SolidInputOptions {
    std::string preprocess = "auto";  // auto | on | off
    double cell = 0;                  // the rebuild's grid step (mesh units)
    double threshold = 0;             // the concavity threshold (mesh units) the report gives the cell as a fraction of
    double weld_tolerance = 0;        // positions this close are one vertex when judging the surface (mesh units)
    int threads = 0;
    std::string purpose;  // why a solid is needed, for the refusal: "a decomposition splits a solid"
    std::string verb;     // what is done to it, for the warnings: "decomposed"
};

struct SolidInput {
    Mesh solid;          // positions and triangles, closed, consistently oriented, outward
    io::Json preprocess;  // the report's "preprocess" object: mode, rebuilt, reason, grid, distances, seconds
};

// Throws Error{Geometry} (exit 4) for no triangles, for an open surface with
// preprocess "off", and for nothing to rebuild. Warnings (a rebuild, a turned
// surface) go to `warnings`.
SolidInput solidInput(const Mesh& mesh, const SolidInputOptions& options, std::vector<std::string>& warnings);

}  // namespace solidkit::ops
