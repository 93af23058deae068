// glTF accessors decoded into numbers (glTF 2.0 specification, section
// Accessors; KHR_mesh_quantization for integer positions and texture coordinates).
//
// 1. The accessor's type and component type must be ones its attribute allows.
// 2. Its bufferView must lie inside its buffer, and its elements (byteStride
//    apart, or packed) inside the view; counts are checked before any product
//    of them is formed, so no size overflows.
// 3. Its numbers are charged to the file's budget, then read component by
//    component (little-endian, unaligned), normalised integers mapped as the
//    specification maps them; an accessor without a bufferView is zeros.
// 4. Sparse substitutions are applied last, each index checked.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>

#include "core/base/error.h"
#include "io/gltf_internal.h"
#include "io/readers.h"

namespace solidkit::io::detail::gltf {
namespace {

int componentSize(int component_type) {
    switch (component_type) {
        case kByte:
        case kUnsignedByte: return 1;
        case kShort:
        case kUnsignedShort: return 2;
        case kUnsignedInt:
        case kFloat: return 4;
        default: return 0;
    }
}

std::string componentName(int component_type) {
    switch (component_type) {
        case kByte: return "byte";
        case kUnsignedByte: return "unsigned byte";
        case kShort: return "short";
        case kUnsignedShort: return "unsigned short";
        case TINYGLTF_COMPONENT_TYPE_INT: return "int";
        case kUnsignedInt: return "unsigned int";
        case kFloat: return "float";
        case TINYGLTF_COMPONENT_TYPE_DOUBLE: return "double";
        default: return "component type " + std::to_string(component_type);
    }
}

template <class T>
T load(const unsigned char* p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

// One component as a number; normalised integers as the specification maps them.
double readComponent(const unsigned char* p, int component_type, bool normalized) {
    switch (component_type) {
        case kByte: {
            const double v = load<int8_t>(p);
            return normalized ? std::max(v / 127.0, -1.0) : v;
        }
        case kUnsignedByte: {
            const double v = load<uint8_t>(p);
            return normalized ? v / 255.0 : v;
        }
        case kShort: {
            const double v = load<int16_t>(p);
            return normalized ? std::max(v / 32767.0, -1.0) : v;
        }
        case kUnsignedShort: {
            const double v = load<uint16_t>(p);
            return normalized ? v / 65535.0 : v;
        }
        case kUnsignedInt: return load<uint32_t>(p);
        case kFloat: return load<float>(p);
        default: return 0.0;
    }
}

bool hasMeshoptExtension(const tinygltf::ExtensionMap& extensions) {
    return extensions.count("EXT_meshopt_compression") > 0 || extensions.count("KHR_meshopt_compression") > 0;
}

std::string typeName(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return "SCALAR";
        case TINYGLTF_TYPE_VEC2: return "VEC2";
        case TINYGLTF_TYPE_VEC3: return "VEC3";
        case TINYGLTF_TYPE_VEC4: return "VEC4";
        case TINYGLTF_TYPE_MAT2: return "MAT2";
        case TINYGLTF_TYPE_MAT3: return "MAT3";
        case TINYGLTF_TYPE_MAT4: return "MAT4";
        default: return "type " + std::to_string(type);
    }
}

// The bytes of all of a model's buffers (the BIN chunk, data: URIs, external files).
size_t bufferBytes(const tinygltf::Model& model) {
    size_t total = 0;
    for (const tinygltf::Buffer& b : model.buffers) total += b.data.size();
    return total;
}

}  // namespace

AccessorDecoder::AccessorDecoder(const tinygltf::Model& model, const std::string& name, const GltfLimits& limits,
                                 bool binary)
    : model_(model), name_(name), binary_(binary), extra_numbers_(limits.extra_numbers),
      budget_total_(bufferBytes(model) + limits.extra_numbers), budget_left_(budget_total_) {}

void AccessorDecoder::corrupt(const std::string& fact) const { fail(name_, fact, kCorruptFix); }

void AccessorDecoder::charge(size_t numbers, const std::string& what) {
    if (numbers <= budget_left_) {
        budget_left_ -= numbers;
        return;
    }
    fail(name_,
         what + " would take what solidkit decodes from this file past " + std::to_string(budget_total_) +
             " numbers (the " + std::to_string(budget_total_ - extra_numbers_) +
             " bytes of its buffers plus " + std::to_string(extra_numbers_) +
             " for zero-filled accessors and instanced meshes)",
         "the file is corrupt, or expands to more geometry than solidkit reads from a file of its size; "
         "instance the meshes less, or store the geometry itself");
}

bool AccessorDecoder::hasNoData(int index) const {
    return index < 0 || static_cast<size_t>(index) >= model_.accessors.size() ||
           (model_.accessors[static_cast<size_t>(index)].bufferView < 0 &&
            !model_.accessors[static_cast<size_t>(index)].sparse.isSparse);
}

// The bytes of bufferView `index`, checked to lie inside its buffer.
AccessorDecoder::ViewBytes AccessorDecoder::viewBytes(int index, const std::string& label) const {
    if (index < 0 || static_cast<size_t>(index) >= model_.bufferViews.size())
        corrupt(label + " uses bufferView " + std::to_string(index) + ", which does not exist (the file has " +
                std::to_string(model_.bufferViews.size()) + ")");
    const tinygltf::BufferView& view = model_.bufferViews[static_cast<size_t>(index)];
    if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= model_.buffers.size())
        corrupt(label + ": bufferView " + std::to_string(index) + " uses buffer " + std::to_string(view.buffer) +
                ", which does not exist (the file has " + std::to_string(model_.buffers.size()) + ")");
    const tinygltf::Buffer& buffer = model_.buffers[static_cast<size_t>(view.buffer)];
    if (hasMeshoptExtension(view.extensions) && hasMeshoptExtension(buffer.extensions))
        fail(name_, label + ": bufferView " + std::to_string(index) + " is meshopt-compressed (EXT_meshopt_compression)",
             decompressFix(binary_));
    const size_t size = buffer.data.size();
    if (view.byteOffset > size || view.byteLength > size - view.byteOffset)
        corrupt(label + ": bufferView " + std::to_string(index) + " spans bytes " + std::to_string(view.byteOffset) +
                " to " + std::to_string(view.byteOffset + view.byteLength) + " of buffer " +
                std::to_string(view.buffer) + ", which has " + std::to_string(size));
    return {buffer.data.data() + view.byteOffset, view.byteLength, view.byteStride};
}

