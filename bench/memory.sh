#!/usr/bin/env bash
# Memory: the ray tree's bytes per triangle against Embree's (embreex), and
# each command's peak resident set against the mesh's own arrays.
#
#   bash bench/memory.sh [--large]
#
# 1. The ray tree, in process, on spot_loop4 (1.5M triangles, float32 PLY):
#    solidkit_memory_bench (bench/memory_bench.cpp: RayTracer's resident set
#    after its build, its peak during it, both over the set before, and the
#    arrays it holds) on 1 and 2 threads, and memory_embree.py (embreex's
#    scene over the same float32 arrays, committed by one ray, measured the
#    same way). With --large also the torus of ../shared/bench/gen.py at
#    2896 x 1448 (8.4M triangles), written as float32, the size of the issue's
#    first figure.
# 2. The commands, each a process of its own on spot_loop4: its peak resident
#    set (getrusage's ru_maxrss of the child) over the mesh's arrays (24 bytes
#    a position and 12 a triangle: 36 MB here), the "at most 3x the mesh
#    plus the output" rule of issue 18.
#
# About a minute on 2 cores, plus the build. Raw JSON lines in
# $SCRATCH/results.jsonl. Nothing is asserted.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"
large=0
while [ $# -gt 0 ]; do
  case "$1" in
    --large) large=1; shift ;;
    -h|--help) bench_help ;;
    *) bench_unknown "$1" ;;
  esac
done
say() { echo "memory: $*" >&2; }

bench_build solidkit-memory-bench-build.log solidkit_memory_bench
bench_peers
scratch="${SCRATCH:-$(mktemp -d "${TMPDIR:-/tmp}/solidkit-memory-bench.XXXXXX")}"
mkdir -p "$scratch"
results="$scratch/results.jsonl"
: > "$results"

xz -dkc "$corpus/spot_loop4.ply.xz" > "$scratch/spot_loop4.ply"
meshes=("$scratch/spot_loop4.ply")
if [ "$large" = 1 ]; then
  say "writing the 2896 x 1448 torus as float32"
  "$py" - "$peers" "$scratch/torus.ply" <<'EOF'
import sys
import numpy as np
sys.path.insert(0, sys.argv[1])
import gen
V, F = gen.torus(2896, 1448)
header = ("ply\nformat binary_little_endian 1.0\n"
          f"element vertex {len(V)}\nproperty float x\nproperty float y\nproperty float z\n"
          f"element face {len(F)}\nproperty list uchar int vertex_indices\nend_header\n")
faces = np.zeros(len(F), dtype=[("n", "u1"), ("i", "<i4", 3)])
faces["n"] = 3
faces["i"] = F
with open(sys.argv[2], "wb") as f:
    f.write(header.encode())
    f.write(np.ascontiguousarray(V, dtype="<f4").tobytes())
    f.write(faces.tobytes())
EOF
  meshes+=("$scratch/torus.ply")
fi

for mesh in "${meshes[@]}"; do
  say "ray tree on $(basename "$mesh")"
  for threads in 1 2; do
    "$build/bench/solidkit_memory_bench" "$mesh" --threads "$threads" | sed "s/^{/{\"threads\":$threads,/" >> "$results"
  done
  "$py" "$here/memory_embree.py" "$mesh" | sed "s/^{/{\"file\":\"$(basename "$mesh")\",/" >> "$results"
done

say "commands on spot_loop4"
mesh="$scratch/spot_loop4.ply"
printf '0 0 5 0 0 -1\n0.1 0.2 5 0 0 -1\n' > "$scratch/rays.txt"
printf '0 0 0\n0.1 0.2 0.3\n' > "$scratch/points.txt"
"$py" - "$solidkit" "$mesh" "$scratch" >> "$results" <<'EOF'
import json, os, resource, subprocess, sys
solidkit, mesh, scratch = sys.argv[1:4]
info = json.loads(subprocess.run([solidkit, "info", mesh], capture_output=True, check=True).stdout)
mesh_bytes = 24 * info["vertices"] + 12 * info["triangles"]
commands = {
    "info": ["info", mesh],
    "massprops": ["massprops", mesh],
    "check": ["check", mesh],
    "hull": ["hull", mesh, "-o", f"{scratch}/hull.obj"],
    "simplify-hull": ["simplify-hull", mesh, "--max-vertices", "32", "-o", f"{scratch}/simple.obj"],
    "raycast": ["raycast", mesh, "--rays", f"{scratch}/rays.txt"],
    "inside": ["inside", mesh, "--points", f"{scratch}/points.txt"],
    "convert": ["convert", mesh, "-o", f"{scratch}/copy.ply"],
}
for name, args in commands.items():
    out = f"{scratch}/{name}.stdout"
    with open(out, "wb") as f:
        p = subprocess.Popen([solidkit, *args], stdout=f, stderr=subprocess.DEVNULL)
        _, status, usage = os.wait4(p.pid, 0)
    written = os.path.getsize(out) + sum(os.path.getsize(args[i + 1]) for i, a in enumerate(args) if a == "-o")
    print(json.dumps({"tool": "solidkit", "command": name, "exit": os.waitstatus_to_exitcode(status),
                      "peak_bytes": usage.ru_maxrss * 1024, "mesh_bytes": mesh_bytes, "output_bytes": written,
                      "peak_over_mesh": usage.ru_maxrss * 1024 / mesh_bytes}))
EOF

"$py" - "$results" <<'EOF'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
print("| mesh | tree | threads | resident B/triangle | peak B/triangle | held B/triangle (wide nodes, corners, order) |")
print("|---|---|---:|---:|---:|---|")
for r in rows:
    if "command" in r:
        continue
    name = r["file"].split("/")[-1]
    if r["tool"] == "embreex":
        print(f"| {name} | Embree (embreex) | 1 | {r['resident_bytes_per_triangle']:.1f} | {r['peak_bytes_per_triangle']:.1f} | |")
    else:
        h = r["held"]
        print(f"| {name} | solidkit | {r['threads']} | {r['resident_bytes_per_triangle']:.1f} | {r['peak_bytes_per_triangle']:.1f} | "
              f"{r['held_bytes_per_triangle']:.1f} ({h['wide_nodes']:.1f}, {h['corners']:.1f}, {h['order']:.1f}) |")
print()
print("| command on spot_loop4 | exit | peak MB | peak / mesh arrays | output MB |")
print("|---|---:|---:|---:|---:|")
for r in rows:
    if "command" in r:
        print(f"| {r['command']} | {r['exit']} | {r['peak_bytes'] / 1e6:.0f} | {r['peak_over_mesh']:.2f} | {r['output_bytes'] / 1e6:.1f} |")
EOF
say "raw results: $results"
