// Mesh file dispatch: format detection, whole-file reads (readFileBytes: files
// and stdin, for meshes and for the record streams of records.h), and atomic
// writes (temporary file in the target folder, then rename).
#include "io/mesh_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <random>
#include <system_error>

#include "core/base/coordinate_range.h"
#include "core/base/error.h"
#include "core/base/parallel.h"
#include "io/file_guard.h"
#include "io/huge_pages.h"
#include "io/readers.h"

namespace solidkit::io {
namespace {

constexpr std::array<std::string_view, 7> kFormatNames = {"obj", "off", "ply", "stl", "gltf", "glb", "xyz"};

std::string lower(std::string_view s) {
    std::string out(s);
    std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return out;
}

std::string knownFormats() {
    std::string s;
    for (auto n : kFormatNames) s += (s.empty() ? "" : ", ") + std::string(n);
    return s;
}

std::string readStream(std::istream& in) {
    std::string bytes;
    char buffer[1 << 16];
    while (in.read(buffer, sizeof buffer) || in.gcount() > 0) bytes.append(buffer, static_cast<size_t>(in.gcount()));
    return bytes;
}

}  // namespace

namespace {

// An input opened for reading after its path was checked; `size` is known for
// regular files only (pipes and devices grow as they are read).
struct OpenInput {
    std::ifstream in;
    std::optional<uintmax_t> size;
};

// Why `path` cannot be opened, as a message fact and fix, from the error of stat().
[[noreturn]] void failPath(const std::string& path, const std::error_code& ec) {
    namespace fs = std::filesystem;
    if (ec.value() == ELOOP)
        detail::fail(path, "is a loop of symbolic links (too many levels of symbolic links)",
                     "point the link at a real file");
    if (ec.value() == EACCES)
        detail::fail(path, "cannot be reached (permission denied on a folder of its path)",
                     "check the folders' permissions");
    if (ec.value() == ENAMETOOLONG) detail::fail(path, "is too long a path", "shorten it");
    std::error_code link_ec;
    if (fs::is_symlink(fs::symlink_status(path, link_ec))) {
        const fs::path target = fs::read_symlink(path, link_ec);
        detail::fail(path, "is a symbolic link to '" + target.string() + "', which does not exist",
                     "fix the link or name the file itself");
    }
    if (!ec || ec.value() == ENOENT || ec.value() == ENOTDIR) detail::fail(path, "no such file", "check the path");
    detail::fail(path, "cannot be opened (" + ec.message() + ")", "check the path and its permissions");
}

OpenInput openInput(const std::string& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (ec || !fs::exists(st)) failPath(path, ec);
    if (fs::is_directory(st)) detail::fail(path, "is a directory, not a file", "name a file inside it");
    OpenInput input{std::ifstream(path, std::ios::binary), std::nullopt};
    if (!input.in) detail::fail(path, std::string("cannot be opened (") + std::strerror(errno) + ")", "check its permissions");
    if (fs::is_regular_file(st)) {
        const uintmax_t size = fs::file_size(path, ec);
        if (!ec) input.size = size;
    }
    rememberInput(path);
    return input;
}

// Appends up to `limit` bytes of `in` to `bytes`; false when `in` failed (not at its end).
bool appendFrom(std::istream& in, std::string& bytes, uintmax_t limit) {
    char buffer[1 << 16];
    while (limit > 0) {
        in.read(buffer, static_cast<std::streamsize>(std::min<uintmax_t>(sizeof buffer, limit)));
        const auto got = static_cast<size_t>(in.gcount());
        if (got == 0) break;
        bytes.append(buffer, got);
        limit -= got;
    }
    return !in.bad();
}

// The rest of `input` after the `bytes` already read from it.
std::string readRest(OpenInput& input, std::string bytes, const std::string& path) {
    // One read into a buffer of the file's size; streams (pipes, /dev/stdin) grow instead.
    if (input.size && *input.size > bytes.size()) {
        const size_t have = bytes.size();
        bytes.resize(static_cast<size_t>(*input.size));
        input.in.read(bytes.data() + have, static_cast<std::streamsize>(*input.size - have));
        if (input.in.bad() || static_cast<uintmax_t>(input.in.gcount()) != *input.size - have)
            detail::fail(path, "read error (the file changed or shrank while it was read)", "check the file system");
    }
    if (!appendFrom(input.in, bytes, UINTMAX_MAX)) detail::fail(path, "read error", "check the file system");
    rememberInput(path);
    return bytes;
}

}  // namespace

int64_t detail::readAt(int fd, char* out, size_t n, uint64_t offset) {
    size_t done = 0;
    while (done < n) {
        const ssize_t got = ::pread(fd, out + done, n - done, static_cast<off_t>(offset + done));
        if (got < 0 && errno == EINTR) continue;
        if (got < 0) return -1;
        if (got == 0) break;
        done += static_cast<size_t>(got);
    }
    return static_cast<int64_t>(done);
}

namespace {

// Closes a file descriptor when it goes.
struct FileDescriptor {
    int fd;
    ~FileDescriptor() { ::close(fd); }
};

// A mesh file's bytes, read whole: a buffer of the file's size, which the
// read fills without writing it first (resizing a std::string zero-fills
// every byte before the read writes it again), in huge pages where the kernel
// gives them, in blocks read at once on up to `threads` threads (the copy out
// of the page cache was a fifth of an OBJ read); or, for what grows as it is
// read, a string.
class InputBytes {
public:
    std::string_view view() const { return buffer_ ? std::string_view(buffer_.get(), size_) : std::string_view(grown_); }

