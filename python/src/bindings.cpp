// solidkit._solidkit: the core on NumPy arrays, without files or processes
// (docs/python.md). Each function takes float64 (n, 3) positions and uint32
// (m, 3) triangles (the Python package converts what it is given, a
// trimesh.Trimesh included), checks them as the readers check a file
// (finite coordinates in the exact predicates' range, indices in range),
// releases the GIL for the work, and returns the command's JSON report as a
// dict: the same code builds it for both (src/ops), so the field names are
// the same by construction. Arrays of numbers come back as NumPy arrays, and
// meshes as {"vertices": (n, 3) float64, "triangles": (m, 3) uint32}.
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
#include "core/base/parallel.h"
#include "core/base/tolerance.h"
#include "core/check/solid_surface.h"
#include "core/convex/convex.h"
#include "core/convex/hull.h"
#include "core/mesh/topology.h"
#include "core/query/batch.h"
#include "core/query/raycast.h"
#include "core/query/winding.h"
#include "ops/check.h"
#include "ops/crop.h"
#include "ops/decompose.h"
#include "ops/hull.h"
#include "ops/massprops.h"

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

// The rows as points, checked as the readers check a file's coordinates. On
// `threads` (rays and queries come by the million): each chunk notes its
// first bad row, and the first of all is reported, as one thread would.
std::vector<Vec3> points(const Rows3& a, const char* what, int threads = 1) {
    std::vector<Vec3> out(a.shape(0));
    const double* d = a.data();
    constexpr size_t kChunk = 1 << 16;
    std::vector<size_t> first_bad((out.size() + kChunk - 1) / kChunk, SIZE_MAX);
    parallelChunks(out.size(), kChunk, threads, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            out[i] = {d[3 * i], d[3 * i + 1], d[3 * i + 2]};
            if (first_bad[begin / kChunk] == SIZE_MAX &&
                !(inCoordinateRange(out[i].x) && inCoordinateRange(out[i].y) && inCoordinateRange(out[i].z)))
                first_bad[begin / kChunk] = i;
        }
    });
    for (size_t i : first_bad) {
        if (i == SIZE_MAX) continue;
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

// A number array of JSON (every element a number, or every element an array
// of the same length of numbers): its shape (1 or 2 dimensions) and whether
// every number is an integer; nullopt for anything else (empty included).
struct NumberArray {
    std::vector<size_t> shape;
    bool integers = true;
};

std::optional<NumberArray> numberArray(const io::Json& a) {
    if (a.empty()) return std::nullopt;
    NumberArray out;
    auto visit = [&out](const io::Json& x) {
        if (!x.is_number()) return false;
        out.integers = out.integers && !x.is_number_float();
        return true;
    };
    if (a.front().is_array()) {
        const size_t cols = a.front().size();
        if (cols == 0) return std::nullopt;
        for (const io::Json& row : a) {
            if (!row.is_array() || row.size() != cols) return std::nullopt;
            for (const io::Json& x : row)
                if (!visit(x)) return std::nullopt;
        }
        out.shape = {a.size(), cols};
    } else {
        for (const io::Json& x : a)
            if (!visit(x)) return std::nullopt;
        out.shape = {a.size()};
    }
    return out;
}

template <class T>
nb::object numbers(const io::Json& a, const NumberArray& shape) {
    std::vector<T> values;
    auto take = [&values](const io::Json& x) { values.push_back(x.get<T>()); };
    for (const io::Json& x : a) {
        if (x.is_array()) {
            for (const io::Json& y : x) take(y);
        } else {
            take(x);
        }
    }
    if (shape.shape.size() == 1) return nb::cast(array<T>(std::move(values), {shape.shape[0]}));
    return nb::cast(array<T>(std::move(values), {shape.shape[0], shape.shape[1]}));
}

// A report as Python objects: objects as dicts (in the report's order),
// arrays of numbers as NumPy arrays (int64 where every number is an
// integer, else float64), other arrays as lists, null as None.
nb::object toPython(const io::Json& j) {
    switch (j.type()) {
        case io::Json::value_t::object: {
            nb::dict d;
            for (auto it = j.begin(); it != j.end(); ++it) d[nb::str(it.key().c_str(), it.key().size())] = toPython(it.value());
            return d;
        }
        case io::Json::value_t::array: {
            if (const std::optional<NumberArray> shape = numberArray(j))
                return shape->integers ? numbers<int64_t>(j, *shape) : numbers<double>(j, *shape);
            nb::list l;
            for (const io::Json& x : j) l.append(toPython(x));
            return l;
        }
        case io::Json::value_t::string: {
            const std::string& text = j.get_ref<const std::string&>();
            return nb::str(text.c_str(), text.size());
        }
        case io::Json::value_t::boolean: return nb::bool_(j.get<bool>());
        case io::Json::value_t::number_integer: return nb::int_(j.get<int64_t>());
        case io::Json::value_t::number_unsigned: return nb::int_(j.get<uint64_t>());
        case io::Json::value_t::number_float: return nb::float_(j.get<double>());
        default: return nb::none();
    }
}

nb::list warningsList(const std::vector<std::string>& warnings) {
    nb::list out;
    for (const std::string& w : warnings) out.append(w);
    return out;
}

// {"vertices": (n, 3) float64, "triangles": (m, 3) uint32}.
nb::dict meshArrays(std::span<const Vec3> positions, std::span<const Triangle> triangles) {
    std::vector<double> corners;
    corners.reserve(3 * positions.size());
    for (const Vec3& v : positions) corners.insert(corners.end(), {v.x, v.y, v.z});
    std::vector<uint32_t> tri;
    tri.reserve(3 * triangles.size());
    for (const Triangle& t : triangles) tri.insert(tri.end(), t.begin(), t.end());
    nb::dict m;
    m["vertices"] = array<double>(std::move(corners), {positions.size(), 3});
    m["triangles"] = array<uint32_t>(std::move(tri), {triangles.size(), 3});
    return m;
}

nb::dict convexArrays(const ConvexPolyhedron& c) { return meshArrays(c.vertices(), triangulateFaces(c.boundary)); }

nb::dict hullArrays(const Rows3& input, double tolerance, int threads) {
    const std::vector<Vec3> p = points(input, "points", threads);
    std::optional<VerifiedHull> hull;
    io::Json report;
    {
        nb::gil_scoped_release release;
        hull = verifiedHull(p, HullOptions{tolerance, threads});
        report = ops::hullReport(*hull, p.size(), false, true);
    }
    nb::dict d = nb::cast<nb::dict>(toPython(report));
    d["mesh"] = convexArrays(hull->hull.polyhedron);
    return d;
}

nb::dict simplifyHullArrays(const Rows3& input, std::optional<size_t> max_vertices, std::optional<size_t> max_planes,
                            std::optional<size_t> max_faces_per_vertex, std::optional<double> max_error,
                            std::optional<std::string> mode, std::optional<std::string> preset) {
    ops::SimplifyRequest request;
    request.max_vertices = max_vertices;
    request.max_planes = max_planes;
    request.max_faces_per_vertex = max_faces_per_vertex;
    request.max_error_rel = max_error;
    request.mode = mode.value_or("");
    request.preset = preset.value_or("");
    request.details = true;
    request.caller = ops::Caller::Python;
    ops::simplifyPlan(request);
    const std::vector<Vec3> p = points(input, "points");
    std::optional<ops::SimplifyResult> result;
    {
        nb::gil_scoped_release release;
        result = ops::simplifyHullOf(p, request);
    }
    nb::dict d = nb::cast<nb::dict>(toPython(result->report));
    d["mesh"] = convexArrays(result->result.polyhedron);
    return d;
}

nb::dict masspropsArrays(const Rows3& vertices, const Index3& triangles, std::optional<double> density, std::optional<double> mass_total,
                         bool allow_open, double weld_tolerance, int threads) {
    ops::MassRequest request;
    request.density = density;
    request.mass = mass_total;
    request.allow_open = allow_open;
    request.weld_rel = weld_tolerance;
    request.threads = threads;
    request.caller = ops::Caller::Python;
    const Mesh m = mesh(vertices, triangles);
    std::optional<ops::MassResult> result;
    {
        nb::gil_scoped_release release;
        result = ops::massPropertiesOf(m, request);
    }
    nb::dict d = nb::cast<nb::dict>(toPython(result->report));
    d["warnings"] = warningsList(result->warnings);
    return d;
}

nb::dict checkArrays(const Rows3& vertices, const Index3& triangles, const std::string& require, size_t max_examples,
                     bool self_intersections, double weld_tolerance, int threads) {
    ops::CheckRequest request;
    request.require = require;
    request.max_examples = max_examples;
    request.self_intersections = self_intersections;
    request.weld_rel = weld_tolerance;
    request.threads = threads;
    request.caller = ops::Caller::Python;
    ops::requiredProperties(request);
    const Mesh m = mesh(vertices, triangles);
    io::Json report;
    {
        nb::gil_scoped_release release;
        report = ops::checkMesh(m, request).report;
    }
    return nb::cast<nb::dict>(toPython(report));
}

using Planes = nb::ndarray<const double, nb::shape<-1, 4>, nb::c_contig, nb::device::cpu>;

nb::dict cropArrays(const Rows3& vertices, const Index3& triangles, std::optional<Planes> planes, std::optional<Rows3> box,
                    std::optional<Rows3> convex_points, std::optional<Index3> convex_triangles, bool subtract,
                    const std::string& keep, bool allow_open, int quantize, double weld_tolerance, int threads) {
    ops::CropRequest request;
    if (planes) {
        const double* v = planes->data();
        for (size_t i = 0; i < planes->shape(0); ++i) {
            const Plane p{{v[4 * i], v[4 * i + 1], v[4 * i + 2]}, v[4 * i + 3]};
            for (double x : {p.n.x, p.n.y, p.n.z, p.d})
                if (!std::isfinite(x)) throw Error(Errc::Usage, "planes: row " + std::to_string(i) + " is not finite; give finite nx, ny, nz, d");
            if (p.n == Vec3{0, 0, 0}) throw Error(Errc::Usage, "planes: row " + std::to_string(i) + " has a zero normal; give a nonzero nx, ny, nz");
            request.planes.push_back(p);
        }
    }
    if (box) {
        if (box->shape(0) != 2) throw Error(Errc::Usage, "box: " + std::to_string(box->shape(0)) + " rows; give (2, 3): the low corner, the high one");
        const std::vector<Vec3> corners = points(*box, "box");
        const std::vector<Plane> six = ops::boxPlanes(corners[0], corners[1], ops::Caller::Python);
        request.planes.insert(request.planes.end(), six.begin(), six.end());
    }
    std::vector<std::string> warnings;
    if (convex_points) {
        if (subtract && (planes || box))
            throw Error(Errc::Usage, "subtract: removes a convex and does not combine with planes or box; subtract first, then crop the result");
        Mesh convex;
        convex.positions = points(*convex_points, subtract ? "subtract" : "with_convex");
        if (convex_triangles) convex = mesh(*convex_points, *convex_triangles);
        const std::vector<Plane> hull = ops::convexPlanes(convex, subtract ? "subtract" : "with_convex", warnings);
        request.planes.insert(request.planes.end(), hull.begin(), hull.end());
    }
    if (request.planes.empty()) throw Error(Errc::Usage, "crop: nothing to cut by; give planes, box, with_convex or subtract");
    request.keep = keep;
    request.subtract = subtract;
    request.allow_open = allow_open;
    request.quantize = quantize;
    if (quantize < 0 || quantize > 5) throw Error(Errc::Usage, "quantize " + std::to_string(quantize) + ": give 0 (planes as given) or 1 to 5");
    request.weld_rel = weld_tolerance;
    request.details = true;
    request.threads = threads;
    request.caller = ops::Caller::Python;
    Mesh m = mesh(vertices, triangles);
    std::optional<ops::CropResult> result;
    {
        nb::gil_scoped_release release;
        result = ops::cropMesh(std::move(m), request);
    }
    warnings.insert(warnings.end(), result->warnings.begin(), result->warnings.end());
    nb::dict d = nb::cast<nb::dict>(toPython(result->report));
    const Mesh& out = result->output;
    nb::dict arrays = meshArrays(out.positions, out.triangles);
    std::vector<uint32_t> parts(out.triangle_parts);
    arrays["triangle_parts"] = array<uint32_t>(std::move(parts), {out.triangles.size()});
    nb::list names;
    for (const Part& p : out.parts) names.append(p.name);
    arrays["part_names"] = names;
    d["mesh"] = arrays;
    d["warnings"] = warningsList(warnings);
    return d;
}

nb::dict decomposeArrays(const Rows3& vertices, const Index3& triangles, double concavity, std::optional<double> concavity_abs,
                         size_t max_hulls, std::optional<size_t> max_vertices_per_hull, std::optional<std::string> preset,
                         const std::string& preprocess, double weld_tolerance, int threads) {
    ops::DecomposeRequest request;
    request.concavity = concavity;
    request.concavity_abs = concavity_abs;
    request.max_hulls = max_hulls;
    request.max_vertices_per_hull = max_vertices_per_hull;
    request.preset = preset.value_or("");
    request.preprocess = preprocess;
    request.weld_rel = weld_tolerance;
    request.details = true;
    request.threads = threads;
    request.caller = ops::Caller::Python;
    ops::decomposeBudget(request);
    const Mesh m = mesh(vertices, triangles);
    std::optional<ops::DecomposeResult> result;
    {
        nb::gil_scoped_release release;
        result = ops::decomposeMesh(m, request);
    }
    nb::dict d = nb::cast<nb::dict>(toPython(result->report));
    nb::list hulls = nb::cast<nb::list>(d["hulls"]);
    for (size_t i = 0; i < result->hulls.size(); ++i) nb::cast<nb::dict>(hulls[i])["mesh"] = convexArrays(result->hulls[i]);
    d["warnings"] = warningsList(result->warnings);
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
    const std::vector<Vec3> o = points(origins, "origins", threads), dir = points(directions, "directions", threads);
    std::vector<Ray> rays(o.size());
    parallelChunks(rays.size(), 1 << 16, threads, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) rays[i] = Ray{o[i], dir[i]};
    });
    for (size_t i = 0; i < rays.size(); ++i)
        if (dir[i] == Vec3{0, 0, 0}) throw Error(Errc::InvalidInput, "directions: row " + std::to_string(i) + " is zero; give a direction");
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
            parallelChunks(n, 1 << 16, threads, [&](size_t begin, size_t end) {
                for (size_t i = begin; i < end; ++i) {
                    const std::optional<RayHit>& h = r.closest[i];
                    if (!h) continue;
                    const Vec3 p = rays[i].origin + rays[i].direction * h->t;
                    hit[i] = 1, front[i] = h->front, t[i] = h->t, triangle[i] = h->triangle;
                    for (int k = 0; k < 3; ++k) point[3 * i + k] = p[k], normal[3 * i + k] = h->normal[k];
                    uv[2 * i] = h->u, uv[2 * i + 1] = h->v;
                }
            });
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
    const std::vector<Vec3> p = points(query, "points", threads);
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
    m.def("hull", &hullArrays, nb::arg("points"), nb::arg("tolerance") = kDefaultRelTol, nb::arg("threads") = 0);
    m.def("simplify_hull", &simplifyHullArrays, nb::arg("points"), nb::arg("max_vertices") = nb::none(),
          nb::arg("max_planes") = nb::none(), nb::arg("max_faces_per_vertex") = nb::none(), nb::arg("max_error") = nb::none(),
          nb::arg("mode") = nb::none(), nb::arg("preset") = nb::none());
    m.def("massprops", &masspropsArrays, nb::arg("vertices"), nb::arg("triangles"), nb::arg("density") = nb::none(),
          nb::arg("mass") = nb::none(), nb::arg("allow_open") = false, nb::arg("weld_tolerance") = kDefaultRelTol,
          nb::arg("threads") = 0);
    m.def("check", &checkArrays, nb::arg("vertices"), nb::arg("triangles"), nb::arg("require") = "solid",
          nb::arg("max_examples") = 10, nb::arg("self_intersections") = true, nb::arg("weld_tolerance") = kDefaultRelTol,
          nb::arg("threads") = 0);
    m.def("crop", &cropArrays, nb::arg("vertices"), nb::arg("triangles"), nb::arg("planes") = nb::none(), nb::arg("box") = nb::none(),
          nb::arg("convex_points") = nb::none(), nb::arg("convex_triangles") = nb::none(), nb::arg("subtract") = false,
          nb::arg("keep") = "below", nb::arg("allow_open") = false, nb::arg("quantize") = 0,
          nb::arg("weld_tolerance") = kDefaultRelTol, nb::arg("threads") = 0);
    m.def("decompose", &decomposeArrays, nb::arg("vertices"), nb::arg("triangles"), nb::arg("concavity") = 0.05,
          nb::arg("concavity_abs") = nb::none(), nb::arg("max_hulls") = 0, nb::arg("max_vertices_per_hull") = nb::none(),
          nb::arg("preset") = nb::none(), nb::arg("preprocess") = "auto", nb::arg("weld_tolerance") = kDefaultRelTol,
          nb::arg("threads") = 0);
    m.def("raycast", &raycastArrays, nb::arg("vertices"), nb::arg("triangles"), nb::arg("origins"), nb::arg("directions"),
          nb::arg("query") = "closest", nb::arg("threads") = 0);
    m.def("inside", &insideArrays, nb::arg("vertices"), nb::arg("triangles"), nb::arg("points"), nb::arg("method") = "winding",
          nb::arg("surface_tolerance") = kDefaultRelTol, nb::arg("threads") = 0);
}
