#!/usr/bin/env python3
"""Embree's ray tree memory on a mesh, measured as solidkit_memory_bench measures solidkit's.

    memory_embree.py MESH.ply

The mesh is read by trimesh (process=False) into float32 positions and int32
triangles, as ../shared/bench/peer_raycast.py hands them to embreex. Then, in
this process: the resident set (VmRSS) before the scene; the scene built
(embreex's EmbreeScene and TriangleMesh, which copies both arrays into
Embree's own buffers) and one ray traced, which commits it and builds the
tree; the resident set after, and the peak (VmHWM, reset through
/proc/self/clear_refs before the build). Prints one JSON line: both less the
start, over the triangles.
"""
import json
import sys

import numpy as np
import trimesh
from embreex import mesh_construction, rtcore_scene


def status_bytes(field):
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(field + ":"):
                return int(line.split()[1]) * 1024
    return 0


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__.strip().splitlines()[2].strip())
    mesh = trimesh.load(sys.argv[1], process=False, force="mesh")
    V = np.ascontiguousarray(mesh.vertices, dtype=np.float32)
    F = np.ascontiguousarray(mesh.faces, dtype=np.int32)
    origin = np.zeros((1, 3), dtype=np.float32)
    direction = np.array([[0.3, 0.5, 0.8]], dtype=np.float32)
    with open("/proc/self/clear_refs", "w") as f:
        f.write("5")
    before = status_bytes("VmRSS")
    scene = rtcore_scene.EmbreeScene()
    mesh_construction.TriangleMesh(scene, V, F)
    hit = scene.run(origin, direction, output=1)
    after = status_bytes("VmRSS")
    peak = status_bytes("VmHWM")
    n = len(F)
    print(json.dumps({"tool": "embreex", "triangles": n, "vertices": len(V),
                      "resident_bytes_per_triangle": (after - before) / n,
                      "peak_bytes_per_triangle": (peak - before) / n,
                      "hit": bool(hit["geomID"][0] != -1)}))


if __name__ == "__main__":
    main()
