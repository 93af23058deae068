#!/usr/bin/env bash
# Ray casting: solidkit against Embree (embreex), Open3D's RaycastingScene and
# trimesh's default ray engine, in one run, through ../shared/bench/peer_raycast.py.
#
#   bash bench/raycast.sh [--repeat N]
#
# Meshes: the largest corpus mesh (spot_loop4, 1,499,136 triangles) and a
# mid-size one (bun_zipper, 69,451 triangles), converted to OBJ by `solidkit
# convert` (shortest exact digits). Rays: 1e6 incoherent and 1e6 coherent per
# mesh (raycast_rays.py). Peers: embreex (single thread, float32), open3d (all
# cores, float32), trimesh_embree (trimesh's default engine when embreex is
# installed), and solidkit on 1 and on all threads through raycast_cmd.sh
# (whole process timed; its own trace time is "query_s", the BVH build
# "build_s"). peer_raycast.py compares every peer's hit/miss and t with the
# first peer's (embreex). Prints a Markdown table (raycast_table.py); raw JSON
# lines in $SCRATCH/results.jsonl. No time is asserted.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"
repeat=3
while [ $# -gt 0 ]; do
  case "$1" in
    --repeat) repeat="$2"; shift 2 ;;
    -h|--help) bench_help ;;
    *) bench_unknown "$1" ;;
  esac
done
say() { echo "raycast: $*" >&2; }

bench_build solidkit-raycast-bench-build.log
bench_peers
scratch="${SCRATCH:-$(mktemp -d "${TMPDIR:-/tmp}/solidkit-raycast-bench.XXXXXX")}"
mkdir -p "$scratch"
results="$scratch/results.jsonl"
: > "$results"

xz -dkc "$corpus/spot_loop4.ply.xz" > "$scratch/spot_loop4.ply"
"$solidkit" convert "$scratch/spot_loop4.ply" -o "$scratch/spot_loop4.obj" >/dev/null
"$solidkit" convert "$corpus/bun_zipper.ply" -o "$scratch/bun_zipper.obj" >/dev/null
threads=$(nproc)
for mesh in spot_loop4 bun_zipper; do
  "$py" "$here/raycast_rays.py" "$scratch/$mesh.obj" "$scratch/$mesh"
  for kind in incoherent coherent; do
    say "$mesh $kind"
    "$py" "$peers/peer_raycast.py" "$scratch/$mesh.obj" "$scratch/${mesh}_$kind.txt" \
      --peers embreex,open3d,trimesh_embree --repeat "$repeat" --tag "$kind" \
      --cmd "solidkit_1t=bash $here/raycast_cmd.sh $solidkit 1 {mesh} {rays} {out}" \
      --cmd "solidkit_${threads}t=bash $here/raycast_cmd.sh $solidkit $threads {mesh} {rays} {out}" >> "$results"
  done
done
"$py" "$here/raycast_table.py" "$results"
say "raw results: $results"
