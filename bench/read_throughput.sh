#!/usr/bin/env bash
# Read throughput of solidkit against OpenMesh's read_mesh and trimesh.load, in
# one run, on the largest corpus mesh written in every format solidkit writes.
#
#   bash bench/read_throughput.sh [--repeat N] [--trimesh-repeat N]
#
# Steps: build solidkit + solidkit_read_bench (Release, -DSOLIDKIT_BENCH=ON) in
# build-bench/; make the peer venv with ../shared/bench/setup.sh when it is
# missing; unpack ../shared/corpus/spot_loop4.ply.xz into a scratch folder and
# convert it with `solidkit convert`; time every reader on every file, file by file; print a
# Markdown table (bench/README.md shows one). The raw JSON lines stay in
# $SCRATCH/results.jsonl. Env: SCRATCH (default: mktemp -d under ${TMPDIR:-/tmp}),
# PEERS_VENV (default ${XDG_CACHE_HOME:-$HOME/.cache}/solidkit-peers), JOBS (2),
# IDLE_WAIT_S (120: how long to wait, per file, for other work on the machine).
# Nothing here asserts a time: the figures are ratios against peers of this run.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"   # repo, corpus, peers, venv, build, jobs; bench_build, bench_peers, busy_cores
repeat=5
trimesh_repeat=3

while [ $# -gt 0 ]; do
  case "$1" in
    --repeat) repeat="$2"; shift 2 ;;
    --trimesh-repeat) trimesh_repeat="$2"; shift 2 ;;
    -h|--help) bench_help ;;
    *) bench_unknown "$1" ;;
  esac
done

say() { echo "read_throughput: $*" >&2; }

src="$corpus/spot_loop4.ply.xz"
[ -f "$src" ] || { say "missing $src (the shared corpus sits beside the repository)"; exit 3; }

# ---- build and peers ------------------------------------------------------------
bench_build solidkit-read-bench-build.log solidkit_read_bench
bench="$build/bench/solidkit_read_bench"
bench_peers

# ---- inputs --------------------------------------------------------------------
scratch="${SCRATCH:-$(mktemp -d "${TMPDIR:-/tmp}/solidkit-read-bench.XXXXXX")}"
mkdir -p "$scratch"
say "scratch folder $scratch"
xz -dkc "$src" > "$scratch/spot_loop4.ply"   # float32 binary PLY, as in the corpus

files=("$scratch/spot_loop4.ply")
labels=("spot_loop4.ply=PLY binary float32")
unavailable=()
convert() {  # convert OUTPUT LABEL [convert options]
  local out="$1" label="$2"; shift 2
  if "$solidkit" convert "$scratch/spot_loop4.ply" -o "$scratch/$out" "$@" >/dev/null 2>"$scratch/$out.err"; then
    files+=("$scratch/$out"); labels+=("$out=$label")
  else
    say "$label unavailable: solidkit convert -o $out failed: $(tail -n 1 "$scratch/$out.err")"
    unavailable+=("$label ($(tail -n 1 "$scratch/$out.err"))")
  fi
}
convert spot.obj "OBJ"
convert spot_ascii.ply "PLY ASCII" --ascii
convert spot_bin.ply "PLY binary float64"
convert spot.stl "STL binary"
convert spot.glb "GLB"

# ---- timing --------------------------------------------------------------------
# Other work on this machine (compiles, fuzzers) skews every reader. Before each
# file, wait up to IDLE_WAIT_S (default 120) seconds for the CPUs to be idle (less
# than half a core busy over 2 s), and record how busy they were. The three
# readers of one file run back to back, so a row's ratios share the conditions.
wait_idle() {  # sets $busy
  local until=$(( $(date +%s) + ${IDLE_WAIT_S:-120} ))
  while :; do
    busy=$(busy_cores)
    awk -v b="$busy" 'BEGIN { exit !(b < 0.5) }' && return 0
    [ "$(date +%s)" -lt "$until" ] || { say "still busy ($busy cores); timing anyway"; return 0; }
    say "the machine is busy ($busy cores in use by other work); waiting before timing"
    sleep 1
  done
}

results="$scratch/results.jsonl"
: > "$results"
om_version=$(dpkg-query -W -f='${Version}' libopenmesh-dev 2>/dev/null || echo unknown)
tm_version=$("$py" -c 'import trimesh; print(trimesh.__version__)')
np_version=$("$py" -c 'import numpy; print(numpy.__version__)')
cpu_model=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')
printf '{"run": {"date": "%s", "cpus": %s, "cpu": "%s", "openmesh_deb": "%s", "trimesh": "%s", "numpy": "%s", "python": "%s", "repeat": %s, "trimesh_repeat": %s}}\n' \
  "$(date -u +%Y-%m-%dT%H:%M:%SZ)" "$(nproc)" "$cpu_model" "$om_version" "$tm_version" "$np_version" \
  "$("$py" -c 'import platform; print(platform.python_version())')" "$repeat" "$trimesh_repeat" >> "$results"

say "timing ${#files[@]} files: solidkit and OpenMesh 1 warm-up + $repeat reads, trimesh 1 warm-up + $trimesh_repeat"
for f in "${files[@]}"; do
  wait_idle
  printf '{"busy": {"file": "%s", "cores_before": %s}}\n' "$(basename "$f")" "$busy" >> "$results"
  "$bench" "$f" --repeat "$repeat" >> "$results" || say "$(basename "$f"): solidkit_read_bench reported a failed read"
  "$py" "$here/trimesh_read.py" "$f" --repeat "$trimesh_repeat" >> "$results" || say "$(basename "$f"): trimesh failed"
done
busy_after=$(busy_cores)
printf '{"busy": {"file": null, "cores_after": %s}}\n' "$busy_after" >> "$results"

# ---- report --------------------------------------------------------------------
echo "Read throughput, $(date -u +%Y-%m-%d), $(nproc) cores ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')),"
echo "OpenMesh $om_version (Debian libopenmesh-dev), trimesh $tm_version (numpy $np_version); medians of $repeat (solidkit, OpenMesh) and $trimesh_repeat (trimesh) reads after one warm-up."
echo
python3 "$here/read_table.py" "$results" --labels "${labels[@]}"
for u in "${unavailable[@]+"${unavailable[@]}"}"; do echo "- unavailable: $u"; done
echo
echo "raw JSON lines: $results"
