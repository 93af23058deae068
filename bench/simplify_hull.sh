#!/usr/bin/env bash
# Budgeted hulls: solidkit simplify-hull (inner, outer) against CoACD and V-HACD
# asked for one hull with the same vertex cap, at 8, 16, 32 and 64 vertices on
# twelve corpus meshes, in one run (bench/simplify_hull.py has the method).
#
#   bash bench/simplify_hull.sh [--budgets 8,16,32,64]
#
# Builds solidkit (Release) in build-bench/, makes the peer venv when it has no
# trimesh (../shared/bench/setup.sh installs coacd and vhacdx too), converts
# each mesh to OBJ with `solidkit convert`, runs simplify_hull.py, and prints a
# Markdown table (simplify_hull_table.py). Raw JSON lines stay in
# $SCRATCH/results.jsonl. About 10 minutes on 2 cores (V-HACD dominates).
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"
budgets=8,16,32,64
while [ $# -gt 0 ]; do
  case "$1" in
    --budgets) budgets="$2"; shift 2 ;;
    -h|--help) bench_help ;;
    *) bench_unknown "$1" ;;
  esac
done
say() { echo "simplify_hull: $*" >&2; }

bench_build solidkit-simplify-hull-bench-build.log
bench_peers
"$py" -c 'import coacd, vhacdx' || { say "coacd and vhacdx are not importable from $py (../shared/bench/setup.sh)"; exit 3; }
scratch="${SCRATCH:-$(mktemp -d "${TMPDIR:-/tmp}/solidkit-simplify-hull-bench.XXXXXX")}"
mkdir -p "$scratch"
results="$scratch/results.jsonl"
meshes=()
for f in "$repo/data/spot.obj" "$corpus/armadillo.off" "$corpus/bun_zipper.ply" "$corpus/fandisk.off" "$corpus/Fox.glb" \
         "$corpus/1002_tray_bottom.STL" "$corpus/couplingdown.off" "$corpus/featuretype.STL" "$corpus/teapot.obj" \
         "$corpus/rabbit.obj" "$corpus/CesiumMan.glb" "$corpus/elephant-with-holes.off"; do
  out="$scratch/$(basename "${f%.*}").obj"
  "$solidkit" convert "$f" -o "$out" > /dev/null
  meshes+=("$out")
done
"$py" "$here/simplify_hull.py" "$solidkit" "$scratch" "${meshes[@]}" --budgets "$budgets" > "$results"
"$py" "$here/simplify_hull_table.py" "$results"
say "raw results: $results"
