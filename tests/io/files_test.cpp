// File-level behaviour: what the path names, atomic writes, and stdin/stdout rules.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <fstream>
#include <iterator>
#include <thread>

#include "io/file_guard.h"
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

// readFileBytes, the bytes of a path as they are (NUL and 0xff included), and
// its errors.
TEST(Files, ReadFileBytes) {
    const fs::path dir = test::makeTempDir();
    const std::string bytes = std::string("0 0 0 0 0 1\n\0\xff", 14);
    std::ofstream(dir / "rays.txt", std::ios::binary) << bytes;
    EXPECT_EQ(io::readFileBytes((dir / "rays.txt").string()), bytes);
    std::ofstream(dir / "empty.txt", std::ios::binary).flush();
    EXPECT_EQ(io::readFileBytes((dir / "empty.txt").string()), "");
    const std::string missing = (dir / "nope.txt").string();
    expectError([&] { io::readFileBytes(missing); }, Errc::InvalidInput, missing + ": no such file; check the path");
    expectError([&] { io::readFileBytes(dir.string()); }, Errc::InvalidInput,
                dir.string() + ": is a directory, not a file");
    fs::remove_all(dir);
}

// Each path problem says what it is: a loop of links is not a missing file.
TEST(Files, SymbolicLinkLoopsAndBrokenLinksAreNamed) {
    const fs::path dir = test::makeTempDir();
    fs::create_symlink("b.obj", dir / "a.obj");
    fs::create_symlink("a.obj", dir / "b.obj");
    const std::string loop = (dir / "a.obj").string();
    expectError([&] { io::readMesh(loop); }, Errc::InvalidInput,
                loop + ": is a loop of symbolic links (too many levels of symbolic links); point the link at a real file");
    expectError([&] { io::readFileBytes(loop); }, Errc::InvalidInput, loop + ": is a loop of symbolic links");
    fs::create_symlink("gone.obj", dir / "broken.obj");
    const std::string broken = (dir / "broken.obj").string();
    expectError([&] { io::readMesh(broken); }, Errc::InvalidInput,
                broken + ": is a symbolic link to 'gone.obj', which does not exist; fix the link or name the file itself");
    writeText(dir / "real.obj", "v 0 0 0\n");
    fs::create_symlink("real.obj", dir / "link.obj");
    EXPECT_EQ(io::readMesh((dir / "link.obj").string()).mesh.positions.size(), 1u);
    io::forgetInputs();  // the files go; a later test's file may get their inode
    fs::remove_all(dir);
}

// A binary STL's size follows from its first 84 bytes: a file of 1 GiB of zeros
// (sparse: it takes no disk) declaring no triangles is refused from them, and
// the message tells both sizes.
TEST(Files, OversizedBinaryStlIsRefusedFromItsHeader) {
    const fs::path dir = test::makeTempDir();
    const fs::path big = dir / "zeros.stl";
    writeText(big, "");
    fs::resize_file(big, uintmax_t{1} << 30);
    expectError([&] { io::readMesh(big.string()); }, Errc::InvalidInput,
                big.string() + ": has 1073741824 bytes, but its header declares 0 triangles: 84 + 50 × 0 = 84 "
                               "bytes; the file is corrupt or not a binary STL");
    io::forgetInputs();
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
    // note: the tests before read files and deleted them; out.obj may get one of
    // their inodes, which the input guard (file_guard.h) still remembers.
    io::forgetInputs();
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

TEST(Files, AnOutputThatIsNotARegularFileIsWrittenInPlace) {
    // A FIFO stands for every target that is not a regular file (/dev/null,
    // /dev/stdout, a terminal): the bytes go into it, and it is still a FIFO
    // afterwards, not a regular file renamed over it.
    const fs::path dir = test::makeTempDir();
    const fs::path fifo = dir / "out.obj";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    std::string received;
    std::thread reader([&] {
        std::ifstream in(fifo, std::ios::binary);
        received.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    });
    const std::string bytes = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    io::writeFileAtomically(fifo.string(), bytes);
    reader.join();
    EXPECT_EQ(received, bytes);
    struct stat st {};
    ASSERT_EQ(::stat(fifo.c_str(), &st), 0);
    EXPECT_TRUE(S_ISFIFO(st.st_mode));
    size_t entries = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
        (void)e;
        ++entries;
    }
    EXPECT_EQ(entries, 1u);  // no temporary left beside it
    fs::remove_all(dir);
}

TEST(Files, StdinNeedsAFormat) {
    expectError([] { io::readMesh("-"); }, Errc::Usage, "--format");
}

}  // namespace
}  // namespace solidkit
