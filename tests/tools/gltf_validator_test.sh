#!/usr/bin/env bash
# Khronos' glTF-Validator on what `solidkit convert` and `solidkit simulate
# -o` write: every glTF and GLB must have no errors. Inputs: the meshes in data/ (to .glb and .gltf), every
# corpus mesh, every OBJ/OFF/PLY/STL/glTF/GLB of Debian's assimp-testmodels that
# solidkit reads (exit 0; each to .glb), and a hand-made OBJ whose normals are
# zero or not unit length. A conversion that fails is a failure too.
# Fails when the validator is not installed (scripts/setup installs it, so a
# missing one is a broken set-up, not a reason to pass); the assimp part is
# skipped, with a message, when that package is absent.
# Usage: gltf_validator_test.sh SOLIDKIT_BINARY REPOSITORY_ROOT
set -euo pipefail
solidkit="$1"
root="$2"
tools="$root/.tools"
corpus="$root/tests/corpus"             # the repository's copy of the corpus
assimp_models="/usr/share/assimp/models"  # Debian's assimp-testmodels
if [ ! -f "$tools/node_modules/gltf-validator/package.json" ] || ! command -v node >/dev/null; then
  echo "FAIL: glTF-Validator is not installed; run scripts/setup (it puts it in .tools/)"
  exit 1
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

outputs=()
failed=0
empty=0
# convert INPUT OUTPUT [EMPTY_OK]: converts, or reports the failure and counts it.
# With EMPTY_OK, exit 4 "nothing to write" (a file of lines only, or an empty
# scene: docs/convert.md, "What every writer refuses") is counted apart, not a failure.
convert() {
  local rc=0
  "$solidkit" convert "$1" -o "$2" >/dev/null 2>"$work/err" || rc=$?
  if [ "$rc" -eq 0 ]; then
    outputs+=("$2")
  elif [ "$rc" -eq 4 ] && [ "${3:-}" = EMPTY_OK ] && grep -q ": nothing to write: " "$work/err"; then
    empty=$((empty + 1))
  else
    echo "FAILED (exit $rc): solidkit convert $1 -o $(basename "$2"): $(head -c 400 "$work/err")"
    failed=$((failed + 1))
  fi
}

n=0
for input in "$root/data/spot.obj" "$root/data/nested.glb" "$root/data/cube.obj"; do
  n=$((n + 1))
  name="$(basename "${input%.*}")"
  convert "$input" "$work/$n-$name.glb"
  convert "$input" "$work/$n-$name.gltf"
done

# Animations: simulate rigid's spin of a mesh about its centre of mass (a
# node rotation), and simulate soft's frames (morph targets and weights), on
# the mesh's edges and carried by a lattice.
simulate() {  # simulate OUTPUT ARGS...
  local out="$1"; shift
  if "$solidkit" simulate "$@" -o "$out" >/dev/null 2>"$work/err"; then
    outputs+=("$out")
  else
    echo "FAILED: solidkit simulate $* -o $(basename "$out"): $(head -c 400 "$work/err")"
    failed=$((failed + 1))
  fi
}
for ext in glb gltf; do
  simulate "$work/spin.$ext" rigid "$root/data/spot.obj" --omega 0,5,0.05 --steps 200 --every 10
  simulate "$work/soft.$ext" soft "$root/data/spot.obj" --pin 'y>0.5' --steps 20 --every 5
  simulate "$work/lattice.$ext" soft "$root/data/spot.obj" --springs lattice --lattice 6 --ground -0.6 --steps 20 --every 5
done

# Normals glTF does not allow: zero-length (the normals are then dropped), and
# not of unit length (then normalised).
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 0\nvn 0 0 2\nf 1//1 2//2 3//2\nf 1//2 3//2 4//2\n' \
  >"$work/bad_normals.obj"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 2\nvn 0.5 0.5 0.5\nf 1//1 2//2 3//2\nf 1//2 3//2 4//1\n' \
  >"$work/long_normals.obj"
convert "$work/bad_normals.obj" "$work/bad_normals.glb"
convert "$work/long_normals.obj" "$work/long_normals.glb"

if [ -d "$corpus" ]; then
  for input in "$corpus"/*; do
    case "${input,,}" in
      *.obj | *.off | *.ply | *.stl | *.gltf | *.glb) ;;
      *.xz)
        # The large corpus mesh is xz-compressed; its name keeps the real extension.
        xz -dc "$input" >"$work/$(basename "${input%.xz}")"
        input="$work/$(basename "${input%.xz}")"
        ;;
      *) continue ;;
    esac
    n=$((n + 1))
    convert "$input" "$work/$n-$(basename "${input%.*}").glb"
  done
else
  echo "FAIL: no corpus at $corpus (a checkout without it tests nothing real)"
  exit 1
fi

if [ -d "$assimp_models" ]; then
  readable=0
  refused=0
  while IFS= read -r -d '' input; do
    # Only what solidkit reads: the deliberately broken models are refused (exit 3).
    if ! "$solidkit" info "$input" >/dev/null 2>&1; then
      refused=$((refused + 1))
      continue
    fi
    readable=$((readable + 1))
    n=$((n + 1))
    base="$(basename "${input%.*}")"
    convert "$input" "$work/$n-${base//[^A-Za-z0-9_.-]/_}.glb" EMPTY_OK
  done < <(find "$assimp_models" -type f \( -iname '*.obj' -o -iname '*.off' -o -iname '*.ply' -o -iname '*.stl' \
             -o -iname '*.gltf' -o -iname '*.glb' \) -print0 | sort -z)
  echo "assimp-testmodels: $readable files read, $empty of them with nothing to write (exit 4), $refused refused" \
    "by solidkit (exit 3; not validated)"
else
  echo "note: skipped the assimp part: assimp-testmodels is not installed (no $assimp_models)"
fi

status=0
node "$root/tests/tools/validate_gltf.js" "$tools" "${outputs[@]}" || status=$?
if [ "$failed" -gt 0 ]; then
  echo "$failed conversion(s) failed"
  exit 1
fi
exit "$status"
