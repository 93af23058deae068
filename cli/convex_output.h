// What the commands that write convex polyhedra share (hull, simplify-hull):
// writing one as triangles or as its convex polygon faces, and the output's
// entry in the report. (Errors name the input in main.cpp, for every command.)
#pragma once

#include <string>

#include "command.h"
#include "core/convex/convex.h"

namespace solidkit::cli {

// The write options for -o OUTPUT: the format resolved as every command does,
// binary unless `ascii`; refuses --polygons (Errc::Usage) for a format that
// holds triangles only.
io::WriteOptions convexWriteOptions(const std::string& output, const std::string& output_format, bool ascii, bool polygons);

// Writes c to `output`: its faces as polygons, or fanned into triangles
// (triangulateFaces). Warnings go to stderr.
io::WriteReport writeConvex(const ConvexPolyhedron& c, const std::string& output, const io::WriteOptions& options, bool polygons);

// {"path", "format", "encoding", "faces": "polygons" | "triangles"}.
io::Json convexOutputJson(const std::string& output, const io::WriteReport& written, bool polygons);

}  // namespace solidkit::cli
