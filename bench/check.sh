#!/usr/bin/env bash
# `solidkit check` against trimesh's is_watertight + is_winding_consistent, in
# one run, on the largest corpus mesh (../shared/corpus/spot_loop4.ply.xz,
# 1,499,136 triangles).
#
#   bash bench/check.sh [--repeat N]
#
# Builds solidkit and solidkit_check_bench (Release) in build-bench/, makes the
# peer venv when it has no trimesh, unpacks the mesh (binary PLY, read by both),
# and times, medians of N (default 5):
#   1. solidkit_check_bench: read; the topology checks (checkSolid without the
#      self-intersection pass); the self-intersection pass alone; read + topology;
#   2. check_trimesh.py: trimesh.load; is_watertight + is_winding_consistent on a
#      fresh Trimesh; load + both;
#   3. whole processes: `solidkit check FILE` (every check) and with
#      --no-self-intersections.
# Prints a Markdown table; raw JSON lines in $SCRATCH/results.jsonl. Nothing is
# asserted: the figures mean something as ratios within the run.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"
repeat=5
while [ $# -gt 0 ]; do
  case "$1" in
    --repeat) repeat="$2"; shift 2 ;;
    -h|--help) bench_help ;;
    *) bench_unknown "$1" ;;
  esac
done
say() { echo "check: $*" >&2; }

bench_build solidkit-check-bench-build.log solidkit_check_bench
bench_peers
scratch="${SCRATCH:-$(mktemp -d "${TMPDIR:-/tmp}/solidkit-check-bench.XXXXXX")}"
mkdir -p "$scratch"
results="$scratch/results.jsonl"
: > "$results"
mesh="$scratch/spot_loop4.ply"
xz -dkc "$corpus/spot_loop4.ply.xz" > "$mesh"

say "solidkit_check_bench"
"$build/bench/solidkit_check_bench" "$mesh" --repeat "$repeat" >> "$results"
say "trimesh"
"$py" "$here/check_trimesh.py" "$mesh" --repeat "$repeat" >> "$results"
whole() {  # whole LABEL ARGS...: median wall time of $repeat runs (after one warm-up)
  local label="$1"; shift
  local rc=0
  "$solidkit" check "$mesh" "$@" > /dev/null || rc=$?
  [ "$rc" -le 1 ] || { say "solidkit check $* exited $rc"; exit 3; }
  local times=()
  for _ in $(seq "$repeat"); do
    local t0 t1
    t0=$(date +%s.%N)
    "$solidkit" check "$mesh" "$@" > /dev/null || [ $? -eq 1 ]
    t1=$(date +%s.%N)
    times+=("$(echo "$t1 - $t0" | bc -l)")
  done
  printf '%s\n' "${times[@]}" | sort -g | awk -v label="$label" '{ a[NR] = $1 } END {
    m = (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2
    printf "{\"tool\": \"%s\", \"whole_median_s\": %.6f}\n", label, m }' >> "$results"
}
say "whole processes"
whole solidkit_check
whole solidkit_check_no_self --no-self-intersections --require closed,manifold,oriented,outward
"$py" - "$results" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
by = {r["tool"]: r for r in rows}
s, t = by["solidkit"], by["trimesh"]
def ms(x): return f"{x * 1e3:.1f} ms" if x < 1 else f"{x:.2f} s"
print("| step | solidkit | trimesh | trimesh / solidkit |")
print("|---|---:|---:|---:|")
for key, name in [("read_median_s", "read"), ("compute_median_s", "checks, loading excluded"),
                  ("both_median_s", "checks, loading included")]:
    print(f"| {name} | {ms(s[key])} | {ms(t[key])} | {t[key] / s[key]:.2f}x |")
print(f"| self-intersection pass (solidkit only) | {ms(s['self_intersections_median_s'])} | - | - |")
print(f"| whole `solidkit check` (every check) | {ms(by['solidkit_check']['whole_median_s'])} | - | - |")
print(f"| whole `solidkit check --no-self-intersections` | {ms(by['solidkit_check_no_self']['whole_median_s'])} | - | - |")
print()
print(f"Verdicts: solidkit closed={s['watertight']} oriented={s['winding_consistent']} "
      f"self_intersections={s['self_intersections']}; trimesh watertight={t['watertight']} "
      f"winding_consistent={t['winding_consistent']} (trimesh {t['trimesh_version']}).")
PY
say "raw results: $results"
