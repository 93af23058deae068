#!/usr/bin/env python3
"""Markdown table of bench/decompose.sh's results (one JSON line per mesh).

    decompose_table.py RESULTS.jsonl

Per mesh and tool, every tool's hulls scored by `solidkit score`
(docs/score.md): hulls, concavity (CoACD's, in its unit), Hausdorff
hulls->mesh and mesh->hulls (over the diagonal), coverage, volume outside
(over the mesh's volume), total vertices, time; then the medians per tool over
the meshes every tool finished, and solidkit's ratios to each peer.
"""
import json
import statistics
import sys

FIELDS = ("hull_count", "concavity", "hausdorff_hulls_to_mesh", "hausdorff_mesh_to_hulls", "coverage",
          "volume_outside_rel", "total_vertices", "time_s")
HEAD = "hulls, concavity, H hulls→mesh, H mesh→hulls, coverage, outside, vertices, time"


def cells(r):
    return (f"{r['hull_count']}, {r['concavity']:.4f}, {r['hausdorff_hulls_to_mesh']:.4f}, "
            f"{r['hausdorff_mesh_to_hulls']:.4f}, {r['coverage']:.4f}, {r['volume_outside_rel']:.3f}, "
            f"{r['total_vertices']}, {r['time_s']:.2f} s")


def main():
    rows = [json.loads(line) for line in open(sys.argv[1]) if line.strip()]
    tools = []
    for row in rows:
        for r in row["results"]:
            if r["peer"] not in tools:
                tools.append(r["peer"])
    print("| mesh | faces | " + " | ".join(f"{t}: {HEAD}" for t in tools) + " |")
    print("|---|---:|" + "---|" * len(tools))
    done = {t: {} for t in tools}
    for row in rows:
        out = []
        by = {r["peer"]: r for r in row["results"]}
        for t in tools:
            r = by.get(t, {})
            if "error" in r or "score" not in r:
                out.append(r.get("error", "-")[:40])
                continue
            flat = {**r["score"], "time_s": r["time_s"]}
            done[t][row["input"]] = flat
            out.append(cells(flat))
        print(f"| {row['input']} | {row.get('faces', '')} | " + " | ".join(out) + " |")
    common = set.intersection(*(set(d) for d in done.values())) if tools else set()
    if not common:
        return
    print()
    print(f"Medians over the {len(common)} meshes every tool finished:")
    print()
    print("| tool | hulls | concavity | H hulls→mesh | H mesh→hulls | coverage | outside | vertices | time |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    med = {}
    for t in tools:
        rs = [done[t][m] for m in sorted(common)]
        med[t] = {k: statistics.median(r[k] for r in rs) for k in FIELDS}
        m = med[t]
        print(f"| {t} | {m['hull_count']:g} | {m['concavity']:.4f} | {m['hausdorff_hulls_to_mesh']:.4f} | "
              f"{m['hausdorff_mesh_to_hulls']:.4f} | {m['coverage']:.4f} | {m['volume_outside_rel']:.3f} | "
              f"{m['total_vertices']:g} | {m['time_s']:.2f} s |")
    if "solidkit" in med:
        print()
        for t in tools:
            if t == "solidkit":
                continue
            ratios_h = [done["solidkit"][m]["hull_count"] / done[t][m]["hull_count"] for m in sorted(common)]
            ratios_t = [done["solidkit"][m]["time_s"] / done[t][m]["time_s"] for m in sorted(common)]
            print(f"- solidkit / {t}: median hull-count ratio {statistics.median(ratios_h):.2f}, "
                  f"median time ratio {statistics.median(ratios_t):.2f}")


if __name__ == "__main__":
    main()
