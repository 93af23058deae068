// OpenMesh bridge: the reader OpenMesh is exact for (float32 binary PLY) and the
// writer it is exact for (binary STL, which is float32 by definition).
//
// note: read through an importer, not read_mesh(TriMesh&): a TriMesh refuses
// non-manifold faces ("complex edge") and the file's own face count would be
// lost silently. The importer below takes every vertex and face as the file has
// them. Writing goes through an exporter over solidkit::Mesh for the same reason.
// OpenMesh types live and die inside this file.
#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/exporter/BaseExporter.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>

#include <sstream>

#include "core/error.h"
#include "io/polygons.h"
#include "io/readers.h"

namespace solidkit::io::detail {
namespace {

using OpenMesh::EdgeHandle;
using OpenMesh::FaceHandle;
using OpenMesh::HalfedgeHandle;
using OpenMesh::VertexHandle;
using OpenMesh::Vec2f;
using OpenMesh::Vec3d;
using OpenMesh::Vec3f;
using OpenMesh::Vec3uc;
using OpenMesh::Vec3ui;
using OpenMesh::Vec4f;
using OpenMesh::Vec4uc;
using OpenMesh::Vec4ui;
using StatusInfo = OpenMesh::Attributes::StatusInfo;

// Collects what a reader module finds, unchanged.
class CollectingImporter final : public OpenMesh::IO::BaseImporter {
public:
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;                 // empty unless the file has them
    std::vector<std::array<double, 2>> uvs;    // empty unless the file has them
    PolygonSoup soup;

    VertexHandle add_vertex(const Vec3f& p) override { return add_vertex(Vec3d(p[0], p[1], p[2])); }
    VertexHandle add_vertex(const Vec3d& p) override {
        positions.push_back({p[0], p[1], p[2]});
        return VertexHandle(static_cast<int>(positions.size() - 1));
    }
    VertexHandle add_vertex() override { return add_vertex(Vec3d(0, 0, 0)); }
    HalfedgeHandle add_edge(VertexHandle, VertexHandle) override { return HalfedgeHandle(); }
    FaceHandle add_face(const VHandles& indices) override {
        for (const VertexHandle& v : indices) {
            if (!v.is_valid() || static_cast<size_t>(v.idx()) >= positions.size()) {
                bad_index = true;
                return FaceHandle();
            }
            soup.addCorner(static_cast<uint32_t>(v.idx()));
        }
        soup.endFace();
        return FaceHandle(static_cast<int>(soup.faces() - 1));
    }
    FaceHandle add_face(HalfedgeHandle) override { return FaceHandle(); }
    void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<Vec2f>&) override {}
    void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<Vec3f>&) override {}
    void set_face_texindex(FaceHandle, int) override {}
    void set_point(VertexHandle v, const Vec3f& p) override {
        if (v.is_valid() && static_cast<size_t>(v.idx()) < positions.size()) positions[v.idx()] = {p[0], p[1], p[2]};
    }
    void set_halfedge(VertexHandle, HalfedgeHandle) override {}
    void set_normal(VertexHandle v, const Vec3f& n) override { set_normal(v, Vec3d(n[0], n[1], n[2])); }
    void set_normal(VertexHandle v, const Vec3d& n) override {
        if (!v.is_valid() || static_cast<size_t>(v.idx()) >= positions.size()) return;
        normals.resize(positions.size());
        normals[v.idx()] = {n[0], n[1], n[2]};
    }
    void set_color(VertexHandle, const Vec3uc&) override {}
    void set_color(VertexHandle, const Vec4uc&) override {}
    void set_color(VertexHandle, const Vec3f&) override {}
    void set_color(VertexHandle, const Vec4f&) override {}
    void set_texcoord(VertexHandle v, const Vec2f& t) override {
        if (!v.is_valid() || static_cast<size_t>(v.idx()) >= positions.size()) return;
        uvs.resize(positions.size());
        // note: PLY's v axis points up, solidkit's (glTF's) down.
        uvs[v.idx()] = {t[0], 1.0 - static_cast<double>(t[1])};
    }
    void set_status(VertexHandle, const StatusInfo&) override {}
    void set_next(HalfedgeHandle, HalfedgeHandle) override {}
    void set_face(HalfedgeHandle, FaceHandle) override {}
    void request_face_texcoords2D() override {}
    void set_texcoord(HalfedgeHandle, const Vec2f&) override {}
    void set_texcoord(VertexHandle, const Vec3f&) override {}
    void set_texcoord(HalfedgeHandle, const Vec3f&) override {}
    void set_status(HalfedgeHandle, const StatusInfo&) override {}
    void set_color(EdgeHandle, const Vec3uc&) override {}
    void set_color(EdgeHandle, const Vec4uc&) override {}
    void set_color(EdgeHandle, const Vec3f&) override {}
    void set_color(EdgeHandle, const Vec4f&) override {}
    void set_status(EdgeHandle, const StatusInfo&) override {}
    void set_normal(FaceHandle, const Vec3f&) override {}
    void set_normal(FaceHandle, const Vec3d&) override {}
    void set_color(FaceHandle, const Vec3uc&) override {}
    void set_color(FaceHandle, const Vec4uc&) override {}
    void set_color(FaceHandle, const Vec3f&) override {}
    void set_color(FaceHandle, const Vec4f&) override {}
    void set_status(FaceHandle, const StatusInfo&) override {}
    void add_texture_information(int, std::string) override {}
    size_t n_vertices() const override { return positions.size(); }
    size_t n_faces() const override { return soup.faces(); }
    size_t n_edges() const override { return 0; }

