#!/usr/bin/env bash
# Approximate convex decomposition: solidkit decompose against CoACD and V-HACD
# (vhacdx), each at its defaults, in one run, every tool's hulls scored by
# `solidkit score` (docs/score.md: CoACD's concavity of each hull against the
# mesh's part inside it, the Hausdorff distances hulls->mesh and mesh->hulls
# over the diagonal, coverage, the volume outside the mesh, hull count, total
# vertices). The peers run as ../shared/bench/peer_decompose.py runs them (its
# make_peer, through bench/decompose_peers.py, which writes their hulls).
#
#   bash bench/decompose.sh [--meshes a,b,...] [--all] [--corpus] [--peers coacd,vhacdx] [--timeout S]
#
# Meshes: ../shared/acd/ (29 meshes of the V-HACD set), by default a quick
# subset (--all: every mesh), named without their .off; and with --corpus
# the meshes of ../shared/corpus/ that corpus.json says are closed, named
# with their extension (fandisk.off, Fox.glb). Decision: the corpus's
# spot_loop4 (1.5M triangles, closed) is left out: it is the ray and reading
# benchmark's mesh, and a decomposition of it at the defaults is a run of its
# own. --meshes takes names of either kind. Each is converted to OBJ by
# `solidkit convert` (shortest exact digits: every tool reads the same
# doubles; a glTF's nodes with their transforms, one mesh). The machine is waited on until idle before each mesh. Times are
# each tool's wall time for the decomposition alone (solidkit: the whole
# command, reading and writing included). Nothing here asserts a time: ratios
# in one run only. Prints a Markdown table; raw JSON lines stay in
# $SCRATCH/results.jsonl. SOLIDKIT=path uses that binary instead of building
# build-bench/ (say so with the figures: timings want the Release build).
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"   # repo, corpus, peers, venv, build, jobs; bench_build, bench_peers, busy_cores
acd="$repo/../shared/acd"
meshes="chair,cup,block,eight,helix,hornbug,venus,table"
peer_list="coacd,vhacdx"
timeout=600
with_corpus=0
while [ $# -gt 0 ]; do
  case "$1" in
    --meshes) meshes="$2"; shift 2 ;;
    --all) meshes=$(cd "$acd" && ls *.off | sed 's/\.off$//' | paste -sd, -); shift ;;
    --corpus) with_corpus=1; shift ;;
    --peers) peer_list="$2"; shift 2 ;;
    --timeout) timeout="$2"; shift 2 ;;
    -h|--help) bench_help ;;
    *) bench_unknown "$1" ;;
  esac
done
say() { echo "decompose: $*" >&2; }

if [ "$with_corpus" = 1 ]; then
  closed=$(python3 -c 'import json, sys
print(",".join(m["file"] for m in json.load(open(sys.argv[1]))["meshes"] if m.get("closed") and m["file"] != "spot_loop4.ply.xz"))' "$corpus/corpus.json")
  meshes="$meshes,$closed"
fi
# The source of a mesh name: the V-HACD set's OFF, else the corpus's file.
source_of() { if [ -f "$acd/$1.off" ]; then echo "$acd/$1.off"; else echo "$corpus/$1"; fi; }

if [ -n "${SOLIDKIT:-}" ]; then solidkit="$SOLIDKIT"; else bench_build solidkit-decompose-bench-build.log; fi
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

now() { date +%s.%N; }
IFS=, read -r -a names <<< "$meshes"
IFS=, read -r -a peer_names <<< "$peer_list"
for name in "${names[@]}"; do
  obj="$scratch/$name.obj"
  src=$(source_of "$name")
  [ -f "$src" ] || { say "$name: no $acd/$name.off and no $src"; exit 2; }
  "$solidkit" convert "$src" -o "$obj" >/dev/null
  faces=$("$solidkit" info "$obj" | "$py" -c 'import json, sys; print(json.load(sys.stdin)["triangles"])')
  wait_idle
  say "$name: solidkit"
  runs="$scratch/$name.runs.jsonl"
  : > "$runs"
  t0=$(now)
  if timeout "$timeout" "$solidkit" decompose "$obj" -o "$scratch/$name.solidkit.obj" > "$scratch/$name.solidkit.report.json" 2>"$scratch/$name.solidkit.err"; then
    echo "{\"peer\": \"solidkit\", \"time_s\": $(awk -v a="$t0" -v b="$(now)" 'BEGIN { print b - a }')}" >> "$runs"
  else
    echo "{\"peer\": \"solidkit\", \"error\": \"solidkit decompose exited $? (see $name.solidkit.err)\"}" >> "$runs"
  fi
  # With the PhysX GPU limit of 64 corners per hull (simplify-hull's outer
  # mode): the hulls must still cover the mesh.
  wait_idle
  say "$name: solidkit --max-vertices-per-hull 64"
  t0=$(now)
  if timeout "$timeout" "$solidkit" decompose "$obj" --max-vertices-per-hull 64 -o "$scratch/$name.solidkit_v64.obj" > "$scratch/$name.solidkit_v64.report.json" 2>"$scratch/$name.solidkit_v64.err"; then
    echo "{\"peer\": \"solidkit_v64\", \"time_s\": $(awk -v a="$t0" -v b="$(now)" 'BEGIN { print b - a }')}" >> "$runs"
  else
    echo "{\"peer\": \"solidkit_v64\", \"error\": \"solidkit decompose --max-vertices-per-hull 64 exited $? (see $name.solidkit_v64.err)\"}" >> "$runs"
  fi
  for peer in "${peer_names[@]}"; do
    wait_idle
    say "$name: $peer"
    "$py" "$here/decompose_peers.py" "$obj" --peer "$peer" -o "$scratch/$name.$peer.obj" --timeout "$timeout" >> "$runs"
  done
  # Every tool's hulls, scored by the one definition.
  for tool in solidkit solidkit_v64 "${peer_names[@]}"; do
    if [ -s "$scratch/$name.$tool.obj" ]; then
      "$solidkit" score "$obj" "$scratch/$name.$tool.obj" > "$scratch/$name.$tool.score.json" 2>>"$scratch/$name.score.err" || true
    fi
  done
  "$py" - "$name" "$scratch" "$runs" "$faces" >> "$results" <<'PY'
import json, os, sys
name, scratch, runs, faces = sys.argv[1:5]
out = []
for line in open(runs):
    r = json.loads(line)
    path = os.path.join(scratch, f"{name}.{r['peer']}.score.json")
    if "error" not in r:
        if os.path.exists(path) and os.path.getsize(path):
            s = json.load(open(path))
            r["score"] = {k: s[k] for k in ("hull_count", "total_vertices", "concavity", "hausdorff_hulls_to_mesh",
                                            "hausdorff_mesh_to_hulls", "coverage", "volume_outside_rel", "overlap_rel")}
            r["score"]["seconds"] = s["seconds"]["total"]
        else:
            r["error"] = "solidkit score failed (see the .score.err file)"
    out.append(r)
print(json.dumps({"input": name, "faces": int(faces), "results": out}))
PY
done
"$py" "$here/decompose_table.py" "$results"
say "raw results: $results"
