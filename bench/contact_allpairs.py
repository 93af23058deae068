#!/usr/bin/env python3
"""Every pair of a set of hulls by FCL's broad phase, for bench/contact.sh.

    contact_allpairs.py HULLS.obj [--repeat R]

The parts of HULLS.obj (one `o`/`g` per hull, what `solidkit decompose`
writes) become python-fcl Convex objects over their Qhull triangles (scipy),
registered with a DynamicAABBTreeCollisionManager; timed, R times (default
3), medians: setup() and collide() with the default callback, asked for
every colliding pair (num_max_contacts 1 each, no contact details), which is
what `solidkit contact --all-pairs` answers (its pairs that overlap or
touch). Loading the file and building the Convex objects are not timed.
Prints one JSON line.
"""
import argparse
import json
import os
import statistics
import sys
import time

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "shared", "bench"))

import common as C  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("hulls")
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    import fcl
    from scipy.spatial import ConvexHull

    V, parts = C.load_obj_parts(a.hulls)
    objs = []
    for _, F in parts:
        v = V[np.unique(F)]
        tris = ConvexHull(v).simplices.astype(np.int32)
        faces = np.hstack([np.full((len(tris), 1), 3, dtype=np.int32), tris]).ravel()
        objs.append(fcl.CollisionObject(fcl.Convex(v, len(tris), faces), fcl.Transform()))

    def job():
        manager = fcl.DynamicAABBTreeCollisionManager()
        manager.registerObjects(objs)
        manager.setup()
        data = fcl.CollisionData(request=fcl.CollisionRequest(num_max_contacts=1))
        # note: python-fcl's default callback stops at the first collision unless
        # the request asks for more: every pair is wanted here.
        data.request.num_max_contacts = 100000000
        manager.collide(data, fcl.defaultCollisionCallback)
        return len(data.result.contacts)

    job()
    times, pairs = [], 0
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        pairs = job()
        times.append(time.perf_counter() - t0)
    print(json.dumps({"tool": "fcl", "query": "all_pairs", "parts": len(objs), "colliding_pairs": pairs,
                      "time_s": statistics.median(times)}))


if __name__ == "__main__":
    main()
