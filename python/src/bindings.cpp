// solidkit._solidkit: the core on NumPy arrays, without files or processes
// (docs/python.md). Each function takes float64 (n, 3) positions and uint32
// (m, 3) triangles (the Python package converts what it is given, a
// trimesh.Trimesh included), checks them as the readers check a file
// (finite coordinates in the exact predicates' range, indices in range),
// releases the GIL for the work, and returns a dict with the field names of
// the command's JSON report; arrays come back as NumPy arrays.
//
// Errors are the CLI's, as Python exceptions of the same class as its exit
// codes: UsageError (2), InputError (3), GeometryError (4), InternalError (70),
// all subclasses of solidkit.Error, each with its `exit_code`.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/base/coordinate_range.h"
#include "core/base/error.h"
#include "core/base/tolerance.h"
#include "core/check/solid_surface.h"
#include "core/convex/convex.h"
#include "core/convex/hull.h"
#include "core/mass/mass.h"
#include "core/mesh/topology.h"
#include "core/query/batch.h"
#include "core/query/raycast.h"
#include "core/query/winding.h"

namespace nb = nanobind;
using namespace solidkit;

namespace {

using Rows3 = nb::ndarray<const double, nb::shape<-1, 3>, nb::c_contig, nb::device::cpu>;
using Index3 = nb::ndarray<const uint32_t, nb::shape<-1, 3>, nb::c_contig, nb::device::cpu>;

// The exception classes, one per error code.
PyObject* g_error = nullptr;
PyObject* g_usage = nullptr;
PyObject* g_input = nullptr;
PyObject* g_geometry = nullptr;
PyObject* g_internal = nullptr;

PyObject* classFor(Errc code) {
    switch (code) {
        case Errc::Usage: return g_usage;
        case Errc::InvalidInput: return g_input;
        case Errc::Geometry: return g_geometry;
        case Errc::OutputFailed: return g_error;
        case Errc::Internal: break;
    }
    return g_internal;
}

std::vector<Vec3> points(const Rows3& a, const char* what) {
    std::vector<Vec3> out(a.shape(0));
    const double* d = a.data();
    for (size_t i = 0; i < out.size(); ++i) {
        out[i] = {d[3 * i], d[3 * i + 1], d[3 * i + 2]};
        for (int k = 0; k < 3; ++k)
            if (!inCoordinateRange(out[i][k]))
                throw Error(Errc::InvalidInput, std::string(what) + ": row " + std::to_string(i) + " holds " +
                                                    std::to_string(out[i][k]) +
                                                    "; give finite coordinates, each 0 or of magnitude 1e-80 to 1e100");
    }
    return out;
}

Mesh mesh(const Rows3& vertices, const Index3& triangles) {
    Mesh m;
    m.positions = points(vertices, "vertices");
    m.triangles.resize(triangles.shape(0));
    const uint32_t* t = triangles.data();
    for (size_t i = 0; i < m.triangles.size(); ++i) {
        m.triangles[i] = {t[3 * i], t[3 * i + 1], t[3 * i + 2]};
        for (uint32_t v : m.triangles[i])
            if (v >= m.positions.size())
                throw Error(Errc::InvalidInput, "triangles: row " + std::to_string(i) + " names vertex " + std::to_string(v) +
                                                    " of " + std::to_string(m.positions.size()) + "; give indices below the vertex count");
    }
    return m;
}

// A NumPy array that owns `values` (moved into its capsule).
template <class T>
nb::ndarray<nb::numpy, T> array(std::vector<T>&& values, std::initializer_list<size_t> shape) {
    auto* held = new std::vector<T>(std::move(values));
    nb::capsule owner(held, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
    return nb::ndarray<nb::numpy, T>(held->data(), shape, owner);
}

nb::ndarray<nb::numpy, double> vec3(Vec3 v) { return array<double>({v.x, v.y, v.z}, {3}); }

nb::ndarray<nb::numpy, double> mat3(const Mat3& m) {
    std::vector<double> out;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) out.push_back(m[r][c]);
    return array<double>(std::move(out), {3, 3});
}

nb::dict hullArrays(const Rows3& input, double tolerance) {
    const std::vector<Vec3> p = points(input, "points");
    std::optional<ConvexHull> hull;
    std::vector<Triangle> triangles;
    double outside = 0, tol = 0;
    {
        nb::gil_scoped_release release;
        hull = convexHull(p, HullOptions{tolerance});
        triangles = triangulateFaces(hull->polyhedron.boundary);
        Aabb box;
        for (const Vec3& q : p) box.grow(q);
        tol = absoluteTolerance(box, tolerance);
        outside = maxOutsideDistance(hull->polyhedron, p);
    }
    const ConvexPolyhedron& c = hull->polyhedron;
    if (!(outside <= tol))
        throw Error(Errc::Internal, "an input point is " + std::to_string(outside) + " outside the hull, beyond the tolerance " +
                                        std::to_string(tol) + "; please report this input");
    std::vector<double> corners;
    for (const Vec3& v : c.vertices()) corners.insert(corners.end(), {v.x, v.y, v.z});
    std::vector<uint32_t> tri;
    for (const Triangle& t : triangles) tri.insert(tri.end(), t.begin(), t.end());
    std::vector<double> planes;
    for (const Plane& pl : c.planes) planes.insert(planes.end(), {pl.n.x + 0.0, pl.n.y + 0.0, pl.n.z + 0.0, pl.d + 0.0});
    nb::dict d;
    d["points"] = p.size();
    d["vertices"] = c.vertices().size();
    d["faces"] = triangles.size();
    d["planes"] = c.faceCount();
    d["triangles"] = triangles.size();
    d["volume"] = volume(c);
    d["area"] = area(c);
    d["tolerance"] = tol;
    d["max_outside_distance"] = outside;
    d["vertex_sources"] = array<uint32_t>(std::vector<uint32_t>(hull->source), {hull->source.size()});
    d["face_planes"] = array<double>(std::move(planes), {c.planes.size(), 4});
    nb::dict m;
    m["vertices"] = array<double>(std::move(corners), {c.vertices().size(), 3});
    m["triangles"] = array<uint32_t>(std::move(tri), {triangles.size(), 3});
    d["mesh"] = m;
    return d;
}

nb::dict masspropsArrays(const Rows3& vertices, const Index3& triangles, std::optional<double> density, std::optional<double> mass_total,
                   bool allow_open, int threads) {
    if (density && mass_total) throw Error(Errc::Usage, "density and mass: give one of them; the other follows from the volume");
    if (density && !(*density > 0 && std::isfinite(*density)))
        throw Error(Errc::Usage, "density " + std::to_string(*density) + ": not a positive number; give one");
    if (mass_total && !(*mass_total > 0 && std::isfinite(*mass_total)))
        throw Error(Errc::Usage, "mass " + std::to_string(*mass_total) + ": not a positive number; give one");
    const Mesh m = mesh(vertices, triangles);
    if (m.triangles.empty()) throw Error(Errc::InvalidInput, "triangles: none; mass properties need a closed surface");
    SolidSurface surface;
    SolidMass solid;
    {
        nb::gil_scoped_release release;
        const double tol = absoluteTolerance(bounds(m), kDefaultRelTol);
        const Weld weld = weldPositions(m.positions, tol, threads);
        surface = solidSurface(m.positions, m.triangles, weld, threads);
        solid = solidMassProperties(m.positions, m.triangles, 1.0, threads);
    }
    nb::list warnings;
    if (!surface.solid) {
        const std::string fact = "not a closed, consistently oriented surface (" + std::to_string(surface.edges.boundary_edges) +
                                 " boundary edges, " + std::to_string(surface.edges.nonmanifold_edges) + " non-manifold edges, " +
                                 std::to_string(surface.flipped_triangles) + " flipped triangles)";
        if (!allow_open)
            throw Error(Errc::Geometry, "the mesh is " + fact + "; mass properties need a solid: close it, or pass allow_open=True");
        warnings.append("the mesh is " + fact + "; computed anyway (allow_open): the result is not a solid's");
    }
    if (!solid.outward) warnings.append("the surface is inside-out (negative signed volume); properties are given with the orientation reversed");
    const double volume_1 = solid.properties.volume;
    const double rho = mass_total ? *mass_total / volume_1 : density.value_or(1.0);
    const MassProperties p = withDensity(solid.properties, rho);
    const PrincipalFrame frame = principalFrame(p.inertia);
    nb::dict d;
    d["volume"] = p.volume;
    d["area"] = p.area;
    d["density"] = p.density;
    d["mass"] = p.mass;
    d["center_of_mass"] = vec3(p.center_of_mass);
    d["inertia"] = mat3(p.inertia);
    d["covariance"] = mat3(p.covariance);
    d["principal_moments"] = vec3(frame.moments);
    nb::dict axes;
    axes["matrix"] = mat3(frame.axes);
    axes["quaternion"] = array<double>({frame.rotation.x, frame.rotation.y, frame.rotation.z, frame.rotation.w}, {4});
    d["principal_axes"] = axes;
    nb::dict facts;
    facts["closed"] = surface.edges.closed;
    facts["consistently_oriented"] = surface.edges.consistently_oriented;
    facts["boundary_edges"] = surface.edges.boundary_edges;
    facts["nonmanifold_edges"] = surface.edges.nonmanifold_edges;
    facts["flipped_triangles"] = surface.flipped_triangles;
    d["facts"] = facts;
    d["warnings"] = warnings;
    return d;
}

nb::dict raycastArrays(const Rows3& vertices, const Index3& triangles, const Rows3& origins, const Rows3& directions,
                 const std::string& query, int threads) {
    RayQuery q;
    if (query == "closest") q = RayQuery::Closest;
    else if (query == "any") q = RayQuery::Any;
    else if (query == "count") q = RayQuery::Count;
    else throw Error(Errc::Usage, "query \"" + query + "\": not a ray query; give closest, any or count");
    if (origins.shape(0) != directions.shape(0))
        throw Error(Errc::Usage, "origins and directions: " + std::to_string(origins.shape(0)) + " and " +
                                     std::to_string(directions.shape(0)) + " rows; give one direction a ray");
    const Mesh m = mesh(vertices, triangles);
    const std::vector<Vec3> o = points(origins, "origins"), dir = points(directions, "directions");
    std::vector<Ray> rays(o.size());
    for (size_t i = 0; i < rays.size(); ++i) {
        if (dir[i] == Vec3{0, 0, 0}) throw Error(Errc::InvalidInput, "directions: row " + std::to_string(i) + " is zero; give a direction");
        rays[i] = Ray{o[i], dir[i]};
    }
    const size_t n = rays.size();
    nb::dict d;
    if (q == RayQuery::Closest) {
        std::vector<uint8_t> hit(n, 0), front(n, 0);
        std::vector<double> t(n, INFINITY), point(3 * n, NAN), normal(3 * n, NAN), uv(2 * n, NAN);
        std::vector<int64_t> triangle(n, -1);
        size_t hits = 0;
        {
            nb::gil_scoped_release release;
            const RayTracer tracer(m.positions, m.triangles);
            const RayResults r = traceRays(tracer, rays, q, threads);
            hits = r.hits;
            for (size_t i = 0; i < n; ++i) {
                const std::optional<RayHit>& h = r.closest[i];
                if (!h) continue;
                const Vec3 p = rays[i].origin + rays[i].direction * h->t;
                hit[i] = 1, front[i] = h->front, t[i] = h->t, triangle[i] = h->triangle;
                for (int k = 0; k < 3; ++k) point[3 * i + k] = p[k], normal[3 * i + k] = h->normal[k];
                uv[2 * i] = h->u, uv[2 * i + 1] = h->v;
            }
        }
        // Booleans as uint8 (the package views them as bool): std::vector<bool> holds bits.
        auto as_bool = [](std::vector<uint8_t>&& v, size_t count) {
            return array<uint8_t>(std::move(v), {count});
        };
        d["hit"] = as_bool(std::move(hit), n);
        d["t"] = array<double>(std::move(t), {n});
        d["point"] = array<double>(std::move(point), {n, 3});
        d["triangle"] = array<int64_t>(std::move(triangle), {n});
        d["uv"] = array<double>(std::move(uv), {n, 2});
        d["normal"] = array<double>(std::move(normal), {n, 3});
        d["front"] = as_bool(std::move(front), n);
        d["hits"] = hits;
        return d;
    }
    std::vector<uint32_t> count;
    size_t hits = 0;
    {
        nb::gil_scoped_release release;
        const RayTracer tracer(m.positions, m.triangles);
        RayResults r = traceRays(tracer, rays, q, threads);
        count = std::move(r.count);
        hits = r.hits;
    }
    if (q == RayQuery::Any) {
        std::vector<uint8_t> hit(count.begin(), count.end());
        d["hit"] = array<uint8_t>(std::move(hit), {n});
    } else {
        d["count"] = array<uint32_t>(std::move(count), {n});
    }
    d["hits"] = hits;
    return d;
}

// Points inside or outside, as `solidkit inside` classifies them: the winding
// number (any mesh) or the ray test (closed meshes), on_surface within the
// surface tolerance (a fraction of the bounding-box diagonal).
nb::dict insideArrays(const Rows3& vertices, const Index3& triangles, const Rows3& query, const std::string& method,
                      double surface_tolerance, int threads) {
    if (method != "winding" && method != "ray") throw Error(Errc::Usage, "method \"" + method + "\": give winding or ray");
    if (!(surface_tolerance >= 0 && surface_tolerance <= 1))
        throw Error(Errc::Usage, "surface_tolerance " + std::to_string(surface_tolerance) + ": give a fraction from 0 to 1");
    const Mesh m = mesh(vertices, triangles);
    const std::vector<Vec3> p = points(query, "points");
    std::vector<uint8_t> inside(p.size()), on_surface(p.size());
    std::vector<double> winding(p.size());
    bool inward = false;
    {
        nb::gil_scoped_release release;
        const Aabb box = bounds(m);
        const SolidSurface surface = solidSurface(m, absoluteTolerance(box, kDefaultRelTol), threads);
        if (method == "ray" && !surface.solid)
            throw Error(Errc::Geometry, "the mesh is not a closed, consistently oriented surface; method \"ray\" needs "
                                        "one: use method \"winding\", which works on any mesh");
        inward = surface.inward;
        const WindingNumber number(m.positions, m.triangles);
        std::unique_ptr<RayTracer> tracer;
        if (method == "ray") tracer = std::make_unique<RayTracer>(m.positions, surface.welded);
        const std::vector<PointClass> v =
            classifyPoints(Containment{number, tracer.get(), surface.inward, absoluteTolerance(box, surface_tolerance)}, p, threads);
        for (size_t i = 0; i < v.size(); ++i) inside[i] = v[i].inside, winding[i] = v[i].winding, on_surface[i] = v[i].on_surface;
    }
    nb::dict d;
    d["inside"] = array<uint8_t>(std::move(inside), {p.size()});
    d["winding"] = array<double>(std::move(winding), {p.size()});
    d["on_surface"] = array<uint8_t>(std::move(on_surface), {p.size()});
    nb::list warnings;
    if (inward) warnings.append("the closed surface faces inward (negative signed volume); points are classified against it turned outward");
    d["warnings"] = warnings;
    return d;
}

}  // namespace

