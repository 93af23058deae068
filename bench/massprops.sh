#!/usr/bin/env bash
# Mass properties of solidkit against trimesh's mass_properties, in one run, on
# the largest closed corpus mesh (../shared/corpus/spot_loop4.ply.xz, 1.5M triangles).
#
#   bash bench/massprops.sh [--repeat N] [--whole-repeat N] [--offsets "1e3 1e4 1e6"] [--no-reference]
#
# Steps: build solidkit + solidkit_massprops_bench (Release, -DSOLIDKIT_BENCH=ON) in
# build-bench/ (the cmake line of read_throughput.sh); make the peer venv with
# ../shared/bench/setup.sh when it has no trimesh; unpack the mesh into a scratch
# folder; write it snapped to a fine grid (so that every move below is exact) and
# moved copies of that (binary PLY, double coordinates, every vertex + (t, t, t)
# for each offset t); then, waiting for an idle machine before each timed block:
#   1. solidkit_massprops_bench FILE --repeat N: read (solidkit::io::readMesh) and
#      compute (solidMassProperties + principalFrame) medians, and the results; also
#      the weld and topology checks that `solidkit massprops` runs before integrating;
#   2. massprops_trimesh.py FILE --repeat N --whole-repeat M (venv python):
#      trimesh.load, mass_properties on a fresh Trimesh, whole `python -c` process;
#   3. the whole command `solidkit massprops FILE`: median of M process runs;
#   4. both tools once on the snapped mesh and every moved copy (agreement only);
#   5. ../shared/bench/peer_massprops.py on an OBJ copy (solidkit convert, shortest
#      exact digits: the same numbers) with its float64 math.fsum reference, trimesh,
#      and `solidkit massprops` through the harness's --cmd hook (--no-reference skips it).
# Prints Markdown tables (agreement, timing, translation, reference; bench/README.md
# shows them). Raw JSON lines stay in $SCRATCH/results.jsonl. Env: SCRATCH (default:
# mktemp -d under ${TMPDIR:-/tmp}), PEERS_VENV (default
# ${XDG_CACHE_HOME:-$HOME/.cache}/solidkit-peers), JOBS (2), IDLE_WAIT_S (120: how long
# to wait, per timed block, for other work on the machine to stop).
# Nothing here asserts a time or a tolerance: the figures are reported, not judged.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"   # repo, corpus, peers, venv, build, jobs; bench_build, bench_peers, busy_cores
repeat=5
whole_repeat=5
offsets="1e3 1e4 1e6"
reference=1

while [ $# -gt 0 ]; do
  case "$1" in
    --repeat) repeat="$2"; shift 2 ;;
    --whole-repeat) whole_repeat="$2"; shift 2 ;;
    --offsets) offsets="$2"; shift 2 ;;
    --no-reference) reference=0; shift ;;
    -h|--help) bench_help ;;
    *) bench_unknown "$1" ;;
  esac
done

say() { echo "massprops: $*" >&2; }

src="$corpus/spot_loop4.ply.xz"
[ -f "$src" ] || { say "missing $src (the shared corpus sits beside the repository)"; exit 3; }

# ---- build and peers ------------------------------------------------------------
bench_build solidkit-massprops-bench-build.log solidkit_massprops_bench
bench="$build/bench/solidkit_massprops_bench"
bench_peers

# ---- inputs --------------------------------------------------------------------
scratch="${SCRATCH:-$(mktemp -d "${TMPDIR:-/tmp}/solidkit-massprops-bench.XXXXXX")}"
mkdir -p "$scratch"
say "scratch folder $scratch"
mesh="$scratch/spot_loop4.ply"
xz -dkc "$src" > "$mesh"   # float32 binary PLY, as in the corpus

results="$scratch/results.jsonl"
: > "$results"

# Translated copies. Adding t to a float32 coordinate can round (the sum needs more
# than 53 bits when the coordinate is tiny), and then the copy is not the mesh
# moved. So the mesh is first snapped to the grid of spacing ulp(T), T the power
# of two above the largest |coordinate + t|: every coordinate of the snapped mesh
# plus any offset t is then exact (checked: "inexact_coordinates" must be 0).
# The snap moves coordinates by less than ulp(T)/2 (2^-33 for offsets up to 1e6,
# against a bounding-box diagonal of 2.6). The snapped mesh is written as offset
# "0", the base of the origin-dependence rows; every copy is a binary PLY with
# double coordinates, so both tools read exactly the doubles written.
say "writing the snapped mesh and its translated copies (offsets: $offsets)"
# shellcheck disable=SC2086
"$py" - "$mesh" "$scratch" $offsets >> "$results" <<'PY'
import json, math, os, sys
import numpy as np
import trimesh

