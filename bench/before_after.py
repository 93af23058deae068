#!/usr/bin/env python3
"""solidkit against an earlier solidkit: the solidkit side of every bench/ driver,
timed for two builds in one run, so that a change that must not change speed
(a restructuring, a refactor) can show it did not.

    python3 bench/before_after.py BEFORE_REPO [--repeat N] [--rounds K] [--scratch DIR]

BEFORE_REPO is a checkout of the earlier commit (`git worktree add --detach
../before <commit>`); "after" is this repository. Both are built in their own
build-bench/ (Release, -DSOLIDKIT_BENCH=ON, the cmake line of bench/lib.sh) with
the bench helpers. Inputs, made once in the scratch folder (default: a new
folder under $TMPDIR) with the *before* binary, so both read the same bytes:
spot_loop4 (1,499,136 triangles, ../shared/corpus/spot_loop4.ply.xz) as its
float32 binary PLY and as OBJ; 1e6 points uniform in a ball and its vertices;
1e6 incoherent and 1e6 coherent rays (raycast_rays.py's construction, written
with Python's own random module: no numpy needed).

Rows (what each bench/ driver times on the solidkit side):
  read_throughput.sh  solidkit_read_bench on the PLY and the OBJ
  check.sh            solidkit_check_bench: read, topology checks, self-intersections
  massprops.sh        solidkit_massprops_bench: weld, topology, integration
  hull.sh             solidkit_hull_bench: hull core and verification, ball and spot vertices
  raycast.sh          `solidkit raycast --threads 1 --stats`: trace time, both ray sets
  simplify_hull.sh    `solidkit simplify-hull --max-vertices 32`, whole process, three meshes
  start-up            `solidkit --version`, whole process
Each row runs K rounds (default 4); a round runs both builds, before first in
even rounds and after first in odd ones, each with --repeat N inside (default
5), and the row reports the median of the round medians. after/before > 1 means the new build is slower. No time is asserted:
read the ratios against the spread between rounds (the "spread" column: the
largest over the smallest round median, worst of the two builds).
"""
import argparse
import json
import lzma
import math
import os
import random
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
AFTER = os.path.dirname(HERE)
SHARED = os.path.normpath(os.path.join(AFTER, "..", "shared"))


def say(msg):
    print(f"before_after: {msg}", file=sys.stderr, flush=True)


def build(repo, jobs):
    out = os.path.join(repo, "build-bench")
    cfg = ["cmake", "-S", repo, "-B", out, "-DCMAKE_BUILD_TYPE=Release", "-DSOLIDKIT_BENCH=ON",
           "-DSOLIDKIT_TESTS=OFF", "-DSOLIDKIT_SANITIZE=OFF"]
    if not os.path.exists(os.path.join(out, "CMakeCache.txt")) and shutil.which("ninja"):
        cfg += ["-G", "Ninja"]
    say(f"building {out}")
    subprocess.run(cfg, check=True, stdout=subprocess.DEVNULL)
    subprocess.run(["cmake", "--build", out, f"-j{jobs}", "--target", "solidkit", "solidkit_read_bench",
                    "solidkit_check_bench", "solidkit_massprops_bench", "solidkit_hull_bench"],
                   check=True, stdout=subprocess.DEVNULL)
    return out


def write_rays(path, rays):
    with open(path, "w") as f:
        for o, d in rays:
            f.write("%.17g %.17g %.17g %.17g %.17g %.17g\n" % (*o, *d))


def unit(v):
    n = math.sqrt(sum(c * c for c in v))
    return [c / n for c in v]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def make_inputs(scratch, solidkit):
    ply = os.path.join(scratch, "spot_loop4.ply")
    if not os.path.exists(ply):
        with lzma.open(os.path.join(SHARED, "corpus", "spot_loop4.ply.xz")) as src, open(ply, "wb") as dst:
            shutil.copyfileobj(src, dst)
    obj = os.path.join(scratch, "spot.obj")
    if not os.path.exists(obj):
        subprocess.run([solidkit, "convert", ply, "-o", obj], check=True, stdout=subprocess.DEVNULL)
    # Bounding box of the mesh, from `solidkit info`.
    info = json.loads(subprocess.run([solidkit, "info", ply], check=True, capture_output=True,
                                     text=True).stdout)
    lo, hi = info["bounds"]["min"], info["bounds"]["max"]
    centre = [(a + b) / 2 for a, b in zip(lo, hi)]
    radius = math.dist(lo, hi) / 2
    rng = random.Random(1)
    n = 1_000_000
    inc = os.path.join(scratch, "rays_incoherent.txt")
    if not os.path.exists(inc):
        rays = []
        for _ in range(n):
            o = unit([rng.gauss(0, 1) for _ in range(3)])
            o = [c + radius * u for c, u in zip(centre, o)]
            t = [a + (b - a) * rng.random() for a, b in zip(lo, hi)]
            rays.append((o, unit([b - a for a, b in zip(o, t)])))
        write_rays(inc, rays)
    coh = os.path.join(scratch, "rays_coherent.txt")
    if not os.path.exists(coh):
        eye_dir = unit([1, 0.6, 0.8])
        eye = [c + 2.5 * radius * u for c, u in zip(centre, eye_dir)]
        forward = [-u for u in eye_dir]
        right = unit(cross(forward, [0, 1, 0]))
        up = cross(right, forward)
        side = int(math.isqrt(n))
        half = math.tan(math.radians(30))
        rays = []
        for j in range(side):
            for i in range(side):
                x = (2 * (i + 0.5) / side - 1) * half
                y = (2 * (j + 0.5) / side - 1) * half
                rays.append((eye, unit([f + x * r + y * u for f, r, u in zip(forward, right, up)])))
        write_rays(coh, rays)
    ball = os.path.join(scratch, "ball_1e6.xyz")
    if not os.path.exists(ball):
        with open(ball, "w") as f:
            count = 0
            while count < n:
                p = [2 * rng.random() - 1 for _ in range(3)]
                if sum(c * c for c in p) <= 1:
                    f.write("%.17g %.17g %.17g\n" % tuple(p))
                    count += 1
    meshes = [os.path.join(AFTER, "tests", "corpus", m) for m in ("bun_zipper.ply", "armadillo.off", "fandisk.off")]
    return {"ply": ply, "obj": obj, "incoherent": inc, "coherent": coh, "ball": ball, "meshes": meshes}