    static InputBytes read(OpenInput& input, const std::string& head, const std::string& path, int threads) {
        InputBytes out;
        const int fd = input.size && *input.size > head.size() ? ::open(path.c_str(), O_RDONLY | O_CLOEXEC) : -1;
        if (fd < 0) {
            out.grown_ = readRest(input, head, path);
            return out;
        }
        const FileDescriptor closer{fd};
        const auto size = static_cast<size_t>(*input.size);
        out.buffer_.reset(new char[size]);  // note: default-initialised, not zeroed
        out.size_ = size;
        detail::adviseHugePages(out.buffer_.get(), size);
        std::memcpy(out.buffer_.get(), head.data(), head.size());
        constexpr size_t kBlock = size_t{16} << 20;
        const size_t from = head.size(), rest = size - from;
        // Per block: 0, the errno of a failed read, or -1 for a short one.
        std::vector<int> outcome((rest + kBlock - 1) / kBlock, 0);
        parallelChunks(rest, kBlock, threads, [&](size_t begin, size_t end) {
            const int64_t got = detail::readAt(fd, out.buffer_.get() + from + begin, end - begin, from + begin);
            outcome[begin / kBlock] = got < 0 ? errno : static_cast<size_t>(got) != end - begin ? -1 : 0;
        });
        for (const int o : outcome) {
            if (o > 0) detail::fail(path, std::string("read error (") + std::strerror(o) + ")", "check the file system");
            if (o < 0) detail::fail(path, "read error (the file changed or shrank while it was read)", "check the file system");
        }
        // A file that grew while it was read: the rest too, as readRest reads it.
        char more[1 << 16];
        uint64_t offset = size;
        int64_t got = 0;
        for (; (got = detail::readAt(fd, more, sizeof more, offset)) > 0; offset += static_cast<uint64_t>(got)) {
            if (out.buffer_) {
                out.grown_.assign(out.buffer_.get(), size);
                out.buffer_.reset();
            }
            out.grown_.append(more, static_cast<size_t>(got));
        }
        if (got < 0) detail::fail(path, std::string("read error (") + std::strerror(errno) + ")", "check the file system");
        rememberInput(path);
        return out;
    }

private:
    std::unique_ptr<char[]> buffer_;
    size_t size_ = 0;
    std::string grown_;
};

}  // namespace

std::string readFileBytes(const std::string& path) {
    if (path == "-") {
        rememberInput("-");
        return readStream(std::cin);
    }
    OpenInput input = openInput(path);
    return readRest(input, {}, path);
}

namespace {

Format outputFormat(const std::string& path, const WriteOptions& options) {
    std::optional<Format> format = options.format;
    if (!format && path != "-") format = formatFromPath(path);
    if (!format)
        throw Error(Errc::Usage, path + ": cannot tell the output format from the name; pass --output-format (one of " +
                                     knownFormats() + ")");
    return *format;
}

}  // namespace

std::string_view formatName(Format format) { return kFormatNames[static_cast<size_t>(format)]; }

std::vector<std::string_view> allFormatNames() { return {kFormatNames.begin(), kFormatNames.end()}; }

std::optional<Format> parseFormat(std::string_view name) {
    std::string n = lower(name);
    if (!n.empty() && n[0] == '.') n.erase(0, 1);
    for (size_t i = 0; i < kFormatNames.size(); ++i)
        if (n == kFormatNames[i]) return static_cast<Format>(i);
    return std::nullopt;
}

std::optional<Format> formatFromPath(const std::filesystem::path& path) {
    const std::string ext = path.extension().string();
    if (ext.empty()) return std::nullopt;
    return parseFormat(ext);
}

namespace {

// What every read ends with, whichever way it read its bytes.
ReadResult finishRead(ReadResult result, Format format, const std::string& display_name, int threads) {
    result.report.format = format;
    detail::validateRead(result.mesh, display_name, threads);
    return result;
}

// An OBJ file of `size` bytes (more than none) read by blocks
// (detail::readObjFile); unset when the file grew while it was read, which
// the whole read takes in as it goes.
std::optional<ReadResult> readObjByBlocks(const std::string& path, uint64_t size, int threads) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) detail::fail(path, std::string("cannot be opened (") + std::strerror(errno) + ")", "check its permissions");
    const FileDescriptor closer{fd};
    ReadResult result = detail::readObjFile(fd, size, path, {threads, 0, 0});
    char more = 0;
    const int64_t got = detail::readAt(fd, &more, 1, size);
    if (got < 0) detail::fail(path, std::string("read error (") + std::strerror(errno) + ")", "check the file system");
    if (got > 0) return std::nullopt;
    rememberInput(path);
    return finishRead(std::move(result), Format::Obj, path, threads);
}

}  // namespace