void AccessorDecoder::checkFormat(const tinygltf::Accessor& a, Semantic semantic, const std::string& label) const {
    int type = TINYGLTF_TYPE_VEC3;
    bool ok = false;
    const int t = a.componentType;
    const bool norm = a.normalized;
    const bool small_int = t == kByte || t == kUnsignedByte || t == kShort || t == kUnsignedShort;
    switch (semantic) {
        case Semantic::Position:  // integers: KHR_mesh_quantization
        case Semantic::TexCoord:
            type = semantic == Semantic::Position ? TINYGLTF_TYPE_VEC3 : TINYGLTF_TYPE_VEC2;
            ok = t == kFloat || small_int;
            break;
        case Semantic::Normal: ok = t == kFloat || ((t == kByte || t == kShort) && norm); break;
        case Semantic::Joints:
            type = TINYGLTF_TYPE_VEC4;
            ok = (t == kUnsignedByte || t == kUnsignedShort) && !norm;
            break;
        case Semantic::Weights:
            type = TINYGLTF_TYPE_VEC4;
            ok = t == kFloat || ((t == kUnsignedByte || t == kUnsignedShort) && norm);
            break;
        case Semantic::Indices:
            type = TINYGLTF_TYPE_SCALAR;
            ok = (t == kUnsignedByte || t == kUnsignedShort || t == kUnsignedInt) && !norm;
            break;
        case Semantic::InverseBindMatrix:
            type = TINYGLTF_TYPE_MAT4;
            ok = t == kFloat;
            break;
    }
    if (a.type != type)
        corrupt(label + " has type " + typeName(a.type) + ", but this attribute needs " + typeName(type));
    if (!ok)
        corrupt(label + " has " + (norm ? "normalized " : "") + componentName(t) +
                " components, which glTF does not allow here");
}

