#!/usr/bin/env bash
# Soft bodies: solidkit's implicit (Baraff-Witkin) step on a 100 x 100 cloth
# against the same step assembled and solved with scipy.sparse, and the three
# solvers side by side, in one run.
#
#   bash bench/simulate.sh [--cloth N] [--steps S] [--dt DT] [--k K] [--repeat R]
#
# solidkit_simulate_bench (bench/simulate_bench.cpp) makes the N x N cloth
# (default 100: 10,000 points, 58,806 springs with bending) as `simulate soft
# --springs edges+bending` does, pinned at two corners, flat under gravity,
# and times S steps (default 10) of DT (0.01) for each solver, on one thread
# and on two (the implicit step must end at the same bytes on both),
# once untimed and R times (default 5), reporting the median pass per step,
# each solver's energy drift and largest stretch; it writes the start and
# the implicit run's end. simulate_scipy.py takes the same S steps by its own
# assembly of the Baraff-Witkin system and scipy's direct solve (SuperLU),
# reports its time per step and how far its positions end from solidkit's,
# over the cloth's size. Raw JSON lines in $SCRATCH/results.jsonl. No time
# is asserted.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"
cloth=100
steps=10
dt=0.01
k=1000
repeat=5
while [ $# -gt 0 ]; do
  case "$1" in
    --cloth) cloth="$2"; shift 2 ;;
    --steps) steps="$2"; shift 2 ;;
    --dt) dt="$2"; shift 2 ;;
    --k) k="$2"; shift 2 ;;
    --repeat) repeat="$2"; shift 2 ;;
    -h|--help) bench_help ;;
    *) bench_unknown "$1" ;;
  esac
done
say() { echo "simulate: $*" >&2; }

bench_build solidkit-simulate-bench-build.log solidkit_simulate_bench
bench_peers
scratch="${SCRATCH:-$(mktemp -d "${TMPDIR:-/tmp}/solidkit-simulate-bench.XXXXXX")}"
mkdir -p "$scratch"
results="$scratch/results.jsonl"
: > "$results"

say "$cloth x $cloth cloth, $steps steps of $dt, k $k: solidkit's three solvers, $repeat passes each, on 1 thread and on 2"
"$build/bench/solidkit_simulate_bench" --cloth "$cloth" --steps "$steps" --dt "$dt" --k "$k" --repeat "$repeat" \
  --threads 1 --state "$scratch/state.json" >> "$results"
"$build/bench/solidkit_simulate_bench" --cloth "$cloth" --steps "$steps" --dt "$dt" --k "$k" --repeat "$repeat" \
  --threads 2 --state "$scratch/state2.json" >> "$results"
if ! cmp -s "$scratch/state.json" "$scratch/state2.json"; then
  say "FAILED: the implicit steps on 2 threads end elsewhere than on 1"
  exit 1
fi
say "the same implicit steps in scipy.sparse (3 passes)"
"$py" "$here/simulate_scipy.py" "$scratch/state.json" --repeat 3 >> "$results"
"$py" - "$results" <<'PY'
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
sk = next(l for l in lines if l["tool"] == "solidkit" and l["threads"] == 1)
sk2 = next(l for l in lines if l["tool"] == "solidkit" and l["threads"] == 2)
sc = next(l for l in lines if l["tool"] == "scipy")
print(json.dumps({"tool": "solidkit/scipy", "implicit_speedup": sc["ms_per_step"] / sk["implicit"]["ms_per_step"],
                  "implicit_speedup_2_threads": sc["ms_per_step"] / sk2["implicit"]["ms_per_step"],
                  "solidkit_implicit_ms_per_step": sk["implicit"]["ms_per_step"],
                  "solidkit_implicit_ms_per_step_2_threads": sk2["implicit"]["ms_per_step"], "scipy_ms_per_step": sc["ms_per_step"],
                  "max_position_difference_over_size": sc["max_position_difference_over_size"]}))
PY
cat "$results"
say "raw results: $results"
