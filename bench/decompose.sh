#!/usr/bin/env bash
# Approximate convex decomposition: solidkit decompose against CoACD and V-HACD
# (vhacdx), each at its defaults, in one run, through ../shared/bench/
# peer_decompose.py, which scores every tool's hulls with the same code
# (hulls, total hull vertices, coverage of the mesh's interior, the fraction
# of the hulls outside the mesh, and the largest distance from a hull's
# surface outside the mesh to the mesh, over the diagonal: a concavity proxy).
# `solidkit score`, CoACD's own concavity for any tool's hulls, is still to
# come (issue 15); until then this is the common scale.
#
#   bash bench/decompose.sh [--meshes a,b,...] [--all] [--peers coacd,vhacdx] [--timeout S]
#
# Meshes: ../shared/acd/ (29 meshes of the V-HACD set), by default a quick
# subset of its closed ones (--all: every mesh; solidkit exits 4 on the open
# ones, since its preprocessing is still to come). Each is converted to OBJ by
# `solidkit convert` (shortest exact digits: every tool reads the same
# doubles). The machine is waited on until idle before each mesh. Nothing here
# asserts a time: ratios in one run only. Prints a Markdown table; raw JSON
# lines stay in $SCRATCH/results.jsonl.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"   # repo, corpus, peers, venv, build, jobs; bench_build, bench_peers, busy_cores
acd="$repo/../shared/acd"
meshes="chair,cup,block,eight,helix,hornbug,venus,table"
peer_list="coacd,vhacdx"
timeout=600
while [ $# -gt 0 ]; do
  case "$1" in
    --meshes) meshes="$2"; shift 2 ;;
    --all) meshes=$(cd "$acd" && ls *.off | sed 's/\.off$//' | paste -sd, -); shift ;;
    --peers) peer_list="$2"; shift 2 ;;
    --timeout) timeout="$2"; shift 2 ;;
    -h|--help) bench_help ;;
    *) bench_unknown "$1" ;;
  esac
done
say() { echo "decompose: $*" >&2; }

bench_build solidkit-decompose-bench-build.log
bench_peers
"$py" -c 'import coacd, vhacdx' || { say "coacd or vhacdx is not importable from $py (../shared/bench/setup.sh)"; exit 3; }

scratch="${SCRATCH:-$(mktemp -d "${TMPDIR:-/tmp}/solidkit-decompose-bench.XXXXXX")}"
mkdir -p "$scratch"
results="$scratch/results.jsonl"
: > "$results"

wait_idle() {
  local waited=0 busy
  while busy=$(busy_cores) && [ "$(awk -v b="$busy" 'BEGIN { print (b > 0.3) }')" = 1 ] && [ "$waited" -lt "${IDLE_WAIT_S:-120}" ]; do
    sleep 5; waited=$((waited + 7))
  done
  [ "$waited" -lt "${IDLE_WAIT_S:-120}" ] || say "the machine is still busy ($busy cores): these numbers need a rerun on an idle machine"
}

IFS=, read -r -a names <<< "$meshes"
for name in "${names[@]}"; do
  obj="$scratch/$name.obj"
  "$solidkit" convert "$acd/$name.off" -o "$obj" >/dev/null
  wait_idle
  say "$name"
  "$py" "$peers/peer_decompose.py" "$obj" --peers "$peer_list" --timeout "$timeout" \
    --cmd "solidkit=$solidkit decompose {in} -o {out}" >> "$results"
done
"$py" "$here/decompose_table.py" "$results"
say "raw results: $results"
