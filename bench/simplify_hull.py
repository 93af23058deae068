"""Budgeted single hulls: solidkit simplify-hull (inner and outer) against CoACD
and V-HACD each asked for one hull with a vertex cap, on the same inputs, in
one run (bench/simplify_hull.sh drives it).

usage: PYTHON simplify_hull.py SOLIDKIT SCRATCH MESH.obj... [--budgets 8,16,32,64]

Each MESH.obj (written by `solidkit convert`, so every tool reads the same
numbers) is hulled at each budget N by:
  solidkit_inner  `solidkit simplify-hull MESH -o OUT --max-vertices N` (whole process timed)
  solidkit_outer  the same with --mode outer
  coacd           coacd.run_coacd(threshold=1.0, max_convex_hull=1, max_ch_vertex=N,
                  decimate=True): one hull (threshold 1.0 is the largest concavity
                  allowed, so CoACD does not split), vertices capped by its decimation
  vhacd           vhacdx.compute_vhacd(maxConvexHulls=1, maxNumVerticesPerCH=N)
(peers timed in-process around the call). Metrics, the same code for every tool,
relative to the input's bounding-box diagonal, against the input's convex hull H
(the best any convex hull can do) and the result R (the hull of its vertices):
  left_out  max distance of an input vertex outside R (0: R contains the input)
  beyond    max distance of R outside H (reached at a corner of R)
  error     max(left_out, beyond): the Hausdorff distance between R and H
A result that is flat or empty (no 3D hull) is recorded as failed, error inf.
Prints JSON lines; no time or error is asserted.
"""
import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np


def log(msg):
    print(f"simplify_hull: {msg}", file=sys.stderr, flush=True)


def outside_distance(points, hull_vertices, hull, diag):
    """Distance of each point outside the convex solid hull (scipy ConvexHull of hull_vertices)."""
    import trimesh
    eq = hull.equations
    s = (points @ eq[:, :3].T + eq[:, 3]).max(axis=1)
    out = s > 1e-12 * diag
    d = np.zeros(len(points))
    if out.any():
        mesh = trimesh.Trimesh(hull_vertices, hull.simplices, process=False)
        _, dist, _ = trimesh.proximity.closest_point(mesh, points[out])
        d[out] = dist
    return d


def metrics(V_in, H_in, R, diag):
    from scipy.spatial import ConvexHull
    hr = ConvexHull(R)
    corners = R[hr.vertices]
    left_out = float(outside_distance(V_in, R, hr, diag).max()) / diag
    beyond = float(outside_distance(corners, V_in, H_in, diag).max()) / diag
    return {"vertices": int(len(hr.vertices)), "left_out": left_out, "beyond": beyond,
            "error": max(left_out, beyond), "contains": left_out <= 1e-9}


def read_obj_vertices(path):
    return np.array([[float(x) for x in line.split()[1:4]] for line in open(path) if line.startswith("v ")])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("solidkit")
    ap.add_argument("scratch")
    ap.add_argument("meshes", nargs="+")
    ap.add_argument("--budgets", default="8,16,32,64")
    args = ap.parse_args()
    budgets = [int(b) for b in args.budgets.split(",")]
    import coacd
    import trimesh
    import vhacdx
    from scipy.spatial import ConvexHull
    coacd.set_log_level("error")
    for path in args.meshes:
        name = os.path.basename(path)
        m = trimesh.load(path, process=False, force="mesh")
        V = np.asarray(m.vertices, np.float64)
        F = np.asarray(m.faces, np.int64)
        diag = float(np.linalg.norm(V.max(0) - V.min(0)))
        H = ConvexHull(V)
        log(f"{name}: {len(V)} vertices, hull {len(H.vertices)}")
        for n in budgets:
            rows = {}
            for mode in ("inner", "outer"):
                out = os.path.join(args.scratch, f"{name}.{mode}.{n}.obj")
                start = time.perf_counter()
                subprocess.run([args.solidkit, "simplify-hull", path, "-o", out, "--max-vertices", str(n), "--mode", mode],
                               check=True, capture_output=True)
                rows[f"solidkit_{mode}"] = (read_obj_vertices(out), time.perf_counter() - start)
            start = time.perf_counter()
            parts = coacd.run_coacd(coacd.Mesh(V, F), threshold=1.0, max_convex_hull=1, max_ch_vertex=n, decimate=True)
            rows["coacd"] = (np.vstack([np.asarray(p[0]) for p in parts]), time.perf_counter() - start, len(parts))
            start = time.perf_counter()
            hulls = vhacdx.compute_vhacd(V, F.astype(np.uint32), maxConvexHulls=1, maxNumVerticesPerCH=n)
            rows["vhacd"] = (np.vstack([np.asarray(h[0]) for h in hulls]), time.perf_counter() - start, len(hulls))
            for tool, row in rows.items():
                line = {"mesh": name, "budget": n, "tool": tool, "time_s": row[1],
                        "hulls": row[2] if len(row) > 2 else 1, "full_hull_vertices": int(len(H.vertices))}
                try:
                    line.update(metrics(V, H, row[0], diag))
                except Exception as e:  # noqa: BLE001 - a flat or empty result is a result
                    msg = (str(e).strip().splitlines() or [""])[0]
                    line.update({"failed": f"{type(e).__name__}: {msg}"[:200], "error": float("inf"),
                                 "vertices": int(len(row[0]))})
                print(json.dumps(line), flush=True)


if __name__ == "__main__":
    sys.exit(main())