Elements AccessorDecoder::decode(int index, Semantic semantic, const std::string& what) {
    const std::string label = "accessor " + std::to_string(index) + " (" + what + ")";
    if (index < 0 || static_cast<size_t>(index) >= model_.accessors.size())
        corrupt(label + " does not exist (the file has " + std::to_string(model_.accessors.size()) + " accessors)");
    const tinygltf::Accessor& a = model_.accessors[static_cast<size_t>(index)];
    checkFormat(a, semantic, label);
    Elements out;
    out.count = a.count;
    out.components = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
    const auto components = static_cast<size_t>(out.components);
    const auto size = static_cast<size_t>(componentSize(a.componentType));
    const size_t element = size * components;
    if (a.count > std::numeric_limits<size_t>::max() / components)
        corrupt(label + " claims " + std::to_string(a.count) + " elements");
    // note: charged whether the bytes are in the file or not: zeros, sparse
    // bases and a mesh instanced again allocate as much as stored data.
    const std::string charged = label + ": its " + std::to_string(a.count) + " elements";

    if (a.bufferView >= 0) {
        const ViewBytes view = viewBytes(a.bufferView, label);
        const size_t stride = view.stride != 0 ? view.stride : element;
        if (stride < element)
            corrupt(label + ": bufferView " + std::to_string(a.bufferView) + " has byteStride " +
                    std::to_string(stride) + ", less than the " + std::to_string(element) + "-byte element");
        const bool fits = a.count == 0 || (a.byteOffset <= view.length && view.length - a.byteOffset >= element &&
                                           (a.count - 1) <= (view.length - a.byteOffset - element) / stride);
        if (!fits)
            corrupt(label + ": " + std::to_string(a.count) + " elements of " + std::to_string(element) +
                    " bytes, " + std::to_string(stride) + " apart from byte " + std::to_string(a.byteOffset) +
                    ", do not fit in bufferView " + std::to_string(a.bufferView) + " of " +
                    std::to_string(view.length) + " bytes");
        charge(a.count * components, charged);
        out.values.resize(a.count * components);
        const unsigned char* p = view.data + a.byteOffset;
        for (size_t i = 0; i < a.count; ++i, p += stride)
            for (size_t c = 0; c < components; ++c)
                out.values[i * components + c] = readComponent(p + c * size, a.componentType, a.normalized);
    } else {
        charge(a.count * components, charged);
        out.values.assign(a.count * components, 0.0);  // the specification's zeros
    }
    if (a.sparse.isSparse) applySparse(a, label, out);
    return out;
}

void AccessorDecoder::applySparse(const tinygltf::Accessor& a, const std::string& label, Elements& out) const {
    const auto& sparse = a.sparse;
    if (sparse.count < 0 || static_cast<size_t>(sparse.count) > a.count)
        corrupt(label + " has " + std::to_string(sparse.count) + " sparse elements for " + std::to_string(a.count));
    const int index_type = sparse.indices.componentType;
    if (index_type != kUnsignedByte && index_type != kUnsignedShort && index_type != kUnsignedInt)
        corrupt(label + " has sparse indices of " + componentName(index_type) + ", not an unsigned integer type");
    if (sparse.indices.byteOffset < 0 || sparse.values.byteOffset < 0)
        corrupt(label + " has a negative sparse byteOffset");
    const auto count = static_cast<size_t>(sparse.count);
    const auto components = static_cast<size_t>(out.components);
    const auto size = static_cast<size_t>(componentSize(a.componentType));
    const auto index_size = static_cast<size_t>(componentSize(index_type));
    const ViewBytes indices = viewBytes(sparse.indices.bufferView, label + " sparse indices");
    const ViewBytes values = viewBytes(sparse.values.bufferView, label + " sparse values");
    const auto index_offset = static_cast<size_t>(sparse.indices.byteOffset);
    const auto value_offset = static_cast<size_t>(sparse.values.byteOffset);
    if (index_offset > indices.length || (indices.length - index_offset) / index_size < count)
        corrupt(label + ": its " + std::to_string(count) + " sparse indices do not fit in bufferView " +
                std::to_string(sparse.indices.bufferView));
    if (value_offset > values.length || (values.length - value_offset) / (size * components) < count)
        corrupt(label + ": its " + std::to_string(count) + " sparse values do not fit in bufferView " +
                std::to_string(sparse.values.bufferView));
    for (size_t k = 0; k < count; ++k) {
        const auto target =
            static_cast<size_t>(readComponent(indices.data + index_offset + k * index_size, index_type, false));
        if (target >= a.count)
            corrupt(label + ": sparse index " + std::to_string(target) + " is past its " + std::to_string(a.count) +
                    " elements");
        const unsigned char* p = values.data + value_offset + k * size * components;
        for (size_t c = 0; c < components; ++c)
            out.values[target * components + c] = readComponent(p + c * size, a.componentType, a.normalized);
    }
}

}  // namespace solidkit::io::detail::gltf
