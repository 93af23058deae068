"""solidkit's core from Python, on NumPy arrays: no files, no processes.

Every function takes a mesh as ``(vertices, triangles)`` arrays or as a
``trimesh.Trimesh`` (anything with ``.vertices`` and ``.faces``), and returns a
dict with the field names of the command's JSON report (docs/python.md).
Errors are exceptions of the class of the command's exit code:
``UsageError`` (2), ``InputError`` (3), ``GeometryError`` (4),
``InternalError`` (70), all ``solidkit.Error``.
"""
from __future__ import annotations

import numpy as np

from . import _solidkit
from ._solidkit import Error, GeometryError, InputError, InternalError, UsageError

__version__ = _solidkit.__version__
__all__ = ["hull", "simplify_hull", "massprops", "check", "crop", "decompose", "raycast", "inside",
           "Error", "UsageError", "InputError", "GeometryError", "InternalError"]


def _rows3(a, what: str) -> np.ndarray:
    out = np.ascontiguousarray(a, dtype=np.float64)
    if out.ndim != 2 or out.shape[1] != 3:
        raise UsageError(f"{what}: an array of shape {out.shape}; give (n, 3)")
    return out


def _count(value, what: str, optional: bool = False):
    """A count the C++ side takes as an unsigned or an int: a non-negative integer (None where optional)."""
    if value is None and optional:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 0:
        raise UsageError(f"{what} {value!r}: not a count; give an integer 0 or more")
    return int(value)


