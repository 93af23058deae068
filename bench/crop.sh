#!/usr/bin/env bash
# Plane cuts and box crops: solidkit against trimesh slice_mesh_plane(cap=True)
# and manifold3d (trim_by_plane, intersection with a cube), in one run, through
# ../shared/bench/peer_crop.py; then the cap-area check (crop_section.py).
#
#   bash bench/crop.sh [--repeat N] [--no-section]
#
# Meshes: the 1M-triangle torus (torus_1024x512.obj, 1,048,576 triangles, made by
# ../shared/bench/gen.py's torus() in $PEERS_DATA, default ${TMPDIR:-/tmp}/peers-data,
# when missing) and the largest corpus mesh, spot_loop4 (1,499,136 triangles,
# converted to OBJ by `solidkit convert`: shortest exact digits, so every peer
# reads the same doubles). peer_crop.py's default plane and box (from the bbox;
# its plane keeps n·x >= d, solidkit's --plane keeps n·x + d <= 0: the same
# half-space is (-n, d)). Per mesh, waiting for an idle machine first:
#   trimesh        slice_mesh_plane(cap=True), in-process ("op": the cut alone)
#   manifold       Manifold(Mesh64) ("build") then trim_by_plane / ^ cube and
#                  to_mesh64 ("op"), in-process
#   solidkit       `solidkit crop IN -o OUT --plane|--box ... --json` through
#                  crop_cmd.sh, whole process (read + cut + check + write),
#                  OUT in memory (/dev/shm); solidkit_disk: OUT on disk
#   solidkit_core  solidkit_crop_bench: cutByPlane / cropByPlanes in memory,
#                  median of N ("cut_s"); also read_s and write_s
# with the same metrics for all (volume, volume_frac, faces, watertight).
# Then crop_section.py: every closed, consistently oriented mesh of
# ../shared/corpus (corpus.json's facts) and 5 seeded planes each, `solidkit
# crop --json`'s cap_area against the area of trimesh's section of the input
# (shapely, even-odd). Prints Markdown tables (bench/README.md keeps the last
# ones); raw JSON lines stay in $SCRATCH/results.jsonl and $SCRATCH/section.jsonl.
# Nothing here asserts a time: ratios in one run only.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"   # repo, corpus, peers, venv, build, jobs; bench_build, bench_peers, busy_cores
repeat=3
section=1
while [ $# -gt 0 ]; do
  case "$1" in
    --repeat) repeat="$2"; shift 2 ;;
    --no-section) section=0; shift ;;
    -h|--help) bench_help ;;
    *) bench_unknown "$1" ;;
  esac
done
say() { echo "crop: $*" >&2; }

bench_build solidkit-crop-bench-build.log solidkit_crop_bench
bench="$build/bench/solidkit_crop_bench"
bench_peers
"$py" -c 'import manifold3d, shapely' || { say "manifold3d or shapely is not importable from $py"; exit 3; }

data="${PEERS_DATA:-${TMPDIR:-/tmp}/peers-data}"
mkdir -p "$data"
torus="$data/torus_1024x512.obj"
if [ ! -f "$torus" ]; then
  say "generating $torus (../shared/bench/gen.py's torus)"
  "$py" -c 'import sys; sys.path.insert(0, sys.argv[1]); import gen; V, F = gen.torus(1024, 512); gen.write_obj(sys.argv[2], V, F)' \
    "$peers" "$torus"
fi
scratch="${SCRATCH:-$(mktemp -d "${TMPDIR:-/tmp}/solidkit-crop-bench.XXXXXX")}"
mkdir -p "$scratch"
results="$scratch/results.jsonl"
: > "$results"
xz -dkc "$corpus/spot_loop4.ply.xz" > "$scratch/spot_loop4.ply"
"$solidkit" convert "$scratch/spot_loop4.ply" -o "$scratch/spot_loop4.obj" >/dev/null

wait_idle() {
  local waited=0 busy
  while busy=$(busy_cores) && [ "$(awk -v b="$busy" 'BEGIN { print (b > 0.3) }')" = 1 ] && [ "$waited" -lt "${IDLE_WAIT_S:-120}" ]; do
    sleep 5; waited=$((waited + 7))
  done
  echo "{\"busy\": {\"cores\": $busy, \"waited_s\": $waited}}" >> "$results"
  [ "$waited" -lt "${IDLE_WAIT_S:-120}" ] || say "the machine is still busy ($busy cores): these numbers need a rerun on an idle machine"
}

# Outputs: the harness's files ({out}) in memory (/dev/shm where it is
# writable), so that the command's fsync before its rename (the durable,
# atomic write every command makes) waits for no disk; "solidkit_disk" is the
# same command with its output on the scratch folder's disk, for what a user
# writing to disk sees (on this VM's disk the fsync adds 50-200 ms, varying).
memdir="$scratch"
if [ -d /dev/shm ] && [ -w /dev/shm ]; then memdir=$(mktemp -d /dev/shm/solidkit-crop-bench.XXXXXX); fi
for input in "$torus" "$scratch/spot_loop4.obj"; do
  wait_idle
  say "$(basename "$input") (repeat $repeat)"
  TMPDIR="$memdir" "$py" "$peers/peer_crop.py" "$input" --peers trimesh,manifold --ops plane,box --repeat "$repeat" \
    --cmd "solidkit=bash $here/crop_cmd.sh $solidkit {op} {plane} {box} {in} {out}" \
    --cmd "solidkit_disk=bash $here/crop_cmd.sh $solidkit {op} {plane} {box} {in} {out} $scratch/disk" \
    --cmd "solidkit_core=$bench {in} --op {op} --peer-plane {plane} --box {box} --obj {out} --repeat $repeat" >> "$results"
done
rm -rf "$scratch/disk"
[ "$memdir" = "$scratch" ] || rm -rf "$memdir"
"$py" "$here/crop_table.py" "$results"
say "raw results: $results"

if [ "$section" = 1 ]; then
  wait_idle
  say "cap areas against trimesh's section (crop_section.py)"
  "$py" "$here/crop_section.py" "$solidkit" "$corpus" "$scratch/section" > "$scratch/section.jsonl"
  "$py" "$here/crop_section.py" --table "$scratch/section.jsonl"
  say "raw results: $scratch/section.jsonl"
fi
