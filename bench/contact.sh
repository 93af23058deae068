#!/usr/bin/env bash
# Convex-convex contact: solidkit against FCL (python-fcl) and Bullet
# (pybullet) on the same pairs, in one run, one thread.
#
#   bash bench/contact.sh [--pairs N] [--repeat R]
#
# Pairs: solidkit_contact_bench (bench/contact_bench.cpp) makes 32 hulls of 64
# and of 256 corners (points on ellipsoids, every one a corner) and N pairs of
# them (default 20000) at random poses, about half overlapping; it times
# solidkit's distance (GJK), collision (GJK, early out) and full contact
# (SAT, depth, manifold) queries in C++, one thread, and writes the set.
# contact_fcl.cpp times FCL's C++ library on the same set (Debian's
# libfcl-dev, installed here when missing). The two take turns, one timed
# pass each, R times (default 5); each rate is the median of its tool's R
# passes; contact_peers.py answers it with
# python-fcl (distance, collide) and pybullet (getClosestPoints), timed in a
# Python loop (their rates include it). Each compares its answers with
# solidkit's, and contact_check.py measures every pair where python-fcl's
# distance differs from solidkit's by brute force. Then the broad phase on
# the 1146 hulls solidkit decompose makes of the corpus's mengerSponge3, 1
# thread: in memory, allPairs() (solidkit_contact_bench --all-pairs) and
# FCL's DynamicAABBTreeCollisionManager in C++ (solidkit_contact_fcl
# --all-pairs: boolean collisions, and with EPA's contact and depth) in
# turns on the same parts; then `solidkit contact --all-pairs`, the whole
# process; every pair where FCL's EPA depth differs from solidkit's, by brute
# force (contact_depths.py); and python-fcl's manager colliding the same
# hulls (contact_allpairs.py). Raw JSON lines in
# $SCRATCH/results.jsonl. No time is asserted.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"
pairs=20000
repeat=5
while [ $# -gt 0 ]; do
  case "$1" in
    --pairs) pairs="$2"; shift 2 ;;
    --repeat) repeat="$2"; shift 2 ;;
    -h|--help) bench_help ;;
    *) bench_unknown "$1" ;;
  esac
done
say() { echo "contact: $*" >&2; }

# FCL's C++ library (Debian's libfcl-dev) for its own rate, when it can be installed.
if ! dpkg -s libfcl-dev >/dev/null 2>&1; then
  say "installing libfcl-dev (FCL's C++ library) for its C++ rate"
  if [ "$(id -u)" = 0 ]; then apt-get install -y -q libfcl-dev >&2 || true; else sudo -n apt-get install -y -q libfcl-dev >&2 || true; fi
fi
fcl_target=()
if dpkg -s libfcl-dev >/dev/null 2>&1; then fcl_target=(solidkit_contact_fcl); fi
bench_build solidkit-contact-bench-build.log solidkit_contact_bench "${fcl_target[@]}"
bench_peers
scratch="${SCRATCH:-$(mktemp -d "${TMPDIR:-/tmp}/solidkit-contact-bench.XXXXXX")}"
mkdir -p "$scratch"
results="$scratch/results.jsonl"
: > "$results"

for v in 64 256; do
  # solidkit and FCL's C++ in turns, one timed pass each, $repeat times, and
  # the median of each tool's passes: this machine's speed drifts by 20% and
  # more from minute to minute, and turns put both tools under the same drift.
  say "$v-corner hulls, $pairs pairs: solidkit and FCL in C++, in turns, $repeat each"
  : > "$scratch/turns_$v.jsonl"
  for _ in $(seq "$repeat"); do
    "$build/bench/solidkit_contact_bench" --vertices "$v" --pairs "$pairs" --repeat 1 \
      --set "$scratch/set_$v.json" >> "$scratch/turns_$v.jsonl"
    if [ -x "$build/bench/solidkit_contact_fcl" ]; then
      "$build/bench/solidkit_contact_fcl" "$scratch/set_$v.json" --repeat 1 >> "$scratch/turns_$v.jsonl"
    fi
  done
  "$py" - "$scratch/turns_$v.jsonl" >> "$results" <<'PY'
import json, statistics, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
for tool in dict.fromkeys(l["tool"] for l in lines):
    runs = [l for l in lines if l["tool"] == tool]
    out = dict(runs[-1])
    for key in ("distance_per_s", "collide_per_s", "contact_per_s"):
        if key in out:
            out[key] = statistics.median(r[key] for r in runs)
    out["turns"] = len(runs)
    print(json.dumps(out))
