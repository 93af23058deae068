// JSON for solidkit's machine-readable output (nlohmann::json, insertion-ordered).
// Doubles are written in their shortest round-trip form, so a value read back
// is the same double; non-finite values become null.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/base/math.h"

namespace solidkit::io {

using Json = nlohmann::ordered_json;

Json toJson(Vec3 v);
Json toJson(const Mat3& m);  // [[row 0], [row 1], [row 2]]
Json toJson(Quat q);         // [x, y, z, w]
// {"min": [...], "max": [...], "size": [...], "diagonal": d}; nulls for an empty box.
Json toJson(const Aabb& box);

// Pretty-printed with two-space indent and a final newline; deterministic.
std::string dumpJson(const Json& value);

// One line, no spaces, and a final newline: an NDJSON record; deterministic.
std::string dumpJsonLine(const Json& value);

}  // namespace solidkit::io
