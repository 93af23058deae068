// What crosses between openmesh_io.cpp (in the executable) and the OpenMesh
// module (openmesh_plugin.cpp, libsolidkit-openmesh.so): plain data only, as
// core/base/plugin.h asks. The module is the only code that includes OpenMesh.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/base/math.h"

namespace solidkit::io {

struct StlSurface {
    const double* positions = nullptr;  // x, y, z of each vertex
    size_t vertex_count = 0;
    const uint32_t* triangles = nullptr;  // three vertex indices a triangle
    size_t triangle_count = 0;
};

// Binary STL's size: an 80-byte header, a 4-byte count, 50 bytes a triangle.
constexpr size_t binaryStlBytes(size_t triangles) { return 84 + 50 * triangles; }

// The module's entry point: writes `surface` as binary STL into bytes[0,
// capacity) and returns the bytes written, or -1 when OpenMesh could not.
using WriteStlFunction = long (*)(const StlSurface* surface, char* bytes, size_t capacity);
inline constexpr const char* kOpenMeshModule = "solidkit-openmesh";
inline constexpr const char* kOpenMeshEntry = "solidkit_openmesh_write_stl";

}  // namespace solidkit::io
