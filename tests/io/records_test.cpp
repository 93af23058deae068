// Ray, point and pose record streams (records.h): every format's valid forms,
// exact numbers, every error with its line or record, and empty inputs.
#include "core/base/coordinate_range.h"
#include "io/records.h"

#include <gtest/gtest.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "io_test_util.h"

namespace solidkit {
namespace {

using io::RecordFormat;
using io::parsePoints;
using io::parsePoses;
using io::parseRays;
using test::expectError;
using enum io::RecordFormat;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Bit-for-bit equality (tells -0 from 0).
void expectSameBits(double a, double b) {
    EXPECT_EQ(std::bit_cast<uint64_t>(a), std::bit_cast<uint64_t>(b)) << a << " vs " << b;
}

void expectRay(const Ray& r, Vec3 origin, Vec3 direction, double t_min = 0, double t_max = kInf) {
    EXPECT_EQ(r.origin, origin);
    EXPECT_EQ(r.direction, direction);
    EXPECT_EQ(r.t_min, t_min);
    EXPECT_EQ(r.t_max, t_max);
}

// Little-endian bytes of `values`, whatever the host's byte order.
template <class T>
std::string packed(const std::vector<T>& values) {
    using Bits = std::conditional_t<sizeof(T) == 4, uint32_t, uint64_t>;
    std::string out;
    for (T v : values) {
        const Bits bits = std::bit_cast<Bits>(v);
        for (size_t i = 0; i < sizeof(T); ++i) out += static_cast<char>((bits >> (8 * i)) & 0xff);
    }
    return out;
}

// Reading `input` in `format` fails with Error{InvalidInput} whose message
// contains `needle`; the input is named "rays" (or "points").
void raysError(RecordFormat format, const std::string& input, const std::string& needle) {
    expectError([&] { parseRays(input, format, "rays"); }, Errc::InvalidInput, needle);
}
void pointsError(RecordFormat format, const std::string& input, const std::string& needle) {
    expectError([&] { parsePoints(input, format, "points"); }, Errc::InvalidInput, needle);
}

std::string shortest(double v) {
    char buf[32];
    return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

// JSON text of `v`: shortest digits, and "-0.0" for a negative zero, since the
// integer literal "-0" reads as +0 (nlohmann stores it as the integer 0).
std::string jsonNumberText(double v) { return v == 0 && std::signbit(v) ? "-0.0" : shortest(v); }

// Doubles a parser could get wrong: subnormals, extremes, halfway cases, -0.
const std::vector<double> kAwkward = {
    0.1, 0.30000000000000004, 1000000.1234567891, 1e-300, 4.9406564584124654e-324, 2.2250738585072014e-308,
    2.2250738585072009e-308, 1.7976931348623157e308, -0.0, 9007199254740993.0, 123456789012345678901234567890.0,
    -2.5e-7, 1.0 / 3.0, 6.02214076e23};

// The awkward doubles a query point may hold: those inside the range the exact
// predicates compute with (core/base/coordinate_range.h); points outside it are refused.
std::vector<double> awkwardPointCoordinates() {
    std::vector<double> in;
    for (double v : kAwkward)
        if (inCoordinateRange(v)) in.push_back(v);
    return in;
}

// ---------------------------------------------------------------------------
// Format names.

TEST(RecordFormats, NamesParseInAnyCase) {
    EXPECT_EQ(io::parseRecordFormat("text"), RecordFormat::Text);
    EXPECT_EQ(io::parseRecordFormat("NDJSON"), RecordFormat::Ndjson);
    EXPECT_EQ(io::parseRecordFormat("F32"), RecordFormat::F32);
    EXPECT_EQ(io::parseRecordFormat("f64"), RecordFormat::F64);
    EXPECT_EQ(io::parseRecordFormat("json"), std::nullopt);
    EXPECT_EQ(io::parseRecordFormat(""), std::nullopt);
    EXPECT_EQ(io::parseRecordFormat("f3"), std::nullopt);
    const auto names = io::allRecordFormatNames();
    ASSERT_EQ(names.size(), 4u);
    for (size_t i = 0; i < names.size(); ++i) {
        const auto format = io::parseRecordFormat(names[i]);
        ASSERT_TRUE(format);
        EXPECT_EQ(static_cast<size_t>(*format), i);
        EXPECT_EQ(io::recordFormatName(*format), names[i]);
    }
}

// ---------------------------------------------------------------------------
// Text rays.

TEST(TextRays, SixAndEightNumberForms) {
    const auto rays = parseRays("0 0 0 0 0 1\n1 2 3 -1 0 0 0.5 10\n1 1 1 0 1 0 -2 inf\n", Text, "r");
    ASSERT_EQ(rays.size(), 3u);
    expectRay(rays[0], {0, 0, 0}, {0, 0, 1});
    expectRay(rays[1], {1, 2, 3}, {-1, 0, 0}, 0.5, 10);
    expectRay(rays[2], {1, 1, 1}, {0, 1, 0}, -2, kInf);  // a negative tmin is allowed
}

TEST(TextRays, InfinityForms) {
    for (const char* inf : {"inf", "+inf", "INF", "Infinity"}) {
        const std::string text = std::string("0 0 0 1 0 0 0 ") + inf + "\n";
        const auto rays = parseRays(text, Text, "r");
        ASSERT_EQ(rays.size(), 1u) << inf;
        EXPECT_EQ(rays[0].t_max, kInf) << inf;
    }
    // tmin == tmax is a ray of one point.
    EXPECT_EQ(parseRays("0 0 0 1 0 0 2 2", Text, "r").size(), 1u);
}

TEST(TextRays, CommentsBlankLinesTabsAndCrlf) {
    const auto rays = parseRays(
        "# rays\r\n\r\n   # indented\n0\t0\t0\t1\t0\t0\r\n \t \n  1 1 1  0 0 -1  \n#\n2 2 2 0 1 0", Text,
        "r");
    ASSERT_EQ(rays.size(), 3u);
    expectRay(rays[0], {0, 0, 0}, {1, 0, 0});
    expectRay(rays[1], {1, 1, 1}, {0, 0, -1});
    expectRay(rays[2], {2, 2, 2}, {0, 1, 0});  // no final newline
}

TEST(TextRays, AwkwardDoublesRoundTripExactly) {
    std::string text;
    for (double v : kAwkward)
        text += shortest(v) + " 0 0 1 " + shortest(v) + " 0 " + shortest(-std::fabs(v)) + " inf\n";
    const auto rays = parseRays(text, Text, "r");
    ASSERT_EQ(rays.size(), kAwkward.size());
    for (size_t i = 0; i < rays.size(); ++i) {
        expectSameBits(rays[i].origin.x, kAwkward[i]);
        expectSameBits(rays[i].direction.y, kAwkward[i]);
        expectSameBits(rays[i].t_min, -std::fabs(kAwkward[i]));
    }
}

TEST(TextRays, RandomDoublesRoundTripExactlyIn17Digits) {
    std::mt19937_64 rng(7);
    std::string text;
    std::vector<double> values;
    while (values.size() < 3000) {
        const double v = std::bit_cast<double>(rng());
        if (std::isfinite(v)) values.push_back(v);
    }
    char buf[40];
    for (size_t i = 0; i < values.size(); i += 3) {
        for (size_t k = 0; k < 3; ++k) {
            std::snprintf(buf, sizeof buf, "%.17g ", values[i + k]);
            text += buf;
        }
        text += "1 1 1\n";
    }
    const auto rays = parseRays(text, Text, "r");
    ASSERT_EQ(rays.size(), values.size() / 3);
    for (size_t i = 0; i < rays.size(); ++i)
        for (int k = 0; k < 3; ++k) expectSameBits(rays[i].origin[k], values[3 * i + static_cast<size_t>(k)]);
}

TEST(TextRays, WrongCountsNameTheLine) {
    raysError(Text, "0 0 0 0 0 1\n# c\n0 0 0 0 1\n",
              "rays: line 3: expected 6 numbers 'ox oy oz dx dy dz' or 8 'ox oy oz dx dy dz tmin tmax', found 5; "
              "give an origin and a direction");
    raysError(Text, "0 0 0 0 0 1 0\n", "rays: line 1: expected 6 numbers");
    raysError(Text, "\n0 0 0 0 0 1 0 1 2\n",
              "rays: line 2: expected 6 numbers 'ox oy oz dx dy dz' or 8 'ox oy oz dx dy dz tmin tmax', found 9; "
              "keep 6 or 8");
    // A trailing comment is more tokens: only whole-line comments are comments.
    raysError(Text, "0 0 0 0 0 1 # up\n", "rays: line 1: the ray has '#', not a number");
    raysError(Text, "0 0 0 0 0 1 # pointing up\n", "rays: line 1: expected 6 numbers");
}

TEST(TextRays, NonNumbersNameTheLine) {
    raysError(Text, "0 0 0 0 0 1\n0 0 x 0 0 1\n", "rays: line 2: the ray has 'x', not a number; fix the line");
    raysError(Text, "0 0 0 0 0 1,5\n", "rays: line 1: the ray has '1,5', not a number");
    raysError(Text, "0 0 0 0 0 1 0 1e999\n", "rays: line 1: the ray has '1e999', outside the range of a double");
}

TEST(TextRays, InvalidRaysNameTheLine) {
    raysError(Text, "0 0 0 0 0 1\n0 nan 0 0 0 1\n",
              "rays: line 2: the origin has a NaN or infinite coordinate; give a finite origin");
    raysError(Text, "-inf 0 0 0 0 1\n", "rays: line 1: the origin has a NaN or infinite coordinate");
    raysError(Text, "0 0 0 0 inf 1\n", "rays: line 1: the direction has a NaN or infinite component");
    raysError(Text, "0 0 0 nan 0 1\n", "rays: line 1: the direction has a NaN or infinite component");
    raysError(Text, "# c\n\n0 0 0 1 0 0\n\n1 1 1 0 0 1\n\n0 0 0 0 -0 0\n",
              "rays: line 7: the direction is zero; give each ray a non-zero direction");
    raysError(Text, "0 0 0 1 0 0 5 1\n", "rays: line 1: tmin 5 is greater than tmax 1; give tmin <= tmax");
    raysError(Text, "0 0 0 1 0 0 inf inf\n", "rays: line 1: tmin is inf, not a finite number");
    raysError(Text, "0 0 0 1 0 0 -inf 1\n", "rays: line 1: tmin is -inf, not a finite number");
    raysError(Text, "0 0 0 1 0 0 nan 1\n", "rays: line 1: tmin is nan, not a finite number");
    raysError(Text, "0 0 0 1 0 0 0 nan\n", "rays: line 1: tmax is NaN");
    raysError(Text, "0 0 0 1 0 0 0 -inf\n", "rays: line 1: tmin 0 is greater than tmax -inf");
}

// ---------------------------------------------------------------------------
// NDJSON rays.

TEST(NdjsonRays, ArrayAndObjectForms) {
    const auto rays = parseRays(
        "[0, 0, 0, 0, 0, 1]\n"
        "[1, 2, 3, -1, 0, 0, 0.5, 10]\n"
        "[1, 2, 3, -1, 0, 0, 0.5, null]\n"
        "{\"origin\": [1, 2, 3], \"direction\": [0, 1e0, 0]}\n"
        "{\"direction\": [0, 0, -2], \"origin\": [0, 0, 5], \"tmin\": 1, \"tmax\": 4.5}\n"
        "{\"origin\": [0, 0, 0], \"direction\": [1, 0, 0], \"tmax\": null}\n"
        "{\"origin\": [0, 0, 0], \"direction\": [1, 0, 0], \"tmin\": -3}\n",
        Ndjson, "r");
    ASSERT_EQ(rays.size(), 7u);
    expectRay(rays[0], {0, 0, 0}, {0, 0, 1});
    expectRay(rays[1], {1, 2, 3}, {-1, 0, 0}, 0.5, 10);
    expectRay(rays[2], {1, 2, 3}, {-1, 0, 0}, 0.5, kInf);
    expectRay(rays[3], {1, 2, 3}, {0, 1, 0});
    expectRay(rays[4], {0, 0, 5}, {0, 0, -2}, 1, 4.5);
    expectRay(rays[5], {0, 0, 0}, {1, 0, 0});
    expectRay(rays[6], {0, 0, 0}, {1, 0, 0}, -3);
}

TEST(NdjsonRays, BlankLinesAndCrlf) {
    const auto rays = parseRays("\r\n[0,0,0,0,0,1]\r\n   \n\t[1,1,1,1,1,1]  \r\n\n", Ndjson, "r");
    ASSERT_EQ(rays.size(), 2u);
    expectRay(rays[1], {1, 1, 1}, {1, 1, 1});
}

TEST(NdjsonRays, AwkwardDoublesRoundTripExactly) {
    std::string text;
    for (double v : kAwkward)
        text += "{\"origin\": [" + jsonNumberText(v) + ", 0, 0], \"direction\": [0, 0, 1], \"tmin\": " +
                jsonNumberText(-std::fabs(v)) + "}\n";
    const auto rays = parseRays(text, Ndjson, "r");
    ASSERT_EQ(rays.size(), kAwkward.size());
    for (size_t i = 0; i < rays.size(); ++i) {
        expectSameBits(rays[i].origin.x, kAwkward[i]);
        expectSameBits(rays[i].t_min, -std::fabs(kAwkward[i]));
    }
}

TEST(NdjsonRays, BadJsonNamesTheLine) {
    raysError(Ndjson, "[0,0,0,0,0,1]\n[0,0,0,0,0,1\n", "rays: line 2: not valid JSON (");
    raysError(Ndjson, "[0,0,0,0,0,1] [0,0,0,0,0,1]\n", "rays: line 1: not valid JSON");
    raysError(Ndjson, "\n\n0 0 0 0 0 1\n", "rays: line 3: not valid JSON");
    raysError(Ndjson, "[NaN,0,0,0,0,1]\n", "rays: line 1: not valid JSON");
    raysError(Ndjson, "[1e400,0,0,0,0,1]\n", "rays: line 1: not valid JSON (number overflow");
    // nlohmann's own "line 1" and ';' do not leak into the message.
    try {
        parseRays("[0,0,0,0,0,1]\n{\"origin\": x}\n", Ndjson, "r");
        ADD_FAILURE();
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_EQ(m.find("[json.exception"), std::string::npos) << m;
        EXPECT_EQ(m.find("at line 1"), std::string::npos) << m;
        EXPECT_EQ(m.find(';'), m.rfind(';')) << m;
        EXPECT_NE(m.find("; give one JSON value per line"), std::string::npos) << m;
    }
}

TEST(NdjsonRays, WrongShapesNameTheLine) {
    const auto expectShape = [](const std::string& line, const std::string& needle) {
        raysError(Ndjson, "[0,0,0,0,0,1]\n" + line + "\n", "rays: line 2: " + needle);
    };
    expectShape("\"0 0 0 0 0 1\"", "expected an array or an object, found a string");
    expectShape("42", "expected an array or an object, found a number");
    expectShape("null", "expected an array or an object, found null");
    expectShape("[0,0,0,0,1]", "expected an array of 6 or 8 numbers, found 5");
    expectShape("[0,0,0,0,0,1,0]", "expected an array of 6 or 8 numbers, found 7");
    expectShape("[0,0,0,0,0,\"1\"]", "element 6 is a string, not a number");
    expectShape("[0,0,0,0,0,true]", "element 6 is a boolean, not a number");
    expectShape("[0,0,0,0,0,1,null,1]", "element 7 is null, not a number");
    expectShape("[0,0,0,[0],0,1]", "element 4 is an array of 1, not a number");
    expectShape("{\"origin\": [0,0,0]}", "the ray object has no \"direction\"");
    expectShape("{\"direction\": [0,0,1]}", "the ray object has no \"origin\"");
    expectShape("{}", "the ray object has no \"origin\"");
    expectShape("{\"origin\": [0,0], \"direction\": [0,0,1]}",
                "\"origin\" is an array of 2, not an array of 3 numbers");
    expectShape("{\"origin\": [0,0,0], \"direction\": {\"x\": 1}}",
                "\"direction\" is an object, not an array of 3 numbers");
    expectShape("{\"origin\": [0,\"a\",0], \"direction\": [0,0,1]}", "\"origin\"[1] is a string, not a number");
    expectShape("{\"origin\": [0,0,0], \"direction\": [0,0,1], \"tmin\": null}", "\"tmin\" is null, not a number");
    expectShape("{\"origin\": [0,0,0], \"direction\": [0,0,1], \"tmax\": \"inf\"}",
                "\"tmax\" is a string, not a number");
    expectShape("{\"origin\": [0,0,0], \"direction\": [0,0,1], \"t_max\": 5}",
                "unknown key 't_max'; a ray object has origin, direction, tmin and tmax");
}

TEST(NdjsonRays, InvalidRaysNameTheLine) {
    raysError(Ndjson, "[0,0,0,1,0,0]\n\n[0,0,0,0,0,0]\n",
              "rays: line 3: the direction is zero; give each ray a non-zero direction");
    raysError(Ndjson, "{\"origin\": [0,0,0], \"direction\": [0,0,-0.0]}\n", "rays: line 1: the direction is zero");
    raysError(Ndjson, "[0,0,0,1,0,0,3,2]\n", "rays: line 1: tmin 3 is greater than tmax 2");
    raysError(Ndjson, "{\"origin\": [0,0,0], \"direction\": [1,0,0], \"tmax\": -1}\n",
              "rays: line 1: tmin 0 is greater than tmax -1");
}

// ---------------------------------------------------------------------------
// Binary rays.

TEST(BinaryRays, F32ValuesAreExactFloats) {
    const std::vector<float> values = {0.1f, -1e-45f, 3.4028235e38f, 16777215.0f, 1.0f / 3.0f, -0.0f,
                                       1e-38f, 2.5f, 0.0f, -7.0f, 1e10f, 1.17549435e-38f};
    const auto rays = parseRays(packed(values), F32, "r");
    ASSERT_EQ(rays.size(), 2u);
    for (size_t i = 0; i < 2; ++i) {
        for (int k = 0; k < 3; ++k) {
            expectSameBits(rays[i].origin[k], static_cast<double>(values[6 * i + static_cast<size_t>(k)]));
            expectSameBits(rays[i].direction[k], static_cast<double>(values[6 * i + 3 + static_cast<size_t>(k)]));
        }
        EXPECT_EQ(rays[i].t_min, 0.0);
        EXPECT_EQ(rays[i].t_max, kInf);
    }
}

TEST(BinaryRays, F64ValuesAreExact) {
    std::vector<double> values;
    for (double v : kAwkward) {
        values.insert(values.end(), {v, -v, v});
        values.insert(values.end(), {1.0, v, 0.0});
    }
    const auto rays = parseRays(packed(values), F64, "r");
    ASSERT_EQ(rays.size(), kAwkward.size());
    for (size_t i = 0; i < rays.size(); ++i) {
        expectSameBits(rays[i].origin.x, kAwkward[i]);
        expectSameBits(rays[i].origin.y, -kAwkward[i]);
        expectSameBits(rays[i].direction.y, kAwkward[i]);
        EXPECT_EQ(rays[i].t_max, kInf);
    }
}

TEST(BinaryRays, TruncatedRecordIsAnError) {
    const std::string two = packed(std::vector<float>{0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1});
    raysError(F32, two + "x",
              "rays: record 3: truncated: 1 of 24 bytes; the input holds whole records of 6 little-endian float32");
    raysError(F32, two.substr(0, 23), "rays: record 1: truncated: 23 of 24 bytes");
    // The same 48 bytes are one f64 record; 47 are none.
    raysError(F64, two.substr(0, 47),
              "rays: record 1: truncated: 47 of 48 bytes; the input holds whole records of 6 little-endian float64");
    raysError(F64, std::string(50, '\0'), "rays: record 2: truncated: 2 of 48 bytes");
}

TEST(BinaryRays, InvalidRecordsNameTheRecord) {
    raysError(F32, packed(std::vector<float>{0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0}),
              "rays: record 2: the direction is zero; give each ray a non-zero direction");
    raysError(F64, packed(std::vector<double>{0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1, kNaN, 0, 0, 0, 0, 1}),
              "rays: record 3: the origin has a NaN or infinite coordinate");
    raysError(F64, packed(std::vector<double>{0, 0, 0, 0, 0, kInf}),
              "rays: record 1: the direction has a NaN or infinite component");
    raysError(F32, packed(std::vector<float>{std::numeric_limits<float>::infinity(), 0, 0, 0, 0, 1}),
              "rays: record 1: the origin has a NaN or infinite coordinate");
}

// ---------------------------------------------------------------------------
// Empty inputs: no records, no error.

TEST(Records, EmptyInputsGiveNoRecords) {
    for (RecordFormat format : {Text, Ndjson, F32, F64}) {
        EXPECT_TRUE(parseRays("", format, "r").empty());
        EXPECT_TRUE(parsePoints("", format, "p").empty());
    }
    EXPECT_TRUE(parseRays("# no rays\n\n  \r\n", Text, "r").empty());
    EXPECT_TRUE(parseRays("\n  \r\n\t\n", Ndjson, "r").empty());
    EXPECT_TRUE(parsePoints("# no points\n\n", Text, "p").empty());
    EXPECT_TRUE(parsePoints("\r\n\n", Ndjson, "p").empty());
}

// ---------------------------------------------------------------------------
// Points.

TEST(Points, TextIsXyz) {
    const auto points = parsePoints("# cloud\r\n1000000.1234567891 0.1 1.2345678901234567e-80\r\n\n  -0.0\t+2 -3.5e2", Text, "p");
    ASSERT_EQ(points.size(), 2u);
    EXPECT_EQ(points[0], (Vec3{1000000.1234567891, 0.1, 1.2345678901234567e-80}));
    EXPECT_EQ(points[1], (Vec3{0.0, 2.0, -350.0}));
    EXPECT_TRUE(std::signbit(points[1].x));
    const std::vector<double> values = awkwardPointCoordinates();
    std::string text;
    for (double v : values) text += shortest(v) + " " + shortest(-v) + " 1\n";
    const auto awkward = parsePoints(text, Text, "p");
    ASSERT_EQ(awkward.size(), values.size());
    for (size_t i = 0; i < awkward.size(); ++i) {
        expectSameBits(awkward[i].x, values[i]);
        expectSameBits(awkward[i].y, -values[i]);
    }
}

TEST(Points, NdjsonForms) {
    const auto points = parsePoints("[1, 2, 3]\r\n\n{\"point\": [-1, 0.5, 1e90]}\n", Ndjson, "p");
    ASSERT_EQ(points.size(), 2u);
    EXPECT_EQ(points[0], (Vec3{1, 2, 3}));
    EXPECT_EQ(points[1], (Vec3{-1, 0.5, 1e90}));
    const std::vector<double> values = awkwardPointCoordinates();
    std::string text;
    for (double v : values) text += "[" + jsonNumberText(v) + ", 0, 0]\n";
    const auto awkward = parsePoints(text, Ndjson, "p");
    ASSERT_EQ(awkward.size(), values.size());
    for (size_t i = 0; i < awkward.size(); ++i) expectSameBits(awkward[i].x, values[i]);
}

TEST(Points, TextAndNdjsonErrorsNameTheLine) {
    // Text is the XYZ reader's lines and messages (xyz_test.cpp has them all);
    // each NDJSON case follows a valid line 1.
    struct Case {
        RecordFormat format;
        const char* input;
        const char* needle;
    };
    const Case cases[] = {
        {Text, "1 2 3\n\n1 2\n", "line 3: expected three numbers x y z, found 2; give x y z"},
        {Text, "1 2 3 4\n", "line 1: expected three numbers x y z, found 4"},
        {Text, "1 2 3\n1 y 3\n", "line 2: point has 'y', not a number"},
        {Text, "1 2 nan\n", "line 1: point has a NaN or infinite value 'nan'"},
        {Text, "inf 2 3\n", "line 1: point has a NaN or infinite value 'inf'"},
        {Text, "1e999 2 3\n", "line 1: point has '1e999', outside the range of a double"},
        {Ndjson, "[0,0,0]\n[0,0", "line 2: not valid JSON"},
        {Ndjson, "[0,0,0]\n[0,0]", "line 2: expected an array of 3 numbers, found 2"},
        {Ndjson, "[0,0,0]\n[0,0,0,1]", "line 2: expected an array of 3 numbers, found 4"},
        {Ndjson, "[0,0,0]\n[0,null,0]", "line 2: the point[1] is null, not a number"},
        {Ndjson, "[0,0,0]\n\"1 2 3\"", "line 2: expected an array or an object, found a string"},
        {Ndjson, "[0,0,0]\n{\"p\": [0,0,0]}", "line 2: unknown key 'p'"},
        {Ndjson, "[0,0,0]\n{}", "line 2: the point object has no \"point\""},
        {Ndjson, "[0,0,0]\n{\"point\": [0,0]}", "line 2: \"point\" is an array of 2, not an array of 3 numbers"},
    };
    for (const Case& c : cases) pointsError(c.format, c.input, std::string("points: ") + c.needle);
}

TEST(Points, BinaryRecords) {
    const std::vector<float> f = {0.1f, -1e-45f, 3.4028235e38f, 1.0f / 3.0f, -0.0f, 7.0f};
    const auto p32 = parsePoints(packed(f), F32, "p");
    ASSERT_EQ(p32.size(), 2u);
    for (size_t i = 0; i < 2; ++i)
        for (int k = 0; k < 3; ++k) expectSameBits(p32[i][k], static_cast<double>(f[3 * i + static_cast<size_t>(k)]));
    const std::vector<double> in_range = awkwardPointCoordinates();
    const std::vector<double> d(in_range.begin(), in_range.begin() + 9);
    const auto p64 = parsePoints(packed(d), F64, "p");
    ASSERT_EQ(p64.size(), 3u);
    for (size_t i = 0; i < p64.size(); ++i)
        for (int k = 0; k < 3; ++k) expectSameBits(p64[i][k], d[3 * i + static_cast<size_t>(k)]);

    pointsError(F32, packed(f) + "abc",
                "points: record 3: truncated: 3 of 12 bytes; the input holds whole records of 3 little-endian float32");
    pointsError(F64, packed(f).substr(0, 20), "points: record 1: truncated: 20 of 24 bytes");
    pointsError(F64, packed(std::vector<double>{0, 0, 0, 1, kNaN, 1}),
                "points: record 2: the point has a NaN or infinite coordinate");
    pointsError(F32, packed(std::vector<float>{-std::numeric_limits<float>::infinity(), 0, 0}),
                "points: record 1: the point has a NaN or infinite coordinate");
    // Outside the exact range of the predicates the points meet the mesh in.
    pointsError(F64, packed(std::vector<double>{0, 0, 0, 1, 1e-300, 1}),
                "points: record 2: the point has coordinate 1e-300, outside the range solidkit computes exactly");
    pointsError(Text, "1 2 3\n1e200 0 0\n", "points: point 2: the point has coordinate 1e+200, outside the range");
}

// ---- Poses -----------------------------------------------------------------

void posesError(RecordFormat format, const std::string& input, const std::string& needle) {
    expectError([&] { parsePoses(input, format, "poses"); }, Errc::InvalidInput, needle);
}

TEST(Poses, TranslationAndQuaternionOrARowMajorMatrix) {
    const auto p = parsePoses("1 2 3 0 0 0 1\n# a quarter turn about z\n0 0 0 0 0 0.7071067811865476 0.7071067811865476\n"
                              "1 0 0 4  0 1 0 5  0 0 1 6  0 0 0 1\n",
                              Text, "poses");
    ASSERT_EQ(p.size(), 3u);
    EXPECT_EQ(p[0].offset, (Vec3{1, 2, 3}));
    EXPECT_EQ(p[0].linear, Mat3::identity());
    // The quarter turn about z takes x to y.
    const Vec3 x = p[1].apply({1, 0, 0});
    EXPECT_NEAR(x.x, 0, 1e-15);
    EXPECT_NEAR(x.y, 1, 1e-15);
    EXPECT_EQ(p[2].offset, (Vec3{4, 5, 6}));
    EXPECT_EQ(p[2].linear, Mat3::identity());
}

TEST(Poses, NdjsonForms) {
    const auto p = parsePoses("[1, 2, 3, 0, 0, 0, 1]\n{\"translation\": [4, 5, 6]}\n"
                              "{\"rotation\": [0, 0, 1, 0]}\n{\"matrix\": [2, 0, 0, 1, 0, 2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1]}\n",
                              Ndjson, "poses");
    ASSERT_EQ(p.size(), 4u);
    EXPECT_EQ(p[0].offset, (Vec3{1, 2, 3}));
    EXPECT_EQ(p[1].offset, (Vec3{4, 5, 6}));
    EXPECT_EQ(p[1].linear, Mat3::identity());
    const Vec3 half_turn = p[2].apply({1, 0, 0});  // a half turn about z
    EXPECT_NEAR(half_turn.x, -1, 1e-15);
    EXPECT_EQ(p[3].apply({1, 1, 1}), (Vec3{3, 2, 2}));  // a scale of 2, then x + 1
}

TEST(Poses, BinaryRecordsAreTranslationAndQuaternion) {
    const auto p = parsePoses(packed(std::vector<double>{1, 2, 3, 0, 0, 0, 1, -1, -2, -3, 0, 0, 0, 1}), F64, "poses");
    ASSERT_EQ(p.size(), 2u);
    EXPECT_EQ(p[1].offset, (Vec3{-1, -2, -3}));
    posesError(F32, packed(std::vector<float>{1, 2, 3, 0, 0, 0}), "poses: record 1: truncated: 24 of 28 bytes");
}

TEST(Poses, ErrorsNameTheLineAndTheFix) {
    posesError(Text, "1 2 3\n", "poses: line 1: expected 7 numbers 'tx ty tz qx qy qz qw' or 16");
    posesError(Text, "0 0 0 0 0 0 1\n0 0 0 1 0 0 1\n", "poses: line 2: the quaternion (qx, qy, qz, qw) has length 1.414");
    posesError(Text, "0 0 0 0 0 0 nan\n", "poses: line 1: number 7 is nan, not finite");
    // glTF's column-major order is recognised and named.
    posesError(Text, "1 0 0 0 0 1 0 0 0 0 1 0 4 5 6 1\n", "transpose it");
    posesError(Text, "-1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n", "determinant -1, not positive");
    posesError(Ndjson, "{\"rotation\": [0, 0, 0]}\n", "poses: line 1: \"rotation\" is an array of 3, not an array of 4 numbers");
    posesError(Ndjson, "{\"matrix\": [1], \"translation\": [0, 0, 0]}\n", "a matrix and a translation or rotation");
    posesError(Ndjson, "{\"scale\": [1, 1, 1]}\n", "unknown key 'scale'");
    posesError(Ndjson, "[1, 2]\n", "expected an array of 7 or 16 numbers, found 2");
}

}  // namespace
}  // namespace solidkit
