#!/usr/bin/env bash
# Cross-check of `solidkit score` against bench/score_trimesh.py, an
# independent implementation of the same formulas (trimesh, scipy, Manifold),
# on hulls of meshes of the V-HACD set (../shared/acd/): solidkit decompose's
# at its defaults for each mesh, and CoACD's (its defaults, through
# bench/decompose_peers.py) for the meshes in --coacd. Prints one Markdown
# table per hull set: each field by both, and their difference.
#
#   bash bench/score_check.sh [--meshes chair,table,eight] [--coacd chair,table,eight] [--timeout S]
#
# (score_trimesh.py takes minutes on meshes with many hulls: over 10 on the
# cup's 55, against 6 s for solidkit score.)
#
# SOLIDKIT=path/to/solidkit uses that binary instead of building build-bench/
# (the values do not depend on the build type). Nothing here asserts: the two
# agree to the sampling noise, which docs/score.md states.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
say() { echo "score_check: $*" >&2; }
source "$here/lib.sh"
acd="$repo/../shared/acd"
meshes="chair,table,eight"
coacd="chair,table,eight"
timeout=900
while [ $# -gt 0 ]; do
  case "$1" in
    --meshes) meshes="$2"; shift 2 ;;
    --coacd) coacd="$2"; shift 2 ;;
    --timeout) timeout="$2"; shift 2 ;;
    -h|--help) bench_help ;;
    *) bench_unknown "$1" ;;
  esac
done
if [ -n "${SOLIDKIT:-}" ]; then solidkit="$SOLIDKIT"; else bench_build solidkit-score-check-build.log; fi
bench_peers

scratch="${SCRATCH:-$(mktemp -d "${TMPDIR:-/tmp}/solidkit-score-check.XXXXXX")}"
mkdir -p "$scratch"

compare() {  # MESH HULLS LABEL
  local stem="${2%.obj}"
  local sk="$stem.solidkit_score.json" tm="$stem.trimesh_score.json"
  timeout "$timeout" "$solidkit" score "$1" "$2" > "$sk"
  timeout "$timeout" "$py" "$here/score_trimesh.py" "$1" "$2" > "$tm"
  "$py" - "$sk" "$tm" "$3" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
print(f"\n{sys.argv[3]}: {a['hull_count']} hulls, {a['samples']} mesh samples\n")
print("| field | solidkit score | score_trimesh.py | difference |")
print("|---|---:|---:|---:|")
for k in ("hull_count", "total_vertices", "concavity", "hausdorff_hulls_to_mesh", "hausdorff_mesh_to_hulls",
          "coverage", "volume_outside_rel", "overlap_rel"):
    x, y = a[k], b[k]
    print(f"| {k} | {x:.6g} | {y:.6g} | {x - y:+.2g} |")
worst = max(abs(p["concavity"] - q["concavity"]) for p, q in zip(a["hulls"], b["hulls"]))
print(f"| per-hull concavity, largest difference | | | {worst:.2g} |")
print(f"| solidkit score's time | {a['seconds']['total']:.2f} s | | |")
PY
}

IFS=, read -r -a names <<< "$meshes"
for name in "${names[@]}"; do
  obj="$scratch/$name.obj"
  "$solidkit" convert "$acd/$name.off" -o "$obj" >/dev/null
  say "$name: solidkit decompose"
  timeout "$timeout" "$solidkit" decompose "$obj" -o "$scratch/$name.solidkit_hulls.obj" > "$scratch/$name.decompose.json"
  compare "$obj" "$scratch/$name.solidkit_hulls.obj" "$name, solidkit decompose's hulls"
  if [[ ",$coacd," == *",$name,"* ]]; then
    say "$name: CoACD"
    "$py" "$here/decompose_peers.py" "$obj" --peer coacd -o "$scratch/$name.coacd_hulls.obj" --timeout "$timeout" > "$scratch/$name.coacd.json"
    compare "$obj" "$scratch/$name.coacd_hulls.obj" "$name, CoACD's hulls"
  fi
done
say "files: $scratch"
