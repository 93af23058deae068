// Readers for the per-query record streams (records.h): rays, points and poses
// as text, NDJSON, or packed little-endian f32/f64 records.
//
// Text shares the line scanner of the XYZ reader (text_scan.h; the point text
// format is XYZ's). NDJSON parses each line on its own with nlohmann::json, so
// that every error, a syntax error included, names its line.
#include "io/records.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <type_traits>

#include "core/base/coordinate_range.h"
#include "core/base/error.h"
#include "io/readers.h"
#include "io/text_scan.h"

namespace solidkit::io {
namespace {

using nlohmann::json;

constexpr std::array<std::string_view, 4> kRecordFormatNames = {"text", "ndjson", "f32", "f64"};
constexpr double kInf = std::numeric_limits<double>::infinity();

const char* const kRayForms =
    "give [ox, oy, oz, dx, dy, dz], [ox, oy, oz, dx, dy, dz, tmin, tmax] or "
    "{\"origin\": [x, y, z], \"direction\": [x, y, z]}";
const char* const kPointForms = "give [x, y, z] or {\"point\": [x, y, z]}";
const char* const kPoseForms =
    "give [tx, ty, tz, qx, qy, qz, qw], a 4x4 matrix row by row as 16 numbers, "
    "{\"translation\": [x, y, z], \"rotation\": [qx, qy, qz, qw]} or {\"matrix\": [16 numbers]}";

// Where a record is, for messages: "<name>: line N: <fact>; <fix>" or "<name>: record N: ...".
struct Where {
    const std::string& name;
    const char* unit;
    size_t number;

    [[noreturn]] void fail(const std::string& fact, const std::string& fix) const {
        detail::fail(name, std::string(unit) + " " + std::to_string(number) + ": " + fact, fix);
    }
};

struct Problem {
    std::string fact;
    std::string fix;
};

std::string shortest(double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

// What is wrong with a ray, or nothing: the checks every format shares.
std::optional<Problem> rayProblem(const Ray& ray) {
    if (!isFinite(ray.origin)) return Problem{"the origin has a NaN or infinite coordinate", "give a finite origin"};
    if (!isFinite(ray.direction))
        return Problem{"the direction has a NaN or infinite component", "give a finite direction"};
    if (ray.direction == Vec3{0, 0, 0}) return Problem{"the direction is zero", "give each ray a non-zero direction"};
    if (!std::isfinite(ray.t_min))
        return Problem{"tmin is " + shortest(ray.t_min) + ", not a finite number",
                       "give a finite tmin (0 when left out)"};
    if (std::isnan(ray.t_max))
        return Problem{"tmax is NaN", "give a number, inf (text) or nothing (ndjson) for no limit"};
    if (!(ray.t_min <= ray.t_max))
        return Problem{"tmin " + shortest(ray.t_min) + " is greater than tmax " + shortest(ray.t_max),
                       "give tmin <= tmax"};
    return std::nullopt;
}

Ray checkedRay(const Ray& ray, const Where& at) {
    if (auto problem = rayProblem(ray)) at.fail(problem->fact, problem->fix);
    return ray;
}

// Query points meet the mesh in the exact predicates (the winding number's
// orient3d), so they get the mesh's coordinate range (core/base/coordinate_range.h).
Vec3 checkedPoint(Vec3 p, const Where& at) {
    if (!isFinite(p)) at.fail("the point has a NaN or infinite coordinate", "give finite coordinates");
    for (double x : {p.x, p.y, p.z})
        if (!inCoordinateRange(x))
            at.fail("the point has coordinate " + shortest(x) +
                        ", outside the range solidkit computes exactly (0, or magnitudes 1e-80 to 1e100)",
                    "rescale the points and the mesh together, or round such coordinates to 0");
    return p;
}

// The pose of 7 numbers (translation, quaternion w last) or 16 (a 4x4 matrix
// row by row), or what is wrong with them. Decision: a quaternion within 1%
// of unit length is normalised (hand-typed ones carry 4 or 5 digits); one
// farther off is more likely a mistake (w first, a missing component).
std::optional<Problem> poseProblem(const double* v, size_t n, AffineMap& out) {
    for (size_t k = 0; k < n; ++k)
        if (!std::isfinite(v[k]))
            return Problem{"number " + std::to_string(k + 1) + " is " + shortest(v[k]) + ", not finite",
                           "give finite numbers"};
    if (n == 7) {
        const double len = std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6]);
        if (!(std::abs(len - 1) <= 0.01))
            return Problem{"the quaternion (qx, qy, qz, qw) has length " + shortest(len) + ", not 1",
                           "give a unit quaternion, its scalar part w last"};
        out = AffineMap{toMatrix(Quat{v[3], v[4], v[5], v[6]}), {v[0], v[1], v[2]}};
        return std::nullopt;
    }
    if (!(v[12] == 0 && v[13] == 0 && v[14] == 0 && v[15] == 1)) {
        const bool by_columns = v[3] == 0 && v[7] == 0 && v[11] == 0 && v[15] == 1;
        return Problem{"the matrix's last row is " + shortest(v[12]) + " " + shortest(v[13]) + " " + shortest(v[14]) +
                           " " + shortest(v[15]) + ", not 0 0 0 1",
                       by_columns ? "give the matrix row by row; this one reads as column by column (glTF's order): "
                                    "transpose it"
                                  : "give an affine 4x4 matrix row by row"};
    }
    Mat3 linear;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) linear[r][c] = v[4 * r + c];
    const double det = determinant(linear);
    if (!(det > 0))
        return Problem{"the matrix's 3x3 part has determinant " + shortest(det) + ", not positive",
                       "give a rotation and a translation (a mirror or a collapse turns a shape inside out)"};
    out = AffineMap{linear, {v[3], v[7], v[11]}};
    return std::nullopt;
}

