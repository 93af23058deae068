// Helpers shared by the I/O tests.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <string>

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

}  // namespace solidkit::test
