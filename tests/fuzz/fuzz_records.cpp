// libFuzzer target for the record readers (io/records.h): any bytes, read in
// every RecordFormat, must either give records that hold the promised
// invariants or fail with Error{InvalidInput}. Anything else (a crash, a
// sanitizer report, another exception, an invalid record let through) is a bug.
// Built once per record kind with SOLIDKIT_FUZZ_PARSE set to parseRays,
// parsePoints or parsePoses (tests/fuzz/CMakeLists.txt).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/base/error.h"
#include "io/records.h"

namespace {

[[maybe_unused]] bool valid(const solidkit::Ray& r) {
    return solidkit::isFinite(r.origin) && solidkit::isFinite(r.direction) &&
           !(r.direction == solidkit::Vec3{0, 0, 0}) && std::isfinite(r.t_min) && !std::isnan(r.t_max) &&
           r.t_min <= r.t_max;
}
[[maybe_unused]] bool valid(const solidkit::Vec3& p) { return solidkit::isFinite(p); }
[[maybe_unused]] bool valid(const solidkit::AffineMap& m) {
    for (int r = 0; r < 3; ++r)
        if (!solidkit::isFinite({m.linear[r][0], m.linear[r][1], m.linear[r][2]})) return false;
    return solidkit::isFinite(m.offset) && solidkit::determinant(m.linear) > 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using solidkit::io::RecordFormat;
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    for (RecordFormat format : {RecordFormat::Text, RecordFormat::Ndjson, RecordFormat::F32, RecordFormat::F64}) {
        try {
            for (const auto& record : solidkit::io::SOLIDKIT_FUZZ_PARSE(bytes, format, "fuzz"))
                if (!valid(record)) std::abort();
        } catch (const solidkit::Error& e) {
            if (e.code() != solidkit::Errc::InvalidInput) std::abort();
        }
    }
    return 0;
}
