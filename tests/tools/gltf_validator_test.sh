#!/usr/bin/env bash
# Khronos' glTF-Validator on what `solidkit convert` writes: every glTF and GLB
# must have no errors. Skips (exit 77) when scripts/setup has not installed the
# validator. Usage: gltf_validator_test.sh SOLIDKIT_BINARY REPOSITORY_ROOT
set -euo pipefail
solidkit="$1"
root="$2"
tools="$root/.tools"
if [ ! -f "$tools/node_modules/gltf-validator/package.json" ] || ! command -v node >/dev/null; then
  echo "skipped: glTF-Validator is not installed (scripts/setup puts it in .tools/)"
  exit 77
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
inputs=("$root/data/spot.obj" "$root/data/nested.glb" "$root/data/cube.obj")
corpus="$root/../shared/corpus"
for f in Fox.glb CesiumMilkTruck.glb TestScene.gltf teapot.obj; do
  [ -f "$corpus/$f" ] && inputs+=("$corpus/$f")
done
outputs=()
for input in "${inputs[@]}"; do
  name="$(basename "${input%.*}")"
  for ext in glb gltf; do
    "$solidkit" convert "$input" -o "$work/$name.$ext" >/dev/null 2>&1
    outputs+=("$work/$name.$ext")
  done
done
node "$root/tests/tools/validate_gltf.js" "$tools" "${outputs[@]}"
