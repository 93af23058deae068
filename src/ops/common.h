// What the operations share (src/ops: each command's work on meshes in
// memory, the verification of what it returns, and its report's fields, for
// the CLI and the Python module alike): how an error names an option of the
// caller, why a surface is not a solid in the words every refusal uses, and
// building a report out of several.
#pragma once

#include <chrono>
#include <string>
#include <string_view>

#include "core/base/error.h"
#include "core/mesh/topology.h"
#include "io/json.h"

namespace solidkit::ops {

// Who called, for the messages that name one of its options: the command
// line ("--allow-open", "--max-vertices") or Python ("allow_open=True",
// "max_vertices"). Options are named once, in snake case.
enum class Caller { Cli, Python };

// "--max-vertices" or "max_vertices".
std::string option(Caller caller, std::string_view snake_name);
// A flag that is set: "--allow-open" or "allow_open=True".
std::string flagSet(Caller caller, std::string_view snake_name);

// Why a surface is not a closed, consistently oriented one: the counts ("3
// boundary edges, 0 non-manifold edges, 2 flipped triangles", and the edges
// used twice one way where no flipped triangle explains them), and a fix for
// each count that is not zero, joined ("close the holes and fix the winding ...").
struct SurfaceFaults {
    std::string counts, fixes;
};
SurfaceFaults surfaceFaults(const EdgeFacts& edges, size_t flipped_triangles);

// Seconds of the steady clock since `start`: the `seconds` of a report.
using Clock = std::chrono::steady_clock;
inline double since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// Appends every field of `from` to `to` (an object), in order.
void appendFields(io::Json& to, const io::Json& from);

// (n, d) as [nx, ny, nz, d]; adding 0.0 turns -0 into 0.
io::Json planeJson(const Plane& p);

}  // namespace solidkit::ops
