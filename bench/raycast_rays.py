#!/usr/bin/env python3
"""Ray files for bench/raycast.sh: 1e6 rays against a mesh's bounding box.

    raycast_rays.py MESH.obj OUT_PREFIX [--n 1000000] [--seed 1]

incoherent: origins uniform on the bounding sphere (centre and radius of the
  box), each aimed at a uniform random point inside the box.
coherent: a pinhole camera 2.5 radii from the centre on the (1, 0.6, 0.8)
  direction, looking at the centre, one ray per pixel of a square grid
  (sqrt(n) x sqrt(n), 60 degree field of view).
Writes OUT_PREFIX_incoherent.txt and OUT_PREFIX_coherent.txt: "ox oy oz dx dy dz"
per line (unit directions, 17 significant digits).
"""
import argparse
import numpy as np


def bbox(path):
    lo = np.full(3, np.inf)
    hi = -lo
    with open(path) as f:
        chunk = []
        for line in f:
            if line.startswith("v "):
                chunk.append(line[2:])
                if len(chunk) == 200000:
                    a = np.loadtxt(chunk, ndmin=2)[:, :3]
                    lo, hi = np.minimum(lo, a.min(0)), np.maximum(hi, a.max(0))
                    chunk = []
        if chunk:
            a = np.loadtxt(chunk, ndmin=2)[:, :3]
            lo, hi = np.minimum(lo, a.min(0)), np.maximum(hi, a.max(0))
    return lo, hi


def write(path, o, d):
    np.savetxt(path, np.hstack([o, d]), fmt="%.17g")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mesh")
    ap.add_argument("prefix")
    ap.add_argument("--n", type=int, default=1000000)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    lo, hi = bbox(a.mesh)
    c, r = (lo + hi) / 2, np.linalg.norm(hi - lo) / 2
    rng = np.random.default_rng(a.seed)
    s = rng.normal(size=(a.n, 3))
    o = c + r * s / np.linalg.norm(s, axis=1)[:, None]
    t = lo + rng.random((a.n, 3)) * (hi - lo)
    d = t - o
    write(a.prefix + "_incoherent.txt", o, d / np.linalg.norm(d, axis=1)[:, None])
    k = int(round(np.sqrt(a.n)))
    eye = c + 2.5 * r * np.array([1, 0.6, 0.8]) / np.linalg.norm([1, 0.6, 0.8])
    fwd = (c - eye) / np.linalg.norm(c - eye)
    right = np.cross(fwd, [0, 0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, fwd)
    h = np.tan(np.radians(30))
    u, v = np.meshgrid((np.arange(k) + 0.5) / k * 2 - 1, (np.arange(k) + 0.5) / k * 2 - 1)
    d = fwd + h * (u.reshape(-1, 1) * right + v.reshape(-1, 1) * up)
    write(a.prefix + "_coherent.txt", np.repeat(eye[None], len(d), axis=0), d / np.linalg.norm(d, axis=1)[:, None])


if __name__ == "__main__":
    main()
