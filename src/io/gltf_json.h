// Internal to src/io: what solidkit checks in a glTF document's JSON itself,
// before tinygltf parses it (gltf_json.cpp), and the limits of the glTF reader.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "io/mesh_io.h"

namespace solidkit::io::detail {

// Checks, in this order, the document in `bytes` (a GLB container when `binary`,
// else JSON text), and throws Error{InvalidInput} "<name>: <fact>; <fix>" on the
// first problem:
//   1. glTF 1.0: a GLB header of version 1, `asset.version` "1.x" (or the number
//      1), or no `asset.version` with a top-level `version`, a string `scene` or
//      dictionary-style (object) top-level collections; a GLB version other than
//      2 and an asset.version whose major is not 2 are refused too;
//   2. `extensionsRequired` naming an extension solidkit does not decode
//      (KHR_mesh_quantization is decoded; material, texture and light
//      extensions do not change geometry and are accepted);
//   3. a wrong JSON type on the geometry path (scene, scenes, nodes, meshes,
//      primitives, accessors, bufferViews, buffers, skins: every member solidkit
//      reads), named by its JSON path: "meshes[0].primitives: is an object,
//      expected an array". Integers must be JSON integers (not 1.0) and fit an int.
// Wrong types in materials, textures, images and samplers, which solidkit does
// not read, are warnings; the document is then handed to tinygltf without those
// sections (`stripped`), since tinygltf refuses a whole file over some of them.
// A document that is not JSON at all, or a GLB whose chunks do not add up, is
// left for tinygltf to report.
struct GltfJsonCheck {
    std::vector<std::string> warnings;
    std::string stripped;  // when not empty: the document (JSON or GLB) to parse instead
};
GltfJsonCheck checkGltfJson(std::string_view bytes, bool binary, const std::string& name);

// Whether `extension`, listed in extensionsRequired, can be honoured.
bool isSupportedRequiredExtension(const std::string& extension);

// The fix for a file compressed with KHR_draco_mesh_compression or
// EXT_meshopt_compression: decompress it with glTF-Transform.
std::string decompressFix(bool binary);

// How much a glTF file may make the reader decode (docs/formats.md, "Limits every reader enforces").
struct GltfLimits {
    // Numbers decoded beyond the file's buffer bytes: every accessor component
    // decoded (zero-filled accessors, instanced meshes and aliased views included)
    // and every joint name copied is charged to one budget of (bytes in the
    // file's buffers) + extra_numbers. Data the file stores costs at least one
    // buffer byte per number, so a file's own geometry always fits.
    size_t extra_numbers = size_t{1} << 24;
    // Vertices and triangles of the whole mesh stay below this (uint32 indices,
    // the project's limit of 2^31).
    size_t max_elements = size_t{1} << 31;
};

// readGltf with explicit limits (readGltf uses the defaults); for tests.
ReadResult readGltfWithLimits(std::string_view bytes, Format format, const std::string& name,
                              const std::filesystem::path& base_dir, const GltfLimits& limits);

}  // namespace solidkit::io::detail
