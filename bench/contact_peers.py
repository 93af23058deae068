#!/usr/bin/env python3
"""The pairs of solidkit_contact_bench, answered by FCL and Bullet.

    contact_peers.py SET.json [--repeat R] [--peers fcl,bullet]

SET.json is what `solidkit_contact_bench --set` writes: the shapes' corners,
each pair's shapes and poses (A turned by qa, B turned by qb and moved by tb;
quaternions x, y, z, w), and solidkit's answers. Each peer gets the same
shapes (FCL: fcl.Convex over the corners' Qhull triangles, scipy; Bullet: a
mesh collision shape, which Bullet takes as the convex hull of the points)
and the same poses, and is timed over every pair in a Python loop (so its
rate includes the loop and the pose updates: python-fcl's and pybullet's
own overhead, stated with the figures), R times (default 3), medians.

Prints one JSON line per peer: rates, and the agreement with solidkit: on
the pairs solidkit finds apart, the largest and the median difference of the
distances, and how many differ by more than 1e-6 (FCL's default distance
tolerance); on every pair, how many collision answers differ.
"""
import argparse
import json
import statistics
import time

import numpy as np


def rotation(q):
    x, y, z, w = q
    n = x * x + y * y + z * z + w * w
    s = 2.0 / n
    return np.array([[1 - s * (y * y + z * z), s * (x * y - w * z), s * (x * z + w * y)],
                     [s * (x * y + w * z), 1 - s * (x * x + z * z), s * (y * z - w * x)],
                     [s * (x * z - w * y), s * (y * z + w * x), 1 - s * (x * x + y * y)]])


def timed(job, repeat):
    job()  # warm-up
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = job()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def agreement(pairs, distances, collides):
    apart = [k for k, p in enumerate(pairs) if not p["intersects"]]
    diffs = [abs(distances[k] - pairs[k]["distance"]) for k in apart if distances[k] is not None]
    return {
        "apart_pairs": len(apart),
        "distance_max_diff": max(diffs) if diffs else None,
        "distance_median_diff": statistics.median(diffs) if diffs else None,
        "distance_over_1e-6": sum(1 for d in diffs if d > 1e-6),
        "collide_disagree": sum(1 for k, p in enumerate(pairs) if collides[k] is not None and collides[k] != p["intersects"]),
    }


def run_fcl(s, repeat):
    import fcl
    from scipy.spatial import ConvexHull

    geoms = []
    for corners in s["shapes"]:
        v = np.asarray(corners, dtype=np.float64)
        tris = ConvexHull(v).simplices.astype(np.int32)
        faces = np.hstack([np.full((len(tris), 1), 3, dtype=np.int32), tris]).ravel()
        geoms.append(fcl.Convex(v, len(tris), faces))
    objs_a = [fcl.CollisionObject(g, fcl.Transform()) for g in geoms]
    objs_b = [fcl.CollisionObject(g, fcl.Transform()) for g in geoms]
    pairs = s["pairs"]
    tfs = [(fcl.Transform(rotation(p["qa"]), np.zeros(3)), fcl.Transform(rotation(p["qb"]), np.asarray(p["tb"])))
           for p in pairs]

    def distances():
        out = []
        for p, (ta, tb) in zip(pairs, tfs):
            a, b = objs_a[p["a"]], objs_b[p["b"]]
            a.setTransform(ta)
            b.setTransform(tb)
            out.append(fcl.distance(a, b, fcl.DistanceRequest(), fcl.DistanceResult()))
        return out

    def collides():
        out = []
        for p, (ta, tb) in zip(pairs, tfs):
            a, b = objs_a[p["a"]], objs_b[p["b"]]
            a.setTransform(ta)
            b.setTransform(tb)
            out.append(fcl.collide(a, b, fcl.CollisionRequest(), fcl.CollisionResult()) > 0)
        return out

    d_s, d = timed(distances, repeat)
    c_s, c = timed(collides, repeat)
    # FCL reports a negative or zero distance for overlapping pairs: only apart ones compare.
    d = [x if x > 0 else None for x in d]
    return {"tool": "fcl", "version": getattr(fcl, "__version__", "?"), "distance_per_s": len(pairs) / d_s,
            "collide_per_s": len(pairs) / c_s, **agreement(pairs, d, c)}


def run_bullet(s, repeat):
    import pybullet as pb

    client = pb.connect(pb.DIRECT)
    shapes = [pb.createCollisionShape(pb.GEOM_MESH, vertices=corners, physicsClientId=client) for corners in s["shapes"]]
    bodies_a = [pb.createMultiBody(0, sh, physicsClientId=client) for sh in shapes]
    bodies_b = [pb.createMultiBody(0, sh, physicsClientId=client) for sh in shapes]
    pairs = s["pairs"]
    far = 10.0  # every pair's shapes are within this of each other (centres at most 3 apart)

    def distances():
        out = []
        for p in pairs:
            a, b = bodies_a[p["a"]], bodies_b[p["b"]]
            pb.resetBasePositionAndOrientation(a, [0, 0, 0], p["qa"], physicsClientId=client)
            pb.resetBasePositionAndOrientation(b, p["tb"], p["qb"], physicsClientId=client)
            pts = pb.getClosestPoints(a, b, far, physicsClientId=client)
            out.append(min(pt[8] for pt in pts) if pts else None)
        return out

    d_s, d = timed(distances, repeat)
    c = [None if x is None else x <= 0 for x in d]
    d_apart = [x if x is not None and x > 0 else None for x in d]
    pb.disconnect(client)
    return {"tool": "bullet", "version": str(pb.getAPIVersion()) if hasattr(pb, "getAPIVersion") else "?",
            "distance_per_s": len(pairs) / d_s, **agreement(pairs, d_apart, c)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("set")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--peers", default="fcl,bullet")
    a = ap.parse_args()
    with open(a.set) as f:
        s = json.load(f)
    for peer in a.peers.split(","):
        try:
            out = {"fcl": run_fcl, "bullet": run_bullet}[peer](s, a.repeat)
        except Exception as e:  # a missing module or a peer failure is a result line, not a crash
            out = {"tool": peer, "error": f"{type(e).__name__}: {e}"}
        print(json.dumps({"vertices": s["vertices"], "pairs": len(s["pairs"]), **out}), flush=True)


if __name__ == "__main__":
    main()
