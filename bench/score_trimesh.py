#!/usr/bin/env python3
"""An independent `solidkit score`: the same formulas (docs/score.md), other code.

    score_trimesh.py MESH HULLS [--seed S] [--concavity-unit U]

Reads MESH (any format trimesh reads) and HULLS (an OBJ with one `o`/`g` per
hull, parsed here; a glTF/GLB, one hull per node through trimesh's scene; or a
folder, one hull per mesh file sorted by name) and prints one JSON object
with the fields `solidkit score` prints: hull_count, total_vertices,
concavity (CoACD's, in its unit: half MESH's longest bounding-box side),
hausdorff_hulls_to_mesh, hausdorff_mesh_to_hulls (over the diagonal),
coverage, volume_outside (+ _rel), overlap (+ _rel), and per hull vertices,
planes, volume, part_volume, concavity.

Independent of solidkit on every step: hulls by scipy's Qhull; the part of the
mesh inside a hull by Manifold's boolean (trimesh.boolean.intersection); the
samples by trimesh.sample.sample_surface (random, seeded: not solidkit's
stratified hash); distances by trimesh.proximity.closest_point; inside the
mesh by trimesh's contains (rays); pairwise overlaps by scipy's
HalfspaceIntersection. Sample counts are CoACD's (max(1000, 2000 area) in its
frame, capped at 65536 as solidkit caps them), so the two agree to the
sampling noise, not to the digit.
"""
import argparse
import json
import os
import sys

import numpy as np
import trimesh
from scipy.optimize import linprog
from scipy.spatial import ConvexHull, HalfspaceIntersection

K = 0.3
MAX_SAMPLES = 1 << 16


def sample_count(area, unit):
    wanted = 2000 * area / (unit * unit)
    return int(min(max(wanted, 1000), MAX_SAMPLES))


def obj_parts(path):
    """(name, vertices) per `o`/`g` group of an OBJ that has faces."""
    verts, groups, current = [], {}, None
    order = []
    for line in open(path, encoding="utf-8", errors="replace"):
        w = line.split()
        if not w:
            continue
        if w[0] == "v":
            verts.append([float(x) for x in w[1:4]])
        elif w[0] in ("o", "g"):
            current = " ".join(w[1:])
        elif w[0] == "f":
            idx = []
            for c in w[1:]:
                i = int(c.split("/")[0])
                idx.append(i - 1 if i > 0 else len(verts) + i)
            if current not in groups:
                groups[current] = set()
                order.append(current)
            groups[current].update(idx)
    V = np.asarray(verts, np.float64)
    return [(name if name is not None else f"part{k}", V[sorted(groups[name])]) for k, name in enumerate(order)]


def scene_parts(path):
    loaded = trimesh.load(path, process=False)
    if isinstance(loaded, trimesh.Trimesh):
        return [("part0", np.asarray(loaded.vertices))]
    out = []
    for node in loaded.graph.nodes_geometry:
        transform, geom = loaded.graph[node]
        m = loaded.geometry[geom]
        v = trimesh.transform_points(np.asarray(m.vertices), transform)
        out.append((node, v))
    return out


def read_hulls(path):
    if os.path.isdir(path):
        files = sorted(f for f in os.listdir(path) if os.path.splitext(f)[1].lower() in
                       (".obj", ".off", ".ply", ".stl", ".gltf", ".glb"))
        return [(f, np.vstack([v for _, v in read_hulls(os.path.join(path, f))])) for f in files]
    if path.lower().endswith(".obj"):
        return obj_parts(path)
    return scene_parts(path)


class Hull:
    def __init__(self, name, points):
        self.name = name
        q = ConvexHull(points)
        self.points = points[q.vertices]
        self.volume = q.volume
        self.eq = q.equations  # outward unit normals, offsets: n.x + d <= 0 inside
        self.mesh = trimesh.Trimesh(points, q.simplices, process=True)
        trimesh.repair.fix_normals(self.mesh)
        # Distinct planes: Qhull's facets are triangles; coplanar ones share an equation.
        self.planes = len(np.unique(np.round(self.eq / max(np.abs(self.eq).max(), 1e-300), 9), axis=0))
        self.lo, self.hi = self.points.min(0), self.points.max(0)


def distances(mesh, points, batch=2000):
    """Unsigned distance to the surface, in batches (closest_point's candidate
    arrays grow with points x nearby triangles)."""
    out = np.zeros(len(points))
    for i in range(0, len(points), batch):
        out[i:i + batch] = trimesh.proximity.closest_point(mesh, points[i:i + batch])[1]
    return out


