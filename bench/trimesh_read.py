"""trimesh's read throughput, the peer row of bench/read_throughput.sh.

usage: PYTHON trimesh_read.py FILE... [--repeat N]   (PYTHON: the peer venv's)

For each file: trimesh.load(file, process=False, force="mesh") once untimed
(warm-up: imports of the format's loader, page cache), then N timed loads;
prints one JSON line per file with the same fields as solidkit_read_bench:
{"file", "format", "bytes", "repeat", "trimesh": {"reader", "vertices",
"triangles", "median_s", "times_s", "mb_per_s", "triangles_per_s"} or
{"reader", "error"}}. A timed load ends with the Trimesh object built; its
destruction is not timed. Progress on stderr.
"""
import argparse
import gc
import json
import os
import statistics
import sys
import time


def time_loads(trimesh, path, repeat):
    """One warm-up load, then `repeat` timed loads; returns (last mesh, seconds per load)."""
    mesh = trimesh.load(path, process=False, force="mesh")
    triangles = len(mesh.faces)
    times = []
    for _ in range(repeat):
        del mesh
        gc.collect()
        start = time.perf_counter()
        mesh = trimesh.load(path, process=False, force="mesh")
        times.append(time.perf_counter() - start)
        if len(mesh.faces) != triangles:
            raise RuntimeError("triangle count changed between loads")
    return mesh, times


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("files", nargs="+")
    ap.add_argument("--repeat", type=int, default=3, help="timed loads per file (default 3)")
    args = ap.parse_args()
    import trimesh

    failures = 0
    for path in args.files:
        size = os.path.getsize(path)
        ext = os.path.splitext(path)[1].lower().lstrip(".")
        line = {"file": os.path.basename(path), "format": ext, "bytes": size, "repeat": args.repeat}
        print(f"trimesh_read: {path} ...", file=sys.stderr, flush=True)
        try:
            mesh, times = time_loads(trimesh, path, args.repeat)
            vertices, triangles = len(mesh.vertices), len(mesh.faces)
            med = statistics.median(times)
            line["trimesh"] = {"reader": "trimesh", "vertices": vertices, "triangles": triangles,
                               "median_s": med, "times_s": times,
                               "mb_per_s": size / 1e6 / med, "triangles_per_s": triangles / med}
        except Exception as e:  # noqa: BLE001 - a failed format is a result, not a crash
            failures += 1
            msg = (str(e).strip().splitlines() or [""])[0]
            line["trimesh"] = {"reader": "trimesh", "error": f"{type(e).__name__}: {msg}"[:300]}
        line["trimesh_version"] = trimesh.__version__
        print(json.dumps(line), flush=True)
        gc.collect()
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
