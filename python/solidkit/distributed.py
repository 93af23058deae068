"""A batch manifest on a Ray cluster: one Ray task per job (docs/python.md).

    from solidkit.distributed import run_on_ray
    summary = run_on_ray("assets.ndjson", "results.ndjson", address="auto")

The manifest is the one ``solidkit batch`` reads, and it is read by it:
``solidkit batch MANIFEST --dry-run`` gives the jobs, so there is one parser.
Each task runs its one job as ``solidkit batch - -o -`` with the job's line on
stdin, in the job's folder, on whichever worker Ray picks, so the result line
is the one ``solidkit batch`` writes, field for field; the driver gives it
back its manifest line (``job``) and appends it to RESULTS as the task ends.
The summary has batch's fields. Ray schedules; nothing here does.

The workers need the solidkit executable (``executable``: a path, or a name
on each worker's PATH) and the manifest's files at the same paths (a shared
file system), as with any cluster job on files.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from typing import Optional


def _dry_run(executable: str, manifest: str) -> list[dict]:
    """The manifest's jobs as `solidkit batch --dry-run` reads them."""
    done = subprocess.run([executable, "batch", manifest, "--dry-run"], capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(done.stderr.strip() or f"solidkit batch --dry-run exited {done.returncode}")
    return [json.loads(line) for line in done.stdout.splitlines() if line.strip()]


def _key(job: dict) -> str:
    """A job's identity in a results file, as `solidkit batch --resume` writes it (sorted keys, compact)."""
    return json.dumps({"command": job["command"], "inputs": job["inputs"], "output": job["output"] or "",
                       "args": job["args"]}, sort_keys=True, separators=(",", ":"), ensure_ascii=False)


def _run_one(executable: str, job: dict, threads: int) -> dict:
    """On a worker: the job through `solidkit batch -`, its result line back."""
    spec = {k: job[k] for k in ("command", "inputs", "args")}
    if job.get("output"):
        spec["output"] = job["output"]
    if job.get("id"):
        spec["id"] = job["id"]
    env = dict(os.environ, SOLIDKIT_THREADS=str(threads))
    done = subprocess.run([executable, "batch", "-", "-o", "-", "--jobs", "1"], input=json.dumps(spec) + "\n",
                          capture_output=True, text=True, cwd=job["folder"] or None, env=env)
    lines = [line for line in done.stdout.splitlines() if line.strip()]
    if len(lines) < 2:  # the batch itself failed: no result line
        return {"command": job["command"], "inputs": job["inputs"], "output": job.get("output"), "args": job["args"],
                "exit_code": done.returncode, "seconds": 0.0, "error": done.stderr.strip() or None, "warnings": []}
    return json.loads(lines[0])


def run_on_ray(manifest: str, results: str = "-", *, address: Optional[str] = None, executable: str = "solidkit",
               cpus_per_job: int = 1, resume: bool = False, ray_init: Optional[dict] = None) -> dict:
    """Runs the manifest's jobs as Ray tasks and writes one result line per job to `results` ("-": stdout)
    as each ends; returns the summary (batch's fields). `address`: the cluster, as ray.init takes it
    ("auto", "ray://host:10001"), or None for a local instance (`ray_init` passes more to ray.init).
    `resume`: keep the jobs whose result line is in `results` and whose output exists, as batch --resume."""
    import ray  # the package's one use of Ray: importing solidkit needs none

    start = time.monotonic()
    manifest = os.path.abspath(manifest) if manifest != "-" else manifest
    # A relative path ("build/solidkit") is the caller's: each job runs in its
    # own folder, where it would name nothing. A bare name is looked up on
    # each worker's PATH.
    if os.sep in executable and not os.path.isabs(executable):
        executable = os.path.abspath(executable)
    jobs = _dry_run(executable, manifest)
    kept: dict[str, int] = {}
    if resume and results != "-" and os.path.exists(results):
        with open(results, encoding="utf-8") as f:
            for line in f:
                try:
                    r = json.loads(line)
                    kept[_key(r)] = int(r["exit_code"])
                except (ValueError, KeyError, TypeError):
                    continue  # a torn last line, say
    pending, exit_codes, skipped = [], {}, 0
    for job in jobs:
        output = job.get("output")
        if _key(job) in kept and (not output or os.path.exists(os.path.join(job["folder"], output))):
            skipped += 1
            code = kept[_key(job)]
            exit_codes[str(code)] = exit_codes.get(str(code), 0) + 1
        else:
            pending.append(job)

    started_here = not ray.is_initialized()
    if started_here:
        ray.init(address=address, **(ray_init or {}))
    try:
        task = ray.remote(num_cpus=cpus_per_job)(_run_one)
        running = {task.remote(executable, job, cpus_per_job): job for job in pending}
        out = sys.stdout if results == "-" else open(results, "a" if resume else "w", encoding="utf-8")
        ended = []
        try:
            while running:
                ready, _ = ray.wait(list(running), num_returns=1)
                job = running.pop(ready[0])
                line = ray.get(ready[0])
                line["job"] = job["job"]
                out.write(json.dumps(line, separators=(",", ":"), ensure_ascii=False) + "\n")
                out.flush()
                ended.append(line)
                code = str(line["exit_code"])
                exit_codes[code] = exit_codes.get(code, 0) + 1
        finally:
            if out is not sys.stdout:
                out.close()
    finally:
        if started_here:
            ray.shutdown()
    by_time = sorted(ended, key=lambda r: -r.get("seconds", 0.0))
    return {
        "manifest": manifest, "results": results, "jobs": len(jobs), "ran": len(ended), "skipped": skipped,
        "not_run": len(pending) - len(ended), "interrupted": False, "exit_codes": exit_codes,
        "failed": [{k: r.get(k) for k in ("job", "command", "inputs", "exit_code", "error")} for r in ended
                   if r["exit_code"] != 0],
        "slowest": [{k: r.get(k) for k in ("job", "command", "inputs", "seconds")} for r in by_time[:5]],
        "seconds": time.monotonic() - start,
    }
