#!/usr/bin/env python3
"""Cap areas of `solidkit crop` against an independent section (bench/crop.sh).

    crop_section.py SOLIDKIT CORPUS_DIR SCRATCH_DIR [--planes 5] [--seed 20261215]  > section.jsonl
                    (../shared/bench, for its OBJ loader, is found beside the repository)
    crop_section.py --table section.jsonl

For every mesh that CORPUS_DIR/corpus.json marks closed and consistently
oriented (its facts, from trimesh and TetGen, not solidkit's verdicts; the
.xz one is skipped), 5 seeded planes through the middle of the bounding box
(unit normal n uniform on the sphere, through a point uniform in the box's
middle 60%; solidkit's convention n.x + d = 0). For each plane:
  solidkit   `solidkit crop MESH -o OUT --plane nx,ny,nz,d --json`: planes[0].cap_area
  reference  trimesh's mesh.section(plane_origin=-d n, plane_normal=n), the
             loops it closes (Path2D.polygons_closed, as shapely polygons in the
             plane), combined even-odd (symmetric difference): the area inside
             an odd number of loops. For a mesh free of self-intersections the
             loops are disjoint and this is the section's area; where
             corpus.json marks the mesh self-intersecting, solidkit caps the
             signed sum of the loops and the two may differ (reported apart).
One JSON line per plane; --table prints the Markdown summary with the largest
relative difference |ours - reference| / reference.
"""
import json
import os
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared", "bench"))
import common as C  # noqa: E402  (../shared/bench: the harness's OBJ loader)


def reference_area(mesh, n, d):
    import shapely
    path = mesh.section(plane_origin=-d * n, plane_normal=n)
    if path is None:
        return 0.0, 0, 0
    planar, _ = path.to_2D()
    polys = [p for p in planar.polygons_closed if p is not None]
    region = None
    for p in polys:
        p = shapely.make_valid(p) if not p.is_valid else p
        region = p if region is None else region.symmetric_difference(p)
    return (0.0 if region is None else float(region.area)), len(polys), len(planar.entities)


def run(solidkit, corpus, scratch, planes, seed):
    import trimesh
    os.makedirs(scratch, exist_ok=True)
    facts = json.load(open(os.path.join(corpus, "corpus.json")))["meshes"]
    for entry in facts:
        name = entry["file"]
        if not (entry.get("closed") and entry.get("consistently_oriented")) or name.endswith(".xz"):
            continue
        path = os.path.join(corpus, name)
        # The harness reads what solidkit reads: the mesh as `solidkit convert` writes it (exact digits).
        obj = os.path.join(scratch, os.path.splitext(name)[0] + ".obj")
        subprocess.run([solidkit, "convert", path, "-o", obj], check=True, capture_output=True)
        V, F = C.load_obj(obj)
        mesh = trimesh.Trimesh(V, F, process=False)
        lo, hi = mesh.bounds
        rng = np.random.default_rng([seed, len(name), sum(map(ord, name))])
        for k in range(planes):
            n = rng.normal(size=3)
            n /= np.linalg.norm(n)
            p = lo + (0.2 + 0.6 * rng.random(3)) * (hi - lo)
            d = float(-n @ p)
            out = os.path.join(scratch, "cut.obj")
            plane = ",".join("%.17g" % x for x in [*n, d])
            r = subprocess.run([solidkit, "crop", obj, "-o", out, "--plane", plane, "--json"], capture_output=True, text=True)
            rec = {"mesh": name, "self_intersecting": entry.get("self_intersecting"), "plane_index": k,
                   "plane": [*map(float, n), d]}
            if r.returncode == 4 and "nothing is left" in r.stderr:
                rec["cap_area"], rec["loops"], rec["closed"] = 0.0, 0, None  # the plane misses the mesh
                rec["note"] = "nothing below the plane (exit 4)"
            elif r.returncode != 0:
                rec["error"] = f"exit {r.returncode}: {r.stderr.strip()[-300:]}"
            else:
                rep = json.loads(r.stdout)
                rec["cap_area"] = rep["planes"][0]["cap_area"]
                rec["loops"] = rep["planes"][0]["loops"]
                rec["closed"] = rep["closed"]
            ref, nloops, nent = reference_area(mesh, n, d)
            rec["reference_area"] = ref
            rec["reference_loops"] = nloops
            rec["reference_entities"] = nent
            if "cap_area" in rec:
                rec["rel_diff"] = abs(rec["cap_area"] - ref) / ref if ref > 0 else (0.0 if rec["cap_area"] == 0 else float("inf"))
            print(json.dumps(rec), flush=True)


def table(path):
    rows = [json.loads(l) for l in open(path) if l.strip()]
    by = {}
    for r in rows:
        by.setdefault(r["mesh"], []).append(r)
    print("| mesh | self-intersecting (corpus.json) | planes | loops (solidkit / trimesh) | max rel. difference of cap area | errors |")
    print("|---|---|---:|---|---:|---|")
    worst = {False: 0.0, True: 0.0}
    for name, rs in by.items():
        diffs = [r["rel_diff"] for r in rs if "rel_diff" in r]
        errs = [r["error"] for r in rs if "error" in r]
        loops = ", ".join(f"{r.get('loops', '-')}/{r['reference_loops']}" for r in rs)
        m = max(diffs) if diffs else float("nan")
        si = bool(rs[0]["self_intersecting"])
        if diffs:
            worst[si] = max(worst[si], m)
        print(f"| {name} | {'yes' if si else 'no'} | {len(rs)} | {loops} | {m:.2e} | {len(errs) or ''} {errs[0][:80] if errs else ''} |")
    print()
    print(f"max relative difference: {worst[False]:.2e} on meshes free of self-intersections, "
          f"{worst[True]:.2e} on self-intersecting ones")


if __name__ == "__main__":
    a = sys.argv[1:]
    if a and a[0] == "--table":
        table(a[1])
    else:
        opts = {"--planes": 5, "--seed": 20261215}
        pos = []
        i = 0
        while i < len(a):
            if a[i] in opts:
                opts[a[i]] = int(a[i + 1])
                i += 2
            else:
                pos.append(a[i])
                i += 1
        if len(pos) != 3:
            sys.exit(__doc__)
        run(*pos, opts["--planes"], opts["--seed"])