src, out_dir, offsets = sys.argv[1], sys.argv[2], sys.argv[3:]
m = trimesh.load(src, process=False, force="mesh")
V = np.asarray(m.vertices, dtype=np.float64)
F = np.asarray(m.faces, dtype=np.int64)
big = max([float(t) for t in offsets] + [1.0]) + float(np.abs(V).max())
T = 2.0 ** math.ceil(math.log2(big))
S = (V + T) - T  # multiples of ulp(T): exact under any shift up to T
snapped = int(np.count_nonzero(S != V))
faces = np.empty(len(F), dtype=[("n", "u1"), ("v", "<i4", (3,))])
faces["n"] = 3
faces["v"] = F
for text in ["0"] + offsets:
    t = float(text)
    W = S + t
    inexact = int(np.count_nonzero((W - t) != S))
    path = os.path.join(out_dir, f"spot_shift_{text}.ply")
    header = ("ply\nformat binary_little_endian 1.0\ncomment spot_loop4 snapped to multiples of "
              f"{np.spacing(T):.17g}, translated by (t, t, t), t = {text}\n"
              f"element vertex {len(W)}\nproperty double x\nproperty double y\nproperty double z\n"
              f"element face {len(F)}\nproperty list uchar int vertex_indices\nend_header\n")
    with open(path, "wb") as f:
        f.write(header.encode("ascii"))
        f.write(W.astype("<f8").tobytes())
        f.write(faces.tobytes())
    print(json.dumps({"role": "translated_file", "offset": text, "file": os.path.basename(path),
                      "coordinates": int(W.size), "inexact_coordinates": inexact, "grid": float(np.spacing(T)),
                      "snapped_coordinates": snapped, "snap_max_abs": float(np.abs(S - V).max())}))
PY

# ---- idle wait -----------------------------------------------------------------
# Other work on this machine (colleagues' compiles) skews the timings. Before each
# timed block, wait up to IDLE_WAIT_S seconds for less than half a core to be busy
# over 2 s (the rule of read_throughput.sh), and record how busy it was.
wait_idle() {  # wait_idle LABEL; sets $busy and records it
  local until=$(( $(date +%s) + ${IDLE_WAIT_S:-120} ))
  while :; do
    busy=$(busy_cores)
    if awk -v b="$busy" 'BEGIN { exit !(b < 0.5) }'; then break; fi
    if [ "$(date +%s)" -ge "$until" ]; then say "still busy ($busy cores); timing anyway"; break; fi
    say "the machine is busy ($busy cores in use by other work); waiting before timing $1"
    sleep 1
  done
  printf '{"role": "busy", "block": "%s", "cores_before": %s}\n' "$1" "$busy" >> "$results"
}

# record ROLE OFFSET COMMAND...: one JSON line {"role", "offset", "data": <the command's JSON line>}
record() {
  local role="$1" offset="$2" out
  shift 2
  out=$("$@" | tail -n 1) || say "$role ${offset}: $(basename "$1") failed"
  [ -n "$out" ] || out='{"error": "no output"}'
  printf '{"role": "%s", "offset": "%s", "data": %s}\n' "$role" "$offset" "$out" >> "$results"
}

# Whole-command timer: one untimed warm-up run, then N runs of the process.
time_whole() {  # time_whole N COMMAND...
  "$py" - "$@" <<'PY'
import json, statistics, subprocess, sys, time
n, cmd = int(sys.argv[1]), sys.argv[2:]
def run():
    start = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    elapsed = time.perf_counter() - start
    if p.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)}: exit {p.returncode}: {p.stderr.strip()[-300:]}")
    return elapsed, p.stdout
_, out = run()
times = [run()[0] for _ in range(n)]
j = json.loads(out)
print(json.dumps({"tool": "solidkit massprops", "whole_median_s": statistics.median(times), "whole_times_s": times,
                  "volume": j["volume"], "center_mass": j["center_of_mass"], "inertia": j["inertia"],
                  "closed": j.get("closed"), "warnings": j.get("warnings")}))