    bool bad_index = false;
};

// Presents a solidkit::Mesh to OpenMesh's writer modules.
class MeshExporter final : public OpenMesh::IO::BaseExporter {
public:
    explicit MeshExporter(const Mesh& mesh) : mesh_(mesh) {}

    Vec3f point(VertexHandle v) const override {
        const Vec3 p = mesh_.positions[v.idx()];
        return Vec3f(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z));
    }
    Vec3d pointd(VertexHandle v) const override {
        const Vec3 p = mesh_.positions[v.idx()];
        return Vec3d(p.x, p.y, p.z);
    }
    bool is_point_double() const override { return true; }
    Vec3f normal(VertexHandle v) const override {
        const Vec3d n = normald(v);
        return Vec3f(static_cast<float>(n[0]), static_cast<float>(n[1]), static_cast<float>(n[2]));
    }
    Vec3d normald(VertexHandle v) const override {
        if (mesh_.normals.empty()) return Vec3d(0, 0, 0);
        const Vec3 n = mesh_.normals[v.idx()];
        return Vec3d(n.x, n.y, n.z);
    }
    bool is_normal_double() const override { return true; }
    Vec3uc color(VertexHandle) const override { return Vec3uc(0, 0, 0); }
    Vec4uc colorA(VertexHandle) const override { return Vec4uc(0, 0, 0, 0); }
    Vec3ui colori(VertexHandle) const override { return Vec3ui(0, 0, 0); }
    Vec4ui colorAi(VertexHandle) const override { return Vec4ui(0, 0, 0, 0); }
    Vec3f colorf(VertexHandle) const override { return Vec3f(0, 0, 0); }
    Vec4f colorAf(VertexHandle) const override { return Vec4f(0, 0, 0, 0); }
    Vec2f texcoord(VertexHandle v) const override {
        if (mesh_.uvs.empty()) return Vec2f(0, 0);
        const auto& uv = mesh_.uvs[v.idx()];
        // note: solidkit keeps glTF's v-down convention; OBJ and PLY files use v-up.
        return Vec2f(static_cast<float>(uv[0]), static_cast<float>(1.0 - uv[1]));
    }
    Vec2f texcoord(HalfedgeHandle) const override { return Vec2f(0, 0); }
    StatusInfo status(VertexHandle) const override { return {}; }
    unsigned int get_vhandles(FaceHandle f, std::vector<VertexHandle>& out) const override {
        const Triangle& t = mesh_.triangles[f.idx()];
        out.clear();
        for (uint32_t v : t) out.emplace_back(static_cast<int>(v));
        return 3;
    }
    HalfedgeHandle getHeh(FaceHandle, VertexHandle) const override { return HalfedgeHandle(); }
    unsigned int get_face_texcoords(std::vector<Vec2f>&) const override { return 0; }
    Vec3f normal(FaceHandle f) const override {
        const Vec3d n = normald(f);
        return Vec3f(static_cast<float>(n[0]), static_cast<float>(n[1]), static_cast<float>(n[2]));
    }
    Vec3d normald(FaceHandle f) const override {
        const Triangle& t = mesh_.triangles[f.idx()];
        const Vec3 a = mesh_.positions[t[0]], b = mesh_.positions[t[1]], c = mesh_.positions[t[2]];
        const Vec3 n = normalized(cross(b - a, c - a));
        return Vec3d(n.x, n.y, n.z);
    }
    Vec3uc color(FaceHandle) const override { return Vec3uc(0, 0, 0); }
    Vec4uc colorA(FaceHandle) const override { return Vec4uc(0, 0, 0, 0); }
    Vec3ui colori(FaceHandle) const override { return Vec3ui(0, 0, 0); }
    Vec4ui colorAi(FaceHandle) const override { return Vec4ui(0, 0, 0, 0); }
    Vec3f colorf(FaceHandle) const override { return Vec3f(0, 0, 0); }
    Vec4f colorAf(FaceHandle) const override { return Vec4f(0, 0, 0, 0); }
    StatusInfo status(FaceHandle) const override { return {}; }
    Vec3uc color(EdgeHandle) const override { return Vec3uc(0, 0, 0); }
    Vec4uc colorA(EdgeHandle) const override { return Vec4uc(0, 0, 0, 0); }
    Vec3ui colori(EdgeHandle) const override { return Vec3ui(0, 0, 0); }
    Vec4ui colorAi(EdgeHandle) const override { return Vec4ui(0, 0, 0, 0); }
    Vec3f colorf(EdgeHandle) const override { return Vec3f(0, 0, 0); }
    Vec4f colorAf(EdgeHandle) const override { return Vec4f(0, 0, 0, 0); }
    StatusInfo status(EdgeHandle) const override { return {}; }
    int get_halfedge_id(VertexHandle) override { return -1; }
    int get_halfedge_id(FaceHandle) override { return -1; }
    int get_next_halfedge_id(HalfedgeHandle) override { return -1; }
    int get_to_vertex_id(HalfedgeHandle) override { return -1; }
    int get_face_id(HalfedgeHandle) override { return -1; }
    StatusInfo status(HalfedgeHandle) const override { return {}; }
    size_t n_vertices() const override { return mesh_.positions.size(); }
    size_t n_faces() const override { return mesh_.triangles.size(); }
    size_t n_edges() const override { return 0; }
    bool is_triangle_mesh() const override { return true; }
    bool has_vertex_normals() const override { return !mesh_.normals.empty(); }
    bool has_vertex_texcoords() const override { return !mesh_.uvs.empty(); }

