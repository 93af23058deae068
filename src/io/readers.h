// Internal to src/io: one function per reader and writer, dispatched by mesh_io.cpp.
// Each reader gets the whole file in memory (but readObjFile, which reads an
// OBJ file a block at a time) and throws Error{InvalidInput} naming `name`
// (the file as the user gave it) on malformed data.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "io/mesh_io.h"

namespace solidkit::io::detail {

// How the OBJ and OFF readers cut their text into ranges parsed at once: on up to
// `threads` threads (0: one per core), in ranges of `range_bytes` (0: a few MiB
// at least, one per thread). The mesh and any error are the same for every
// choice; tests cut small texts at every line to show it.
// A file's ranges are read a block of `block_bytes` at a time (0: 256 KiB;
// a line longer than a block grows it).
struct TextSplit {
    int threads = 0;
    size_t range_bytes = 0;
    size_t block_bytes = 0;
};
ReadResult readObj(std::string_view bytes, const std::string& name, const TextSplit& split = {});
// The same read of an OBJ file's first `size` bytes, from `fd` (open for
// reading, a regular file), never held whole: each range is read a block at
// a time into a buffer of its own, parsed and dropped, so the text costs no
// fresh memory (a buffer of the file's size is zeroed by the kernel and
// written once more by the copy out of the page cache: a fifth of the read).
// A read error, or a file shorter than `size`, is an error naming `name`.
ReadResult readObjFile(int fd, uint64_t size, const std::string& name, const TextSplit& split = {});
// Reads bytes [offset, offset + n) of `fd` into `out`: the count read (short
// at the end of the file), or -1 on an error (errno says which).
int64_t readAt(int fd, char* out, size_t n, uint64_t offset);
ReadResult readOff(std::string_view bytes, const std::string& name, const TextSplit& split = {});
ReadResult readPly(std::string_view bytes, const std::string& name);
ReadResult readStl(std::string_view bytes, const std::string& name);
// How many first bytes of an STL file checkStlSize looks at (and readStl decides by).
inline constexpr size_t kStlHeadBytes = 512;
// Checks, from the first bytes of an STL file (at least kStlHeadBytes of them, or
// the whole file) and its size, that the file is ASCII STL or a binary STL of
// exactly the size its triangle count declares; throws Error{InvalidInput}
// naming the declared and the actual size otherwise. readMesh calls it before
// reading the rest of a file, readStl on every file.
void checkStlSize(std::string_view head, uint64_t file_size, const std::string& name);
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
std::string writeGltf(const Mesh& mesh, Format format, const WriteOptions& options, WriteReport& report);

// True when some coordinate of `mesh` changes in a float32 round trip.
bool roundsInFloat32(const Mesh& mesh);

// Throws Error{InvalidInput} "<name>: <fact>; <fix>" — the message form of
// docs/conventions.md, "Errors and exit codes".
[[noreturn]] void fail(const std::string& name, const std::string& fact, const std::string& fix);

// Checks the invariants readers promise (finite positions inside the coordinate
// range of core/base/coordinate_range.h, at most kMaxMeshElements vertices and
// triangles, indices in range) and throws Error{InvalidInput} naming `name` when
// one is broken. On up to `threads` threads (0: one per core); the vertex or
// problem named is the first, on any count.
void validateRead(const Mesh& mesh, const std::string& name, int threads = 1);

// The most vertices, and the most triangles, a mesh solidkit reads may have:
// 2^31 - 1. Indices are uint32_t, and the bit left over keeps signed index
// arithmetic (OBJ's relative indices, differences of indices) and "one past the
// last" sentinels from overflowing.
inline constexpr uint64_t kMaxMeshElements = (uint64_t{1} << 31) - 1;

// Throws Error{InvalidInput} "<name>: has <count> <what>, more than the 2147483647
// solidkit's 32-bit indices allow; split the mesh into smaller files" when
// `count` > kMaxMeshElements. `what` is plural ("vertices", "triangles"). Every
// reader calls it on a count from a header before allocating for it, and on the
// counts it builds up where no header states them; validateRead calls it on the
// mesh read.
inline void checkIndexLimit(uint64_t count, std::string_view what, const std::string& name) {
    if (count > kMaxMeshElements)
        fail(name,
             "has " + std::to_string(count) + " " + std::string(what) + ", more than the " +
                 std::to_string(kMaxMeshElements) + " solidkit's 32-bit indices allow",
             "split the mesh into smaller files");
}

}  // namespace solidkit::io::detail
