// Text and binary writers for OBJ, OFF, PLY and ASCII STL: solidkit's own.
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
#include <bit>
#include <charconv>
#include <cstring>

#include "core/error.h"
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

std::string writeObj(const Mesh& mesh, WriteReport& report) {
    noteDropped(mesh, report, true, true, true);
    report.encoding = "ascii";
    Out out;
    out.reserve(mesh.positions.size() * 60 + mesh.triangles.size() * 24);
    out.text("# solidkit\n");
    for (const Vec3& p : mesh.positions) out.text("v ").number(p.x).ch(' ').number(p.y).ch(' ').number(p.z).ch('\n');
    // note: OBJ's v axis points up, solidkit's (glTF's) down.
    for (const auto& uv : mesh.uvs) out.text("vt ").number(uv[0]).ch(' ').number(1.0 - uv[1]).ch('\n');
    for (const Vec3& n : mesh.normals) out.text("vn ").number(n.x).ch(' ').number(n.y).ch(' ').number(n.z).ch('\n');
    const bool uv = mesh.hasUvs(), normal = mesh.hasNormals();
    uint32_t part = UINT32_MAX;
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
        // A part starts wherever the part id changes, so triangle order is kept.
        if (mesh.hasParts() && mesh.triangle_parts[t] != part) {
            part = mesh.triangle_parts[t];
            const std::string& name = mesh.parts[part].name;
            out.text("o ").text(name.empty() ? "part" + std::to_string(part) : lineSafe(name)).ch('\n');
        }
        out.ch('f');
        for (uint32_t v : mesh.triangles[t]) {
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

std::string writeOff(const Mesh& mesh, WriteReport& report) {
    noteDropped(mesh, report, false, false, false);
    report.encoding = "ascii";
    Out out;
    out.reserve(mesh.positions.size() * 60 + mesh.triangles.size() * 24);
    out.text("OFF\n").integer(mesh.positions.size()).ch(' ').integer(mesh.triangles.size()).text(" 0\n");
    for (const Vec3& p : mesh.positions) out.number(p.x).ch(' ').number(p.y).ch(' ').number(p.z).ch('\n');
    for (const Triangle& t : mesh.triangles) out.text("3 ").integer(t[0]).ch(' ').integer(t[1]).ch(' ').integer(t[2]).ch('\n');
    return out.take();
}

std::string writePly(const Mesh& mesh, bool binary, WriteReport& report) {
    noteDropped(mesh, report, true, true, false);
    report.encoding = binary ? "binary_little_endian" : "ascii";
    const bool uv = mesh.hasUvs(), normal = mesh.hasNormals();
    Out out;
    out.reserve(mesh.positions.size() * (binary ? 64 : 80) + mesh.triangles.size() * 24 + 512);
    out.text("ply\nformat ").text(binary ? "binary_little_endian" : "ascii").text(" 1.0\ncomment solidkit\n");
    out.text("element vertex ").integer(mesh.positions.size()).ch('\n');
    out.text("property double x\nproperty double y\nproperty double z\n");
    if (normal) out.text("property double nx\nproperty double ny\nproperty double nz\n");
    if (uv) out.text("property double u\nproperty double v\n");
    out.text("element face ").integer(mesh.triangles.size()).ch('\n');
    out.text("property list uchar uint vertex_indices\nend_header\n");
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
        double row[8];
        size_t k = 0;
        const Vec3 p = mesh.positions[i];
        row[k++] = p.x, row[k++] = p.y, row[k++] = p.z;
        if (normal) row[k++] = mesh.normals[i].x, row[k++] = mesh.normals[i].y, row[k++] = mesh.normals[i].z;
        // note: PLY's v axis points up, solidkit's (glTF's) down.
        if (uv) row[k++] = mesh.uvs[i][0], row[k++] = 1.0 - mesh.uvs[i][1];
        for (size_t j = 0; j < k; ++j) {
            if (binary) out.raw(row[j]);
            else (j ? out.ch(' ') : out).number(row[j]);
        }
        if (!binary) out.ch('\n');
    }
    for (const Triangle& t : mesh.triangles) {
        if (binary) {
            out.raw(static_cast<uint8_t>(3)).raw(t[0]).raw(t[1]).raw(t[2]);
        } else {
            out.text("3 ").integer(t[0]).ch(' ').integer(t[1]).ch(' ').integer(t[2]).ch('\n');
        }
    }
    return out.take();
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
        for (int k = 0; k < 3; ++k)
            if (static_cast<double>(static_cast<float>(p[k])) != p[k]) return true;
    return false;
}

std::string writeMeshFile(const Mesh& mesh, Format format, const WriteOptions& options, WriteReport& report) {
    switch (format) {
        case Format::Obj: return writeObj(mesh, report);
        case Format::Off: return writeOff(mesh, report);
        case Format::Ply: return writePly(mesh, options.binary, report);
        case Format::Stl:
            if (options.binary) return writeWithOpenMesh(mesh, format, options, report);
            return writeAsciiStl(mesh, report);
        case Format::Gltf:
        case Format::Glb: return writeGltf(mesh, format, report);
    }
    throw Error(Errc::Internal, "unknown output format");
}

}  // namespace solidkit::io::detail