def run_json(cmd):
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return [json.loads(line) for line in out.splitlines() if line.startswith("{")]


def wall(cmd, repeat):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def measurements(inp, repeat, scratch):
    """The rows: (name, function(build folder) -> {metric: seconds})."""
    def read(build_dir):
        rows = run_json([os.path.join(build_dir, "bench", "solidkit_read_bench"), inp["ply"], inp["obj"],
                         "--repeat", str(repeat), "--no-openmesh"])
        return {f"read {os.path.basename(r['file'])}": r["solidkit"]["median_s"] for r in rows}

    def check(build_dir):
        r = run_json([os.path.join(build_dir, "bench", "solidkit_check_bench"), inp["ply"], "--repeat", str(repeat)])[0]
        return {"check: read": r["read_median_s"], "check: topology checks": r["compute_median_s"],
                "check: self-intersections": r["self_intersections_median_s"]}

    def massprops(build_dir):
        r = run_json([os.path.join(build_dir, "bench", "solidkit_massprops_bench"), inp["ply"],
                      "--repeat", str(repeat)])[0]
        return {"massprops: weld": r["weld_median_s"], "massprops: topology": r["topology_median_s"],
                "massprops: integration": r["compute_median_s"]}

    def hull(build_dir):
        out = {}
        for label, path in (("ball 1e6", inp["ball"]), ("spot vertices", inp["ply"])):
            r = run_json([os.path.join(build_dir, "bench", "solidkit_hull_bench"), path,
                          "--obj", os.path.join(scratch, "hull.obj"), "--repeat", str(repeat)])[0]
            out[f"hull {label}: core"] = r["core_s"]
            out[f"hull {label}: verification"] = r["verify_s"]
        return out

    def raycast(build_dir):
        out = {}
        for label in ("incoherent", "coherent"):
            times = []
            for _ in range(repeat):
                r = run_json([os.path.join(build_dir, "solidkit"), "raycast", inp["obj"], "--rays", inp[label],
                              "-o", os.path.join(scratch, "hits.txt"), "--output-format", "text", "--threads", "1",
                              "--stats"])[0]
                times.append(r["stats"]["trace_s"])
            out[f"raycast {label} 1e6, 1 thread: trace"] = statistics.median(times)
        return out

    def simplify(build_dir):
        return {f"simplify-hull {os.path.basename(m)} 32 vertices": wall(
            [os.path.join(build_dir, "solidkit"), "simplify-hull", m, "-o", os.path.join(scratch, "s.obj"),
             "--max-vertices", "32"], repeat) for m in inp["meshes"]}

    def startup(build_dir):
        return {"start-up (--version)": wall([os.path.join(build_dir, "solidkit"), "--version"], 4 * repeat)}

    return [("read", read), ("check", check), ("massprops", massprops), ("hull", hull), ("raycast", raycast),
            ("simplify-hull", simplify), ("start-up", startup)]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("before", help="checkout of the earlier commit")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--rounds", type=int, default=4)
    ap.add_argument("--scratch")
    ap.add_argument("--jobs", type=int, default=int(os.environ.get("JOBS", "2")))
    ap.add_argument("--only", help="comma-separated rows: read,check,massprops,hull,raycast,simplify-hull,start-up")
    args = ap.parse_args()
    before_build = build(os.path.abspath(args.before), args.jobs)
    after_build = build(AFTER, args.jobs)
    scratch = args.scratch or tempfile.mkdtemp(prefix="before_after.")
    os.makedirs(scratch, exist_ok=True)
    say(f"inputs in {scratch}")
    inp = make_inputs(scratch, os.path.join(before_build, "solidkit"))
    wanted = set(args.only.split(",")) if args.only else None
    results = {}  # metric -> {"before": [round medians], "after": [...]}
    log = open(os.path.join(scratch, "results.jsonl"), "w")
    for name, fn in measurements(inp, args.repeat, scratch):
        if wanted and name not in wanted:
            continue
        say(f"timing {name}")
        for k in range(args.rounds):
            # note: the order alternates (before first in even rounds, after first
            # in odd ones), so that whatever the first run of a pair pays (a cold
            # cache, a clock ramping up) falls on both builds alike.
            pair = (("before", before_build), ("after", after_build))
            for side, build_dir in (pair if k % 2 == 0 else pair[::-1]):
                for metric, seconds in fn(build_dir).items():
                    results.setdefault(metric, {"before": [], "after": []})[side].append(seconds)
                    log.write(json.dumps({"row": name, "metric": metric, "side": side, "round": k, "s": seconds}) + "\n")
    log.close()
    print("| measurement | before (median) | after (median) | after / before | spread between rounds |")
    print("|---|---:|---:|---:|---:|")
    for metric, sides in results.items():
        b, a = statistics.median(sides["before"]), statistics.median(sides["after"])
        spread = max(max(v) / min(v) for v in sides.values() if min(v) > 0)
        print(f"| {metric} | {b * 1e3:.1f} ms | {a * 1e3:.1f} ms | {a / b:.3f} | {spread:.3f} |")


if __name__ == "__main__":
    main()