NB_MODULE(_solidkit, m) {
    m.doc() = "solidkit's core on NumPy arrays (docs/python.md); use the solidkit package, which wraps it";
    m.attr("__version__") = SOLIDKIT_VERSION;
    auto make = [&](const char* name, PyObject* base, int code) {
        PyObject* type = PyErr_NewException((std::string("solidkit.") + name).c_str(), base, nullptr);
        nb::handle(type).attr("exit_code") = code;
        m.attr(name) = nb::handle(type);
        return type;
    };
    g_error = make("Error", PyExc_RuntimeError, 1);
    g_usage = make("UsageError", g_error, 2);
    g_input = make("InputError", g_error, 3);
    g_geometry = make("GeometryError", g_error, 4);
    g_internal = make("InternalError", g_error, 70);
    nb::register_exception_translator([](const std::exception_ptr& p, void*) {
        try {
            std::rethrow_exception(p);
        } catch (const Error& e) {
            PyErr_SetString(classFor(e.code()), e.what());
        }
    });
    m.def("hull", &hullArrays, nb::arg("points"), nb::arg("tolerance") = kDefaultRelTol);
    m.def("massprops", &masspropsArrays, nb::arg("vertices"), nb::arg("triangles"), nb::arg("density") = nb::none(),
          nb::arg("mass") = nb::none(), nb::arg("allow_open") = false, nb::arg("threads") = 0);
    m.def("raycast", &raycastArrays, nb::arg("vertices"), nb::arg("triangles"), nb::arg("origins"), nb::arg("directions"),
          nb::arg("query") = "closest", nb::arg("threads") = 0);
    m.def("inside", &insideArrays, nb::arg("vertices"), nb::arg("triangles"), nb::arg("points"), nb::arg("method") = "winding",
          nb::arg("surface_tolerance") = kDefaultRelTol, nb::arg("threads") = 0);
}
