// File-level behaviour: what the path names, atomic writes, and stdin/stdout rules.
#include <gtest/gtest.h>

#include <fstream>

#include "io_test_util.h"

namespace solidkit {
namespace {

namespace fs = std::filesystem;
using test::expectError;

void writeText(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

TEST(Files, MissingDirectoryEmptyAndUnknown) {
    const fs::path dir = test::makeTempDir();
    expectError([&] { io::readMesh((dir / "nope.obj").string()); }, Errc::InvalidInput, "nope.obj: no such file");
    fs::create_directory(dir / "d.obj");
    expectError([&] { io::readMesh((dir / "d.obj").string()); }, Errc::InvalidInput, "is a directory");
    writeText(dir / "empty.stl", "");
    expectError([&] { io::readMesh((dir / "empty.stl").string()); }, Errc::InvalidInput, "empty.stl: is empty");
    writeText(dir / "mesh.xyzw", "v 0 0 0\n");
    expectError([&] { io::readMesh((dir / "mesh.xyzw").string()); }, Errc::InvalidInput, "unknown extension '.xyzw'");
    writeText(dir / "noext", "v 0 0 0\n");
    expectError([&] { io::readMesh((dir / "noext").string()); }, Errc::InvalidInput, "has no extension");
    io::ReadOptions as_obj;
    as_obj.format = io::Format::Obj;
    EXPECT_EQ(io::readMesh((dir / "noext").string(), as_obj).mesh.positions.size(), 1u);
    fs::remove_all(dir);
}

TEST(Files, UppercaseExtensionsWork) {
    const fs::path dir = test::makeTempDir();
    writeText(dir / "a.OBJ", "v 0 0 0\n");
    EXPECT_EQ(io::readMesh((dir / "a.OBJ").string()).report.format, io::Format::Obj);
    fs::remove_all(dir);
}

// A failed write leaves neither a partial file nor a temporary behind, and an
// existing file keeps its old contents.
TEST(Files, WritesAreAtomic) {
    const fs::path dir = test::makeTempDir();
    const fs::path out = dir / "out.obj";
    writeText(out, "old");
    Mesh m;
    m.positions = {{0, 0, 0}};
    io::writeMesh(m, out.string());
    std::ifstream in(out);
    std::string first;
    std::getline(in, first);
    EXPECT_EQ(first, "# solidkit");

    expectError([&] { io::writeMesh(m, (dir / "missing" / "x.obj").string()); }, Errc::OutputFailed, "does not exist");
    fs::create_directory(dir / "taken.obj");
    expectError([&] { io::writeMesh(m, (dir / "taken.obj").string()); }, Errc::OutputFailed, "is a directory");
    size_t entries = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
        (void)e;
        ++entries;
    }
    EXPECT_EQ(entries, 2u);  // out.obj and the taken.obj folder: no temporaries
    fs::remove_all(dir);
}

TEST(Files, StdinNeedsAFormat) {
    expectError([] { io::readMesh("-"); }, Errc::Usage, "--format");
}

}  // namespace
}  // namespace solidkit