AffineMap checkedPose(const double* v, size_t n, const Where& at) {
    AffineMap pose;
    if (auto problem = poseProblem(v, n, pose)) at.fail(problem->fact, problem->fix);
    return pose;
}

// ---------------------------------------------------------------------------
// Text. Points are XYZ lines (xyz_reader.cpp); rays have 6 or 8 numbers.

std::vector<Ray> textRays(std::string_view bytes, const std::string& name) {
    detail::NumberLines<8> lines(bytes, name);
    std::vector<Ray> rays;
    while (lines.next()) {
        const size_t found = lines.count();
        if (found != 6 && found != 8)
            lines.fail("expected 6 numbers 'ox oy oz dx dy dz' or 8 'ox oy oz dx dy dz tmin tmax', found " +
                           std::to_string(found),
                       found < 6 ? "give an origin and a direction" : "keep 6 or 8 numbers only");
        double v[8];
        for (size_t k = 0; k < found; ++k) v[k] = lines.number(k, "the ray");
        Ray ray{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
        if (found == 8) {
            ray.t_min = v[6];
            ray.t_max = v[7];
        }
        if (auto problem = rayProblem(ray)) lines.fail(problem->fact, problem->fix);
        rays.push_back(ray);
    }
    return rays;
}

std::vector<AffineMap> textPoses(std::string_view bytes, const std::string& name) {
    detail::NumberLines<16> lines(bytes, name);
    std::vector<AffineMap> poses;
    while (lines.next()) {
        const size_t found = lines.count();
        if (found != 7 && found != 16)
            lines.fail("expected 7 numbers 'tx ty tz qx qy qz qw' or 16 (a 4x4 matrix row by row), found " +
                           std::to_string(found),
                       "give a translation and a quaternion, or a matrix");
        double v[16];
        for (size_t k = 0; k < found; ++k) v[k] = lines.number(k, "the pose");
        AffineMap pose;
        if (auto problem = poseProblem(v, found, pose)) lines.fail(problem->fact, problem->fix);
        poses.push_back(pose);
    }
    return poses;
}

// ---------------------------------------------------------------------------
// NDJSON.

// nlohmann's message without its "[json.exception...]" tag and its own line
// number (always 1: each line is parsed alone), printable and short.
std::string jsonMessage(const json::exception& e) {
    std::string_view m = e.what();
    if (const size_t tag = m.find("] "); tag != std::string_view::npos) m.remove_prefix(tag + 2);
    constexpr std::string_view kAt = "parse error at line 1, ";
    if (m.substr(0, kAt.size()) == kAt) m.remove_prefix(kAt.size());
    constexpr size_t kMax = 160;
    std::string out;
    for (size_t i = 0; i < m.size() && out.size() < kMax; ++i) {
        const auto c = static_cast<unsigned char>(m[i]);
        if (c == ';') out += ',';  // a ';' would read as the start of the fix
        else out += (c < 32 || c > 126) ? '?' : static_cast<char>(c);
    }
    return out + (m.size() > kMax ? "..." : "");
}

std::string kindOf(const json& v) {
    if (v.is_null()) return "null";
    if (v.is_array()) return "an array of " + std::to_string(v.size());
    const std::string type = v.type_name();
    return (type[0] == 'o' ? "an " : "a ") + type;
}

double jsonNumber(const json& v, const std::string& what, const Where& at) {
    if (!v.is_number()) at.fail(what + " is " + kindOf(v) + ", not a number", "give a JSON number");
    return v.get<double>();
}

Vec3 jsonVec3(const json& v, const std::string& what, const Where& at) {
    if (!v.is_array() || v.size() != 3)
        at.fail(what + " is " + kindOf(v) + ", not an array of 3 numbers", "give [x, y, z]");
    return {jsonNumber(v[0], what + "[0]", at), jsonNumber(v[1], what + "[1]", at), jsonNumber(v[2], what + "[2]", at)};
}

Ray jsonRay(const json& v, const Where& at) {
    Ray ray;
    if (v.is_array()) {
        const size_t n = v.size();
        if (n != 6 && n != 8) at.fail("expected an array of 6 or 8 numbers, found " + std::to_string(n), kRayForms);
        double x[8];
        for (size_t k = 0; k < n; ++k)
            x[k] = k == 7 && v[k].is_null() ? kInf : jsonNumber(v[k], "element " + std::to_string(k + 1), at);
        ray = Ray{{x[0], x[1], x[2]}, {x[3], x[4], x[5]}};
        if (n == 8) {
            ray.t_min = x[6];
            ray.t_max = x[7];
        }
    } else if (v.is_object()) {
        for (const auto& item : v.items())
            if (item.key() != "origin" && item.key() != "direction" && item.key() != "tmin" && item.key() != "tmax")
                at.fail("unknown key " + detail::quoted(item.key()),
                        "a ray object has origin, direction, tmin and tmax");
        const auto origin = v.find("origin");
        const auto direction = v.find("direction");
        if (origin == v.end() || direction == v.end())
            at.fail(std::string("the ray object has no \"") + (origin == v.end() ? "origin" : "direction") + "\"",
                    kRayForms);
        ray.origin = jsonVec3(*origin, "\"origin\"", at);
        ray.direction = jsonVec3(*direction, "\"direction\"", at);
        if (const auto t = v.find("tmin"); t != v.end()) ray.t_min = jsonNumber(*t, "\"tmin\"", at);
        if (const auto t = v.find("tmax"); t != v.end() && !t->is_null()) ray.t_max = jsonNumber(*t, "\"tmax\"", at);
    } else {
        at.fail("expected an array or an object, found " + kindOf(v), kRayForms);
    }
    return checkedRay(ray, at);
}

Vec3 jsonPoint(const json& v, const Where& at) {
    if (v.is_array()) {
        if (v.size() != 3) at.fail("expected an array of 3 numbers, found " + std::to_string(v.size()), kPointForms);
        return checkedPoint(jsonVec3(v, "the point", at), at);
    }
    if (!v.is_object()) at.fail("expected an array or an object, found " + kindOf(v), kPointForms);
    for (const auto& item : v.items())
        if (item.key() != "point")
            at.fail("unknown key " + detail::quoted(item.key()), "a point object has \"point\" only");
    const auto point = v.find("point");
    if (point == v.end()) at.fail("the point object has no \"point\"", kPointForms);
    return checkedPoint(jsonVec3(*point, "\"point\"", at), at);
}

AffineMap jsonPose(const json& v, const Where& at) {
    double x[16];
    if (v.is_array()) {
        const size_t n = v.size();
        if (n != 7 && n != 16) at.fail("expected an array of 7 or 16 numbers, found " + std::to_string(n), kPoseForms);
        for (size_t k = 0; k < n; ++k) x[k] = jsonNumber(v[k], "element " + std::to_string(k + 1), at);
        return checkedPose(x, n, at);
    }
    if (!v.is_object()) at.fail("expected an array or an object, found " + kindOf(v), kPoseForms);
    for (const auto& item : v.items())
        if (item.key() != "translation" && item.key() != "rotation" && item.key() != "matrix")
            at.fail("unknown key " + detail::quoted(item.key()), "a pose object has translation and rotation, or matrix");
    if (const auto m = v.find("matrix"); m != v.end()) {
        if (v.size() != 1) at.fail("the pose object has a matrix and a translation or rotation", "give one or the other");
        if (!m->is_array() || m->size() != 16)
            at.fail("\"matrix\" is " + kindOf(*m) + ", not an array of 16 numbers", "give the 4x4 matrix row by row");
        for (size_t k = 0; k < 16; ++k) x[k] = jsonNumber((*m)[k], "\"matrix\"[" + std::to_string(k) + "]", at);
        return checkedPose(x, 16, at);
    }
    x[0] = x[1] = x[2] = x[3] = x[4] = x[5] = 0;
    x[6] = 1;
    if (const auto t = v.find("translation"); t != v.end()) {
        const Vec3 p = jsonVec3(*t, "\"translation\"", at);
        x[0] = p.x, x[1] = p.y, x[2] = p.z;
    }
    if (const auto r = v.find("rotation"); r != v.end()) {
        if (!r->is_array() || r->size() != 4)
            at.fail("\"rotation\" is " + kindOf(*r) + ", not an array of 4 numbers", "give [qx, qy, qz, qw]");
        for (size_t k = 0; k < 4; ++k) x[3 + k] = jsonNumber((*r)[k], "\"rotation\"[" + std::to_string(k) + "]", at);
    }
    return checkedPose(x, 7, at);
}

template <class Record, class Convert>
std::vector<Record> ndjsonRecords(std::string_view bytes, const std::string& name, Convert convert) {
    detail::LineCursor cursor(bytes);
    std::vector<Record> records;
    while (!cursor.atEnd()) {
        const std::string_view line = cursor.next();
        if (detail::Tokens(line).empty()) continue;
        const Where at{name, "line", cursor.lineNumber()};
        json value;
        try {
            value = json::parse(line.data(), line.data() + line.size());
        } catch (const json::exception& e) {
            at.fail("not valid JSON (" + jsonMessage(e) + ")", "give one JSON value per line");
        }
        records.push_back(convert(value, at));
    }
    return records;
}

// ---------------------------------------------------------------------------
// f32 / f64: packed little-endian records of N values.

template <class T>
double loadLittleEndian(const char* p) {
    using Bits = std::conditional_t<sizeof(T) == 4, uint32_t, uint64_t>;
    Bits bits = 0;
    for (size_t i = 0; i < sizeof(T); ++i) bits |= static_cast<Bits>(static_cast<unsigned char>(p[i])) << (8 * i);
    return static_cast<double>(std::bit_cast<T>(bits));
}

Ray binaryRay(const double* v, const Where& at) { return checkedRay(Ray{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}}, at); }
Vec3 binaryPoint(const double* v, const Where& at) { return checkedPoint({v[0], v[1], v[2]}, at); }
AffineMap binaryPose(const double* v, const Where& at) { return checkedPose(v, 7, at); }

