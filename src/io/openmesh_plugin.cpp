// The OpenMesh module (libsolidkit-openmesh.so): the binary STL writer, the
// one OpenMesh module that is both exact (binary STL is float32 by
// definition) and robust for solidkit's use, behind one extern "C" entry point
// on plain data (openmesh_stl.h), loaded only when a binary STL is written
// (core/base/plugin.h says why).
//
// note: writing goes through an exporter over the caller's arrays, not through
// an OpenMesh TriMesh: a TriMesh refuses non-manifold faces ("complex edge")
// and would drop them silently. OpenMesh types live and die inside this file.
// Why OpenMesh reads nothing in solidkit: docs/formats.md.
#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/exporter/BaseExporter.hh>

#include <cstring>
#include <sstream>

#include "io/openmesh_stl.h"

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
    explicit MeshExporter(const solidkit::io::StlSurface& mesh) : mesh_(mesh) {}

    Vec3f point(VertexHandle v) const override {
        const Vec3d p = pointd(v);
        return Vec3f(static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2]));
    }
    Vec3d pointd(VertexHandle v) const override {
        const double* p = mesh_.positions + 3 * static_cast<size_t>(v.idx());
        return Vec3d(p[0], p[1], p[2]);
    }
    bool is_point_double() const override { return true; }
    Vec3f normal(VertexHandle v) const override {
        const Vec3d n = normald(v);
        return Vec3f(static_cast<float>(n[0]), static_cast<float>(n[1]), static_cast<float>(n[2]));
    }
    Vec3d normald(VertexHandle) const override { return Vec3d(0, 0, 0); }
    bool is_normal_double() const override { return true; }
    Vec3uc color(VertexHandle) const override { return Vec3uc(0, 0, 0); }
    Vec4uc colorA(VertexHandle) const override { return Vec4uc(0, 0, 0, 0); }
    Vec3ui colori(VertexHandle) const override { return Vec3ui(0, 0, 0); }
    Vec4ui colorAi(VertexHandle) const override { return Vec4ui(0, 0, 0, 0); }
    Vec3f colorf(VertexHandle) const override { return Vec3f(0, 0, 0); }
    Vec4f colorAf(VertexHandle) const override { return Vec4f(0, 0, 0, 0); }
    Vec2f texcoord(VertexHandle) const override { return Vec2f(0, 0); }  // STL has none
    Vec2f texcoord(HalfedgeHandle) const override { return Vec2f(0, 0); }
    StatusInfo status(VertexHandle) const override { return {}; }
    unsigned int get_vhandles(FaceHandle f, std::vector<VertexHandle>& out) const override {
        const uint32_t* t = mesh_.triangles + 3 * static_cast<size_t>(f.idx());
        out.clear();
        for (int k = 0; k < 3; ++k) out.emplace_back(static_cast<int>(t[k]));
        return 3;
    }
    HalfedgeHandle getHeh(FaceHandle, VertexHandle) const override { return HalfedgeHandle(); }
    unsigned int get_face_texcoords(std::vector<Vec2f>&) const override { return 0; }
    Vec3f normal(FaceHandle f) const override {
        const Vec3d n = normald(f);
        return Vec3f(static_cast<float>(n[0]), static_cast<float>(n[1]), static_cast<float>(n[2]));
    }
    Vec3d normald(FaceHandle f) const override {
        using solidkit::Vec3;
        const uint32_t* t = mesh_.triangles + 3 * static_cast<size_t>(f.idx());
        auto at = [&](uint32_t v) { return Vec3{mesh_.positions[3 * v], mesh_.positions[3 * v + 1], mesh_.positions[3 * v + 2]}; };
        const Vec3 a = at(t[0]), b = at(t[1]), c = at(t[2]);
        const Vec3 n = solidkit::normalized(solidkit::cross(b - a, c - a));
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
    size_t n_vertices() const override { return mesh_.vertex_count; }
    size_t n_faces() const override { return mesh_.triangle_count; }
    size_t n_edges() const override { return 0; }
    bool is_triangle_mesh() const override { return true; }
    bool has_vertex_normals() const override { return false; }
    bool has_vertex_texcoords() const override { return false; }

private:
    const solidkit::io::StlSurface& mesh_;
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

extern "C" __attribute__((visibility("default"))) long solidkit_openmesh_write_stl(
    const solidkit::io::StlSurface* surface, char* bytes, size_t capacity) {
    try {
        quietOnce();
        MeshExporter exporter(*surface);
        std::ostringstream out(std::ios::out | std::ios::binary);
        OpenMesh::IO::Options options = OpenMesh::IO::Options::Binary;
        if (!OpenMesh::IO::IOManager().write(out, ".stl", exporter, options, 17)) return -1;
        const std::string written = out.str();
        if (written.size() > capacity) return -1;
        std::memcpy(bytes, written.data(), written.size());
        return static_cast<long>(written.size());
    } catch (...) {
        return -1;
    }
}
