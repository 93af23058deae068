#!/usr/bin/env bash
# peer_crop.py's --cmd for the whole `solidkit crop` command: picks --plane or
# --box by the harness's {op}, maps its plane (keep n·x >= d) to solidkit's
# (keep n·x + d <= 0, so (-n, d)), and puts the --json report on one line (the
# harness keeps the last stdout line as "self"). No subprocess but solidkit and
# tr (and ln, with DISK_DIR), so the timing is the command's plus a shell start.
#   crop_cmd.sh SOLIDKIT OP PLANE BOX IN OUT [DISK_DIR]
# With DISK_DIR, the output is written there (a folder on disk: the command's
# fsync waits for the disk) and OUT becomes a link to it for the harness.
set -euo pipefail
out="$6"
if [ $# -ge 7 ]; then
  mkdir -p "$7"
  out="$7/$(basename "$6")"
fi
if [ "$2" = plane ]; then
  IFS=, read -r -a p <<< "$3"
  for i in 0 1 2; do
    case "${p[$i]}" in -*) p[$i]="${p[$i]#-}" ;; *) p[$i]="-${p[$i]}" ;; esac
  done
  "$1" crop "$5" -o "$out" --plane "${p[0]},${p[1]},${p[2]},${p[3]}" --json | tr -d '\n'
else
  "$1" crop "$5" -o "$out" --box "$4" --json | tr -d '\n'
fi
echo
if [ "$out" != "$6" ]; then ln -sf "$out" "$6"; fi