private:
    const Mesh& mesh_;
};

// OpenMesh reports failures on its own log streams; silence them so that our
// message (naming the file) is the only one the user sees.
struct QuietOpenMesh {
    QuietOpenMesh() {
        omerr().disable();
        omlog().disable();
        omout().disable();
    }
};

void quietOnce() { static QuietOpenMesh quiet; }

}  // namespace

ReadResult readWithOpenMesh(std::string_view bytes, Format format, const std::string& name) {
    quietOnce();
    const char* ext = format == Format::Stl ? ".stl" : ".ply";  // solidkit routes only PLY here today
    CollectingImporter importer;
    std::istringstream in{std::string(bytes), std::ios::in | std::ios::binary};
    OpenMesh::IO::Options options = OpenMesh::IO::Options::Binary;
    if (format == Format::Ply) {
        options += OpenMesh::IO::Options::VertexNormal;
        options += OpenMesh::IO::Options::VertexTexCoord;
    }
    if (!OpenMesh::IO::IOManager().read(in, ext, importer, options) || importer.bad_index)
        fail(name, std::string("OpenMesh could not read this binary ") + (format == Format::Stl ? "STL" : "PLY") +
                       " (truncated or malformed)",
             "check that the file is complete");
    ReadResult result;
    result.report.reader = "openmesh";
    result.report.encoding = "binary";
    result.report.file_vertices = importer.positions.size();
    const size_t n = importer.positions.size();
    result.mesh.positions = std::move(importer.positions);
    if (!importer.normals.empty()) {
        importer.normals.resize(n);
        result.mesh.normals = std::move(importer.normals);
    }
    if (!importer.uvs.empty()) {
        importer.uvs.resize(n);
        result.mesh.uvs = std::move(importer.uvs);
    }
    triangulateInto(importer.soup, {}, result.mesh, result.report);
    return result;
}

std::string writeWithOpenMesh(const Mesh& mesh, Format format, const WriteOptions&, WriteReport& report) {
    if (format != Format::Stl) throw Error(Errc::Internal, "OpenMesh writes binary STL only in solidkit");
    quietOnce();
    report.encoding = "binary";
    if (mesh.hasUvs()) report.dropped.push_back("uvs");
    if (mesh.hasNormals()) report.dropped.push_back("normals");
    if (mesh.hasSkin()) report.dropped.push_back("skin (joints, weights)");
    if (mesh.hasParts() && mesh.parts.size() > 1) report.dropped.push_back("parts");
    if (roundsInFloat32(mesh))
        report.warnings.push_back("binary STL stores float32: coordinates were rounded (write --ascii STL to keep them)");

    MeshExporter exporter(mesh);
    std::ostringstream out(std::ios::out | std::ios::binary);
    OpenMesh::IO::Options options = OpenMesh::IO::Options::Binary;
    if (!OpenMesh::IO::IOManager().write(out, ".stl", exporter, options, 17))
        throw Error(Errc::OutputFailed, "OpenMesh could not encode the mesh as binary STL");
    return out.str();
}

}  // namespace solidkit::io::detail