# Each turn's ratio (solidkit's rate over FCL's in the same turn), and their
# median: the drift within one turn is smaller than across turns.
sk = [l for l in lines if l["tool"] == "solidkit"]
fc = [l for l in lines if l["tool"] == "fcl_cpp"]
if fc:
    ratios = {key: [a[key] / b[key] for a, b in zip(sk, fc)] for key in ("distance_per_s", "collide_per_s")}
    print(json.dumps({"tool": "solidkit/fcl_cpp", "vertices": sk[0]["vertices"], "turns": len(fc),
                      "distance_ratio_median": statistics.median(ratios["distance_per_s"]),
                      "distance_ratio_min": min(ratios["distance_per_s"]),
                      "collide_ratio_median": statistics.median(ratios["collide_per_s"]),
                      "collide_ratio_min": min(ratios["collide_per_s"])}))
PY
  say "$v-corner hulls: python-fcl, pybullet"
  "$py" "$here/contact_peers.py" "$scratch/set_$v.json" --repeat 3 >> "$results"
  say "$v-corner hulls: the pairs where FCL and solidkit disagree, by brute force"
  "$py" "$here/contact_check.py" "$scratch/set_$v.json" >> "$results"
done

hulls="$scratch/menger_hulls.obj"
if [ ! -s "$hulls" ]; then
  say "decomposing mengerSponge3 for the broad phase (about 2 minutes)"
  "$solidkit" decompose "$corpus/mengerSponge3.glb" -o "$hulls" > "$scratch/menger_decompose.json"
fi
say "--all-pairs on $(grep -c '^o ' "$hulls") hulls, in memory: solidkit and FCL in C++, in turns, $repeat each"
: > "$scratch/turns_all_pairs.jsonl"
for _ in $(seq "$repeat"); do
  "$build/bench/solidkit_contact_bench" --all-pairs "$hulls" --repeat 1 >> "$scratch/turns_all_pairs.jsonl"
  if [ -x "$build/bench/solidkit_contact_fcl" ]; then
    "$build/bench/solidkit_contact_fcl" --all-pairs "$hulls" --repeat 1 >> "$scratch/turns_all_pairs.jsonl"
  fi
done
"$py" - "$scratch/turns_all_pairs.jsonl" >> "$results" <<'PY'
import json, statistics, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
sk = [l for l in lines if l["tool"] == "solidkit"]
fc = [l for l in lines if l["tool"] == "fcl_cpp"]
out = dict(sk[-1], time_s=statistics.median(l["time_s"] for l in sk), turns=len(sk))
print(json.dumps(out))
if fc:
    out = dict(fc[-1], turns=len(fc))
    for key in ("boolean", "contact"):
        out[key]["time_s"] = statistics.median(l[key]["time_s"] for l in fc)
    print(json.dumps(out))
    # solidkit's time over FCL's in each turn, and their median.
    for key in ("boolean", "contact"):
        r = [a["time_s"] / b[key]["time_s"] for a, b in zip(sk, fc)]
        print(json.dumps({"tool": "solidkit/fcl_cpp", "query": "all_pairs_" + key, "turns": len(r),
                          "time_ratio_median": statistics.median(r), "time_ratio_min": min(r)}))
PY
say "--all-pairs, the whole process: solidkit contact --all-pairs (read, hulls, contacts, JSON); python-fcl's broad phase"
times=()
for _ in $(seq "$repeat"); do
  t0=$(date +%s.%N)
  "$solidkit" contact "$hulls" --all-pairs --threads 1 > "$scratch/allpairs.json"
  times+=("$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')")
done
median=$(printf '%s\n' "${times[@]}" | sort -g | awk '{ a[NR] = $1 } END { print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2 }')
"$py" -c 'import json, sys
r = json.load(open(sys.argv[1]))
print(json.dumps({"tool": "solidkit", "query": "all_pairs", "parts": r["parts"], "candidate_pairs": r["candidate_pairs"],
                  "overlapping": r["overlapping"], "touching": r["touching"], "time_s": float(sys.argv[2])}))' \
  "$scratch/allpairs.json" "$median" >> "$results"
if [ -x "$build/bench/solidkit_contact_fcl" ]; then
  say "--all-pairs: the pairs where FCL's EPA depth and solidkit's differ, by brute force"
  "$build/bench/solidkit_contact_fcl" --all-pairs "$hulls" --repeat 1 --depths "$scratch/fcl_depths.json" > /dev/null
  "$py" "$here/contact_depths.py" "$hulls" "$scratch/fcl_depths.json" "$scratch/allpairs.json" >> "$results"
fi
"$py" "$here/contact_allpairs.py" "$hulls" --repeat 3 >> "$results"
cat "$results"
say "raw results: $results"