ReadResult readMeshFromMemory(std::string_view bytes, Format format, const std::string& display_name,
                              const std::filesystem::path& base_dir, int threads) {
    if (bytes.empty()) detail::fail(display_name, "is empty", "pass a non-empty mesh file");
    ReadResult result;
    switch (format) {
        case Format::Obj: result = detail::readObj(bytes, display_name, {threads, 0}); break;
        case Format::Off: result = detail::readOff(bytes, display_name, {threads, 0, 0}); break;
        case Format::Ply: result = detail::readPly(bytes, display_name); break;
        case Format::Stl: result = detail::readStl(bytes, display_name); break;
        case Format::Gltf:
        case Format::Glb: result = detail::readGltf(bytes, format, display_name, base_dir); break;
        case Format::Xyz: result = detail::readXyz(bytes, display_name); break;
    }
    return finishRead(std::move(result), format, display_name, threads);
}

ReadResult readMesh(const std::string& path, const ReadOptions& options) {
    if (path == "-") {
        if (!options.format)
            throw Error(Errc::Usage, "-: stdin has no name to tell its format; pass --format (one of " + knownFormats() + ")");
        const std::string bytes = readFileBytes("-");
        return readMeshFromMemory(bytes, *options.format, "<stdin>", std::filesystem::current_path(), options.threads);
    }
    std::optional<Format> format = options.format ? options.format : formatFromPath(path);
    if (!format) {
        const std::string ext = std::filesystem::path(path).extension().string();
        detail::fail(path,
                     ext.empty() ? "has no extension to tell its format"
                                 : "has an unknown extension '" + ext + "'",
                     "pass --format (one of " + knownFormats() + ")");
    }
    OpenInput input = openInput(path);
    // note: an OBJ file is parsed as it is read, a block at a time on each
    // thread, and never held whole (readObjFile).
    if (*format == Format::Obj && input.size && *input.size > 0)
        if (std::optional<ReadResult> read = readObjByBlocks(path, *input.size, options.threads)) return std::move(*read);
    std::string bytes;
    // note: a binary STL's size follows from its first 84 bytes; a file that
    // disagrees (200 MB of zeros declaring no triangles) is refused before the
    // rest of it is read into memory.
    if (*format == Format::Stl && input.size && *input.size > 0) {
        if (!appendFrom(input.in, bytes, detail::kStlHeadBytes)) detail::fail(path, "read error", "check the file system");
        detail::checkStlSize(bytes, *input.size, path);
    }
    const InputBytes whole = InputBytes::read(input, bytes, path, options.threads);
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    return readMeshFromMemory(whole.view(), *format, path, dir.empty() ? std::filesystem::path(".") : dir, options.threads);
}

