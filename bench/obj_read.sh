#!/usr/bin/env bash
# OBJ read throughput of solidkit against fast_obj, in one run, on the two
# inputs of ../shared/bench/objpeers/README.md: spot_loop4 as OBJ (80 MB,
# shortest round-trip digits, up to 17 of them) and a 1M-triangle torus with
# v/vt/vn on every corner (104 MB, 6 decimals).
#
#   bash bench/obj_read.sh [--repeat N] [--rounds R]
#
# Steps: build solidkit + solidkit_read_bench (Release, -DSOLIDKIT_BENCH=ON) in
# build-bench/; build fast_obj's timing driver with ../shared/bench/objpeers/build.sh;
# write spot_loop4.obj (`solidkit convert` of ../shared/corpus/spot_loop4.ply.xz)
# and the torus (objpeers/make_torus_obj.py OUT 1000 500) into a scratch folder;
# then, per file, R rounds, each waiting for an idle machine and running in turn
# solidkit_read_bench --no-openmesh --threads 1, the same with --threads 2, and
# fastobj_bench, N timed loads each (one warm-up first; file reading included,
# the file in the page cache). Reports the median over every timed load of a
# reader, MB/s, and the ratio to fast_obj. fast_obj reads float32 and checks
# nothing; solidkit reads double (exact) and validates every index and number.
# Raw JSON lines stay in $SCRATCH/results.jsonl. Env: SCRATCH, JOBS (2),
# IDLE_WAIT_S (120). Nothing here asserts a time.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"   # repo, corpus, peers, build, jobs; bench_build, busy_cores
repeat=10
rounds=3

while [ $# -gt 0 ]; do
  case "$1" in
    --repeat) repeat="$2"; shift 2 ;;
    --rounds) rounds="$2"; shift 2 ;;
    -h|--help) bench_help ;;
    *) bench_unknown "$1" ;;
  esac
done

say() { echo "obj_read: $*" >&2; }

src="$corpus/spot_loop4.ply.xz"
[ -f "$src" ] || { say "missing $src (the shared corpus sits beside the repository)"; exit 3; }
[ -f "$peers/objpeers/build.sh" ] || { say "missing $peers/objpeers (the shared bench sits beside the repository)"; exit 3; }

bench_build solidkit-obj-read-build.log solidkit_read_bench
bench="$build/bench/solidkit_read_bench"
scratch="${SCRATCH:-$(mktemp -d "${TMPDIR:-/tmp}/solidkit-obj-read.XXXXXX")}"
fastobj=$(OBJPEERS_BIN="$scratch/objpeers" bash "$peers/objpeers/build.sh")

say "writing the inputs into $scratch"
xz -dc "$src" > "$scratch/spot_loop4.ply"
"$solidkit" convert "$scratch/spot_loop4.ply" -o "$scratch/spot_loop4.obj" > /dev/null
python3 "$peers/objpeers/make_torus_obj.py" "$scratch/torus_vt_vn.obj" 1000 500 > /dev/null

results="$scratch/results.jsonl"
: > "$results"
wait_idle() {
  local waited=0 busy
  while busy=$(busy_cores); awk -v b="$busy" 'BEGIN { exit !(b > 0.2) }'; do
    [ "$waited" -ge "${IDLE_WAIT_S:-120}" ] && { say "machine still busy ($busy cores), timing anyway"; break; }
    waited=$((waited + 2))
  done
  echo "$busy"
}
for f in "$scratch/spot_loop4.obj" "$scratch/torus_vt_vn.obj"; do
  for r in $(seq "$rounds"); do
    busy=$(wait_idle)
    say "$(basename "$f"): round $r (other load $busy cores)"
    for t in 1 2; do
      "$bench" "$f" --no-openmesh --threads "$t" --repeat "$repeat" | python3 -c '
import json, sys
line = json.loads(sys.stdin.read()); s = line["solidkit"]
print(json.dumps({"file": line["file"], "reader": "solidkit", "threads": line["threads"], "bytes": line["bytes"],
                  "triangles": s["triangles"], "times_s": s["times_s"], "busy": float(sys.argv[1])}))' "$busy" >> "$results"
    done
    "$fastobj" "$f" "$repeat" | python3 -c '
import json, os, sys
line = json.loads(sys.stdin.read())
print(json.dumps({"file": os.path.basename(line["file"]), "reader": "fast_obj", "threads": 1, "bytes": line["bytes"],
                  "triangles": line["triangles"], "times_s": line["times_s"], "busy": float(sys.argv[1])}))' "$busy" >> "$results"
  done
done

python3 - "$results" <<'EOF'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
print("| file | reader | precision | threads | triangles | median | MB/s | / fast_obj |")
print("|---|---|---|---:|---:|---:|---:|---:|")
for f in dict.fromkeys(r["file"] for r in rows):
    def med(reader, threads):
        times = [t for r in rows if r["file"] == f and r["reader"] == reader and r["threads"] == threads for t in r["times_s"]]
        return statistics.median(times), next(r for r in rows if r["file"] == f and r["reader"] == reader)
    peer, _ = med("fast_obj", 1)
    for reader, threads, precision in (("fast_obj", 1, "float32"), ("solidkit", 1, "float64"), ("solidkit", 2, "float64")):
        m, r = med(reader, threads)
        print(f"| {f} | {reader} | {precision} | {threads} | {r['triangles']:,} | {m * 1e3:.1f} ms | "
              f"{r['bytes'] / 1e6 / m:.0f} | {peer / m:.2f} |")
busy = [r["busy"] for r in rows]
print(f"\n- other load before each round: at most {max(busy):.2f} cores")
EOF
