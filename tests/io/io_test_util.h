// Helpers shared by the I/O tests.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "core/base/error.h"
#include "io/mesh_io.h"

namespace solidkit::test {

inline io::ReadResult readString(const std::string& text, io::Format format, const std::string& name = "test") {
    return io::readMeshFromMemory(text, format, name);
}

// Runs `f`, expects a solidkit::Error of `code` whose message contains `needle`.
template <class F>
void expectError(F&& f, Errc code, const std::string& needle) {
    try {
        f();
        ADD_FAILURE() << "expected an error containing '" << needle << "'";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), code) << e.what();
        EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << "message: " << e.what();
    }
}

// Appends the bytes of `v` as the host stores them (little-endian here), for
// hand-built binary files.
template <class T>
void put(std::string& s, T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    s.append(b, sizeof(T));
}

// The same with the bytes reversed when `big` (a big-endian file on this host).
template <class T>
void put(std::string& s, T v, bool big) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (big) std::reverse(b, b + sizeof(T));
    s.append(b, sizeof(T));
}

// The repository's copy of the real-mesh corpus (tests/corpus/README.md: sources,
// licences, how corpus.json's reference facts were computed). A test that needs
// it fails when it is missing: a checkout without it tests nothing real.
inline std::filesystem::path corpusDir() { return std::filesystem::path(SOLIDKIT_SOURCE_DIR) / "tests" / "corpus"; }

// A GoogleTest parameter name for a file name: every non-alphanumeric character becomes '_'.
inline std::string paramName(const ::testing::TestParamInfo<std::string>& info) {
    std::string s = info.param;
    for (char& c : s)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return s;
}

// A fresh empty folder under the system temporary directory.
std::filesystem::path makeTempDir();

// `count` random plain decimals ("-0.0012", "431.5", "7"), seeded: 1 to
// `max_digits` digits each, the point anywhere among them or before them
// (up to two zeros after it), half negative, and a '+' on some of the rest
// when `plus_signs`; then the exact fast path's edges (2^53 and 2^53 + 1,
// 19 and 20 digits, 22 and 23 after the point, "1.", "-.5", "-0"), the
// parsers' shortDecimal.
std::vector<std::string> fastPathDecimals(size_t count, uint64_t seed, int max_digits, bool plus_signs);

}  // namespace solidkit::test
