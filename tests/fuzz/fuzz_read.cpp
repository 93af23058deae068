// libFuzzer target for one reader: any bytes must either read into a mesh that
// satisfies the Mesh invariants or fail with solidkit::Error. Anything else (a
// crash, a sanitizer report, another exception, a broken invariant) is a bug.
// Built once per format with SOLIDKIT_FUZZ_FORMAT set (tests/fuzz/CMakeLists.txt).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/base/error.h"
#include "io/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using solidkit::io::Format;
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    try {
        // An empty base_dir: external glTF buffers are refused, never looked up on disk.
        const auto result = solidkit::io::readMeshFromMemory(bytes, Format::SOLIDKIT_FUZZ_FORMAT, "fuzz");
        if (solidkit::findInvariantViolation(result.mesh)) std::abort();
    } catch (const solidkit::Error& e) {
        if (e.code() != solidkit::Errc::InvalidInput) std::abort();
    }
    return 0;
}
