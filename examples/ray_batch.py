#!/usr/bin/env python3
"""Shards of `meshscope batch` as Ray tasks: Ray schedules them over its cluster (one machine
or many), each task runs the CLI on shard i/n, and the driver prints every task's JSON lines as
they finish. Ray is the scheduler; this file only starts the tasks and gathers their output.

    python examples/ray_batch.py simplify /data/models /data/out --shards 16 -- --ratio 0.1

With no RAY_ADDRESS it starts a local Ray instance; on a cluster, set RAY_ADDRESS (or run it
with `ray job submit`). Every node needs the repo (with `npm run build` done) at the same path,
or MESHSCOPE pointing at cli/meshscope.mjs, and the folders on a shared file system. A task whose
shard fails as a run (not a bad file: that is a failed line) is retried by Ray (max_retries);
outputs already complete are skipped by the rerun.
"""

import argparse
import json
import os
import subprocess
import sys

import ray

MESHSCOPE = os.environ.get("MESHSCOPE", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "cli", "meshscope.mjs"))


@ray.remote(max_retries=2)
def shard(op, source, out, index, count, jobs, extra):
    """One `meshscope batch` run on shard index/count: its JSON lines and its stderr tail."""
    cmd = ["node", MESHSCOPE, "batch", op, source, "-o", out, "--shard", f"{index}/{count}", "--jobs", str(jobs), *extra]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"shard {index}/{count} failed ({r.returncode}): {r.stderr.strip()[-500:]}")
    return [json.loads(line) for line in r.stdout.splitlines() if line.strip()], r.stderr.strip().splitlines()[-1:]


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("op", choices=["simplify", "check", "stats", "bounds"])
    p.add_argument("source", help="input folder or manifest")
    p.add_argument("out", help="output folder")
    p.add_argument("--shards", type=int, default=4, help="number of Ray tasks (shards)")
    p.add_argument("--jobs", type=int, default=1, help="worker threads per task (its CPUs)")
    p.add_argument("extra", nargs="*", help="batch options after --, e.g. -- --ratio 0.1")
    a = p.parse_args()
    source, out = os.path.abspath(a.source), os.path.abspath(a.out)
    ray.init(address=os.environ.get("RAY_ADDRESS"), include_dashboard=False, log_to_driver=False)
    pending = [shard.options(num_cpus=a.jobs).remote(a.op, source, out, i, a.shards, a.jobs, a.extra) for i in range(a.shards)]
    tally = {"ok": 0, "failed": 0, "skipped": 0}
    while pending:
        done, pending = ray.wait(pending, num_returns=1)
        lines, summary = ray.get(done[0])
        for line in lines:
            tally[line["status"]] += 1
            print(json.dumps(line), flush=True)
        for s in summary:
            print(s, file=sys.stderr, flush=True)
    print(f"ray_batch: {sum(tally.values())} files in {a.shards} shards: {tally['ok']} ok, {tally['failed']} failed, {tally['skipped']} skipped", file=sys.stderr)
    ray.shutdown()


if __name__ == "__main__":
    main()
