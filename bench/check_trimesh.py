"""trimesh's solid checks, the peer of solidkit_check_bench (bench/check.sh).

usage: PYTHON check_trimesh.py FILE [--repeat N]   (PYTHON: the peer venv's)

read:    trimesh.load(FILE, process=False, force="mesh"), as the read benchmark
         times it (one warm-up, then N timed loads).
compute: is_watertight and is_winding_consistent on a fresh
         Trimesh(vertices, faces, process=False) each repeat, built outside the
         timer (trimesh caches both on the object; the first access is what a
         user pays). One warm-up, then N timed runs.
both:    load plus the two checks, as one timed block, N times.

Prints one JSON line: {"file", "tool": "trimesh", "triangles", "repeat",
"read_median_s", "compute_median_s", "both_median_s", the *_times_s lists,
"watertight", "winding_consistent", "trimesh_version"}, or {"file", "tool",
"error"}. No time is asserted.
"""
import argparse
import gc
import json
import os
import statistics
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from trimesh_read import time_loads  # noqa: E402


def checks(mesh):
    return bool(mesh.is_watertight), bool(mesh.is_winding_consistent)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file")
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    import numpy as np
    import trimesh

    line = {"file": os.path.basename(args.file), "tool": "trimesh"}
    try:
        mesh, read_s = time_loads(trimesh, args.file, args.repeat)
        vertices = np.asarray(mesh.vertices, dtype=np.float64)
        faces = np.asarray(mesh.faces)
        del mesh

        def fresh():
            return trimesh.Trimesh(vertices=vertices, faces=faces, process=False)

        expected = checks(fresh())  # warm-up
        compute_s = []
        for _ in range(args.repeat):
            m = fresh()
            gc.collect()
            start = time.perf_counter()
            got = checks(m)
            compute_s.append(time.perf_counter() - start)
            if got != expected:
                raise RuntimeError("the checks changed between runs")
        both_s = []
        for _ in range(args.repeat):
            gc.collect()
            start = time.perf_counter()
            m = trimesh.load(args.file, process=False, force="mesh")
            checks(m)
            both_s.append(time.perf_counter() - start)
            del m
        line.update({"triangles": len(faces), "repeat": args.repeat,
                     "read_median_s": statistics.median(read_s), "read_times_s": read_s,
                     "compute_median_s": statistics.median(compute_s), "compute_times_s": compute_s,
                     "both_median_s": statistics.median(both_s), "both_times_s": both_s,
                     "watertight": expected[0], "winding_consistent": expected[1]})
    except Exception as e:  # noqa: BLE001 - a failure is a result, reported in the JSON
        msg = (str(e).strip().splitlines() or [""])[0]
        line["error"] = f"{type(e).__name__}: {msg}"[:300]
    line["trimesh_version"] = trimesh.__version__
    print(json.dumps(line), flush=True)
    return 1 if "error" in line else 0


if __name__ == "__main__":
    sys.exit(main())
