#!/usr/bin/env bash
# peer_crop.py's --cmd for the whole `solidkit crop` command: picks --plane or
# --box by the harness's {op}, maps its plane (keep n·x >= d) to solidkit's
# (keep n·x + d <= 0, so (-n, d)), and puts the --json report on one line (the
# harness keeps the last stdout line as "self"). No subprocess but solidkit and
# tr, so the timing is the command's plus a shell start.
#   crop_cmd.sh SOLIDKIT OP PLANE BOX IN OUT
set -euo pipefail
if [ "$2" = plane ]; then
  IFS=, read -r -a p <<< "$3"
  for i in 0 1 2; do
    case "${p[$i]}" in -*) p[$i]="${p[$i]#-}" ;; *) p[$i]="-${p[$i]}" ;; esac
  done
  "$1" crop "$5" -o "$6" --plane "${p[0]},${p[1]},${p[2]},${p[3]}" --json | tr -d '\n'
else
  "$1" crop "$5" -o "$6" --box "$4" --json | tr -d '\n'
fi
echo
