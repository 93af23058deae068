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
__all__ = ["hull", "massprops", "raycast", "inside", "Error", "UsageError", "InputError", "GeometryError", "InternalError"]


def _rows3(a, what: str) -> np.ndarray:
    out = np.ascontiguousarray(a, dtype=np.float64)
    if out.ndim != 2 or out.shape[1] != 3:
        raise UsageError(f"{what}: an array of shape {out.shape}; give (n, 3)")
    return out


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


def hull(points, tolerance: float = 1e-9) -> dict:
    """The exact convex hull of `points` ((n, 3), or a mesh's vertices), as `solidkit hull --json` reports it,
    with the hull itself under "mesh" ({"vertices", "triangles"})."""
    if hasattr(points, "vertices"):
        points = points.vertices
    return _solidkit.hull(_rows3(points, "points"), tolerance)


def massprops(vertices, triangles=None, *, density: float | None = None, mass: float | None = None,
              allow_open: bool = False, threads: int = 0) -> dict:
    """Volume, centre of mass, inertia and principal axes of a closed mesh, as `solidkit massprops` reports them."""
    v, t = _mesh(vertices, triangles)
    return _solidkit.massprops(v, t, density, mass, allow_open, threads)


def raycast(vertices, triangles=None, origins=None, directions=None, *, query: str = "closest", threads: int = 0) -> dict:
    """Rays against a mesh: per ray "hit", "t", "point", "triangle", "uv", "normal", "front" (query="closest"),
    "hit" ("any") or "count" ("count"); "hits", the rays that hit anything. A miss has t = inf, triangle -1."""
    if hasattr(vertices, "faces") and directions is None:
        origins, directions, triangles = triangles, origins, None  # raycast(trimesh, origins, directions)
    if origins is None or directions is None:
        raise UsageError("raycast: origins and directions are missing; give both, (n, 3) each")
    v, t = _mesh(vertices, triangles)
    r = _solidkit.raycast(v, t, _rows3(origins, "origins"), _rows3(directions, "directions"), query, threads)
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
    r = _solidkit.inside(v, t, _rows3(points, "points"), method, surface_tolerance, threads)
    for key in ("inside", "on_surface"):
        r[key] = r[key].view(np.bool_)
    return r
