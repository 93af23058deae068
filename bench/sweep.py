"""How each command's cost grows with the mesh: a size sweep on tori.

    python bench/sweep.py BUILD SCRATCH [--sizes 128x64,...] [--repeat N]

BUILD is the Release build folder (build-bench/: the solidkit executable and
the bench helpers), SCRATCH where the meshes and raw results go. Each size is
the torus of ../shared/bench/gen.py (R 1, r 0.4, nu x nv vertices, two
triangles a cell; half the vertices on its hull, and two flat caps of nu
corners), written once as a binary little-endian PLY of doubles. Per size,
each row the median of N runs:

  hull            solidkit_hull_bench: solidkit::convexHull of every vertex, in memory
  hull check      the same run's maxOutsideDistance over every vertex (what `hull` reports)
  manifold3d hull Manifold.hull_points on the same vertices, in this process
  raycast build   `solidkit raycast --threads 1 --stats` on one ray: the tree's build_s
  check           solidkit_check_bench: the topology checks and the self-intersection pass
  massprops       solidkit_massprops_bench: the integration, the weld and the topology checks
  info            `solidkit info`, the whole process (read included)

and per row the exponent of its curve: the least-squares slope of log time
over log size on the sizes of 1e5 vertices and more (below that, fixed costs
dominate), and the ratio between the two largest sizes. Prints a Markdown
table; the raw JSON lines go to SCRATCH/sweep.jsonl. Nothing is asserted.
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "shared", "bench"))
import gen  # noqa: E402  (../shared/bench/gen.py: the torus every bench here uses)

DEFAULT_SIZES = "128x64,256x128,512x256,1024x512,2048x1024,2896x1448"


def write_ply(path, V, F):
    header = (
        "ply\nformat binary_little_endian 1.0\n"
        f"element vertex {len(V)}\nproperty double x\nproperty double y\nproperty double z\n"
        f"element face {len(F)}\nproperty list uchar int vertex_indices\nend_header\n"
    )
    faces = np.zeros(len(F), dtype=[("n", "u1"), ("i", "<i4", 3)])
    faces["n"] = 3
    faces["i"] = F
    with open(path + ".part", "wb") as f:
        f.write(header.encode())
        f.write(np.ascontiguousarray(V, dtype="<f8").tobytes())
        f.write(faces.tobytes())
    os.replace(path + ".part", path)


def last_json(text):
    for line in reversed(text.strip().splitlines()):
        line = line.strip()
        if line.startswith("{"):
            return json.loads(line)
    raise RuntimeError("no JSON line in: " + text[-400:])


def run(cmd, stdin=None):
    done = subprocess.run(cmd, input=stdin, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} exited {done.returncode}: {done.stderr[-400:]}")
    return done.stdout


def median_of(n, measure):
    return statistics.median(measure() for _ in range(n))


def manifold_hull_seconds(V, repeat, limit_s):
    """manifold3d's Manifold.hull_points on V, in this process: a warm-up (as
    solidkit_hull_bench has) and the median of `repeat` runs, or the one run
    when it took longer than limit_s; None without manifold3d."""
    try:
        import manifold3d
    except ImportError:
        return None
    points = np.ascontiguousarray(V, dtype=np.float64)

    def once():
        t = time.perf_counter()
        manifold3d.Manifold.hull_points(points)
        return time.perf_counter() - t

    first = once()
    return first if first > limit_s else median_of(repeat, once)


def measure_size(build, mesh, V, repeat, scratch, peer_limit_s, run_peer):
    solidkit = os.path.join(build, "solidkit")
    helpers = os.path.join(build, "bench")
    row = {}
    hull = last_json(run([os.path.join(helpers, "solidkit_hull_bench"), mesh, "--obj",
                          os.path.join(scratch, "sweep_hull.obj"), "--repeat", str(repeat)]))
    row["hull"] = hull["core_s"]
    row["hull check"] = hull["verify_s"]
    row["manifold3d hull"] = manifold_hull_seconds(V, repeat, peer_limit_s) if run_peer else None

    def ray_build():
        stats = last_json(run([solidkit, "raycast", mesh, "--rays", "-", "--threads", "1", "--stats"],
                              stdin="0 0 0 1 0.1 0.05\n"))
        return stats["stats"]["build_s"]

    row["raycast build"] = median_of(repeat, ray_build)
    check = last_json(run([os.path.join(helpers, "solidkit_check_bench"), mesh, "--repeat", str(repeat)]))
    row["check"] = check["compute_median_s"] + check["self_intersections_median_s"]
    mass = last_json(run([os.path.join(helpers, "solidkit_massprops_bench"), mesh, "--repeat", str(repeat)]))
    row["massprops"] = mass["compute_median_s"] + mass["weld_median_s"] + mass["topology_median_s"]

    def info():
        t = time.perf_counter()
        run([solidkit, "info", mesh])
        return time.perf_counter() - t

    row["info"] = median_of(repeat, info)
    return row


def slope(sizes, times):
    pts = [(math.log(n), math.log(t)) for n, t in zip(sizes, times) if n >= 1e5 and t and t > 0]
    if len(pts) < 2:
        return None
    mx = sum(x for x, _ in pts) / len(pts)
    my = sum(y for _, y in pts) / len(pts)
    return sum((x - mx) * (y - my) for x, y in pts) / sum((x - mx) ** 2 for x, _ in pts)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("build")
    ap.add_argument("scratch")
    ap.add_argument("--sizes", default=DEFAULT_SIZES, help="torus sizes nu x nv, comma-separated")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--peer-limit", type=float, default=20.0,
                    help="seconds: a manifold3d hull slower than this is run once, and not at the next size")
    a = ap.parse_args()
    os.makedirs(a.scratch, exist_ok=True)
    sizes, rows = [], []
    peer_last = None
    with open(os.path.join(a.scratch, "sweep.jsonl"), "w") as raw:
        for spec in a.sizes.split(","):
            nu, nv = (int(x) for x in spec.split("x"))
            V, F = gen.torus(nu, nv)
            mesh = os.path.join(a.scratch, f"torus_{nu}x{nv}.ply")
            if not os.path.exists(mesh):
                write_ply(mesh, V, F)
            print(f"sweep: torus {nu} x {nv} ({len(V)} vertices, {len(F)} triangles)", file=sys.stderr)
            run_peer = peer_last is None or peer_last <= a.peer_limit
            row = measure_size(a.build, mesh, V, a.repeat, a.scratch, a.peer_limit, run_peer)
            peer_last = row["manifold3d hull"] if run_peer else math.inf
            raw.write(json.dumps({"torus": [nu, nv], "vertices": len(V), "triangles": len(F), "seconds": row}) + "\n")
            raw.flush()
            sizes.append(len(V))
            rows.append(row)
    names = list(rows[0].keys())
    print("| vertices | " + " | ".join(f"{n:,}" for n in sizes) + " | exponent (sizes >= 1e5) | ratio, last two sizes |")
    print("|---|" + "---:|" * (len(sizes) + 2))
    for name in names:
        times = [r[name] for r in rows]
        cells = ["" if t is None else f"{t * 1e3:.1f} ms" if t < 1 else f"{t:.2f} s" for t in times]
        k = slope(sizes, times)
        last = times[-1] / times[-2] if len(times) > 1 and times[-1] and times[-2] else None
        print(f"| {name} | " + " | ".join(cells) + f" | {'' if k is None else f'{k:.2f}'} | "
              + ("" if last is None else f"{last:.1f}x for {sizes[-1] / sizes[-2]:.1f}x") + " |")


if __name__ == "__main__":
    main()