// ---------------------------------------------------------------------------
// One kind of record in the four formats.

template <class Record, size_t N>
struct Codec {
    std::vector<Record> (*text)(std::string_view bytes, const std::string& name);
    Record (*ndjson)(const json& value, const Where& at);
    Record (*binary)(const double* values, const Where& at);
    const char* fields;  // the N binary values, "ox oy oz dx dy dz"
};

constexpr Codec<Ray, 6> kRays{textRays, jsonRay, binaryRay, "ox oy oz dx dy dz"};
// Text points are XYZ lines, read by the XYZ reader; then each gets checkedPoint
// (named by its number: the reader keeps no line numbers).
std::vector<Vec3> textPoints(std::string_view bytes, const std::string& name) {
    std::vector<Vec3> points = detail::scanXyzPoints(bytes, name);
    for (size_t i = 0; i < points.size(); ++i) checkedPoint(points[i], Where{name, "point", i + 1});
    return points;
}

constexpr Codec<Vec3, 3> kPoints{textPoints, jsonPoint, binaryPoint, "x y z"};
constexpr Codec<AffineMap, 7> kPoses{textPoses, jsonPose, binaryPose, "tx ty tz qx qy qz qw"};

template <class T, class Record, size_t N>
std::vector<Record> binaryRecords(std::string_view bytes, const std::string& name, const Codec<Record, N>& codec) {
    constexpr size_t kSize = N * sizeof(T);
    const size_t count = bytes.size() / kSize;
    if (const size_t rest = bytes.size() % kSize; rest != 0)
        Where{name, "record", count + 1}.fail(
            "truncated: " + std::to_string(rest) + " of " + std::to_string(kSize) + " bytes",
            "the input holds whole records of " + std::to_string(N) + " little-endian float" +
                std::to_string(8 * sizeof(T)) + " (" + codec.fields + "), " + std::to_string(kSize) + " bytes each");
    std::vector<Record> records;
    records.reserve(count);
    for (size_t i = 0; i < count; ++i) {
        double v[N];
        for (size_t k = 0; k < N; ++k) v[k] = loadLittleEndian<T>(bytes.data() + i * kSize + k * sizeof(T));
        records.push_back(codec.binary(v, Where{name, "record", i + 1}));
    }
    return records;
}

