// OpenMesh bridge: the binary STL writer, the one OpenMesh module that is both
// exact (binary STL is float32 by definition) and robust for solidkit's use.
//
// note: writing goes through an exporter over solidkit::Mesh, not through an
// OpenMesh TriMesh: a TriMesh refuses non-manifold faces ("complex edge") and
// would drop them silently. OpenMesh types live and die inside this file.
// Why OpenMesh reads nothing in solidkit: docs/formats.md.
#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/exporter/BaseExporter.hh>

#include <sstream>

#include "core/base/error.h"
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
