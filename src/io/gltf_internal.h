// Internal to the glTF reader and writer: what their files share.
// (glTF 2.0 specification, sections Scenes, Meshes, Accessors, Skins.)
//
// tinygltf parses and serialises; the geometry is solidkit's own. Reading:
//   1. gltf_json.cpp checks the JSON first: glTF 1.0, required extensions
//      solidkit cannot decode (Draco, meshopt) and wrong JSON types on the
//      geometry path are refused.
//   2. gltf_file.cpp has tinygltf load the JSON or GLB and its buffers (data:
//      URIs, the BIN chunk, files under base_dir only); images are never decoded.
//   3. gltf_scene.cpp walks the default scene's trees, composing transforms
//      (matrix, or T * R * S) in double; each (node, mesh) pair becomes one
//      part. Strips and fans become triangles in the specification's order, a
//      mirroring transform flips the winding, normals use the inverse transpose;
//      a skin keeps its skeleton (SkinJoint: parents, rest transforms, bind space).
//   4. gltf_accessors.cpp decodes the accessors: bounds-checked, strided,
//      normalised, sparse applied, each charged to one per-file budget
//      (GltfLimits) before it is allocated.
//      A skin's inverse bind matrices are decoded here too (float MAT4).
// Writing (gltf_writer.cpp): one node, mesh and TRIANGLES primitive per part,
// float32 attributes in one buffer of 4-byte-aligned views (base64 in .gltf,
// the BIN chunk in .glb); nothing depends on time or addresses, so equal meshes
// give equal bytes. WriteOptions can give each part its own coloured material
// (colour_parts) and hang the parts on the skeleton's joint nodes (part_joints).
#pragma once

#include <tiny_gltf.h>

#include <bit>
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/base/math.h"
#include "io/gltf_json.h"
#include "io/mesh_io.h"

namespace solidkit::io::detail::gltf {

static_assert(std::endian::native == std::endian::little,
              "glTF buffers are little-endian and are copied into numbers as they are");

inline constexpr int kByte = TINYGLTF_COMPONENT_TYPE_BYTE;
inline constexpr int kUnsignedByte = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
inline constexpr int kShort = TINYGLTF_COMPONENT_TYPE_SHORT;
inline constexpr int kUnsignedShort = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
inline constexpr int kUnsignedInt = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
inline constexpr int kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;

inline constexpr int kModePoints = TINYGLTF_MODE_POINTS;
inline constexpr int kModeTriangles = TINYGLTF_MODE_TRIANGLES;
inline constexpr int kModeStrip = TINYGLTF_MODE_TRIANGLE_STRIP;
inline constexpr int kModeFan = TINYGLTF_MODE_TRIANGLE_FAN;

// The fix of every message about a broken reference, size or index in a file.
inline const std::string kCorruptFix = "the file is corrupt or truncated; export it again";

// ---------------------------------------------------------------------------
// File access (gltf_file.cpp).

// Checks the JSON (checkGltfJson: glTF 1.0, required extensions, wrong types),
// then parses the document and loads its buffers; throws Error{InvalidInput} with
// tinygltf's reason and a fix. Sets `binary` to whether it was a GLB container and
// sets `warnings` to the JSON check's warnings. External buffers are read from
// under `base_dir` only (none when it is empty), and are remembered as inputs.
tinygltf::Model loadModel(std::string_view bytes, Format format, const std::string& name,
                          const std::filesystem::path& base_dir, bool& binary, std::vector<std::string>& warnings);

// ---------------------------------------------------------------------------
// Accessors (gltf_accessors.cpp).

// What an accessor is read as; each allows its own types and component types.
enum class Semantic { Position, Normal, TexCoord, Joints, Weights, Indices, InverseBindMatrix };

// An accessor's elements, `components` numbers each, in order.
struct Elements {
    size_t count = 0;
    int components = 0;
    std::vector<double> values;

    double at(size_t i, int c) const { return values[i * static_cast<size_t>(components) + static_cast<size_t>(c)]; }
    Vec3 vec3(size_t i) const { return {at(i, 0), at(i, 1), at(i, 2)}; }
};

// Decodes the accessors of one model and keeps the file's budget: every number
// decoded or copied is charged to (bytes in the model's buffers) +
// GltfLimits::extra_numbers before it is allocated. Errors name the file as
// `name`; the model and the name must outlive the decoder.
class AccessorDecoder {
public:
    AccessorDecoder(const tinygltf::Model& model, const std::string& name, const GltfLimits& limits, bool binary);

    // Accessor `index` decoded: bounds-checked, strided, normalised, sparse
    // applied, checked to be of a type and component type `semantic` allows.
    // `what` says what reads it ("POSITION of mesh 0 primitive 1"). Throws
    // Error{InvalidInput} naming the accessor when it is broken or too large.
    Elements decode(int index, Semantic semantic, const std::string& what);

    // Charges `numbers` to the budget; throws Error{InvalidInput} naming `what`
    // when they do not fit.
    void charge(size_t numbers, const std::string& what);

    // Whether accessor `index` is missing, or has neither a bufferView nor
    // sparse values (as the POSITION of a Draco-compressed primitive).
    bool hasNoData(int index) const;

private:
    struct ViewBytes {
        const unsigned char* data = nullptr;
        size_t length = 0;
        size_t stride = 0;  // 0: tightly packed
    };

    [[noreturn]] void corrupt(const std::string& fact) const;
    ViewBytes viewBytes(int index, const std::string& label) const;
    void checkFormat(const tinygltf::Accessor& a, Semantic semantic, const std::string& label) const;
    void applySparse(const tinygltf::Accessor& a, const std::string& label, Elements& out) const;

    const tinygltf::Model& model_;
    const std::string& name_;
    const bool binary_;
    const size_t extra_numbers_;
    const size_t budget_total_;
    size_t budget_left_;
};

}  // namespace solidkit::io::detail::gltf
