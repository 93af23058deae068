#!/usr/bin/env bash
# The tour of scripts/demo, run with the built binary into a scratch folder: it
# must finish (exit 0) and leave the output of every command it shows, each
# non-empty, so that the demo a new user runs cannot silently lose a step.
# Usage: demo_test.sh SOLIDKIT_BINARY REPOSITORY_ROOT
set -euo pipefail
solidkit="$1"
root="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

SOLIDKIT_BIN="$solidkit" "$root/scripts/demo" "$work" >"$work/demo.log" 2>&1 || {
  echo "FAIL: scripts/demo exits non-zero"
  cat "$work/demo.log"
  exit 1
}
failed=0
# One output per command of the tour (info, check, convert, massprops, hull,
# simplify-hull, raycast, inside, render, batch).
for f in spot.obj.info.json spot.obj.check.json spot.glb spot.glb.convert.json spot.obj.massprops.json \
         spot.hull.obj spot.hull.json spot.physx-gpu.obj spot.physx-gpu.json rays.hits.ndjson points.inside.ndjson \
         spot.render.hull.png spot.render.simplified.png spot.render.crop.png spot.render.decompose.png \
         batch.results.ndjson batch.summary.json batch/spot.obj.hull.obj; do
  if [ ! -s "$work/$f" ]; then
    echo "FAIL: the demo wrote no $f"
    failed=1
  fi
done
for step in "info:" "check:" "convert:" "massprops --verify tetgen:" "hull:" "simplify-hull --preset physx-gpu:" \
            "raycast:" "inside:" "render:" "batch:"; do
  if ! grep -q "^$step" "$work/demo.log"; then
    echo "FAIL: the demo shows no '$step' step"
    failed=1
  fi
done
if [ "$failed" -ne 0 ]; then
  cat "$work/demo.log"
  exit 1
fi
echo "demo: every step ran and wrote its output"
