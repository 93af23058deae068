#!/usr/bin/env python3
"""Markdown table of bench/decompose.sh's results (peer_decompose.py's JSON lines).

    decompose_table.py RESULTS.jsonl

Per mesh and tool: hulls, total hull vertices, coverage (of the mesh's
interior, Monte Carlo), hausdorff_rel (the largest distance from hull surface
outside the mesh to the mesh, over the diagonal), time; then the medians per
tool over the meshes every tool finished, and solidkit's ratios to each peer.
"""
import json
import statistics
import sys


def main():
    rows = [json.loads(line) for line in open(sys.argv[1]) if line.strip()]
    tools = []
    for row in rows:
        for r in row["results"]:
            if r["peer"] not in tools:
                tools.append(r["peer"])
    print("| mesh | faces | " + " | ".join(f"{t}: hulls, vertices, coverage, hausdorff, time" for t in tools) + " |")
    print("|---|---:|" + "---|" * len(tools))
    done = {t: {} for t in tools}
    for row in rows:
        cells = []
        by = {r["peer"]: r for r in row["results"]}
        for t in tools:
            r = by.get(t, {})
            if "error" in r or "hulls" not in r:
                cells.append(r.get("error", "-")[:40])
                continue
            done[t][row["input"]] = r
            cells.append(f"{r['hulls']}, {r['hull_vertices']}, {r.get('coverage', float('nan')):.4f}, "
                         f"{r.get('hausdorff_rel', float('nan')):.4f}, {r['time_s']:.2f} s")
        print(f"| {row['input']} | {row.get('faces', '')} | " + " | ".join(cells) + " |")
    common = set.intersection(*(set(d) for d in done.values())) if tools else set()
    if not common:
        return
    print()
    print(f"Medians over the {len(common)} meshes every tool finished:")
    print()
    print("| tool | hulls | vertices | coverage | hausdorff | time |")
    print("|---|---:|---:|---:|---:|---:|")
    med = {}
    for t in tools:
        rs = [done[t][m] for m in sorted(common)]
        med[t] = {k: statistics.median(r[k] for r in rs) for k in ("hulls", "hull_vertices", "coverage", "hausdorff_rel", "time_s")}
        m = med[t]
        print(f"| {t} | {m['hulls']:g} | {m['hull_vertices']:g} | {m['coverage']:.4f} | {m['hausdorff_rel']:.4f} | {m['time_s']:.2f} s |")
    if "solidkit" in med:
        print()
        for t in tools:
            if t == "solidkit":
                continue
            ratios_h = [done["solidkit"][m]["hulls"] / done[t][m]["hulls"] for m in sorted(common)]
            ratios_t = [done["solidkit"][m]["time_s"] / done[t][m]["time_s"] for m in sorted(common)]
            print(f"- solidkit / {t}: median hull-count ratio {statistics.median(ratios_h):.2f}, "
                  f"median time ratio {statistics.median(ratios_t):.2f}")


if __name__ == "__main__":
    main()
