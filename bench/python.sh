#!/usr/bin/env bash
# The Python package's massprops and raycast against trimesh's on the same
# arrays (bench/python_bindings.py), no file read in either.
#
#   bash bench/python.sh [--rays N] [--repeat R]
#
# Builds the extension module for the peers' Python (nanobind installed into
# the peers' venv) in build-bench-python (SOLIDKIT_PYTHON_ONLY), then runs
# python_bindings.py on spot_loop4 (1.5M triangles) and on bun_zipper. No
# time is asserted.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"
rays=1000000
repeat=5
while [ $# -gt 0 ]; do
  case "$1" in
    --rays) rays="$2"; shift 2 ;;
    --repeat) repeat="$2"; shift 2 ;;
    -h|--help) bench_help ;;
    *) bench_unknown "$1" ;;
  esac
done
say() { echo "python: $*" >&2; }

bench_peers
"$py" -m pip install -q --disable-pip-version-check nanobind==3.1.0
pybuild="$repo/build-bench-python"
say "building the module for $py in $pybuild"
cmake -S "$repo" -B "$pybuild" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSOLIDKIT_PYTHON_ONLY=ON \
  -DPython_EXECUTABLE="$py" >/dev/null
cmake --build "$pybuild" -j"$jobs" --target _solidkit >/dev/null
scratch="${SCRATCH:-$(mktemp -d "${TMPDIR:-/tmp}/solidkit-python-bench.XXXXXX")}"
xz -dc "$corpus/spot_loop4.ply.xz" > "$scratch/spot_loop4.ply"
for mesh in "$scratch/spot_loop4.ply" "$corpus/bun_zipper.ply"; do
  say "$(basename "$mesh"): massprops and $rays rays, $repeat turns"
  PYTHONPATH="$pybuild/python" "$py" "$here/python_bindings.py" "$mesh" --rays "$rays" --repeat "$repeat"
done
