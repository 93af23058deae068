// libFuzzer target for batch's readers (io/manifest.h): any bytes, read as an
// NDJSON and as a CSV manifest, must either give jobs that each have a
// command (not an option, not batch) or fail with Error{InvalidInput}; read
// as a results file, they must give results without throwing. Anything else
// (a crash, a sanitizer report, another exception) is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/base/error.h"
#include "io/manifest.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    for (const auto format : {solidkit::io::ManifestFormat::Ndjson, solidkit::io::ManifestFormat::Csv}) {
        try {
            for (const solidkit::io::ManifestJob& job : solidkit::io::parseManifest(text, format, "fuzz")) {
                const size_t first = job.command.find_first_not_of(" \t\r\n\v\f");
                if (first == std::string::npos || job.command[first] == '-' || job.line == 0) std::abort();
            }
        } catch (const solidkit::Error& e) {
            if (e.code() != solidkit::Errc::InvalidInput) std::abort();
        }
    }
    for (const solidkit::io::EarlierResult& r : solidkit::io::parseResults(text))
        if (r.key.empty() || (r.exit_code && (*r.exit_code < 0 || *r.exit_code > 255))) std::abort();
    return 0;
}
