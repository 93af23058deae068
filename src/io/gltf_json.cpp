// glTF documents checked as JSON before tinygltf parses them (glTF 2.0
// specification, section 5 "Properties Reference", and the GLB header of
// section 4.4; glTF 1.0 for what it looked like before).
//
// tinygltf skips a member of the wrong JSON type without a word (a `primitives`
// object, a `bufferView` of 1.0 or -1, `children` of strings), reads a glTF 1.0
// file as an empty 2.0 scene, and reports a Draco file as "invalid bufferView".
// So the document is parsed once more here with nlohmann-json (the GLB's JSON
// chunk only, never its BIN chunk) and walked: 1. glTF 1.0 is refused; 2.
// required extensions are matched against what solidkit decodes; 3. every member
// on the geometry path that solidkit reads is type-checked, and the first wrong
// one named by its JSON path. Members solidkit never reads are not looked at,
// except materials and textures, whose wrong types are reported as warnings.
#include "io/gltf_json.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "io/readers.h"

namespace solidkit::io::detail {
namespace {

using nlohmann::json;

const std::string kSchemaFix =
    "glTF 2.0 does not allow that here: export the file again, or fix it by hand (Khronos' glTF-Validator lists "
    "every such error)";

std::string kindOf(const json& v) {
    switch (v.type()) {
        case json::value_t::null: return "null";
        case json::value_t::object: return "an object";
        case json::value_t::array: return "an array";
        case json::value_t::string: return "a string";
        case json::value_t::boolean: return "a boolean";
        case json::value_t::number_integer:
        case json::value_t::number_unsigned: return "an integer";
        case json::value_t::number_float: return "a number with a fraction or exponent (" + v.dump() + ")";
        default: return "not a JSON value";
    }
}

const json* member(const json& object, const char* key) {
    const auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
}

// Type checks along one JSON path; `report` receives "<path>: is X, expected Y".
class Checker {
public:
    explicit Checker(std::function<void(const std::string&)> report) : report_(std::move(report)) {}

    bool object(const json& v, const std::string& path) { return expect(v.is_object(), v, path, "an object"); }
    bool array(const json& v, const std::string& path) { return expect(v.is_array(), v, path, "an array"); }
    bool string(const json& v, const std::string& path) { return expect(v.is_string(), v, path, "a string"); }
    bool boolean(const json& v, const std::string& path) { return expect(v.is_boolean(), v, path, "true or false"); }
    bool number(const json& v, const std::string& path) { return expect(v.is_number(), v, path, "a number"); }
    bool integer(const json& v, const std::string& path) {
        // note: tinygltf reads integers as int and skips 1.0; a larger one would wrap.
        if (!expect(v.is_number_integer(), v, path, "an integer")) return false;
        const bool fits = v.is_number_unsigned() ? v.get<uint64_t>() <= uint64_t{INT32_MAX}
                                                 : v.get<int64_t>() >= INT32_MIN && v.get<int64_t>() <= INT32_MAX;
        if (!fits) {
            report_(path + ": is " + v.dump() + ", beyond the range of a 32-bit integer");
            return false;
        }
        return true;
    }
    // An index into another array: an integer >= 0 (tinygltf takes -1 for "absent").
    bool index(const json& v, const std::string& path) {
        if (!integer(v, path)) return false;
        if (v.get<int64_t>() < 0) {
            report_(path + ": is " + v.dump() + ", expected an index (an integer of 0 or more)");
            return false;
        }
        return true;
    }
    // A byte offset, length or element count: an integer >= 0.
    bool size(const json& v, const std::string& path) {
        if (!expect(v.is_number_integer(), v, path, "an integer")) return false;
        if (!v.is_number_unsigned()) {
            report_(path + ": is " + v.dump() + ", expected an integer of 0 or more");
            return false;
        }
        return true;
    }
    bool indexArray(const json& v, const std::string& path) {
        if (!array(v, path)) return false;
        for (size_t i = 0; i < v.size(); ++i)
            if (!index(v[i], path + "[" + std::to_string(i) + "]")) return false;
        return true;
    }
    // An array of `count` numbers.
    bool numbers(const json& v, const std::string& path, size_t count) {
        if (!array(v, path)) return false;
        for (size_t i = 0; i < v.size(); ++i)
            if (!number(v[i], path + "[" + std::to_string(i) + "]")) return false;
        if (v.size() != count) {
            report_(path + ": has " + std::to_string(v.size()) + " numbers, expected " + std::to_string(count));
            return false;
        }
        return true;
    }

    // Calls `check` on member `key` of `parent` when it is there.
    template <class F>
    void optional(const json& parent, const char* key, const std::string& parent_path, F&& check) {
        if (const json* v = member(parent, key)) check(*v, parent_path.empty() ? key : parent_path + "." + key);
    }