def _fraction(value, what: str, high: float = 1.0) -> float:
    """A tolerance given as a fraction of the bounding-box diagonal, from 0 to `high` (the command's range)."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)) or not 0 <= value <= high:
        raise UsageError(f"{what} {value!r}: give a fraction of the bounding-box diagonal from 0 to {high:g}")
    return float(value)


def _planes(planes):
    """float64 (k, 4) rows n, d; one plane may be given as four numbers."""
    p = np.asarray(planes, dtype=np.float64)
    if p.ndim == 1 and p.size == 4:
        p = p.reshape(1, 4)
    if p.ndim != 2 or p.shape[1] != 4:
        raise UsageError(f"planes: an array of shape {p.shape}; give (k, 4): nx, ny, nz, d a row")
    return np.ascontiguousarray(p)


def _mesh(vertices, triangles):
    """(float64 (n, 3), uint32 (m, 3)) from arrays, or from a trimesh.Trimesh given as `vertices`."""
    if triangles is None:
        if not (hasattr(vertices, "vertices") and hasattr(vertices, "faces")):
            raise UsageError("mesh: no triangles; give (vertices, triangles) or a trimesh.Trimesh")
        vertices, triangles = vertices.vertices, vertices.faces
    v = _rows3(vertices, "vertices")
    t = np.asarray(triangles)
    if t.ndim != 2 or t.shape[1] != 3:
        raise UsageError(f"triangles: an array of shape {t.shape}; give (m, 3)")
    if t.size and (not np.issubdtype(t.dtype, np.integer) or t.min() < 0 or t.max() >= 2**32):
        raise InputError("triangles: indices that are not integers from 0 to 2^32 - 1; give vertex indices")
    return v, np.ascontiguousarray(t, dtype=np.uint32)


def hull(points, tolerance: float = 1e-9, *, threads: int = 0) -> dict:
    """The exact convex hull of `points` ((n, 3), or a mesh's vertices), as `solidkit hull --json` reports it,
    with the hull itself under "mesh" ({"vertices", "triangles"}). The same hull on any thread count."""
    if hasattr(points, "vertices"):
        points = points.vertices
    return _solidkit.hull(_rows3(points, "points"), _fraction(tolerance, "tolerance", 1e-3), _count(threads, "threads"))


def simplify_hull(points, *, max_vertices: int | None = None, max_planes: int | None = None,
                  max_faces_per_vertex: int | None = None, max_error: float | None = None, mode: str | None = None,
                  preset: str | None = None) -> dict:
    """A hull of `points` within a budget, as `solidkit simplify-hull --json` reports it: inner (corners are
    input points; the default) or outer (contains every point; the default for a plane budget alone);
    `max_error` a fraction of the bounding-box diagonal; `preset` "physx", "physx-gpu" or "jolt".
    The hull itself under "mesh" ({"vertices", "triangles"})."""
    if hasattr(points, "vertices"):
        points = points.vertices
    return _solidkit.simplify_hull(_rows3(points, "points"), _count(max_vertices, "max_vertices", True),
                                   _count(max_planes, "max_planes", True),
                                   _count(max_faces_per_vertex, "max_faces_per_vertex", True), max_error, mode, preset)


def massprops(vertices, triangles=None, *, density: float | None = None, mass: float | None = None,
              allow_open: bool = False, weld_tolerance: float = 1e-9, threads: int = 0) -> dict:
    """Volume, centre of mass, inertia and principal axes of a closed mesh, as `solidkit massprops` reports them."""
    v, t = _mesh(vertices, triangles)
    return _solidkit.massprops(v, t, density, mass, allow_open, _fraction(weld_tolerance, "weld_tolerance"),
                               _count(threads, "threads"))


def check(vertices, triangles=None, *, require: str = "solid", max_examples: int = 10, self_intersections: bool = True,
          weld_tolerance: float = 1e-9, threads: int = 0) -> dict:
    """Is the mesh a solid? `solidkit check`'s report: every finding counted and located ("checks"),
    "components", "verdicts", "solid", and "passed" (every property of `require` holds). It raises nothing
    for a mesh that fails: read "passed"."""
    v, t = _mesh(vertices, triangles)
    return _solidkit.check(v, t, require, _count(max_examples, "max_examples"), self_intersections,
                           _fraction(weld_tolerance, "weld_tolerance"), _count(threads, "threads"))


def _convex(c):
    """(points, triangles or None) of a convex given as points, (points, triangles) or a trimesh.Trimesh."""
    if c is None:
        return None, None
    if hasattr(c, "vertices") and hasattr(c, "faces"):
        return _mesh(c, None)
    if isinstance(c, tuple) and len(c) == 2:
        return _mesh(*c)
    return _rows3(c, "convex"), None


def crop(vertices, triangles=None, *, planes=None, box=None, with_convex=None, subtract=None, keep: str = "below",
         allow_open: bool = False, quantize: int = 0, weld_tolerance: float = 1e-9, threads: int = 0) -> dict:
    """Cut a closed mesh with closed caps, as `solidkit crop --json` reports it: by `planes` ((k, 4): keep
    n·x + d <= 0), a `box` ((2, 3): low and high corners), the hull of `with_convex` (points, (points,
    triangles) or a trimesh.Trimesh), or `subtract` a convex (the rest as closed pieces). `keep`: below,
    above or both. The pieces under "mesh": "vertices", "triangles", "triangle_parts" (each triangle's index
    into "part_names": "below", "below.cap", "above", ...)."""
    v, t = _mesh(vertices, triangles)
    if with_convex is not None and subtract is not None:
        raise UsageError("with_convex and subtract: give one of them")
    p = None if planes is None else _planes(planes)
    b = None if box is None else _rows3(np.asarray(box, dtype=np.float64).reshape(-1, 3), "box")
    cp, ct = _convex(subtract if subtract is not None else with_convex)
    return _solidkit.crop(v, t, p, b, cp, ct, subtract is not None, keep, allow_open, _count(quantize, "quantize"),
                          _fraction(weld_tolerance, "weld_tolerance"), _count(threads, "threads"))


def decompose(vertices, triangles=None, *, concavity: float = 0.05, concavity_abs: float | None = None,
              max_hulls: int = 0, max_vertices_per_hull: int | None = None, preset: str | None = None,
              preprocess: str = "auto", weld_tolerance: float = 1e-9, threads: int = 0) -> dict:
    """Approximate convex decomposition, as `solidkit decompose --json` reports it; each entry of "hulls"
    carries its hull under "mesh" ({"vertices", "triangles"}) beside its "corners" and "hull_planes"."""
    v, t = _mesh(vertices, triangles)
    return _solidkit.decompose(v, t, concavity, concavity_abs, _count(max_hulls, "max_hulls"),
                               _count(max_vertices_per_hull, "max_vertices_per_hull", True), preset, preprocess,
                               _fraction(weld_tolerance, "weld_tolerance"), _count(threads, "threads"))


def raycast(vertices, triangles=None, origins=None, directions=None, *, query: str = "closest", threads: int = 0) -> dict:
    """Rays against a mesh: per ray "hit", "t", "point", "triangle", "uv", "normal", "front" (query="closest"),
    "hit" ("any") or "count" ("count"); "hits", the rays that hit anything. A miss has t = inf, triangle -1."""
    if hasattr(vertices, "faces") and directions is None:
        origins, directions, triangles = triangles, origins, None  # raycast(trimesh, origins, directions)
    if origins is None or directions is None:
        raise UsageError("raycast: origins and directions are missing; give both, (n, 3) each")
    v, t = _mesh(vertices, triangles)
    r = _solidkit.raycast(v, t, _rows3(origins, "origins"), _rows3(directions, "directions"), query,
                          _count(threads, "threads"))
    for key in ("hit", "front"):
        if key in r:
            r[key] = r[key].view(np.bool_)
    return r


def inside(vertices, triangles=None, points=None, *, method: str = "winding", surface_tolerance: float = 1e-9,
           threads: int = 0) -> dict:
    """Points inside or outside a mesh, as `solidkit inside` classifies them: per point "inside" (bool),
    "winding" and "on_surface" (bool, within surface_tolerance of the bounding-box diagonal); "warnings"."""
    if hasattr(vertices, "faces") and points is None:
        points, triangles = triangles, None  # inside(trimesh, points)
    if points is None:
        raise UsageError("inside: no points; give them, (n, 3)")
    v, t = _mesh(vertices, triangles)
    r = _solidkit.inside(v, t, _rows3(points, "points"), method, surface_tolerance, _count(threads, "threads"))
    for key in ("inside", "on_surface"):
        r[key] = r[key].view(np.bool_)
    return r
