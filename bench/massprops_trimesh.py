"""trimesh's mass properties, the peer of solidkit_massprops_bench (bench/massprops.sh).

usage: PYTHON massprops_trimesh.py FILE [--repeat N] [--whole-repeat N]   (PYTHON: the peer venv's)

read:    trimesh.load(FILE, process=False, force="mesh"), one warm-up, then N
         timed loads (default 5); the Trimesh's destruction is not timed.
compute: mesh.mass_properties on a fresh Trimesh(vertices, faces, process=False)
         each repeat, built outside the timer: trimesh caches the property (and
         the triangles and cross products it is computed from) on the object, so
         a second access on the same object would time a dictionary look-up. The
         timed part is what the first access costs a user: triangles = vertices[faces],
         their cross products, and the integrals. One warm-up, then N timed runs.
whole:   with --whole-repeat N (> 0), N runs of a fresh `PYTHON -c` process that
         imports trimesh, loads FILE and reads mass_properties (after one untimed
         warm-up run); the process wall time, start-up and import included. The
         same number of `PYTHON -c "import trimesh"` runs is timed beside it
         (whole_import_*: the part of the whole that is start-up and import).

Prints one JSON line: {"file", "tool": "trimesh", "vertices", "triangles",
"repeat", "read_median_s", "read_times_s", "compute_median_s", "compute_times_s",
"whole_median_s", "whole_times_s", "whole_import_median_s",
"whole_import_times_s", "volume", "center_mass" [3], "inertia" [[3x3]]
(density 1, about the centre of mass), "trimesh_version", "numpy_version"}, or
{"file", "tool", "error"}. Progress on stderr. No time is asserted.
"""
import argparse
import gc
import json
import os
import statistics
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from trimesh_read import time_loads  # noqa: E402  (the same timed load as the read benchmark)

WHOLE = ("import sys, trimesh; m = trimesh.load(sys.argv[1], process=False, force='mesh'); "
         "p = m.mass_properties; print(repr(float(p.volume)))")


def log(msg):
    print(f"massprops_trimesh: {msg}", file=sys.stderr, flush=True)


def time_compute(trimesh, np, vertices, faces, repeat):
    def fresh():
        return trimesh.Trimesh(vertices=vertices, faces=faces, process=False)

    props = fresh().mass_properties  # warm-up
    times = []
    for _ in range(repeat):
        mesh = fresh()
        gc.collect()
        start = time.perf_counter()
        p = mesh.mass_properties
        times.append(time.perf_counter() - start)
        if p.volume != props.volume or not np.array_equal(p.inertia, props.inertia):
            raise RuntimeError("mass_properties gave different results on the same mesh")
        props = p
        del mesh
    return props, times


def time_process(cmd, repeat):
    subprocess.run(cmd, check=True, capture_output=True)  # warm-up
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True)
        times.append(time.perf_counter() - start)
    return times


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file")
    ap.add_argument("--repeat", type=int, default=5, help="timed loads and computations (default 5)")
    ap.add_argument("--whole-repeat", type=int, default=0,
                    help="timed whole-process runs (default 0: not timed)")
    args = ap.parse_args()
    if args.repeat < 1 or args.whole_repeat < 0:
        ap.error("--repeat must be >= 1 and --whole-repeat >= 0")
    import numpy as np
    import trimesh

    line = {"file": os.path.basename(args.file), "tool": "trimesh"}
    try:
        log(f"{args.file}: read ...")
        mesh, read_s = time_loads(trimesh, args.file, args.repeat)
        vertices = np.asarray(mesh.vertices, dtype=np.float64)
        faces = np.asarray(mesh.faces)
        del mesh
        log(f"{args.file}: compute ...")
        props, compute_s = time_compute(trimesh, np, vertices, faces, args.repeat)
        line.update({"vertices": len(vertices), "triangles": len(faces), "repeat": args.repeat,
                     "read_median_s": statistics.median(read_s), "read_times_s": read_s,
                     "compute_median_s": statistics.median(compute_s), "compute_times_s": compute_s})
        if args.whole_repeat:
            log(f"{args.file}: whole process x{args.whole_repeat} ...")
            whole_s = time_process([sys.executable, "-c", WHOLE, args.file], args.whole_repeat)
            import_s = time_process([sys.executable, "-c", "import trimesh"], args.whole_repeat)
            line.update({"whole_median_s": statistics.median(whole_s), "whole_times_s": whole_s,
                         "whole_import_median_s": statistics.median(import_s), "whole_import_times_s": import_s})
        line.update({"volume": float(props.volume),
                     "center_mass": [float(x) for x in props.center_mass],
                     "inertia": [[float(x) for x in row] for row in props.inertia]})
    except Exception as e:  # noqa: BLE001 - a failure is a result, reported in the JSON
        msg = (str(e).strip().splitlines() or [""])[0]
        line["error"] = f"{type(e).__name__}: {msg}"[:300]
    line["trimesh_version"] = trimesh.__version__
    line["numpy_version"] = np.__version__
    print(json.dumps(line), flush=True)
    return 1 if "error" in line else 0


if __name__ == "__main__":
    sys.exit(main())
