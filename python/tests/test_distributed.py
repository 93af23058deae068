"""The Ray runner (solidkit.distributed) on a local Ray instance (two CPUs,
loopback): every job of a manifest run once as a Ray task, each result line
the one `solidkit batch` writes for that job, the summary's counts, and
resume. Skipped, with the reason, when Ray is not installed (scripts/test's
venv leaves it out: it is large) or SOLIDKIT_BINARY does not name the
executable (ctest sets it)."""
import json
import os
import shutil
import subprocess

import pytest

ray = pytest.importorskip("ray", reason="Ray is not installed (pip install ray): the Ray runner is not tested")
binary = os.environ.get("SOLIDKIT_BINARY", "")
if not os.path.isfile(binary):
    pytest.skip("SOLIDKIT_BINARY does not name the solidkit executable (ctest sets it)", allow_module_level=True)

from solidkit.distributed import run_on_ray  # noqa: E402

CUBE = os.path.join(os.path.dirname(__file__), "..", "..", "data", "cube.obj")


def results(path):
    with open(path, encoding="utf-8") as f:
        return [json.loads(line) for line in f if line.strip()]


def test_a_manifest_runs_on_a_local_ray_instance(tmp_path):
    shutil.copy(CUBE, tmp_path / "cube.obj")
    (tmp_path / "open.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    manifest = tmp_path / "jobs.ndjson"
    manifest.write_text("\n".join(json.dumps(j) for j in [
        {"command": "info", "input": "cube.obj", "id": "first"},
        {"command": "hull", "input": "cube.obj", "output": "out/cube.hull.obj", "args": ["--polygons"]},
        {"command": "check", "input": "open.obj", "args": ["--require", "closed"]},
        {"command": "massprops", "input": "missing.obj"},
    ]) + "\n")
    out = tmp_path / "ray.ndjson"
    summary = run_on_ray(str(manifest), str(out), executable=binary,
                         ray_init={"num_cpus": 2, "include_dashboard": False, "_node_ip_address": "127.0.0.1"})
    assert summary["jobs"] == 4 and summary["ran"] == 4 and summary["skipped"] == 0
    assert summary["exit_codes"] == {"0": 2, "1": 1, "3": 1}
    lines = {r["job"]: r for r in results(out)}
    assert sorted(lines) == [1, 2, 3, 4]
    assert lines[1]["id"] == "first"
    assert (tmp_path / "out" / "cube.hull.obj").exists()
    assert "missing.obj" in lines[4]["error"]
    # Each line is the one `solidkit batch` writes for the job, but its time.
    subprocess.run([binary, "batch", str(manifest), "-o", str(tmp_path / "batch.ndjson"), "--jobs", "1"], check=False)
    for r in results(tmp_path / "batch.ndjson"):
        mine = dict(lines[r["job"]])
        for line in (mine, r):
            line.pop("seconds")
        assert mine == r
    # Resume: every job has its line and output.
    again = run_on_ray(str(manifest), str(out), executable=binary, resume=True,
                       ray_init={"num_cpus": 2, "include_dashboard": False, "_node_ip_address": "127.0.0.1"})
    assert again["ran"] == 0 and again["skipped"] == 4
    (tmp_path / "out" / "cube.hull.obj").unlink()
    again = run_on_ray(str(manifest), str(out), executable=binary, resume=True,
                       ray_init={"num_cpus": 2, "include_dashboard": False, "_node_ip_address": "127.0.0.1"})
    assert again["ran"] == 1 and len(results(out)) == 5