def concavity(part, hull, unit, rng):
    """CoACD's measure of the part against its hull (mesh units)."""
    vol_term = K * np.cbrt(3 * abs(hull.volume - part.volume) / (4 * np.pi))
    if len(part.faces) == 0:
        return 0.0
    a = trimesh.sample.sample_surface(part, sample_count(part.area, unit), seed=int(rng.integers(1 << 31)))[0]
    b = trimesh.sample.sample_surface(hull.mesh, sample_count(hull.mesh.area, unit), seed=int(rng.integers(1 << 31)))[0]
    hb = max(distances(hull.mesh, a).max(), distances(part, b).max())
    return max(hb, vol_term)


def interior_point(A, b):
    """Chebyshev centre of {x: A x <= b} (A rows unit), and its radius."""
    res = linprog(np.r_[0, 0, 0, -1], A_ub=np.c_[A, np.ones(len(A))], b_ub=b, bounds=[(None, None)] * 3 + [(0, None)])
    if not res.success:
        return None, 0.0
    return res.x[:3], res.x[3]


def overlap_volume(h1, h2, scale):
    if np.any(h1.hi < h2.lo) or np.any(h2.hi < h1.lo):
        return 0.0
    eq = np.vstack([h1.eq, h2.eq])
    centre, r = interior_point(eq[:, :3], -eq[:, 3])
    if centre is None or r <= 1e-9 * scale:
        return 0.0
    hs = HalfspaceIntersection(eq, centre)
    try:
        return ConvexHull(hs.intersections).volume
    except Exception:
        return 0.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("mesh")
    ap.add_argument("hulls")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--concavity-unit", type=float)
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)

    mesh = trimesh.load(a.mesh, process=False, force="mesh")
    mesh.merge_vertices()
    if mesh.volume < 0:
        mesh.invert()
    lo, hi = mesh.bounds
    diag = float(np.linalg.norm(hi - lo))
    unit = a.concavity_unit or float((hi - lo).max() / 2)
    tol = 1e-9 * diag
    hulls = [Hull(n, v) for n, v in read_hulls(a.hulls) if len(v) >= 4]
    if not hulls:
        sys.exit("score_trimesh: no hulls")

    per, outside = [], 0.0
    for h in hulls:
        part = trimesh.boolean.intersection([mesh, h.mesh], engine="manifold")
        c = concavity(part, h, unit, rng)
        outside += h.volume - part.volume
        per.append({"name": h.name, "vertices": len(h.points), "planes": h.planes, "volume": h.volume,
                    "part_volume": float(part.volume), "concavity": c / unit})

    # The mesh's surface samples against the union of the hulls.
    s = trimesh.sample.sample_surface(mesh, sample_count(mesh.area, unit), seed=int(rng.integers(1 << 31)))[0]
    above = np.full(len(s), np.inf)
    for h in hulls:
        above = np.minimum(above, (s @ h.eq[:, :3].T + h.eq[:, 3]).max(1))
    covered = above <= tol
    # Within the tolerance of a hull's planes: on it (0); beyond it, the
    # nearest hull's surface.
    d = np.where(covered, 0.0, np.inf)
    todo = np.nonzero(~covered)[0]
    for h in hulls:
        if len(todo):
            d[todo] = np.minimum(d[todo], distances(h.mesh, s[todo]))

    # The hulls' boundaries (corners and face samples) against the mesh solid.
    pts = [np.vstack([h.points, trimesh.sample.sample_surface(h.mesh, sample_count(h.mesh.area, unit),
                                                              seed=int(rng.integers(1 << 31)))[0]]) for h in hulls]
    pts = np.vstack(pts)
    dist = distances(mesh, pts)
    far = dist > 1e-9 * diag
    inside = np.zeros(len(pts), bool)
    idx = np.nonzero(far)[0]
    for i in range(0, len(idx), 20000):
        inside[idx[i:i + 20000]] = mesh.contains(pts[idx[i:i + 20000]])
    to_mesh = float(np.where(inside, 0.0, dist).max())

    overlap = 0.0
    for i in range(len(hulls)):
        for j in range(i + 1, len(hulls)):
            overlap += overlap_volume(hulls[i], hulls[j], diag)

    vol = float(mesh.volume)
    print(json.dumps({
        "tool": "trimesh", "unit": unit, "diagonal": diag, "mesh_volume": vol,
        "hull_count": len(hulls), "total_vertices": int(sum(len(h.points) for h in hulls)),
        "concavity": max(p["concavity"] for p in per),
        "hausdorff_hulls_to_mesh": to_mesh / diag,
        "hausdorff_mesh_to_hulls": float(d.max()) / diag,
        "coverage": float(covered.mean()), "samples": int(len(s)),
        "volume_outside": outside, "volume_outside_rel": outside / vol,
        "overlap": overlap, "overlap_rel": overlap / vol,
        "hulls": per,
    }))


if __name__ == "__main__":
    main()
