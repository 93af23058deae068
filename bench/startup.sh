#!/usr/bin/env bash
# Start-up: how long `solidkit --version` and `solidkit info` on a one-triangle
# OBJ take from spawn to exit, against qconvex -V (Qhull's CLI) and /bin/true
# (the machine's floor for starting any process), in one run.
#
#   bash bench/startup.sh [--runs N] [--rounds R] [--before EXE]
#
# --before EXE: the same two solidkit rows for an earlier solidkit executable
# (git worktree add ../before COMMIT; build it), in the same turns.
# solidkit_startup_bench (bench/startup_bench.cpp) starts each program N times
# (default 1000) with posix_spawn and reports the median; the programs take
# turns, R rounds (default 3), and the table gives the median of the rounds'
# medians. Raw JSON lines in $SCRATCH/results.jsonl. Nothing is asserted.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"
runs=1000
rounds=3
before=""
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    --rounds) rounds="$2"; shift 2 ;;
    --before) before="$2"; shift 2 ;;
    -h|--help) bench_help ;;
    *) bench_unknown "$1" ;;
  esac
done
say() { echo "startup: $*" >&2; }

bench_build solidkit-startup-bench-build.log solidkit_startup_bench
scratch="${SCRATCH:-$(mktemp -d "${TMPDIR:-/tmp}/solidkit-startup-bench.XXXXXX")}"
mkdir -p "$scratch"
results="$scratch/results.jsonl"
: > "$results"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n' > "$scratch/triangle.obj"

spawn="$build/bench/solidkit_startup_bench"
rows=("solidkit --version|$solidkit --version" "solidkit info (one triangle)|$solidkit info $scratch/triangle.obj"
      "/bin/true|/bin/true")
if [ -n "$before" ]; then
  rows+=("before: solidkit --version|$before --version" "before: solidkit info (one triangle)|$before info $scratch/triangle.obj")
fi
if command -v qconvex >/dev/null; then rows+=("qconvex -V|$(command -v qconvex) -V"); fi
for round in $(seq "$rounds"); do
  for row in "${rows[@]}"; do
    name="${row%%|*}"
    read -r -a cmd <<< "${row#*|}"
    "$spawn" "$runs" "${cmd[@]}" | sed "s|^{|{\"row\":\"$name\",\"round\":$round,|" >> "$results"
  done
done
python3 - "$results" <<'PY'
import json, statistics, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
rows = list(dict.fromkeys(l["row"] for l in lines))
print("| program | start to exit, median of the rounds' medians | rounds' medians |")
print("|---|---:|---|")
for r in rows:
    m = [l["median_ms"] for l in lines if l["row"] == r]
    print(f"| {r} | {statistics.median(m):.2f} ms | {', '.join(f'{x:.2f}' for x in m)} |")
PY
say "raw results: $results"
