// Text and binary writers for OBJ, OFF, PLY, ASCII STL and XYZ: solidkit's own.
// OBJ, OFF and PLY also write polygon faces (PolygonMesh) through the same code.
//
// note: measured with Debian's OpenMesh 9.0 through an exporter that reports
// double points (is_point_double) and a precision of 17: its OBJ and OFF writers
// still print the float32 point (1000000.1234567891 comes out as 1000000.125),
// its ASCII STL writer prints 10 digits of the float32 point, and its PLY writer
// crashes without an OpenMesh kernel behind the exporter. None is lossless, so
// these formats are written here; binary STL, which is float32 by definition,
// stays with OpenMesh (openmesh_io.cpp).
//
// Numbers are written with std::to_chars in the shortest form that reads back as
// the same double. Output depends on nothing but the mesh: no dates, no paths.
#include <algorithm>
#include <bit>
#include <cassert>
#include <charconv>
#include <cstring>
#include <span>

#include "core/base/error.h"
#include "core/base/parallel.h"
#include "io/readers.h"

namespace solidkit::io::detail {
namespace {

class Out {
public:
    Out& number(double v) {
        char buf[32];
        const auto r = std::to_chars(buf, buf + sizeof buf, v == 0 ? 0.0 : v);  // no "-0"
        s_.append(buf, r.ptr);
        return *this;
    }
    Out& integer(uint64_t v) {
        char buf[24];
        const auto r = std::to_chars(buf, buf + sizeof buf, v);
        s_.append(buf, r.ptr);
        return *this;
    }
    Out& text(std::string_view t) {
        s_.append(t);
        return *this;
    }
    Out& ch(char c) {
        s_.push_back(c);
        return *this;
    }
    template <class T>
    Out& raw(T value) {
        static_assert(std::endian::native == std::endian::little, "binary writers assume a little-endian host");
        char b[sizeof(T)];
        std::memcpy(b, &value, sizeof(T));
        s_.append(b, sizeof(T));
        return *this;
    }
    void reserve(size_t n) { s_.reserve(n); }
    std::string_view view() const { return s_; }
    std::string take() { return std::move(s_); }

private:
    std::string s_;
};

// Part names are written on one line: newlines and other control characters become '_'.
std::string lineSafe(std::string_view name) {
    std::string s(name);
    for (char& c : s)
        if (static_cast<unsigned char>(c) < 32) c = '_';
    return s;
}

void noteDropped(const Mesh& mesh, WriteReport& report, bool uvs, bool normals, bool parts) {
    if (mesh.hasUvs() && !uvs) report.dropped.push_back("uvs");
    if (mesh.hasNormals() && !normals) report.dropped.push_back("normals");
    if (mesh.hasParts() && mesh.parts.size() > 1 && !parts) report.dropped.push_back("parts");
    if (mesh.hasSkin()) report.dropped.push_back("skin (joints, weights)");
}

// What a file's vertex section holds: a Mesh's positions and attributes, or a
// PolygonMesh's positions alone. Attribute spans are empty or one per position.
struct Vertices {
    std::span<const Vec3> positions;
    std::span<const std::array<double, 2>> uvs;
    std::span<const Vec3> normals;
};

Vertices verticesOf(const Mesh& mesh) { return {mesh.positions, mesh.uvs, mesh.normals}; }

// The faces a writer emits: a Mesh's triangles or a PolygonMesh's polygons, so
// that OBJ, OFF and PLY have one face writer each for both.
class Faces {
public:
    explicit Faces(const std::vector<Triangle>& triangles) : triangles_(&triangles) {}
    explicit Faces(const PolygonMesh& polygons) : polygons_(&polygons) {
        for (size_t f = 0; f < polygons.faceCount(); ++f) {
            // A face needs three corners; writing fewer would make a file no reader accepts.
            assert(polygons.face(f).size() >= 3);
            max_corners_ = std::max(max_corners_, polygons.face(f).size());
        }
    }