PY
}

# ---- run -----------------------------------------------------------------------
{
  printf '{"role": "run", "date": "%s", "cpus": %s, "cpu": "%s", "solidkit": "%s", "compiler": "%s", ' \
    "$(date -u +%Y-%m-%dT%H:%M:%SZ)" "$(nproc)" "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')" \
    "$("$solidkit" --version 2>/dev/null | head -n 1)" \
    "$("$(sed -n 's/^CMAKE_CXX_COMPILER:[^=]*=//p' "$build/CMakeCache.txt")" --version 2>/dev/null | head -n 1)"
  printf '"trimesh": "%s", "numpy": "%s", "python": "%s", "repeat": %s, "whole_repeat": %s}\n' \
    "$("$py" -c 'import trimesh; print(trimesh.__version__)')" "$("$py" -c 'import numpy; print(numpy.__version__)')" \
    "$("$py" -c 'import platform; print(platform.python_version())')" "$repeat" "$whole_repeat"
} >> "$results"

say "timing solidkit_massprops_bench (1 warm-up + $repeat)"
wait_idle solidkit
record solidkit 0 "$bench" "$mesh" --repeat "$repeat"
say "timing trimesh (1 warm-up + $repeat; whole process 1 + $whole_repeat)"
wait_idle trimesh
record trimesh 0 "$py" "$here/massprops_trimesh.py" "$mesh" --repeat "$repeat" --whole-repeat "$whole_repeat"
say "timing the whole command: solidkit massprops (1 warm-up + $whole_repeat)"
wait_idle solidkit_cli
record solidkit_cli 0 time_whole "$whole_repeat" "$solidkit" massprops "$mesh"
printf '{"role": "busy", "block": "after", "cores_after": %s}\n' "$(busy_cores)" >> "$results"

for t in 0 $offsets; do
  say "snapped copy translated by ($t, $t, $t): both tools, once each"
  record solidkit_shift "$t" "$bench" "$scratch/spot_shift_$t.ply" --repeat 1
  record trimesh_shift "$t" "$py" "$here/massprops_trimesh.py" "$scratch/spot_shift_$t.ply" --repeat 1
done

if [ "$reference" = 1 ]; then
  say "independent reference: ../shared/bench/peer_massprops.py on an OBJ copy"
  if "$solidkit" convert "$mesh" -o "$scratch/spot.obj" >/dev/null 2>"$scratch/convert.err"; then
    # The harness's --cmd contract wants the last stdout line to be one JSON object
    # with "center_mass"; `solidkit massprops` prints indented JSON with "center_of_mass".
    adapter="$(printf '%q' "$py") -c 'import json,sys; j=json.load(sys.stdin); j[\"center_mass\"]=j[\"center_of_mass\"]; print(json.dumps(j))'"
    record reference 0 "$py" "$peers/peer_massprops.py" "$scratch/spot.obj" --peers ref,trimesh --repeat 1 \
      --cmd "solidkit=$(printf '%q' "$solidkit") massprops {in} | $adapter"
  else
    say "solidkit convert to OBJ failed: $(tail -n 1 "$scratch/convert.err"); no reference rows"
  fi
fi

# ---- report --------------------------------------------------------------------
"$py" - "$results" <<'PY'
import json, math, sys

lines = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
run = next(l for l in lines if l["role"] == "run")
busy = {l["block"]: l.get("cores_before", l.get("cores_after")) for l in lines if l["role"] == "busy"}
data = {(l["role"], l["offset"]): l["data"] for l in lines if "data" in l}
shifted = {l["offset"]: l for l in lines if l["role"] == "translated_file"}
sk, tm, cli = data.get(("solidkit", "0"), {}), data.get(("trimesh", "0"), {}), data.get(("solidkit_cli", "0"), {})

def num(x, digits=16):
    return "n/a" if x is None else f"{x:.{digits}g}"

def diff(x):
    if x is None:
        return "n/a"
    return "0" if x == 0 else f"{x:.1e}"

def secs(x):
    return "n/a" if x is None else (f"{x:.3f} s" if x >= 0.1 else f"{x * 1000:.1f} ms")

def rel(a, b):
    s = max(abs(a), abs(b))
    return abs(a - b) / s if s > 0 else 0.0

def maxabs(m):
    return max(abs(x) for row in m for x in row)

