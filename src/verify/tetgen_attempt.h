// What crosses between tetgen_volume.cpp (in the executable) and the TetGen
// module (tetgen_plugin.cpp, libsolidkit-tetgen.so): plain data only, as
// plugin.h asks. The module is the only code that includes tetgen.h.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/mass/mass.h"

namespace solidkit::verify {

// A welded surface of triangles, as TetGen is given it.
struct TetgenSurface {
    const double* points = nullptr;  // x, y, z of each point
    size_t point_count = 0;
    const uint32_t* faces = nullptr;   // three point indices a face
    const uint32_t* source = nullptr;  // the caller's triangle of each face
    size_t face_count = 0;
};

// One TetGen run's answer.
constexpr size_t kMaxNamedFaces = 32;
struct TetgenAttempt {
    int status = 0;  // 0 ok, > 0 TetGen's error code, -1 did not finish in time, -2 the run failed
    RawMoments moments;
    size_t tetrahedra = 0;
    size_t steiner_points = 0;
    size_t intersecting = 0;              // detector runs ("d"): faces TetGen lists
    uint32_t named[kMaxNamedFaces] = {};  // the first of them, as the caller's triangle indices
};

// The module's entry point: tetrahedralize `surface` with `switches`, then
// integrate (or, with "d", list the intersecting faces) into *out.
using TetgenAttemptFunction = void (*)(const TetgenSurface* surface, const char* switches, TetgenAttempt* out);
inline constexpr const char* kTetgenModule = "solidkit-tetgen";
inline constexpr const char* kTetgenEntry = "solidkit_tetgen_attempt";

}  // namespace solidkit::verify
