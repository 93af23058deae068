#!/usr/bin/env python3
"""The Baraff-Witkin implicit step in scipy.sparse, on solidkit_simulate_bench's cloth.

    simulate_scipy.py STATE.json [--repeat R]

An implementation independent of solidkit's (src/sim/soft_body.cpp): the
same step from its definition (Baraff and Witkin 1998; the talk's slide 69),
assembled as a sparse matrix and solved directly. Per step of size h:

    A dv = b,  A = M - h df/dv - h^2 df/dx,  b = h (f + h df/dx v)

with f the spring forces (-k (|p| - r) p/|p|, damping -c ((v_a - v_b).u) u)
and gravity on the free points, df/dx the spring Jacobian
-k [P + (I - P)(1 - min(1, r/|p|))] (P = u u^T), df/dv = -c P; the pinned
points' rows and columns are dropped (their dv is 0: Baraff-Witkin's
filtering gives the same), the rest solved by scipy.sparse.linalg.spsolve
(SuperLU), then v += dv, x += h v on the free points. Takes the steps
STATE.json asks for from its start, R times (default 3), and prints one JSON
line: the median time per step (assembly and solve), and the largest
distance between its positions and solidkit's after the steps (STATE.json's
final_positions), over the cloth's size.
"""
import argparse
import json
import statistics
import time

import numpy as np
import scipy
import scipy.sparse as sp
import scipy.sparse.linalg as spla


def step(x, v, m, free, springs, gravity, h):
    a, b, rest, k, c = springs
    n = len(x)
    p = x[a] - x[b]
    length = np.linalg.norm(p, axis=1)
    u = p / length[:, None]
    rel = v[a] - v[b]
    fs = (-k * (length - rest) - c * np.einsum("ij,ij->i", rel, u))[:, None] * u
    f = np.zeros((n, 3))
    np.add.at(f, a, fs)
    np.add.at(f, b, -fs)
    f[free] += m[free, None] * gravity
    P = u[:, :, None] * u[:, None, :]
    ratio = np.minimum(1.0, rest / length)
    eye = np.eye(3)[None]
    jx = -k[:, None, None] * (P + (eye - P) * (1 - ratio)[:, None, None])
    jv = -c[:, None, None] * P
    S = -h * jv - h * h * jx  # each spring's block: +S at (a, a), (b, b), -S at (a, b), (b, a)
    # df/dx v, spring by spring
    jxv = np.einsum("kij,kj->ki", jx, rel)
    fxv = np.zeros((n, 3))
    np.add.at(fxv, a, jxv)
    np.add.at(fxv, b, -jxv)
    rhs = h * (f + h * fxv)
    # Assemble A (3n x 3n) in COO.
    ii, jj = np.meshgrid(np.arange(3), np.arange(3), indexing="ij")
    rows, cols, vals = [], [], []
    for r_pt, c_pt, sign in ((a, a, 1.0), (b, b, 1.0), (a, b, -1.0), (b, a, -1.0)):
        rows.append((3 * r_pt[:, None, None] + ii[None]).ravel())
        cols.append((3 * c_pt[:, None, None] + jj[None]).ravel())
        vals.append((sign * S).ravel())
    rows.append(np.arange(3 * n))
    cols.append(np.arange(3 * n))
    vals.append(np.repeat(m, 3))
    A = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(3 * n, 3 * n))
    dofs = (3 * free[:, None] + np.arange(3)[None]).ravel()
    dv = np.zeros(3 * n)
    dv[dofs] = spla.spsolve(A[dofs][:, dofs].tocsc(), rhs.ravel()[dofs])
    v = v.copy()
    x = x.copy()
    v[free] += dv.reshape(n, 3)[free]
    x[free] += h * v[free]
    return x, v


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("state")
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    s = json.load(open(a.state))
    x0 = np.array(s["positions"], dtype=float)
    m = np.array(s["masses"], dtype=float)
    pinned = np.zeros(len(x0), dtype=bool)
    pinned[s["pinned"]] = True
    free = np.flatnonzero(~pinned)
    sp_ = np.array(s["springs"], dtype=float)
    springs = (sp_[:, 0].astype(np.int64), sp_[:, 1].astype(np.int64), sp_[:, 2], sp_[:, 3], sp_[:, 4])
    gravity = np.array(s["gravity"], dtype=float)
    h, steps = s["dt"], s["steps"]
    times = []
    for _ in range(a.repeat):
        x, v = x0.copy(), np.zeros_like(x0)
        t0 = time.perf_counter()
        for _ in range(steps):
            x, v = step(x, v, m, free, springs, gravity, h)
        times.append((time.perf_counter() - t0) / steps)
    theirs = np.array(s["final_positions"], dtype=float)
    diff = float(np.max(np.linalg.norm(x - theirs, axis=1))) / s["size"]
    print(json.dumps({"tool": "scipy", "scipy": scipy.__version__, "points": len(x0), "springs": len(sp_),
                      "steps": steps, "dt": h, "ms_per_step": 1e3 * statistics.median(times),
                      "max_position_difference_over_size": diff}))


if __name__ == "__main__":
    main()
