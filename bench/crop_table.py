#!/usr/bin/env python3
"""bench/crop.sh's results (peer_crop.py JSON lines) as one Markdown table.

Times: "solidkit cut" is cutByPlane / cropByPlanes in memory (solidkit_crop_bench's
own median, "cut_s"); "trimesh cut" is slice_mesh_plane(cap=True) alone (the
"op" phase: its Trimesh(process=False) build is apart and small); manifold3d is
Manifold(Mesh64) plus trim_by_plane or ^ cube plus to_mesh64 (its "time_s":
without the build it has no mesh to cut; "op" alone in brackets). "solidkit
command" is the whole `solidkit crop ... --json` process (read, cut, check,
write an OBJ), its output in memory (/dev/shm: the write's fsync waits for no
disk), and "on disk" the same with its output on disk; "read", "prepare" (weld, solidSurface, snap: what the command
does before it cuts), "verify" (solidSurface of the kept side, as the command
checks each piece) and "write" (OBJ) are solidkit_crop_bench's single timings
of the same steps, for where the command's time goes.
Ratios > 1 mean solidkit is faster. "closed" is the harness's own
trimesh is_watertight of each output as indexed (and after trimesh's merge,
when that differs), with the command's own "closed" for solidkit.
"""
import json
import sys


def ms(t):
    return "" if t is None else (f"{t * 1e3:.0f} ms" if t < 1 else f"{t:.2f} s")


def ratio(a, b):
    return "" if a is None or b is None or b <= 0 else f"{a / b:.2f}x"


def main(path):
    print("| input | op | solidkit cut | trimesh cut | manifold3d build + op (op) | trimesh / solidkit | manifold / solidkit "
          "| solidkit command | on disk | read | prepare | verify | write | read / command (on disk) | closed: solidkit core, command, trimesh, manifold "
          "| kept volume fraction: solidkit, trimesh, manifold |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|")
    busy = None
    for line in open(path):
        rec = json.loads(line)
        if "busy" in rec:
            busy = rec["busy"]
            continue
        for op in ("plane", "box"):
            by = {r["peer"]: r for r in rec["results"] if r.get("op") == op}
            if not by:
                continue
            core = by.get("solidkit_core", {})
            cmd = by.get("solidkit", {})
            disk = by.get("solidkit_disk", {})
            tm = by.get("trimesh", {})
            mf = by.get("manifold", {})
            core_self = core.get("self") or {}
            cmd_self = cmd.get("self") or {}
            cut = core_self.get("cut_s")
            tcut = (tm.get("phases") or {}).get("op")
            mtot, mop = mf.get("time_s"), (mf.get("phases") or {}).get("op")
            proc, read, write = cmd.get("time_s"), core_self.get("read_s"), core_self.get("write_s")
            prep, verify = core_self.get("prepare_s"), core_self.get("verify_s")

            def closed(r, own=None):
                if "error" in r:
                    return "err"
                if not r:
                    return ""
                s = "yes" if r.get("watertight") else "no"
                if r.get("watertight_merged") != r.get("watertight"):
                    s += f" (merged: {'yes' if r.get('watertight_merged') else 'no'})"
                if own is not None and own != r.get("watertight"):
                    s += f" (own: {'yes' if own else 'no'})"
                return s

            def frac(r):
                v = r.get("volume_frac")
                return "err" if v is None else f"{v:.6f}"

            print(f"| {rec['input']} ({rec['faces']:,} tri) | {op} | {ms(cut)} | {ms(tcut)} | {ms(mtot)} ({ms(mop)}) | "
                  f"{ratio(tcut, cut)} | {ratio(mtot, cut)} | {ms(proc)} | {ms(disk.get('time_s'))} | {ms(read)} | {ms(prep)} | "
                  f"{ms(verify)} | {ms(write)} | {ratio(read, proc)} ({ratio(read, disk.get('time_s'))}) | "
                  f"{closed(core, core_self.get('closed'))}, {closed(cmd, cmd_self.get('closed'))}, {closed(tm)}, {closed(mf)} | "
                  f"{frac(core)}, {frac(tm)}, {frac(mf)} |")
        errors = [(r["peer"], r.get("op"), r["error"]) for r in rec["results"] if "error" in r]
        for peer, op, err in errors:
            print(f"|  | {op} | {peer}: {err[:120]} ||||||||||||||")
    if busy is not None:
        print(f"\n(other load before the last row: {busy['cores']} cores)")


if __name__ == "__main__":
    main(sys.argv[1])
