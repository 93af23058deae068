#!/usr/bin/env python3
"""bench/hull.sh's results (peer_hull.py JSON lines) as one Markdown table.

Times: scipy and manifold3d are in-process compute times; solidkit_core is
solidkit::convexHull in memory (the bench binary's own median, "core_s");
qconvex and `solidkit hull` are whole processes (read + hull + write).
Ratios > 1 mean solidkit is faster.
"""
import json
import sys


def ms(t):
    return "" if t is None else (f"{t * 1e3:.1f} ms" if t < 1 else f"{t:.2f} s")


def main(path):
    print("| input | points | hull vertices (solidkit / Qhull / manifold) | solidkit core | scipy (Qhull) | manifold3d "
          "| scipy / solidkit | manifold / solidkit | qconvex process | solidkit process | qconvex / solidkit "
          "| max outside / diag (solidkit, Qhull, manifold) | volume equals Qhull's (10 digits) |")
    print("|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|")
    for line in open(path):
        rec = json.loads(line)
        by = {r["peer"]: r for r in rec["results"]}

        def t(name):
            r = by.get(name, {})
            if name == "solidkit_core":
                return (r.get("self") or {}).get("core_s")
            if name == "manifold":
                return (r.get("phases") or {}).get("hull", r.get("time_s"))
            return r.get("time_s")

        def ratio(a, b):
            return "" if a is None or b is None or b <= 0 else f"{a / b:.2f}x"

        def g(name, key, fmt="{}"):
            v = by.get(name, {}).get(key)
            return "err" if v is None else fmt.format(v)

        core, scipy, man, qc, proc = t("solidkit_core"), t("scipy"), t("manifold"), t("qconvex"), t("solidkit")
        vs, vq = by.get("solidkit_core", {}).get("volume"), by.get("scipy", {}).get("volume")
        # The harness rounds volumes to 10 significant digits: equal there, or not.
        vdiff = "" if vs is None or vq is None else ("yes" if vs == vq else f"no ({vs} vs {vq})")
        print(f"| {rec['input']} | {rec['n']:,} | {g('solidkit_core', 'hull_vertices')} / {g('scipy', 'hull_vertices')} / "
              f"{g('manifold', 'hull_vertices')} | {ms(core)} | {ms(scipy)} | {ms(man)} | {ratio(scipy, core)} | "
              f"{ratio(man, core)} | {ms(qc)} | {ms(proc)} | {ratio(qc, proc)} | "
              f"{g('solidkit_core', 'max_outside_rel', '{:.1e}')}, {g('scipy', 'max_outside_rel', '{:.1e}')}, "
              f"{g('manifold', 'max_outside_rel', '{:.1e}')} | {vdiff} |")


if __name__ == "__main__":
    main(sys.argv[1])