namespace {

// "STL output", for messages about an output that has no name yet.
std::string outputLabel(Format format) {
    static constexpr std::array<std::string_view, 7> kLabels = {"OBJ", "OFF", "PLY", "STL", "glTF", "GLB", "XYZ"};
    return std::string(kLabels[static_cast<size_t>(format)]) + " output";
}

std::string outputName(const std::string& path) { return path == "-" ? "<stdout>" : path; }

// Whatever solidkit writes, solidkit reads back: a mesh without vertices makes a
// file no reader accepts (an empty XYZ, a glTF scene of nothing), and STL holds
// triangles only. Refused with Error{Geometry} before anything is written.
// note: OBJ, OFF, PLY and XYZ write the vertices of a mesh without triangles, and
// glTF/GLB a POINTS primitive; every reader gives those points back.
void checkSomethingToWrite(size_t vertices, size_t faces, Format format, const std::string& name) {
    if (vertices == 0)
        throw Error(Errc::Geometry, name + ": nothing to write: the mesh has no vertices; give an input that holds "
                                           "triangles or points (solidkit skips lines and empty scenes)");
    if (faces == 0 && format == Format::Stl)
        throw Error(Errc::Geometry, name + ": nothing to write: the mesh has no triangles and STL holds triangles "
                                           "only; write OBJ, OFF, PLY, glTF or XYZ for points");
}

std::string encodeNamed(const Mesh& mesh, Format format, const WriteOptions& options, WriteReport& report,
                        const std::string& name) {
    checkSomethingToWrite(mesh.positions.size(), mesh.triangles.size(), format, name);
    report.format = format;
    if ((options.rotation_animation || options.morph_animation) && format != Format::Gltf && format != Format::Glb)
        report.dropped.push_back("animation");
    return detail::writeMeshFile(mesh, format, options, report);
}

}  // namespace

std::string encodeMesh(const Mesh& mesh, Format format, const WriteOptions& options, WriteReport& report) {
    return encodeNamed(mesh, format, options, report, outputLabel(format));
}

bool storesFloat32(Format format, const WriteOptions& options) {
    return (format == Format::Stl && options.binary) || format == Format::Gltf || format == Format::Glb;
}

WriteReport writeMesh(const Mesh& mesh, const std::string& path, const WriteOptions& options) {
    WriteReport report;
    writeFileAtomically(path, encodeNamed(mesh, outputFormat(path, options), options, report, outputName(path)));
    return report;
}

std::string encodePolygonMesh(const PolygonMesh& mesh, Format format, const WriteOptions& options, WriteReport& report) {
    checkSomethingToWrite(mesh.positions.size(), 1, format, outputLabel(format));
    report.format = format;
    return detail::writePolygonMeshFile(mesh, format, options, report, "");
}

WriteReport writePolygonMesh(const PolygonMesh& mesh, const std::string& path, const WriteOptions& options) {
    WriteReport report;
    report.format = outputFormat(path, options);
    checkSomethingToWrite(mesh.positions.size(), 1, report.format, outputName(path));
    const std::string bytes = detail::writePolygonMeshFile(mesh, report.format, options, report, outputName(path));
    writeFileAtomically(path, bytes);
    return report;
}

void writeStdout(std::string_view bytes) {
    std::cout.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    std::cout.flush();
    if (!std::cout)
        throw Error(Errc::OutputFailed, "<stdout>: write failed; check that the disk has space and the pipe is open");
}

namespace {

// Flushes a file's data to the disk: an output must survive a crash right after
// the command exits 0 (the rename alone can reach the disk before the data).
bool syncFile(int fd) {
    while (::fsync(fd) != 0)
        if (errno != EINTR) return errno == EINVAL;  // EINVAL: a file system that cannot sync (never a loss)
    return true;
}

// Makes the rename itself durable. Best effort: some file systems refuse to
// sync a folder, and the data is already on disk.
void syncFolder(const std::filesystem::path& dir) {
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;
    (void)syncFile(fd);
    ::close(fd);
}

// Writes into an existing file that is not a regular one (a device such as
// /dev/null or /dev/stdout, a FIFO, a terminal): there is nothing to replace
// atomically, and renaming a temporary over it would put a regular file where
// the device was (as root, over /dev/null itself).
void writeInPlace(const std::string& path, std::string_view bytes) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
    if (fd < 0)
        throw Error(Errc::OutputFailed, path + ": cannot be opened for writing (" + std::strerror(errno) +
                                            "); check its permissions");
    size_t written = 0;
    while (written < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            const int err = errno;
            ::close(fd);
            throw Error(Errc::OutputFailed, path + ": write failed (" + std::strerror(err) +
                                                "); check that the device has space and the pipe is open");
        }
        written += static_cast<size_t>(n);
    }
    if (::close(fd) != 0)
        throw Error(Errc::OutputFailed, path + ": write failed (" + std::strerror(errno) + "); check the device");
}

}  // namespace