    size_t size() const { return triangles_ ? triangles_->size() : polygons_->faceCount(); }
    size_t corners() const { return triangles_ ? 3 * triangles_->size() : polygons_->corners.size(); }
    size_t maxCorners() const { return max_corners_; }
    std::span<const uint32_t> operator[](size_t f) const {
        return triangles_ ? std::span<const uint32_t>((*triangles_)[f]) : polygons_->face(f);
    }

private:
    const std::vector<Triangle>* triangles_ = nullptr;
    const PolygonMesh* polygons_ = nullptr;
    size_t max_corners_ = 3;
};

// Lines `line(out, i)` for i in [0, n), in order: in blocks encoded on up to
// `threads` at once and appended in order (shortest-form doubles are most of
// a text file's encoding time), so the bytes are the same on any count.
template <class Line>
void blockLines(Out& out, size_t n, int threads, Line line) {
    constexpr size_t kBlock = 1 << 14;
    if (n <= kBlock) {
        for (size_t i = 0; i < n; ++i) line(out, i);
        return;
    }
    std::vector<Out> blocks((n + kBlock - 1) / kBlock);
    parallelChunks(n, kBlock, threads, [&](size_t begin, size_t end) {
        Out& b = blocks[begin / kBlock];
        for (size_t i = begin; i < end; ++i) line(b, i);
    });
    for (Out& b : blocks) out.text(b.view());
}

// One `PREFIXx y z` line per vector: OBJ's `v` and `vn` lines, OFF's vertex section, XYZ.
void positionLines(Out& out, std::span<const Vec3> positions, std::string_view prefix, int threads) {
    blockLines(out, positions.size(), threads, [&](Out& o, size_t i) {
        const Vec3& p = positions[i];
        o.text(prefix).number(p.x).ch(' ').number(p.y).ch(' ').number(p.z).ch('\n');
    });
}

// One `k i0 .. ik-1` line per face (0-based): OFF's and ASCII PLY's face sections.
void countedFaceLines(Out& out, const Faces& faces) {
    for (size_t f = 0; f < faces.size(); ++f) {
        const std::span<const uint32_t> face = faces[f];
        out.integer(face.size());
        for (uint32_t v : face) out.ch(' ').integer(v);
        out.ch('\n');
    }
}

// `face_parts` (one part id per face, or empty) and `parts` name the `o` blocks.
std::string encodeObj(const Vertices& vertices, const Faces& faces, std::span<const uint32_t> face_parts,
                      std::span<const Part> parts, int threads, WriteReport& report) {
    report.encoding = "ascii";
    Out out;
    out.reserve(vertices.positions.size() * 60 + faces.corners() * 8);
    out.text("# solidkit\n");
    positionLines(out, vertices.positions, "v ", threads);
    // note: OBJ's v axis points up, solidkit's (glTF's) down.
    blockLines(out, vertices.uvs.size(), threads, [&](Out& o, size_t i) {
        o.text("vt ").number(vertices.uvs[i][0]).ch(' ').number(1.0 - vertices.uvs[i][1]).ch('\n');
    });
    positionLines(out, vertices.normals, "vn ", threads);
    const bool uv = !vertices.uvs.empty(), normal = !vertices.normals.empty();
    uint32_t part = UINT32_MAX;
    for (size_t f = 0; f < faces.size(); ++f) {
        // A part starts wherever the part id changes, so face order is kept.
        if (!face_parts.empty() && face_parts[f] != part) {
            part = face_parts[f];
            const std::string& name = parts[part].name;
            out.text("o ").text(name.empty() ? "part" + std::to_string(part) : lineSafe(name)).ch('\n');
        }
        out.ch('f');
        for (uint32_t v : faces[f]) {
            out.ch(' ').integer(v + 1ull);
            if (uv || normal) {
                out.ch('/');
                if (uv) out.integer(v + 1ull);
                if (normal) out.ch('/').integer(v + 1ull);
            }
        }
        out.ch('\n');
    }
    return out.take();
}

std::string encodeOff(const Vertices& vertices, const Faces& faces, int threads, WriteReport& report) {
    report.encoding = "ascii";
    Out out;
    out.reserve(vertices.positions.size() * 60 + faces.corners() * 8);
    out.text("OFF\n").integer(vertices.positions.size()).ch(' ').integer(faces.size()).text(" 0\n");
    positionLines(out, vertices.positions, "", threads);
    countedFaceLines(out, faces);
    return out.take();
}

std::string encodePly(const Vertices& vertices, const Faces& faces, bool binary, WriteReport& report) {
    report.encoding = binary ? "binary_little_endian" : "ascii";
    const bool uv = !vertices.uvs.empty(), normal = !vertices.normals.empty();
    // A uchar count is what every PLY reader expects; only a face too large for it
    // (a hull's cap on a dense circle) makes the count a uint.
    const bool wide_count = faces.maxCorners() > UINT8_MAX;
    Out out;
    out.reserve(vertices.positions.size() * (binary ? 64 : 80) + faces.corners() * 8 + 512);
    out.text("ply\nformat ").text(binary ? "binary_little_endian" : "ascii").text(" 1.0\ncomment solidkit\n");
    out.text("element vertex ").integer(vertices.positions.size()).ch('\n');
    out.text("property double x\nproperty double y\nproperty double z\n");
    if (normal) out.text("property double nx\nproperty double ny\nproperty double nz\n");
    if (uv) out.text("property double u\nproperty double v\n");
    out.text("element face ").integer(faces.size()).ch('\n');
    out.text(wide_count ? "property list uint uint vertex_indices\n" : "property list uchar uint vertex_indices\n");
    out.text("end_header\n");
    for (size_t i = 0; i < vertices.positions.size(); ++i) {
        double row[8];
        size_t k = 0;
        const Vec3 p = vertices.positions[i];
        row[k++] = p.x, row[k++] = p.y, row[k++] = p.z;
        if (normal) row[k++] = vertices.normals[i].x, row[k++] = vertices.normals[i].y, row[k++] = vertices.normals[i].z;
        // note: PLY's v axis points up, solidkit's (glTF's) down.
        if (uv) row[k++] = vertices.uvs[i][0], row[k++] = 1.0 - vertices.uvs[i][1];
        for (size_t j = 0; j < k; ++j) {
            if (binary) out.raw(row[j]);
            else (j ? out.ch(' ') : out).number(row[j]);
        }
        if (!binary) out.ch('\n');
    }
    if (!binary) {
        countedFaceLines(out, faces);
        return out.take();
    }
    for (size_t f = 0; f < faces.size(); ++f) {
        const std::span<const uint32_t> face = faces[f];
        if (wide_count) out.raw(static_cast<uint32_t>(face.size()));
        else out.raw(static_cast<uint8_t>(face.size()));
        for (uint32_t v : face) out.raw(v);
    }
    return out.take();
}

// No header or comment line: many XYZ readers take every line as a point.
std::string encodeXyz(std::span<const Vec3> positions, int threads, WriteReport& report) {
    report.encoding = "ascii";
    Out out;
    out.reserve(positions.size() * 60);
    positionLines(out, positions, "", threads);
    return out.take();
}

std::string writeObj(const Mesh& mesh, int threads, WriteReport& report) {
    noteDropped(mesh, report, true, true, true);
    return encodeObj(verticesOf(mesh), Faces(mesh.triangles), mesh.triangle_parts, mesh.parts, threads, report);
}

std::string writeOff(const Mesh& mesh, int threads, WriteReport& report) {
    noteDropped(mesh, report, false, false, false);
    return encodeOff(verticesOf(mesh), Faces(mesh.triangles), threads, report);
}

std::string writePly(const Mesh& mesh, bool binary, WriteReport& report) {
    noteDropped(mesh, report, true, true, false);
    return encodePly(verticesOf(mesh), Faces(mesh.triangles), binary, report);
}

std::string writeXyz(const Mesh& mesh, int threads, WriteReport& report) {
    if (!mesh.triangles.empty()) report.dropped.push_back("triangles");
    noteDropped(mesh, report, false, false, false);
    return encodeXyz(mesh.positions, threads, report);
}

std::string writeAsciiStl(const Mesh& mesh, WriteReport& report) {
    noteDropped(mesh, report, false, false, true);
    report.encoding = "ascii";
    Out out;
    out.reserve(mesh.triangles.size() * 260);
    // One `solid` per run of triangles of one part, so that parts survive.
    const size_t n = mesh.triangles.size();
    size_t t = 0;
    do {
        const uint32_t part = mesh.hasParts() && n > 0 ? mesh.triangle_parts[t] : 0;
        const std::string name = mesh.hasParts() && n > 0 ? lineSafe(mesh.parts[part].name) : "solidkit";
        out.text("solid ").text(name).ch('\n');
        for (; t < n && (!mesh.hasParts() || mesh.triangle_parts[t] == part); ++t) {
            const Triangle& tri = mesh.triangles[t];
            const Vec3 a = mesh.positions[tri[0]], b = mesh.positions[tri[1]], c = mesh.positions[tri[2]];
            const Vec3 nrm = normalized(cross(b - a, c - a));
            out.text("facet normal ").number(nrm.x).ch(' ').number(nrm.y).ch(' ').number(nrm.z).text("\nouter loop\n");
            for (const Vec3& p : {a, b, c})
                out.text("vertex ").number(p.x).ch(' ').number(p.y).ch(' ').number(p.z).ch('\n');
            out.text("endloop\nendfacet\n");
        }
        out.text("endsolid ").text(name).ch('\n');
    } while (t < n);
    return out.take();
}

}  // namespace

bool roundsInFloat32(const Mesh& mesh) {
    for (const Vec3& p : mesh.positions)
        if (!(roundedToFloat32(p) == p)) return true;
    return false;
}

std::string writeMeshFile(const Mesh& mesh, Format format, const WriteOptions& options, WriteReport& report) {
    switch (format) {
        case Format::Obj: return writeObj(mesh, options.threads, report);
        case Format::Off: return writeOff(mesh, options.threads, report);
        case Format::Ply: return writePly(mesh, options.binary, report);
        case Format::Stl:
            if (options.binary) return writeWithOpenMesh(mesh, format, options, report);
            return writeAsciiStl(mesh, report);
        case Format::Gltf:
        case Format::Glb: return writeGltf(mesh, format, options, report);
        case Format::Xyz: return writeXyz(mesh, options.threads, report);
    }
    throw Error(Errc::Internal, "unknown output format");
}

std::string writePolygonMeshFile(const PolygonMesh& mesh, Format format, const WriteOptions& options,
                                 WriteReport& report, const std::string& name) {
    const Vertices vertices{mesh.positions, {}, {}};
    const char* triangles_only = nullptr;
    switch (format) {
        case Format::Obj: return encodeObj(vertices, Faces(mesh), {}, {}, options.threads, report);
        case Format::Off: return encodeOff(vertices, Faces(mesh), options.threads, report);
        case Format::Ply: return encodePly(vertices, Faces(mesh), options.binary, report);
        case Format::Xyz:
            if (mesh.faceCount() > 0) report.dropped.push_back("faces");
            return encodeXyz(mesh.positions, options.threads, report);
        case Format::Stl: triangles_only = "STL"; break;
        case Format::Gltf: triangles_only = "glTF"; break;
        case Format::Glb: triangles_only = "GLB"; break;
    }
    if (!triangles_only) throw Error(Errc::Internal, "unknown output format");
    throw Error(Errc::Usage, (name.empty() ? "" : name + ": ") + triangles_only +
                                 " holds triangles only; write OBJ, OFF or PLY for polygon faces, or leave out --polygons");
}

}  // namespace solidkit::io::detail
