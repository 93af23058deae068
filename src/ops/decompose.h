// `decompose` on a mesh in memory: the solid it splits (the input, or the
// closed surface rebuilt from its winding number), the decomposition into
// convex hulls, what is returned verified (the share of the input's surface
// the hulls hold), and the report's fields (docs/decompose.md). The command
// writes the hulls, one part each; the Python module returns them as arrays.
// (One hull per bone, `--by-bones`, needs a skinned glTF and stays with the
// command.)
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/base/tolerance.h"
#include "core/decompose/decompose.h"
#include "ops/common.h"

namespace solidkit::ops {

struct DecomposeRequest {
    double concavity = 0.05;              // CoACD's normalised unit (half the longest bounding-box side)
    std::optional<double> concavity_abs;  // mesh units (overrides concavity)
    size_t max_hulls = 0;                 // 0: no limit
    std::optional<size_t> max_vertices_per_hull;
    std::string preset;                   // "", "physx", "physx-gpu", "jolt": per-hull limits
    double weld_rel = kDefaultRelTol;
    std::string preprocess = "auto";      // auto | on | off (solid_input.h)
    bool float32_output = false;          // the output stores float32: corners rounded and pushed outward
    bool details = false;                 // each hull's "corners" and "hull_planes"
    int threads = 0;
    std::function<void(const DecomposeProgress&)> progress;  // optional
    Caller caller = Caller::Cli;
};

struct DecomposeResult {
    std::vector<ConvexPolyhedron> hulls;  // as returned (float32 corners where asked)
    std::vector<std::string> names;       // "hull_000", ...
    // "unit", "concavity_threshold", "input_volume", "hull_count",
    // "concavity", "coverage", "volume_outside", "total_vertices", "splits",
    // "merges", "refined", "inside_others", "hulls", "preprocess", "seconds"
    // (preprocess, decompose, split, merge, measure).
    io::Json report;
    std::vector<std::string> warnings;
};

// The per-hull budget of the request (Error{Usage} for an unknown preset,
// fewer than 4 vertices).
HullBudget decomposeBudget(const DecomposeRequest& request);

DecomposeResult decomposeMesh(const Mesh& mesh, const DecomposeRequest& request);

// "hull_000", "hull_001", ...: the name of hull i, its part in the output.
std::string hullName(size_t i);

}  // namespace solidkit::ops