void writeFileAtomically(const std::string& path, std::string_view bytes) {
    if (path == "-") return writeStdout(bytes);
    refuseInputOverwrite(path);
    namespace fs = std::filesystem;
    const fs::path target(path);
    std::error_code ec;
    if (fs::is_directory(target, ec))
        throw Error(Errc::OutputFailed, path + ": is a directory; name an output file");
    struct stat existing {};
    if (::stat(path.c_str(), &existing) == 0 && !S_ISREG(existing.st_mode)) return writeInPlace(path, bytes);
    const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
    if (!fs::is_directory(dir, ec))
        throw Error(Errc::OutputFailed, path + ": folder " + dir.string() + " does not exist; create it first");

    // note: the temporary lives in the target's folder so that rename() is atomic.
    std::string leaf = ".";  // note: built by append, not operator+, which trips GCC 12's -Wrestrict at -O3
    leaf.append(target.filename().string()).append(".tmp-XXXXXX");
    const std::string tmpl = (dir / leaf).string();
    std::vector<char> name(tmpl.begin(), tmpl.end());
    name.push_back('\0');
    const int fd = ::mkstemp(name.data());
    if (fd < 0)
        throw Error(Errc::OutputFailed, path + ": cannot create a file in " + dir.string() + " (" +
                                            std::strerror(errno) + "); check the folder's permissions");
    const std::string tmp(name.data());
    const auto abandon = [&](const std::string& fact, const std::string& fix) {
        const int err = errno;
        ::close(fd);
        ::unlink(tmp.c_str());
        throw Error(Errc::OutputFailed, path + ": " + fact + " (" + std::strerror(err) + "); " + fix);
    };
    size_t written = 0;
    while (written < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) abandon("write failed", "check free space");
        written += static_cast<size_t>(n);
    }
    // mkstemp creates 0600; give the file the permissions a plain create would.
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::fchmod(fd, 0666 & ~mask);
    if (!syncFile(fd)) abandon("cannot be flushed to disk", "check the disk");
    if (::close(fd) != 0 || ::rename(tmp.c_str(), path.c_str()) != 0) {
        const int err = errno;
        ::unlink(tmp.c_str());
        throw Error(Errc::OutputFailed, path + ": cannot be written (" + std::strerror(err) + "); check the folder's permissions and free space");
    }
    syncFolder(dir);
}

namespace detail {

namespace {

std::string shortestText(double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

}  // namespace

void fail(const std::string& name, const std::string& fact, const std::string& fix) {
    throw Error(Errc::InvalidInput, name + ": " + fact + (fix.empty() ? "" : "; " + fix));
}

void validateRead(const Mesh& mesh, const std::string& name, int threads) {
    checkIndexLimit(mesh.positions.size(), "vertices", name);
    checkIndexLimit(mesh.triangles.size(), "triangles", name);
    // The first vertex that breaks a rule, found on every thread; its message below.
    const size_t first = parallelFindFirst(mesh.positions.size(), size_t{1} << 16, threads, [&](size_t begin, size_t end) {
        for (; begin < end; ++begin) {
            const Vec3& p = mesh.positions[begin];
            if (!isFinite(p) || !inCoordinateRange(p.x) || !inCoordinateRange(p.y) || !inCoordinateRange(p.z)) break;
        }
        return begin;
    });
    for (size_t i = first; i < mesh.positions.size(); ++i) {
        const Vec3& p = mesh.positions[i];
        if (!isFinite(p))
            fail(name, "vertex " + std::to_string(i + 1) + " has a NaN or infinite coordinate",
                 "fix or remove that vertex");
        for (int k = 0; k < 3; ++k) {
            if (inCoordinateRange(p[k])) continue;
            const std::string value = shortestText(p[k]);
            if (std::fabs(p[k]) > kMaxCoordinate)
                fail(name,
                     "vertex " + std::to_string(i + 1) + " has coordinate " + value +
                         ", outside the range solidkit computes exactly (|x| <= 1e100)",
                     "rescale the mesh");
            fail(name,
                 "vertex " + std::to_string(i + 1) + " has coordinate " + value +
                     ", below the smallest nonzero magnitude solidkit computes exactly (1e-80)",
                 "rescale the mesh, or round such coordinates to 0");
        }
    }
    if (auto problem = findInvariantViolation(mesh, threads)) throw Error(Errc::Internal, name + ": reader produced " + *problem);
}

}  // namespace detail
}  // namespace solidkit::io
