#!/usr/bin/env bash
# peer_raycast.py's --cmd for solidkit: `solidkit raycast` writes one line per ray
# (t first, "inf" for a miss) to OUT and its --stats line to stdout; this renames
# that line's trace time to the harness's "query_s" (its key for a core rate).
#   raycast_cmd.sh SOLIDKIT THREADS MESH RAYS OUT
set -euo pipefail
"$1" raycast "$3" --rays "$4" -o "$5" --output-format text --threads "$2" --stats |
  sed -e 's/"trace_s"/"query_s"/' -e 's/^{"stats":\(.*\)}$/\1/'
