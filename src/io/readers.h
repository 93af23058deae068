// Internal to src/io: one function per reader and writer, dispatched by mesh_io.cpp.
// Each reader gets the whole file in memory and throws Error{InvalidInput}
// naming `name` (the file as the user gave it) on malformed data.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "io/mesh_io.h"

namespace solidkit::io::detail {

ReadResult readObj(std::string_view bytes, const std::string& name);
ReadResult readOff(std::string_view bytes, const std::string& name);
ReadResult readPly(std::string_view bytes, const std::string& name);
ReadResult readStl(std::string_view bytes, const std::string& name);
ReadResult readXyz(std::string_view bytes, const std::string& name);
// The points of an XYZ text (readXyz's lines and errors), none for a text with no
// point lines; also the text format of parsePoints (records.h).
std::vector<Vec3> scanXyzPoints(std::string_view bytes, const std::string& name);
ReadResult readGltf(std::string_view bytes, Format format, const std::string& name,
                    const std::filesystem::path& base_dir);

// Writers: writers.cpp for OBJ, OFF, PLY, ASCII STL and XYZ (OpenMesh's round them
// to float32), OpenMesh for binary STL, tinygltf for glTF/GLB. writeMeshFile dispatches.
std::string writeMeshFile(const Mesh& mesh, Format format, const WriteOptions& options, WriteReport& report);
// Polygon faces, for OBJ, OFF, PLY and XYZ; any other format throws Error{Usage},
// whose message starts with `name` when it is not empty.
std::string writePolygonMeshFile(const PolygonMesh& mesh, Format format, const WriteOptions& options,
                                 WriteReport& report, const std::string& name);
std::string writeWithOpenMesh(const Mesh& mesh, Format format, const WriteOptions& options, WriteReport& report);
std::string writeGltf(const Mesh& mesh, Format format, WriteReport& report);

// True when some coordinate of `mesh` changes in a float32 round trip.
bool roundsInFloat32(const Mesh& mesh);

// The whole of `path` ("-" is stdin) in memory; Error{InvalidInput} naming the
// path when it is missing, a directory or unreadable.
std::string readInput(const std::string& path);

// Throws Error{InvalidInput} "<name>: <fact>; <fix>" — the message form of DESIGN.md §4.
[[noreturn]] void fail(const std::string& name, const std::string& fact, const std::string& fix);

// Checks the invariants readers promise (finite positions, indices in range) and
// throws Error{InvalidInput} naming `name` when one is broken.
void validateRead(const Mesh& mesh, const std::string& name);

}  // namespace solidkit::io::detail
