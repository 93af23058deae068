"""Markdown tables from bench/simplify_hull.py's JSON lines: per budget, each
tool's median and worst error over the meshes it gave a 3D hull for, how often
it contains the input and how often it failed, and how many meshes solidkit's
inner and outer hulls beat both peers on (a failed peer counts as beaten);
then every row."""
import json
import statistics
import sys

rows = [json.loads(line) for line in open(sys.argv[1]) if line.strip()]
tools = ["solidkit_inner", "solidkit_outer", "coacd", "vhacd"]
budgets = sorted({r["budget"] for r in rows})
by = {(r["mesh"], r["budget"], r["tool"]): r for r in rows}
meshes = sorted({r["mesh"] for r in rows})

print("| budget | tool | median error | worst error | median left out | median beyond | contains input | failed | median time | beats both peers |")
print("|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|")
for n in budgets:
    for tool in tools:
        every = [by[(m, n, tool)] for m in meshes if (m, n, tool) in by]
        rs = [r for r in every if "failed" not in r]
        failed = len(every) - len(rs)
        if not rs:
            continue
        beats = ""
        if tool.startswith("solidkit"):
            wins = sum(1 for m in meshes if all(by[(m, n, tool)]["error"] < by[(m, n, p)]["error"] for p in ("coacd", "vhacd")))
            beats = f"{wins}/{len(meshes)}"
        print(f"| {n} | {tool} | {statistics.median(r['error'] for r in rs):.4f} | {max(r['error'] for r in rs):.4f} | "
              f"{statistics.median(r['left_out'] for r in rs):.4f} | {statistics.median(r['beyond'] for r in rs):.4f} | "
              f"{sum(r['contains'] for r in rs)}/{len(every)} | {failed} | {statistics.median(r['time_s'] for r in every):.3f} s | {beats} |")
print()
print("| mesh | budget | " + " | ".join(f"{t} error (vertices)" for t in tools) + " |")
print("|---|---:|" + "---:|" * len(tools))
for m in meshes:
    for n in budgets:
        cells = []
        for t in tools:
            r = by.get((m, n, t))
            cells.append("-" if not r else f"failed ({r['vertices']})" if "failed" in r else f"{r['error']:.4f} ({r['vertices']})")
        print(f"| {m} | {n} | " + " | ".join(cells) + " |")
