// Per-query record streams: the rays of `raycast`, the points of `inside` and
// the poses of `contact`.
//
// Four encodings, the same for both kinds of record:
//   text    one record per line, whitespace-separated numbers parsed exactly
//           (std::from_chars). Blank lines and lines whose first non-blank
//           character is '#' are skipped; CRLF is accepted. A ray is
//           `ox oy oz dx dy dz` or `ox oy oz dx dy dz tmin tmax` (tmax may be
//           `inf`); a point is `x y z`, exactly as in an .xyz file.
//   ndjson  one JSON value per non-blank line. A ray is an array of 6 or 8
//           numbers (the 8th may be null: no limit), or an object
//           {"origin": [x, y, z], "direction": [x, y, z], "tmin": t, "tmax": t}
//           with tmin (default 0) and tmax (default, or null: +inf) optional and
//           no other keys. A point is [x, y, z] or {"point": [x, y, z]}.
//           Numbers are read exactly, except that the integer literal -0 is
//           +0 (nlohmann keeps it as an integer); -0.0 is negative zero.
//   f32     packed little-endian float32 records: 6 values a ray (origin,
//   f64     direction; tmin 0, tmax +inf), 3 a point; float64 likewise. The byte
//           count must be a whole number of records.
//
// A pose is `tx ty tz qx qy qz qw` (a translation and a quaternion, w last:
// 7 numbers; f32/f64 records have these 7) or an affine 4x4 matrix row by
// row (16 numbers, text and ndjson), or in ndjson an object
// {"translation": [x, y, z], "rotation": [qx, qy, qz, qw]} (either may be
// left out) or {"matrix": [16 numbers, row by row]}.
//
// Every record is validated at the edge: coordinates finite, a ray's direction
// not zero, tmin finite, tmax not NaN, tmin <= tmax; a pose's numbers finite, its
// quaternion within 1% of unit length (then normalised), its matrix's last row
// exactly 0 0 0 1 and its 3x3 part's determinant positive. A violation, a malformed
// line or a truncated record throws Error{Errc::InvalidInput} with the message
// "<name>: line N: <fact>; <fix>" ("record N" for f32/f64), N 1-based. An input
// with no records is not an error: it reads as no records.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/base/math.h"
#include "core/mesh/mesh.h"
#include "core/query/ray.h"

namespace solidkit::io {

enum class RecordFormat { Text, Ndjson, F32, F64 };

// "text", "ndjson", "f32", "f64" (any case); nullopt for another name.
std::optional<RecordFormat> parseRecordFormat(std::string_view name);
// "text", "ndjson", "f32" or "f64".
std::string_view recordFormatName(RecordFormat format);
// Every record format name, in the order of RecordFormat.
std::vector<std::string_view> allRecordFormatNames();

// The rays of `bytes` in `format`; `name` (the input as the user gave it) starts
// every error message.
std::vector<Ray> parseRays(std::string_view bytes, RecordFormat format, const std::string& name);

// The points of `bytes` in `format`, validated and named as parseRays does.
std::vector<Vec3> parsePoints(std::string_view bytes, RecordFormat format, const std::string& name);

// The poses of `bytes` in `format` (rigid placements, or affine maps that keep
// orientation), validated and named as parseRays does.
std::vector<AffineMap> parsePoses(std::string_view bytes, RecordFormat format, const std::string& name);

}  // namespace solidkit::io
