// libFuzzer target for one reader: any bytes must either read into a mesh that
// satisfies the Mesh invariants or fail with solidkit::Error. Anything else (a
// crash, a sanitizer report, another exception, a broken invariant) is a bug.
// Built once per format with SOLIDKIT_FUZZ_FORMAT set (tests/fuzz/CMakeLists.txt).
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core/base/error.h"
#include "io/mesh_io.h"
#include "io/readers.h"

namespace {

// OBJ is parsed in ranges of lines at once (io/readers.h, TextSplit), and a
// file a block at a time: cut into ranges of 7 bytes, and read from a file
// (a memfd: no disk) in blocks of 5 bytes, the same bytes must read into the
// same mesh, or fail with the same message.
[[maybe_unused]] void expectTheSameInRanges(std::string_view bytes) {
    using solidkit::io::detail::readObj;
    using solidkit::io::detail::readObjFile;
    std::string whole, cut, blocks;
    solidkit::Mesh a, b, c;
    try {
        a = readObj(bytes, "fuzz", {1, bytes.size()}).mesh;
    } catch (const solidkit::Error& e) {
        whole = e.what();
    }
    try {
        b = readObj(bytes, "fuzz", {1, 7}).mesh;
    } catch (const solidkit::Error& e) {
        cut = e.what();
    }
    auto same = [&](const solidkit::Mesh& x) {
        return a.positions == x.positions && a.triangles == x.triangles && a.uvs == x.uvs && a.normals == x.normals &&
               a.triangle_parts == x.triangle_parts;
    };
    if (whole != cut || !same(b)) std::abort();
    const int fd = memfd_create("fuzz", MFD_CLOEXEC);
    if (fd < 0 || write(fd, bytes.data(), bytes.size()) != static_cast<ssize_t>(bytes.size())) std::abort();
    try {
        c = readObjFile(fd, bytes.size(), "fuzz", {1, 7, 5}).mesh;
    } catch (const solidkit::Error& e) {
        blocks = e.what();
    }
    close(fd);
    if (whole != blocks || !same(c)) std::abort();
}

// OFF's body is parsed in ranges too: in ranges of 7 bytes, the same mesh
// or the same message.
[[maybe_unused]] void expectTheSameOffInRanges(std::string_view bytes) {
    using solidkit::io::detail::readOff;
    std::string whole, cut;
    solidkit::Mesh a, b;
    try {
        a = readOff(bytes, "fuzz", {1, bytes.size(), 0}).mesh;
    } catch (const solidkit::Error& e) {
        whole = e.what();
    }
    try {
        b = readOff(bytes, "fuzz", {1, 7, 0}).mesh;
    } catch (const solidkit::Error& e) {
        cut = e.what();
    }
    if (whole != cut || a.positions != b.positions || a.triangles != b.triangles) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using solidkit::io::Format;
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    if constexpr (Format::SOLIDKIT_FUZZ_FORMAT == Format::Obj) expectTheSameInRanges(bytes);
    if constexpr (Format::SOLIDKIT_FUZZ_FORMAT == Format::Off) expectTheSameOffInRanges(bytes);
    try {
        // An empty base_dir: external glTF buffers are refused, never looked up on disk.
        const auto result = solidkit::io::readMeshFromMemory(bytes, Format::SOLIDKIT_FUZZ_FORMAT, "fuzz");
        if (solidkit::findInvariantViolation(result.mesh)) std::abort();
    } catch (const solidkit::Error& e) {
        if (e.code() != solidkit::Errc::InvalidInput) std::abort();
    }
    return 0;
}
