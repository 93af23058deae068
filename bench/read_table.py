"""Merges the JSON lines of solidkit_read_bench and trimesh_read.py into the
Markdown table of bench/README.md.

usage: python3 read_table.py RESULTS.jsonl [--labels FILE=LABEL ...]

Ratios are medians over medians of the same run; a reader that failed shows
its error under the table, and a triangle count that differs between readers
is flagged there too, and so is a vertex count that differs (a soup left
unmerged by one reader and merged by another is not the same work).
"""
import argparse
import json
import sys


def fmt(x, digits=0):
    return "n/a" if x is None else f"{x:,.{digits}f}"


def ratio(a, b):
    if a is None or b is None or b <= 0:
        return "n/a"
    return f"{a / b:.2f}x"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results")
    ap.add_argument("--labels", nargs="*", default=[], metavar="FILE=LABEL")
    args = ap.parse_args()
    labels = dict(item.split("=", 1) for item in args.labels)

    rows, order, busy, busy_end = {}, [], {}, None
    with open(args.results) as f:
        for text in f:
            text = text.strip()
            if not text.startswith("{"):
                continue
            line = json.loads(text)
            if "busy" in line:
                if line["busy"].get("file"):
                    busy[line["busy"]["file"]] = line["busy"]["cores_before"]
                else:
                    busy_end = line["busy"].get("cores_after")
                continue
            if "file" not in line:
                continue
            if line["file"] not in rows:
                rows[line["file"]] = {"bytes": line["bytes"]}
                order.append(line["file"])
            for reader in ("solidkit", "openmesh", "trimesh"):
                if reader in line:
                    rows[line["file"]][reader] = line[reader]

    notes = ["- other load: cores busy with work outside this benchmark, measured over 2 s just before"
             " the row was timed (0 = idle machine)" + ("" if busy_end is None else f"; {busy_end:.2f} at the end")]

    def get(row, reader, key):
        r = row.get(reader)
        return None if not r or "error" in r else r.get(key)

    out = ["| format | file | solidkit parser | size MB | triangles | solidkit MB/s | OpenMesh MB/s | trimesh MB/s "
           "| solidkit Mtri/s | OpenMesh Mtri/s | trimesh Mtri/s | solidkit/trimesh | solidkit/OpenMesh | other load |",
           "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for name in order:
        row = rows[name]
        for reader in ("solidkit", "openmesh", "trimesh"):
            r = row.get(reader)
            if r and "error" in r:
                notes.append(f"- `{name}`: {reader} failed: {r['error']}")
            elif reader == "openmesh" and reader in row and r is None:
                notes.append(f"- `{name}`: OpenMesh has no reader for this format")
        counts = {k: get(row, k, "triangles") for k in ("solidkit", "openmesh", "trimesh")}
        known = {k: v for k, v in counts.items() if v is not None}
        if len(set(known.values())) > 1:
            notes.append(f"- `{name}`: triangle counts differ: " + ", ".join(f"{k} {v}" for k, v in known.items()))
        verts = {k: get(row, k, "vertices") for k in ("solidkit", "openmesh", "trimesh")}
        verts = {k: v for k, v in verts.items() if v is not None}
        if len(set(verts.values())) > 1:
            notes.append(f"- `{name}`: vertex counts differ (not the same work: merged or not): "
                         + ", ".join(f"{k} {v:,}" for k, v in verts.items()))
        via = get(row, "solidkit", "via")
        tri = counts["solidkit"] if counts["solidkit"] is not None else next(iter(known.values()), None)
        mtri = {k: (lambda v: None if v is None else v / 1e6)(get(row, k, "triangles_per_s"))
                for k in ("solidkit", "openmesh", "trimesh")}
        mbs = {k: get(row, k, "mb_per_s") for k in ("solidkit", "openmesh", "trimesh")}
        sk_s = get(row, "solidkit", "median_s")
        out.append("| " + " | ".join([
            labels.get(name, name), f"`{name}`", via.split("/")[0] if via else "n/a", fmt(row["bytes"] / 1e6, 1), fmt(tri),
            fmt(mbs["solidkit"], 1), fmt(mbs["openmesh"], 1), fmt(mbs["trimesh"], 1),
            fmt(mtri["solidkit"], 2), fmt(mtri["openmesh"], 2), fmt(mtri["trimesh"], 2),
            # time ratios: peer seconds over solidkit seconds (same file, so = MB/s ratio)
            ratio(get(row, "trimesh", "median_s"), sk_s), ratio(get(row, "openmesh", "median_s"), sk_s),
            fmt(busy.get(name), 2),
        ]) + " |")
    print("\n".join(out))
    if notes:
        print()
        print("\n".join(notes))
    return 0


if __name__ == "__main__":
    sys.exit(main())
