#!/usr/bin/env python3
"""bench/raycast.sh's JSON lines as a Markdown table: per mesh and ray kind,
each peer's build time, rays/s (solidkit: its own trace time), hits, and the
rays whose hit/miss differs from Embree's or whose t differs beyond 1e-6 of the
diagonal (peer_raycast.py's max_dt_rel)."""
import json
import sys


def main(path):
    print("| mesh | rays | peer | threads | build | rays/s | vs embreex | hits | hit/miss ≠ embreex | max Δt / diag |")
    print("|---|---|---|---:|---:|---:|---:|---:|---:|---:|")
    for line in open(path):
        rec = json.loads(line)
        by = {r["peer"]: r for r in rec["results"]}
        ref = by.get("embreex", {}).get("rays_per_s")
        for r in rec["results"]:
            if "error" in r:
                print(f"| {rec['input']} | {rec.get('note', '')} | {r['peer']} | | | error: {r['error'][:60]} | | | | |")
                continue
            name = r["peer"]
            self = r.get("self") or {}
            build = self.get("build_s", (r.get("phases") or {}).get("build"))
            threads = self.get("threads", "all" if name == "open3d" else 1)
            rate = r.get("rays_per_s")
            ratio = f"{rate / ref:.2f}x" if rate and ref else ""
            b = "" if build is None else (f"{build * 1e3:.1f} ms" if build < 1 else f"{build:.2f} s")
            print(f"| {rec['input']} | {rec.get('note', '')} | {name} | {threads} | {b} | {rate / 1e6:.2f} M | {ratio} | "
                  f"{r.get('hits', '')} | {r.get('hit_mismatch', '')} | {r.get('max_dt_rel', 0):.1e} |")


if __name__ == "__main__":
    main(sys.argv[1])
