#!/usr/bin/env bash
# How each command's cost grows with the mesh: hull (and its check) against
# manifold3d's, the ray tree's build, check, massprops and info on tori from
# 8k to 4.2M vertices, with the exponent of each curve (bench/sweep.py).
#
#   bash bench/sweep.sh [--repeat N] [--sizes NUxNV,...]
#
# About 5 minutes on 2 cores at the default sizes, plus the build. The meshes
# and raw JSON lines stay in $SCRATCH (default a new folder under $TMPDIR).
# Nothing here asserts a time.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"
repeat=3
sizes=()
while [ $# -gt 0 ]; do
  case "$1" in
    --repeat) repeat="$2"; shift 2 ;;
    --sizes) sizes=(--sizes "$2"); shift 2 ;;
    -h|--help) bench_help ;;
    *) bench_unknown "$1" ;;
  esac
done
say() { echo "sweep: $*" >&2; }

bench_build solidkit-sweep-bench-build.log solidkit_hull_bench solidkit_check_bench solidkit_massprops_bench
bench_peers
scratch="${SCRATCH:-$(mktemp -d "${TMPDIR:-/tmp}/solidkit-sweep-bench.XXXXXX")}"
"$py" "$here/sweep.py" "$build" "$scratch" --repeat "$repeat" "${sizes[@]}"
say "raw results: $scratch/sweep.jsonl"