    // Calls `each(element, path)` on every element of the top-level array `key`,
    // after checking that it is an array of objects.
    template <class F>
    void objects(const json& root, const char* key, F&& each) {
        const json* list = member(root, key);
        if (!list || !array(*list, key)) return;
        for (size_t i = 0; i < list->size(); ++i) {
            const std::string path = std::string(key) + "[" + std::to_string(i) + "]";
            if (object((*list)[i], path)) each((*list)[i], path);
        }
    }

private:
    bool expect(bool ok, const json& v, const std::string& path, const char* expected) {
        if (!ok) report_(path + ": is " + kindOf(v) + ", expected " + expected);
        return ok;
    }

    std::function<void(const std::string&)> report_;
};

// The members of the geometry path that GltfReader reads (gltf_scene.cpp,
// gltf_accessors.cpp).
void checkGeometry(const json& root, Checker& c) {
    c.optional(root, "scene", "", [&](const json& v, const std::string& p) { c.index(v, p); });
    c.objects(root, "scenes", [&](const json& scene, const std::string& path) {
        c.optional(scene, "nodes", path, [&](const json& v, const std::string& p) { c.indexArray(v, p); });
    });
    c.objects(root, "nodes", [&](const json& node, const std::string& path) {
        c.optional(node, "children", path, [&](const json& v, const std::string& p) { c.indexArray(v, p); });
        c.optional(node, "mesh", path, [&](const json& v, const std::string& p) { c.index(v, p); });
        c.optional(node, "skin", path, [&](const json& v, const std::string& p) { c.index(v, p); });
        c.optional(node, "name", path, [&](const json& v, const std::string& p) { c.string(v, p); });
        c.optional(node, "matrix", path, [&](const json& v, const std::string& p) { c.numbers(v, p, 16); });
        c.optional(node, "translation", path, [&](const json& v, const std::string& p) { c.numbers(v, p, 3); });
        c.optional(node, "rotation", path, [&](const json& v, const std::string& p) { c.numbers(v, p, 4); });
        c.optional(node, "scale", path, [&](const json& v, const std::string& p) { c.numbers(v, p, 3); });
    });
    c.objects(root, "meshes", [&](const json& mesh, const std::string& path) {
        c.optional(mesh, "name", path, [&](const json& v, const std::string& p) { c.string(v, p); });
        c.optional(mesh, "primitives", path, [&](const json& list, const std::string& list_path) {
            if (!c.array(list, list_path)) return;
            for (size_t i = 0; i < list.size(); ++i) {
                const json& primitive = list[i];
                const std::string p = list_path + "[" + std::to_string(i) + "]";
                if (!c.object(primitive, p)) return;
                c.optional(primitive, "attributes", p, [&](const json& attributes, const std::string& ap) {
                    if (!c.object(attributes, ap)) return;
                    for (const auto& [semantic, accessor] : attributes.items()) c.index(accessor, ap + "." + semantic);
                });
                c.optional(primitive, "indices", p, [&](const json& v, const std::string& vp) { c.index(v, vp); });
                c.optional(primitive, "mode", p, [&](const json& v, const std::string& vp) { c.index(v, vp); });
                c.optional(primitive, "extensions", p, [&](const json& v, const std::string& vp) { c.object(v, vp); });
            }
        });
    });
    c.objects(root, "accessors", [&](const json& a, const std::string& path) {
        c.optional(a, "bufferView", path, [&](const json& v, const std::string& p) { c.index(v, p); });
        c.optional(a, "byteOffset", path, [&](const json& v, const std::string& p) { c.size(v, p); });
        c.optional(a, "componentType", path, [&](const json& v, const std::string& p) { c.integer(v, p); });
        c.optional(a, "count", path, [&](const json& v, const std::string& p) { c.size(v, p); });
        c.optional(a, "type", path, [&](const json& v, const std::string& p) { c.string(v, p); });
        c.optional(a, "normalized", path, [&](const json& v, const std::string& p) { c.boolean(v, p); });
        c.optional(a, "sparse", path, [&](const json& sparse, const std::string& sp) {
            if (!c.object(sparse, sp)) return;
            c.optional(sparse, "count", sp, [&](const json& v, const std::string& p) { c.size(v, p); });
            for (const char* part : {"indices", "values"})
                c.optional(sparse, part, sp, [&](const json& o, const std::string& op) {
                    if (!c.object(o, op)) return;
                    c.optional(o, "bufferView", op, [&](const json& v, const std::string& p) { c.index(v, p); });
                    c.optional(o, "byteOffset", op, [&](const json& v, const std::string& p) { c.size(v, p); });
                    c.optional(o, "componentType", op, [&](const json& v, const std::string& p) { c.integer(v, p); });
                });
        });
    });
    c.objects(root, "bufferViews", [&](const json& view, const std::string& path) {
        c.optional(view, "buffer", path, [&](const json& v, const std::string& p) { c.index(v, p); });
        for (const char* key : {"byteOffset", "byteLength", "byteStride"})
            c.optional(view, key, path, [&](const json& v, const std::string& p) { c.size(v, p); });
        c.optional(view, "extensions", path, [&](const json& v, const std::string& p) { c.object(v, p); });
    });
    c.objects(root, "buffers", [&](const json& buffer, const std::string& path) {
        c.optional(buffer, "byteLength", path, [&](const json& v, const std::string& p) { c.size(v, p); });
        c.optional(buffer, "uri", path, [&](const json& v, const std::string& p) { c.string(v, p); });
    });
    c.objects(root, "skins", [&](const json& skin, const std::string& path) {
        c.optional(skin, "joints", path, [&](const json& v, const std::string& p) { c.indexArray(v, p); });
    });
}

// Materials and textures: solidkit reads none of them, but tinygltf refuses a
// file over some of their wrong types, so each is named.
void checkLooks(const json& root, Checker& c) {
    for (const char* key : {"textures", "images", "samplers"}) c.objects(root, key, [](const json&, const std::string&) {});
    auto textureInfo = [&](const json& t, const std::string& tp) {
        if (!c.object(t, tp)) return;
        c.optional(t, "index", tp, [&](const json& v, const std::string& p) { c.index(v, p); });
        c.optional(t, "texCoord", tp, [&](const json& v, const std::string& p) { c.index(v, p); });
        c.optional(t, "scale", tp, [&](const json& v, const std::string& p) { c.number(v, p); });
        c.optional(t, "extensions", tp, [&](const json& e, const std::string& ep) {
            if (!c.object(e, ep)) return;
            for (const auto& [ext, body] : e.items()) c.object(body, ep + "." + ext);
        });
    };
    c.objects(root, "materials", [&](const json& material, const std::string& path) {
        c.optional(material, "pbrMetallicRoughness", path, [&](const json& pbr, const std::string& pp) {
            if (!c.object(pbr, pp)) return;
            for (const char* key : {"baseColorTexture", "metallicRoughnessTexture"}) c.optional(pbr, key, pp, textureInfo);
        });
        for (const char* key : {"normalTexture", "occlusionTexture", "emissiveTexture"})
            c.optional(material, key, path, textureInfo);
    });
    c.objects(root, "meshes", [&](const json& mesh, const std::string& path) {
        const json* list = member(mesh, "primitives");
        if (!list || !list->is_array()) return;
        for (size_t i = 0; i < list->size(); ++i)
            if ((*list)[i].is_object())
                c.optional((*list)[i], "material", path + ".primitives[" + std::to_string(i) + "]",
                           [&](const json& v, const std::string& p) { c.index(v, p); });
    });
}

[[noreturn]] void refuseVersion1(const std::string& name, const std::string& why) {
    fail(name, why + "; glTF 1.0 is not supported", "convert it to glTF 2.0 (e.g. `gltf-pipeline -i in.gltf -o out.gltf`)");
}

// The JSON chunk of a GLB container (an empty view when the header or chunk does
// not add up: tinygltf then reports it). Throws for a GLB of version 1.
std::string_view glbJson(std::string_view bytes, const std::string& name) {
    if (bytes.size() < 20 || bytes.substr(0, 4) != "glTF") return {};
    uint32_t version = 0, length = 0, type = 0;
    std::memcpy(&version, bytes.data() + 4, 4);
    std::memcpy(&length, bytes.data() + 12, 4);
    std::memcpy(&type, bytes.data() + 16, 4);
    if (version == 1) refuseVersion1(name, "is a binary glTF 1.0 file (GLB version 1)");
    if (version != 2)
        fail(name, "is a GLB of version " + std::to_string(version) + ", not 2", "solidkit reads GLB version 2 (glTF 2.0)");
    if (type != 0x4E4F534Au || length > bytes.size() - 20) return {};
    return bytes.substr(20, length);
}

void checkVersion(const json& root, const std::string& name) {
    const json* asset = member(root, "asset");
    const json* version = asset && asset->is_object() ? member(*asset, "version") : nullptr;
    if (version && version->is_string()) {
        const std::string v = version->get<std::string>();
        const std::string major = v.substr(0, v.find('.'));
        if (major == "0" || major == "1") refuseVersion1(name, "is glTF " + v + " (asset.version)");
        if (major != "2") fail(name, "has asset.version \"" + v + "\", not 2.x", "solidkit reads glTF 2.0");
        return;
    }
    if (version && version->is_number() && version->get<double>() < 2)
        refuseVersion1(name, "is glTF " + version->dump() + " (asset.version, a number: glTF 1.0 style)");
    if (version) return;  // another type: tinygltf says asset.version is missing
    if (member(root, "version"))
        refuseVersion1(name, "has its version at the top level, not in asset.version (glTF 1.0 style)");
    if (const json* scene = member(root, "scene"); scene && scene->is_string())
        refuseVersion1(name, "names its scene by a string id (glTF 1.0 style)");
    for (const char* key : {"meshes", "nodes", "accessors", "bufferViews", "buffers", "scenes"})
        if (const json* list = member(root, key); list && list->is_object())
            refuseVersion1(name, std::string("has no asset.version and its ") + key +
                                     " are a dictionary of objects (glTF 1.0 style)");
}

void checkRequiredExtensions(const json& root, const std::string& name, bool binary) {
    const json* required = member(root, "extensionsRequired");
    if (!required) return;
    Checker c([&](const std::string& fact) { fail(name, fact, kSchemaFix); });
    if (!c.array(*required, "extensionsRequired")) return;
    for (size_t i = 0; i < required->size(); ++i) {
        const json& ext = (*required)[i];
        c.string(ext, "extensionsRequired[" + std::to_string(i) + "]");
        const std::string e = ext.get<std::string>();
        if (isSupportedRequiredExtension(e)) continue;
        if (e == "KHR_draco_mesh_compression" || e == "EXT_meshopt_compression" || e == "KHR_meshopt_compression")
            fail(name, "uses " + e + ", which solidkit does not decode", decompressFix(binary));
        fail(name, "requires the glTF extension " + e + ", which solidkit does not decode",
             "write the file again without " + e + " (glTF-Transform, gltfpack or Blender can)");
    }
}

}  // namespace

bool isSupportedRequiredExtension(const std::string& extension) {
    // These change only how a surface looks, never its geometry.
    static constexpr std::string_view kLookOnly[] = {"KHR_materials_",   "KHR_texture_transform", "KHR_texture_basisu",
                                                     "EXT_texture_webp", "EXT_texture_avif",      "KHR_lights_punctual"};
    if (extension == "KHR_mesh_quantization") return true;
    return std::any_of(std::begin(kLookOnly), std::end(kLookOnly),
                       [&](std::string_view prefix) { return std::string_view(extension).starts_with(prefix); });
}

std::string decompressFix(bool binary) {
    return binary ? "decompress it first (e.g. `gltf-transform copy in.glb out.glb`)"
                  : "decompress it first (e.g. `gltf-transform copy in.gltf out.gltf`)";
}

GltfJsonCheck checkGltfJson(std::string_view bytes, bool binary, const std::string& name) {
    GltfJsonCheck result;
    const std::string_view text = binary ? glbJson(bytes, name) : bytes;
    if (text.empty()) return result;
    json root = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
    if (root.is_discarded() || !root.is_object()) return result;  // tinygltf says why

    checkVersion(root, name);
    checkRequiredExtensions(root, name, binary);
    Checker geometry([&](const std::string& fact) { fail(name, fact, kSchemaFix); });
    checkGeometry(root, geometry);

    size_t problems = 0;
    Checker looks([&](const std::string& fact) {
        if (++problems <= 3) result.warnings.push_back(fact + "; materials and textures ignored");
    });
    checkLooks(root, looks);
    if (problems == 0) return result;
    if (problems > 3)
        result.warnings.push_back(std::to_string(problems - 3) + " more wrong type(s) in materials and textures");

    // note: tinygltf refuses a whole file over some of these, so it gets the
    // document without them; solidkit reads no materials anyway.
    for (const char* key : {"materials", "textures", "images", "samplers"}) root.erase(key);
    if (json* meshes = root.contains("meshes") ? &root["meshes"] : nullptr)
        for (json& mesh : *meshes)
            if (mesh.contains("primitives"))
                for (json& primitive : mesh["primitives"]) primitive.erase("material");
    std::string stripped = root.dump(-1, ' ', false, json::error_handler_t::replace);
    if (!binary) {
        result.stripped = std::move(stripped);
        return result;
    }
    // A GLB again: header, the new JSON chunk (padded with spaces), the rest as it was.
    while (stripped.size() % 4 != 0) stripped.push_back(' ');
    const size_t rest = 20 + text.size();
    const std::string_view tail = bytes.substr(std::min(rest, bytes.size()));
    const auto total = static_cast<uint32_t>(20 + stripped.size() + tail.size());
    const auto json_length = static_cast<uint32_t>(stripped.size());
    std::string glb(bytes.substr(0, 8));
    glb.append(reinterpret_cast<const char*>(&total), 4);
    glb.append(reinterpret_cast<const char*>(&json_length), 4);
    glb.append(bytes.substr(16, 4));
    glb.append(stripped);
    glb.append(tail);
    result.stripped = std::move(glb);
    return result;
}

}  // namespace solidkit::io::detail
