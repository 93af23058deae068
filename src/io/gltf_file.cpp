// glTF file access: tinygltf loads the JSON or GLB document and its buffers
// through callbacks that answer only for files under the glTF file's folder.
//
// 1. The JSON is checked first (checkGltfJson, gltf_json.cpp).
// 2. The content, not the extension, decides between GLB and JSON text.
// 3. tinygltf parses it; a buffer URI resolves against base_dir alone, never
//    the working directory; images are skipped, never decoded; an external
//    buffer read is remembered as an input, so no output may replace it.
// 4. tinygltf's failure becomes one line of fact, with a fix for the common
//    causes (a missing or mis-sized buffer file).
#include <filesystem>
#include <fstream>
#include <limits>

#include "core/base/error.h"
#include "io/file_guard.h"
#include "io/gltf_internal.h"
#include "io/readers.h"

namespace solidkit::io::detail::gltf {
namespace {

// tinygltf looks a URI up as JoinPath(base_dir, uri) and then as "./" + uri. Only
// paths under `prefix` are answered, so buffers resolve against base_dir alone
// (and never against the working directory); an empty prefix answers nothing.
// note: ".." inside a URI is allowed, as relative references in asset folders are common.
struct FileAccess {
    std::string prefix;  // base_dir with a trailing '/', or empty
};

bool fileExists(const std::string& path, void* user) {
    const auto* access = static_cast<const FileAccess*>(user);
    if (access->prefix.empty() || path.compare(0, access->prefix.size(), access->prefix) != 0) return false;
    std::error_code ec;
    return std::filesystem::is_regular_file(path, ec);
}

std::string keepPath(const std::string& path, void*) { return path; }

bool readWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
    if (!fileExists(path, user)) {
        *err = "not readable";
        return false;
    }
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    const std::streamoff size = in ? static_cast<std::streamoff>(in.tellg()) : -1;
    if (size < 0) {
        *err = "cannot be opened";
        return false;
    }
    out->resize(static_cast<size_t>(size));
    in.seekg(0);
    in.read(reinterpret_cast<char*>(out->data()), size);
    if (!in) {
        *err = "read error";
        return false;
    }
    rememberInput(path);  // an external buffer is an input too: no output may replace it
    return true;
}

bool refuseWrite(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    *err = "solidkit writes glTF through a stream";
    return false;
}

// Images carry no geometry: never decoded, and a missing image file is no error.
bool skipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
    return true;
}

// tinygltf's error text on one line, without trailing blanks, at most 400 characters.
std::string oneLine(const std::string& text) {
    std::string out;
    bool separate = false;
    for (char c : text) {
        if (c == '\n' || c == '\r') {
            separate = !out.empty();
            continue;
        }
        if (separate) out += "; ";
        separate = false;
        out += c;
    }
    while (!out.empty() && (out.back() == ' ' || out.back() == '.' || out.back() == ';')) out.pop_back();
    if (out.size() > 400) out = out.substr(0, 397) + "...";
    return out.empty() ? "no reason given" : out;
}

bool isGlbContainer(std::string_view bytes) { return bytes.substr(0, 4) == "glTF"; }

bool looksLikeJson(std::string_view bytes) {
    const size_t first = bytes.find_first_not_of(" \t\r\n\xEF\xBB\xBF");
    return first != std::string_view::npos && bytes[first] == '{';
}

}  // namespace

tinygltf::Model loadModel(std::string_view bytes, Format format, const std::string& name,
                          const std::filesystem::path& base_dir, bool& binary, std::vector<std::string>& warnings) {
    if (bytes.size() > std::numeric_limits<unsigned int>::max())
        fail(name, "is larger than 4 GiB", "glTF and GLB files are limited to 4 GiB");
    // note: the content decides, not the extension: a .gltf may hold a GLB and a .glb JSON.
    binary = isGlbContainer(bytes) || (format == Format::Glb && !looksLikeJson(bytes));
    GltfJsonCheck check = checkGltfJson(bytes, binary, name);
    warnings = std::move(check.warnings);
    if (!check.stripped.empty()) bytes = check.stripped;

    FileAccess access;
    if (!base_dir.empty()) {
        access.prefix = base_dir.string();
        if (access.prefix.back() != '/') access.prefix += '/';
    }
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(&skipImage, nullptr);
    loader.SetFsCallbacks(tinygltf::FsCallbacks{&fileExists, &keepPath, &readWholeFile, &refuseWrite, &access});

    tinygltf::Model model;
    std::string err, warn;
    bool ok = false;
    const auto length = static_cast<unsigned int>(bytes.size());
    try {
        ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                                  length, base_dir.string())
                    : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(), length, base_dir.string());
    } catch (const std::exception& e) {
        ok = false;
        err = e.what();
    }
    if (ok) return model;

    std::string fix = binary ? "check that it is a complete GLB (binary glTF 2.0) file"
                             : "check that it is a complete glTF 2.0 JSON file";
    if (err.find("File not found") != std::string::npos || err.find("File read error") != std::string::npos)
        fix = base_dir.empty()
                  ? "external buffers are looked up in the glTF file's folder, and none was given: read it by its "
                    "path, or embed the buffers (data: URIs or GLB)"
                  : "put the buffer file in " + base_dir.string() + ", or embed the buffers (data: URIs or GLB)";
    else if (err.find("File size mismatch") != std::string::npos)
        fix = "the buffer file is not the size the glTF says; export the file again";
    fail(name, std::string("cannot be read as ") + (binary ? "GLB" : "glTF") + " (tinygltf: " + oneLine(err) + ")", fix);
}

}  // namespace solidkit::io::detail::gltf
