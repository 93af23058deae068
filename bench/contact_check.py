#!/usr/bin/env python3
"""Where FCL and solidkit disagree on a distance, a brute force says who is right.

    contact_check.py SET.json [--over 1e-6]

For every pair of SET.json (solidkit_contact_bench's) that solidkit finds
apart, python-fcl's distance (fcl.Convex over the corners' Qhull triangles,
default request) is compared with solidkit's; each pair where they differ by
more than --over is measured by brute force, independent of both: every
corner of one hull against the other's triangles (trimesh's exact
closest_point), and every edge of one against every edge of the other
(closed-form segment-segment distance, numpy). Prints one JSON line: the
disagreeing pairs and, for each, the three distances and which of the two
tools is within 1e-9 of the brute force.
"""
import argparse
import json

import numpy as np


def rotation(q):
    x, y, z, w = q
    s = 2.0 / (x * x + y * y + z * z + w * w)
    return np.array([[1 - s * (y * y + z * z), s * (x * y - w * z), s * (x * z + w * y)],
                     [s * (x * y + w * z), 1 - s * (x * x + z * z), s * (y * z - w * x)],
                     [s * (x * z - w * y), s * (y * z + w * x), 1 - s * (x * x + y * y)]])


def segment_distances(p0, p1, q0, q1):
    """Distances between every segment p0[i]-p1[i] and every q0[j]-q1[j]."""
    d1 = (p1 - p0)[:, None, :]
    d2 = (q1 - q0)[None, :, :]
    r = p0[:, None, :] - q0[None, :, :]
    a = np.sum(d1 * d1, -1)
    e = np.sum(d2 * d2, -1)
    f = np.sum(d2 * r, -1)
    c = np.sum(d1 * r, -1)
    b = np.sum(d1 * d2, -1)
    denom = a * e - b * b
    s = np.where(denom > 1e-30, np.clip((b * f - c * e) / np.where(denom > 1e-30, denom, 1), 0, 1), 0)
    t = (b * s + f) / e
    s = np.where(t < 0, np.clip(-c / a, 0, 1), np.where(t > 1, np.clip((b - c) / a, 0, 1), s))
    t = np.clip(t, 0, 1)
    return np.linalg.norm((p0[:, None, :] + d1 * s[..., None]) - (q0[None, :, :] + d2 * t[..., None]), axis=-1)


def brute(va, vb):
    import trimesh
    from scipy.spatial import ConvexHull

    ha, hb = ConvexHull(va), ConvexHull(vb)
    ma, mb = trimesh.Trimesh(va, ha.simplices, process=False), trimesh.Trimesh(vb, hb.simplices, process=False)
    best = min(trimesh.proximity.closest_point(mb, va)[1].min(), trimesh.proximity.closest_point(ma, vb)[1].min())
    ea = np.unique(np.sort(np.vstack([ha.simplices[:, [0, 1]], ha.simplices[:, [1, 2]], ha.simplices[:, [2, 0]]]), 1), axis=0)
    eb = np.unique(np.sort(np.vstack([hb.simplices[:, [0, 1]], hb.simplices[:, [1, 2]], hb.simplices[:, [2, 0]]]), 1), axis=0)
    return float(min(best, segment_distances(va[ea[:, 0]], va[ea[:, 1]], vb[eb[:, 0]], vb[eb[:, 1]]).min()))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("set")
    ap.add_argument("--over", type=float, default=1e-6)
    a = ap.parse_args()
    import fcl
    from scipy.spatial import ConvexHull

    with open(a.set) as f:
        s = json.load(f)
    shapes = [np.asarray(c, dtype=np.float64) for c in s["shapes"]]
    geoms = []
    for v in shapes:
        tris = ConvexHull(v).simplices.astype(np.int32)
        geoms.append(fcl.Convex(v, len(tris), np.hstack([np.full((len(tris), 1), 3, dtype=np.int32), tris]).ravel()))
    out = []
    for k, p in enumerate(s["pairs"]):
        if p["intersects"]:
            continue
        ra, rb = rotation(p["qa"]), rotation(p["qb"])
        oa = fcl.CollisionObject(geoms[p["a"]], fcl.Transform(ra, np.zeros(3)))
        ob = fcl.CollisionObject(geoms[p["b"]], fcl.Transform(rb, np.asarray(p["tb"])))
        d_fcl = fcl.distance(oa, ob, fcl.DistanceRequest(), fcl.DistanceResult())
        if abs(d_fcl - p["distance"]) <= a.over:
            continue
        d = brute(shapes[p["a"]] @ ra.T, shapes[p["b"]] @ rb.T + np.asarray(p["tb"]))
        out.append({"pair": k, "solidkit": p["distance"], "fcl": d_fcl, "brute": d,
                    "solidkit_right": abs(p["distance"] - d) <= 1e-9, "fcl_right": abs(d_fcl - d) <= 1e-9})
    print(json.dumps({"vertices": s["vertices"], "disagreements": len(out),
                      "solidkit_right": sum(o["solidkit_right"] for o in out),
                      "fcl_right": sum(o["fcl_right"] for o in out), "pairs": out}))


if __name__ == "__main__":
    main()
