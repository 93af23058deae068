// solidkit mesh files: read any supported format into a Mesh, write a Mesh out.
//
// Which code reads what (docs/formats.md has the measurements behind it):
//   OBJ, OFF, PLY, STL
//       solidkit's own parsers (std::from_chars): OpenMesh 9 parses text and PLY
//       doubles as float32, drops degenerate binary STL triangles, and its PLY
//       reader can hang on a malformed header.
//   glTF, GLB
//       tinygltf.
//   XYZ
//       solidkit's own: a point cloud, one `x y z` line per point.
// Writers: solidkit's own for OBJ, OFF, PLY, ASCII STL and XYZ (shortest
// round-trip digits; OpenMesh 9's writers print float32 values), OpenMesh for
// binary STL (float32 by definition), tinygltf for glTF/GLB.
//
// Every read validates at the edge: a file that cannot be read, parsed, or that
// holds non-finite coordinates or out-of-range indices throws
// Error{Errc::InvalidInput} with a message naming the file, the line or
// accessor, the fact and the fix.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/mesh/mesh.h"

namespace solidkit::io {

enum class Format { Obj, Off, Ply, Stl, Gltf, Glb, Xyz };

// "obj", "off", "ply", "stl", "gltf", "glb", "xyz".
std::string_view formatName(Format format);
// Format for a name or extension ("obj", ".OBJ", "glb"); nullopt if unknown.
std::optional<Format> parseFormat(std::string_view name);
// Format from a path's extension, or nullopt (no or unknown extension).
std::optional<Format> formatFromPath(const std::filesystem::path& path);
// Every format name, in the order of Format.
std::vector<std::string_view> allFormatNames();

struct ReadOptions {
    std::optional<Format> format;  // overrides the extension; required for "-" (stdin)
    int threads = 0;               // for the readers that parse on several (OBJ); 0: one per core. The mesh
                                   // and any error are the same on any number.
};

struct ReadReport {
    Format format = Format::Obj;
    std::string encoding;        // "ascii", "binary_little_endian", "binary_big_endian", "binary",
                                 // "gltf_embedded", "gltf_external", "glb"
    std::string reader;          // "solidkit" or "tinygltf"
    size_t file_vertices = 0;    // vertex records in the file (OBJ `v` lines, PLY/OFF vertices, glTF
                                 // accessor elements summed over primitives)
    size_t polygons = 0;         // faces in the file before triangulation (triangles count as one)
    size_t polygons_triangulated = 0;  // faces with more than three corners, split into triangles
    size_t nonconvex_polygons = 0;     // of those, the ones that are not convex (ear-clipped, or bad)
    size_t bad_polygons = 0;           // self-intersecting or zero-area polygons, fanned
    size_t seam_vertices = 0;          // vertices added because one position carries several
                                       // UV/normal combinations (OBJ)
    std::vector<std::string> warnings; // things the user should know; nothing fatal
};

struct ReadResult {
    Mesh mesh;
    ReadReport report;
};

// The whole of `path` ("-" is stdin) in memory, remembered as an input
// (file_guard.h). Throws Error{InvalidInput} naming the path when it cannot be
// read: missing, a directory, a loop or a broken symbolic link, unreadable.
std::string readFileBytes(const std::string& path);

// Reads `path` ("-" is stdin). Throws Error{InvalidInput} for unreadable or
// invalid input (missing file, directory, empty, unknown format, malformed data)
// and Error{Usage} when the format cannot be determined.
ReadResult readMesh(const std::string& path, const ReadOptions& options = {});

// Reads a mesh held in memory. `display_name` names it in messages; `base_dir`
// resolves a glTF's external buffers (empty: external buffers are an error).
ReadResult readMeshFromMemory(std::string_view bytes, Format format, const std::string& display_name,
                              const std::filesystem::path& base_dir = {}, int threads = 0);

struct WriteOptions {
    std::optional<Format> format;  // overrides the extension; required for "-" (stdout)
    bool binary = true;            // PLY and STL: binary (default) or ASCII
    int threads = 0;               // text formats' number lines, encoded on this many threads (0: one per core); the same bytes on any count
    // glTF/GLB: each part gets its own material with a distinct base colour
    // (hues a golden-ratio turn apart, in part order), so that any viewer shows
    // the parts apart. Off by default: a file converted keeps no invented
    // materials; decompose turns it on for its hulls.
    bool colour_parts = false;
    // glTF/GLB: the parts hang on the mesh's skeleton (Mesh::skeleton, named
    // by Mesh::joint_names). Empty: off. Otherwise one entry per part, the
    // joint whose bind space the part's positions are in, each joint at most
    // once. Every joint becomes a node named after it, parented as the
    // skeleton, with its rest transform; a root joint's parent_world becomes a
    // "skeleton_root" node above it (when not identity); part p is the mesh of
    // joint part_joints[p]'s node. No skin is written (the parts are rigid).
    // Other formats ignore it.
    std::vector<uint32_t> part_joints;
    // glTF/GLB: the whole mesh turned about `pivot` by `rotations[k]` at
    // `times[k]` (seconds, increasing; one rotation each), as a node
    // animation any viewer plays: a node "spin" at the pivot whose rotation
    // is animated (LINEAR, which viewers interpolate by slerp), over a node
    // "pivot" that moves the mesh's nodes by -pivot. The positions stay as
    // they are. Other formats drop it (reported as "animation").
    struct RotationAnimation {
        Vec3 pivot;
        std::vector<double> times;
        std::vector<Quat> rotations;
    };
    std::optional<RotationAnimation> rotation_animation;
    // glTF/GLB: the mesh's positions at `times[k]` (seconds, increasing) are
    // `frames[k]` (one position per mesh vertex), as morph targets, one per
    // frame (its displacements from the positions written), whose weights an
    // animation steps through: at times[k] target k has weight 1 and every
    // other 0 (STEP interpolation), so any viewer plays the frames as they
    // are. Other formats drop it (reported as "animation").
    struct MorphAnimation {
        std::vector<double> times;
        std::vector<std::vector<Vec3>> frames;
    };
    std::optional<MorphAnimation> morph_animation;
};

// Whether `format` written with `options` stores positions as float32 (binary
// STL, glTF, GLB; every other writer is lossless): commands that make new
// points round them to float32 first for these, so that what they verify is
// what is written.
bool storesFloat32(Format format, const WriteOptions& options);

struct WriteReport {
    Format format = Format::Obj;
    std::string encoding;               // as in ReadReport
    std::vector<std::string> dropped;   // mesh contents the format cannot hold ("uvs", "parts", ...)
    std::vector<std::string> warnings;  // precision loss and similar
};

// Encodes `mesh` in `format` into bytes (what writeMesh writes). Whatever it
// encodes, readMesh reads back. Throws Error{Geometry} ("nothing to write")
// when the mesh has no vertices, or, for STL (triangles only), no triangles.
std::string encodeMesh(const Mesh& mesh, Format format, const WriteOptions& options, WriteReport& report);

// Writes `mesh` to `path` ("-" is stdout): the bytes go to a temporary file in
// the target folder, which is renamed into place, so a failure leaves no partial
// file. Throws Error{OutputFailed} when the file cannot be written,
// Error{Usage} when the format cannot be determined or `path` is an input
// (writeFileAtomically), and encodeMesh's Error{Geometry} before any file is made.
WriteReport writeMesh(const Mesh& mesh, const std::string& path, const WriteOptions& options = {});

// Polygon faces (a convex polyhedron's, say) written as polygons, not fans.
// OBJ (`f` lines), OFF and PLY hold them; PLY's face list is `list uchar uint
// vertex_indices`, or `list uint uint` when a face has more than 255 corners.
// Vertex sections, precision and headers are those of encodeMesh. XYZ writes the
// positions and reports "faces" in `dropped` when there are any. STL, glTF and
// GLB hold triangles only: Error{Usage}. Every face has at least three corners
// (a precondition, asserted).
std::string encodePolygonMesh(const PolygonMesh& mesh, Format format, const WriteOptions& options, WriteReport& report);

// Writes `mesh` to `path` ("-" is stdout) as encodePolygonMesh encodes it,
// atomically and with the format resolved as writeMesh does.
WriteReport writePolygonMesh(const PolygonMesh& mesh, const std::string& path, const WriteOptions& options = {});

// Writes `bytes` to `path` ("-" is stdout): the one path every output of
// solidkit takes. Refuses (Error{Usage}, nothing touched) a path that names a
// file this process has read (file_guard.h). The bytes go to a temporary file
// in the target folder, are flushed to disk (fsync), and the file is renamed
// into place and the folder synced, so a failure leaves no partial file and a
// crash after return cannot leave an empty one. Error{OutputFailed} when the
// file cannot be written.
void writeFileAtomically(const std::string& path, std::string_view bytes);

// Writes `bytes` to stdout and flushes; Error{OutputFailed} when that fails
// (a full disk, a closed pipe).
void writeStdout(std::string_view bytes);

}  // namespace solidkit::io