template <class Record, size_t N>
std::vector<Record> parseRecords(std::string_view bytes, RecordFormat format, const std::string& name,
                                 const Codec<Record, N>& codec) {
    switch (format) {
        case RecordFormat::Text: return codec.text(detail::textOf(bytes, name), name);
        case RecordFormat::Ndjson: return ndjsonRecords<Record>(detail::textOf(bytes, name), name, codec.ndjson);
        case RecordFormat::F32: return binaryRecords<float>(bytes, name, codec);
        case RecordFormat::F64: return binaryRecords<double>(bytes, name, codec);
    }
    return {};
}

bool equalIgnoringCase(std::string_view a, std::string_view b) {
    const auto lower = [](char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); };
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [&](char x, char y) {
               return lower(x) == lower(y);
           });
}

}  // namespace

std::optional<RecordFormat> parseRecordFormat(std::string_view name) {
    for (size_t i = 0; i < kRecordFormatNames.size(); ++i)
        if (equalIgnoringCase(name, kRecordFormatNames[i])) return static_cast<RecordFormat>(i);
    return std::nullopt;
}

std::string_view recordFormatName(RecordFormat format) { return kRecordFormatNames[static_cast<size_t>(format)]; }

std::vector<std::string_view> allRecordFormatNames() { return {kRecordFormatNames.begin(), kRecordFormatNames.end()}; }

std::vector<Ray> parseRays(std::string_view bytes, RecordFormat format, const std::string& name) {
    return parseRecords(bytes, format, name, kRays);
}

std::vector<Vec3> parsePoints(std::string_view bytes, RecordFormat format, const std::string& name) {
    return parseRecords(bytes, format, name, kPoints);
}

std::vector<AffineMap> parsePoses(std::string_view bytes, RecordFormat format, const std::string& name) {
    return parseRecords(bytes, format, name, kPoses);
}

}  // namespace solidkit::io