print(f"Mass properties, {run['date'][:10]}, {run['cpus']} cores ({run['cpu']}); {run['solidkit']} ({run['compiler']}), "
      f"trimesh {run['trimesh']} (numpy {run['numpy']}, Python {run['python']}); medians of {run['repeat']} "
      f"(read, compute) and {run['whole_repeat']} (whole command) after one warm-up.")
print()
for name, d in (("solidkit", sk), ("trimesh", tm), ("solidkit massprops", cli)):
    if "error" in d or not d:
        print(f"- {name} failed: {d.get('error', 'no result')}")
if sk and tm and "error" not in sk and "error" not in tm:
    diag = sk["bbox_diagonal"]
    print(f"Agreement on `{sk['file']}` ({sk['vertices']:,} vertices, {sk['triangles']:,} triangles; "
          f"bounding-box diagonal {diag:.6g}; density 1, inertia about the centre of mass):")
    print()
    print("| quantity | solidkit | trimesh | relative difference |")
    print("|---|---:|---:|---:|")
    print(f"| volume | {num(sk['volume'])} | {num(tm['volume'])} | {diff(rel(sk['volume'], tm['volume']))} |")
    for k, axis in enumerate("xyz"):
        a, b = sk["center_mass"][k], tm["center_mass"][k]
        print(f"| centre of mass {axis} (/ bbox diagonal) | {num(a)} | {num(b)} | {diff(abs(a - b) / diag)} |")
    Is, It = sk["inertia"], tm["inertia"]
    scale = max(maxabs(Is), maxabs(It))
    for (i, j) in ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)):
        name = "xyz"[i] + "xyz"[j]
        print(f"| inertia {name} (/ max abs entry) | {num(Is[i][j])} | {num(It[i][j])} | "
              f"{diff(abs(Is[i][j] - It[i][j]) / scale)} |")
    worst = max(abs(Is[i][j] - It[i][j]) for i in range(3) for j in range(3)) / scale
    print(f"| inertia, all entries (max abs diff / max abs entry) | | | {diff(worst)} |")
    print()
    print("Timing (the same run, back to back):")
    print()
    print("| step | solidkit | trimesh | trimesh / solidkit |")
    print("|---|---:|---:|---:|")
    def row(label, a, b):
        ratio = f"{b / a:.1f}x" if a and b else "n/a"
        print(f"| {label} | {secs(a)} | {secs(b)} | {ratio} |")
    row("read (`readMesh` / `trimesh.load`)", sk["read_median_s"], tm["read_median_s"])
    row("compute (`solidMassProperties` + `principalFrame` / `mass_properties`), every core", sk["compute_median_s"], tm["compute_median_s"])
    if sk.get("compute_one_thread_median_s"):
        row("compute, one thread", sk["compute_one_thread_median_s"], tm["compute_median_s"])
    row("read + compute", sk["read_median_s"] + sk["compute_median_s"], tm["read_median_s"] + tm["compute_median_s"])
    row("whole command (`solidkit massprops FILE` / `python -c` load + mass_properties)",
        cli.get("whole_median_s"), tm.get("whole_median_s"))
    print(f"| in the whole: weld of coincident positions (`weldPositions`) | {secs(sk.get('weld_median_s'))} | "
          "not done | |")
    print(f"| in the whole: closed and oriented? (`analyzeEdges`; `countFlippedTriangles` only when inconsistent) | "
          f"{secs(sk.get('topology_median_s'))} | not done | |")
    print(f"| in the whole: process start-up and `import trimesh` | n/a | {secs(tm.get('whole_import_median_s'))} | |")
    print(f"| compute / read | {sk['compute_median_s'] / sk['read_median_s']:.2f} | "
          f"{tm['compute_median_s'] / tm['read_median_s']:.2f} | |")
    if sk.get("compute_one_thread_median_s"):
        print(f"| compute / read, one thread | {sk['compute_one_thread_median_s'] / sk['read_median_s']:.2f} | | |")
    print()
    def spread(label, times):
        return f"{label} {min(times):.3f}-{max(times):.3f} s" if times else f"{label} n/a"
    print("- spread of the timed runs (min-max): " + ", ".join([
        spread("solidkit read", sk.get("read_times_s")), spread("compute", sk.get("compute_times_s")),
        spread("compute on one thread", sk.get("compute_one_thread_times_s")),
        spread("whole", cli.get("whole_times_s")), spread("trimesh read", tm.get("read_times_s")),
        spread("compute", tm.get("compute_times_s")), spread("whole", tm.get("whole_times_s"))]))
    print(f"- other load (cores busy with other work over 2 s before each block): solidkit {busy.get('solidkit')}, "
          f"trimesh {busy.get('trimesh')}, solidkit massprops {busy.get('solidkit_cli')}, after {busy.get('after')}")
    if cli and "error" not in cli:
        print(f"- `solidkit massprops` reported closed={cli.get('closed')}, volume {num(cli['volume'])} "
              f"(relative difference to the bench's: {diff(rel(cli['volume'], sk['volume']))})")
    print()

    offs = [o for o in shifted if o != "0" and ("solidkit_shift", o) in data]
    base_sk = data.get(("solidkit_shift", "0"), {})
    base_tm = data.get(("trimesh_shift", "0"), {})
    if offs and shifted.get("0"):
        s0 = shifted["0"]
        print(f"Origin dependence: the mesh snapped to multiples of {s0['grid']:.3g} ({s0['snapped_coordinates']:,} "
              f"coordinates moved, by at most {s0['snap_max_abs']:.2g}) so that every move below is exact, then moved "
              "by (t, t, t); change against each tool's own result on the snapped, unmoved mesh (volume: relative; "
              "centre of mass minus t: / bbox diagonal; inertia: max abs entry difference / max abs entry):")
        print()
        print("| offset t | coordinates rounded by the move | solidkit volume | solidkit centre of mass | "
              "solidkit inertia | trimesh volume | trimesh centre of mass | trimesh inertia | "
              "centre of mass storage bound |")
        print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
        def changes(base, moved, t):
            for d in (base, moved):
                if not d or "error" in d:
                    return ["failed: " + str(d.get("error", "no result"))[:60]] * 3
            dv = rel(moved["volume"], base["volume"])
            dc = sum(((moved["center_mass"][k] - t) - base["center_mass"][k]) ** 2 for k in range(3)) ** 0.5 / diag
            di = max(abs(moved["inertia"][i][j] - base["inertia"][i][j]) for i in range(3) for j in range(3))
            return [diff(dv), diff(dc), diff(di / maxabs(base["inertia"]))]
        for o in offs:
            t = float(o)
            f = shifted[o]
            cells = (changes(base_sk, data.get(("solidkit_shift", o), {}), t) +
                     changes(base_tm, data.get(("trimesh_shift", o), {}), t))
            # A double near t holds a coordinate to ulp(t)/2: the centre of mass moved
            # to t cannot be reported closer than sqrt(3) ulp(t)/2 to the exact one.
            bound = 3 ** 0.5 * (math.ulp(t + max(abs(x) for x in base_sk["center_mass"])) / 2) / diag
            print(f"| {o} | {f['inexact_coordinates']:,} of {f['coordinates']:,} | " + " | ".join(cells) +
                  f" | {diff(bound)} |")
        print()
        print("- centre of mass storage bound: sqrt(3) ulp(t)/2 / bbox diagonal, the rounding of a double "
              "near t; a change at or below it is the output format's, not the method's")
        print()

ref = data.get(("reference", "0"))
if ref is not None:
    if "results" not in ref:
        print(f"- reference harness failed: {ref.get('error', ref)}")
    else:
        print(f"Against the float64 math.fsum reference of ../shared/bench/peer_massprops.py, on `{ref['input']}` "
              f"(the same mesh as OBJ):")
        print()
        print("| peer | volume | centre of mass (/ bbox diagonal) | inertia (max abs diff / max abs entry) | area |")
        print("|---|---:|---:|---:|---:|")
        for r in ref["results"]:
            if r["peer"] == "ref":
                continue
            if "error" in r:
                print(f"| {r['peer']} | failed: {r['error'][:80]} | | | |")
                continue
            label = "solidkit massprops (--cmd)" if r["peer"] == "solidkit" else f"{r['peer']} {r.get('version') or ''}".strip()
            print(f"| {label} | {diff(r.get('vol_rel_err'))} | {diff(r.get('com_err_rel'))} | "
                  f"{diff(r.get('inertia_rel_err'))} | {diff(r.get('area_rel_err'))} |")
        print()
print(f"raw JSON lines: {sys.argv[1]}")
PY
