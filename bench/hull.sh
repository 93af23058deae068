#!/usr/bin/env bash
# Convex hulls: solidkit against Qhull (qconvex and scipy.spatial.ConvexHull) and
# manifold3d's hull_points, in one run, through ../shared/bench/peer_hull.py.
#
#   bash bench/hull.sh [--repeat N] [--quick]
#
# Inputs: 1e4, 1e5 and 1e6 points in a ball and on a sphere surface (every point
# extreme), from ../shared/bench/gen.py (made in $PEERS_DATA, default
# ${TMPDIR:-/tmp}/peers-data, when missing), and the vertices of every corpus mesh
# (../shared/corpus, converted to OBJ by `solidkit convert`: shortest exact digits,
# so every peer reads the same doubles). --quick: 1e4 and 1e5 only, no corpus.
# Per input, waiting for an idle machine first, peer_hull.py runs
#   scipy     Qhull "Qt" in-process (compute only: arrays in, simplices out)
#   qconvex   Qhull's CLI, whole process (text parse included)
#   manifold  manifold3d Manifold.hull_points in-process (compute only)
#   solidkit       `solidkit hull IN -o OUT`, whole process (read + hull + verify + write)
#   solidkit_core  solidkit_hull_bench: solidkit::convexHull in memory, median of N ("core_s")
# with the same metrics for all (hull vertices, facets, volume, the largest input
# distance outside the hull). sphere_1e6 runs once per peer (Qhull takes ~10 s).
# Prints a Markdown table (bench/README.md keeps the last one); raw JSON lines stay
# in $SCRATCH/results.jsonl. Nothing here asserts a time: ratios in one run only.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"   # repo, corpus, peers, venv, build, jobs; bench_build, bench_peers, busy_cores
repeat=3
quick=0
while [ $# -gt 0 ]; do
  case "$1" in
    --repeat) repeat="$2"; shift 2 ;;
    --quick) quick=1; shift ;;
    -h|--help) bench_help ;;
    *) bench_unknown "$1" ;;
  esac
done
say() { echo "hull: $*" >&2; }

bench_build solidkit-hull-bench-build.log solidkit_hull_bench
bench="$build/bench/solidkit_hull_bench"
bench_peers

data="${PEERS_DATA:-${TMPDIR:-/tmp}/peers-data}"
if [ ! -f "$data/sphere_1e6.xyz" ]; then
  say "generating the synthetic inputs in $data (../shared/bench/gen.py)"
  "$py" "$peers/gen.py" "$data" >&2
fi
scratch="${SCRATCH:-$(mktemp -d "${TMPDIR:-/tmp}/solidkit-hull-bench.XXXXXX")}"
mkdir -p "$scratch"
results="$scratch/results.jsonl"
: > "$results"

inputs=()
sizes="1e4 1e5 1e6"
[ "$quick" = 1 ] && sizes="1e4 1e5"
for kind in ball sphere; do
  for n in $sizes; do inputs+=("$data/${kind}_$n.xyz"); done
done
if [ "$quick" = 0 ]; then
  for mesh in "$corpus"/*; do
    case "$mesh" in *.obj|*.off|*.ply|*.stl|*.STL|*.glb|*.gltf) ;; *) continue ;; esac
    out="$scratch/$(basename "${mesh%.*}").obj"
    if "$solidkit" convert "$mesh" -o "$out" >/dev/null 2>&1; then inputs+=("$out"); fi
  done
  # The largest corpus mesh ships compressed.
  if [ -f "$corpus/spot_loop4.ply.xz" ]; then
    xz -dkc "$corpus/spot_loop4.ply.xz" > "$scratch/spot_loop4.ply"
    "$solidkit" convert "$scratch/spot_loop4.ply" -o "$scratch/spot_loop4.obj" >/dev/null && inputs+=("$scratch/spot_loop4.obj")
  fi
fi

wait_idle() {
  local waited=0
  while [ "$(awk -v b="$(busy_cores)" 'BEGIN { print (b > 0.3) }')" = 1 ] && [ "$waited" -lt "${IDLE_WAIT_S:-120}" ]; do
    sleep 5; waited=$((waited + 7))
  done
}

for input in "${inputs[@]}"; do
  r="$repeat"
  case "$input" in *sphere_1e6*) r=1 ;; esac
  wait_idle
  say "$(basename "$input") (repeat $r)"
  "$py" "$peers/peer_hull.py" "$input" --peers scipy,qconvex,manifold --repeat "$r" \
    --cmd "solidkit=$solidkit hull {in} -o {out}" \
    --cmd "solidkit_core=$bench {in} --obj {out} --repeat $r" >> "$results"
done
"$py" "$here/hull_table.py" "$results"
say "raw results: $results"
