#!/usr/bin/env python3
"""Where FCL's and solidkit's penetration depths differ, a brute force says who is right.

    contact_depths.py HULLS.obj FCL_DEPTHS.json SOLIDKIT.json [--over 1e-6]

FCL_DEPTHS.json is solidkit_contact_fcl --all-pairs --depths's output (EPA's
depth of every pair FCL finds colliding), SOLIDKIT.json is `solidkit contact
HULLS.obj --all-pairs`'s report. Each pair whose depths differ by more than
--over (a pair solidkit finds touching has depth 0) is measured by brute
force, independent of both: the Minkowski difference A - B as the convex
hull (scipy's Qhull) of every difference of a corner of A and one of B; the
depth is the least distance from the origin to one of its facet planes when
the origin is inside it, else 0. Prints one JSON line: the counts, and
which of the two tools is within 1e-9 of the brute force (relative to the
pair's size) on each disagreeing pair.
"""
import argparse
import json
import os
import sys

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "shared", "bench"))

import common as C  # noqa: E402


def brute_depth(a, b):
    from scipy.spatial import ConvexHull

    diff = (a[:, None, :] - b[None, :, :]).reshape(-1, 3)
    eq = ConvexHull(diff).equations  # n . x + offset <= 0 inside, n unit
    return float(max(0.0, np.min(-eq[:, 3])))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("hulls")
    ap.add_argument("fcl_depths")
    ap.add_argument("solidkit")
    ap.add_argument("--over", type=float, default=1e-6)
    a = ap.parse_args()
    V, parts = C.load_obj_parts(a.hulls)
    corners = [V[np.unique(F)] for _, F in parts]
    report = json.load(open(a.solidkit))
    solidkit = {(p["a"], p["b"]): p["depth"] for p in report["pairs"]}
    fcl = json.load(open(a.fcl_depths))
    checked = solidkit_right = fcl_right = 0
    worst = []
    for i, j, depth in fcl:
        i, j = int(i), int(j)
        ours = solidkit.get((i, j), 0.0)
        if abs(ours - depth) <= a.over:
            continue
        checked += 1
        brute = brute_depth(corners[i], corners[j])
        size = max(np.ptp(corners[i], axis=0).max(), np.ptp(corners[j], axis=0).max())
        ok_s, ok_f = bool(abs(ours - brute) <= 1e-9 * size), bool(abs(depth - brute) <= 1e-9 * size)
        solidkit_right += int(ok_s)
        fcl_right += int(ok_f)
        worst.append({"a": i, "b": j, "solidkit": ours, "fcl": depth, "brute": brute,
                      "solidkit_right": ok_s, "fcl_right": ok_f})
    worst.sort(key=lambda w: -abs(w["fcl"] - w["brute"]))
    print(json.dumps({"check": "all_pairs_depths", "fcl_colliding": len(fcl), "disagreements": checked,
                      "solidkit_right": solidkit_right, "fcl_right": fcl_right, "largest": worst[:5]}))


if __name__ == "__main__":
    main()
