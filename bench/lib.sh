# Shared by the bench/ drivers (source it after setting `here` to bench/ and
# defining `say`): repository paths, the Release build in build-bench/, the peer
# venv, the machine-load probe the drivers wait on before timing, and their
# --help and unknown-argument messages.

repo=$(cd "$here/.." && pwd)
corpus="$repo/../shared/corpus"
peers="$repo/../shared/bench"
venv="${PEERS_VENV:-${XDG_CACHE_HOME:-$HOME/.cache}/solidkit-peers}"
build="$repo/build-bench"
jobs="${JOBS:-2}"

# bench_build LOG_NAME TARGET...: Release build of solidkit and TARGETs in build-bench/.
bench_build() {
  local log_name="$1"; shift
  local generator=()
  if [ ! -f "$build/CMakeCache.txt" ] && command -v ninja >/dev/null; then generator=(-G Ninja); fi
  say "building in $build (Release, -j$jobs)"
  local build_log="${TMPDIR:-/tmp}/$log_name"
  if ! { cmake -S "$repo" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DSOLIDKIT_BENCH=ON \
               -DSOLIDKIT_TESTS=OFF -DSOLIDKIT_SANITIZE=OFF &&
         cmake --build "$build" -j"$jobs" --target solidkit "$@"; } >"$build_log" 2>&1; then
    grep -m 5 -E 'error|FAILED' "$build_log" >&2 || tail -n 20 "$build_log" >&2
    say "build failed (full log: $build_log)"
    exit 3
  fi
  solidkit="$build/solidkit"
}

# bench_peers: the peer venv with trimesh, made by ../shared/bench/setup.sh when missing; sets $py.
bench_peers() {
  if ! "$venv/bin/python" -c 'import trimesh' >/dev/null 2>&1; then
    say "no trimesh in $venv: running ../shared/bench/setup.sh (needs root and PyPI)"
    bash "$peers/setup.sh" >&2 || true
  fi
  py="$venv/bin/python"
  "$py" -c 'import trimesh' || { say "trimesh is still not importable from $py"; exit 3; }
}

# busy_cores: CPU time used by everything on the machine, in cores, over 2 seconds.
busy_cores() {
  local a b
  a=($(head -n 1 /proc/stat)); sleep 2; b=($(head -n 1 /proc/stat))
  awk -v u1="$(( a[1] + a[2] + a[3] + a[6] + a[7] ))" -v t1="$(( a[1] + a[2] + a[3] + a[4] + a[5] + a[6] + a[7] ))" \
      -v u2="$(( b[1] + b[2] + b[3] + b[6] + b[7] ))" -v t2="$(( b[1] + b[2] + b[3] + b[4] + b[5] + b[6] + b[7] ))" \
      -v n="$(nproc)" 'BEGIN { printf "%.2f", (t2 > t1) ? n * (u2 - u1) / (t2 - t1) : 0 }'
}

# bench_help: prints the driver's header comment (its usage) and exits 0.
bench_help() {
  sed -n "2,/^set -euo/{/^#/p}" "$0" | sed 's/^# \{0,1\}//'
  exit 0
}

# bench_unknown ARG: the usage error for an argument the driver does not take (exit 2).
bench_unknown() {
  echo "$(basename "$0"): unknown argument $1 (try --help)" >&2
  exit 2
}
