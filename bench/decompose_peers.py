#!/usr/bin/env python3
"""Runs one decomposition peer as peer_decompose.py runs it, and writes its hulls.

    decompose_peers.py MESH.obj --peer coacd|vhacdx -o HULLS.obj [--timeout S]

The peer is ../shared/bench/peer_decompose.py's own (make_peer: CoACD's and
V-HACD's defaults, timed by common.repeat_timed once), so the runs are the
benchmark's as they were; what this adds is the hulls, written as one OBJ with
one `o partN` per hull (common.write_obj), for `solidkit score` to score. Prints one JSON
object: peer, version, params, time_s, hulls (or error).
"""
import argparse
import json
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "shared", "bench"))

import common as C  # noqa: E402
import peer_decompose  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("mesh")
    ap.add_argument("--peer", required=True)
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--timeout", type=float, default=600)
    a = ap.parse_args()
    V, F = C.load_obj(a.mesh)
    run, ver, kw = peer_decompose.make_peer(a.peer, V, F)

    def job():
        summ, parts = C.repeat_timed(run, 1)
        parts = [(v, f) for v, f in parts if len(f)]
        C.write_obj(a.output, None, None, parts=parts)  # one `o partN` per hull, 17 digits
        return {**summ, "hulls": len(parts)}
    print(json.dumps({"peer": a.peer, "version": ver, "params": kw, **C.isolated(job, a.timeout)}))


if __name__ == "__main__":
    main()
