#!/usr/bin/env python3
"""The solidkit Python package against trimesh on the same NumPy arrays, no
file read in either (the mesh is loaded once, before any timing).

    python_bindings.py MESH [--rays N] [--repeat R]

massprops: solidkit.massprops(v, f, allow_open=True) (the weld, the closed check and the
integrals) against trimesh.triangles.mass_properties(v[f]) (the integrals
alone), one thread each. raycast: N incoherent rays (origins uniform in the
mesh's box grown by half, directions uniform on the sphere), the nearest hit
of each: solidkit.raycast(v, f, o, d) on 1 and 2 threads against trimesh's
Embree intersector (embreex), RayMeshIntersector(mesh).intersects_first(o, d),
each call building its tree (a fresh Trimesh for trimesh). The calls take
turns, R times; medians, and the hit counts, which must agree. One JSON line.
"""
import argparse
import json
import statistics
import time

import numpy as np
import trimesh
import trimesh.ray.ray_pyembree

import solidkit


def timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("mesh")
    ap.add_argument("--rays", type=int, default=1_000_000)
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    mesh = trimesh.load(a.mesh, process=False, force="mesh")
    v = np.ascontiguousarray(mesh.vertices, dtype=np.float64)
    f = np.ascontiguousarray(mesh.faces, dtype=np.int64)
    rng = np.random.default_rng(1)
    lo, hi = v.min(0), v.max(0)
    pad = 0.5 * (hi - lo)
    origins = rng.uniform(lo - pad, hi + pad, size=(a.rays, 3))
    directions = rng.normal(size=(a.rays, 3))
    directions /= np.linalg.norm(directions, axis=1)[:, None]

    runs = {k: [] for k in ("massprops_solidkit", "massprops_trimesh", "rays_solidkit_1", "rays_solidkit_2", "rays_embree")}
    checks = {}
    for _ in range(a.repeat):
        t, r = timed(lambda: solidkit.massprops(v, f, allow_open=True, threads=1))
        runs["massprops_solidkit"].append(t)
        checks["volume_solidkit"] = r["volume"]
        t, r = timed(lambda: trimesh.triangles.mass_properties(v[f]))
        runs["massprops_trimesh"].append(t)
        checks["volume_trimesh"] = float(r["volume"])
        for threads in (1, 2):
            t, r = timed(lambda: solidkit.raycast(v, f, origins, directions, threads=threads))
            runs[f"rays_solidkit_{threads}"].append(t)
            checks["hits_solidkit"] = int(r["hits"])
        fresh = trimesh.Trimesh(v, f, process=False)
        t, first = timed(lambda: trimesh.ray.ray_pyembree.RayMeshIntersector(fresh).intersects_first(origins, directions))
        runs["rays_embree"].append(t)
        checks["hits_embree"] = int((first >= 0).sum())
    med = {k: statistics.median(x) for k, x in runs.items()}
    print(json.dumps({
        "mesh": a.mesh, "triangles": len(f), "rays": a.rays, "repeat": a.repeat,
        "seconds": med,
        "massprops_speedup_over_trimesh": med["massprops_trimesh"] / med["massprops_solidkit"],
        "rays_speedup_over_embree_1_thread": med["rays_embree"] / med["rays_solidkit_1"],
        "rays_speedup_over_embree_2_threads": med["rays_embree"] / med["rays_solidkit_2"],
        **checks,
    }))


if __name__ == "__main__":
    main()
