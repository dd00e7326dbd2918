#!/usr/bin/env python3
"""MeshLib's side of the collide bench (bench/collide.bench.mjs): one scene, one fresh process.

  python bench/meshlib_collide.py MODELS '{"a": "armadillo.obj", "b": "car.obj",
      "scale": 0.02, "move": [0, -0.3, 0], "runs": 7, "placed": false, "threads": 0}'

Loads both OBJs with mrmeshpy.loadMesh, then times what our child times in its own process:
both AABB trees the first time, the first findCollidingTriangles, `runs` more builds of both
trees (invalidateCaches, then getAABBTree) and `runs` warm queries on the cached trees. Prints
one JSON line with the same keys as our child (buildMs, firstMs, builds, warm: that process's
medians) plus each figure's process CPU time, the threads the process ran and the pairs.

B is placed as our bench places it: scaled about its origin by `scale`, then moved by `move`.
`placed: false` passes that as findCollidingTriangles' rigidB2A, as our core applies its pose at
query time to trees built in file coordinates; `placed: true` moves B's points first (outside
every timing) and queries without a transform, MeshLib's faster path for a still scene (this
wheel visits the transformed boxes far more slowly than plain ones).

`threads: 1` runs MeshLib on one core: the Python API has no thread-count setting, but TBB sizes
its pool from the process's CPU affinity when it starts, so the process pins itself to the CPU
it is on before importing MeshLib. `threads: 0` is MeshLib as shipped (TBB, every core).

A measuring tool for the bench's peer, never a test dependency (scripts/bench-peers.mjs makes
its venv).
"""
import json
import os
import sys
import time


def current_cpu():
    """The CPU this process last ran on (field 39 of /proc/self/stat)."""
    with open("/proc/self/stat", encoding="ascii") as f:
        return int(f.read().rsplit(")", 1)[1].split()[36])


def median(xs):
    return sorted(xs)[len(xs) // 2]


def timed(fn):
    """fn's result, its wall ms and this process's CPU ms (every thread's)."""
    c0 = time.process_time()
    t0 = time.perf_counter()
    out = fn()
    return out, (time.perf_counter() - t0) * 1e3, (time.process_time() - c0) * 1e3


def main():
    models, scene = sys.argv[1], json.loads(sys.argv[2])
    if scene.get("threads") == 1:
        os.sched_setaffinity(0, {current_cpu()})
    from meshlib import mrmeshpy as mr

    a = mr.loadMesh(os.path.join(models, scene["a"]))
    b = mr.loadMesh(os.path.join(models, scene["b"]))
    s = float(scene["scale"])
    xf = mr.AffineXf3f(mr.Matrix3f.scale(s), mr.Vector3f(*(float(v) for v in scene["move"])))
    if scene.get("placed"):
        b.transform(xf)
        b.invalidateCaches()
        xf = None
    part_a, part_b = mr.MeshPart(a), mr.MeshPart(b)

    def trees():
        a.getAABBTree()
        b.getAABBTree()

    def query():
        return mr.findCollidingTriangles(part_a, part_b, xf)

    _, build_ms, build_cpu = timed(trees)
    pairs, first_ms, first_cpu = timed(query)

    runs = int(scene.get("runs", 7))
    builds, builds_cpu = [], []
    for _ in range(runs):
        a.invalidateCaches()
        b.invalidateCaches()
        _, ms, cpu = timed(trees)
        builds.append(ms)
        builds_cpu.append(cpu)
    warm, warm_cpu = [], []
    for _ in range(runs):
        again, ms, cpu = timed(query)
        warm.append(ms)
        warm_cpu.append(cpu)
        if len(again) != len(pairs):
            raise SystemExit(f"meshlib_collide: a warm query found {len(again)} pairs, the first {len(pairs)}")

    print(json.dumps({
        "version": mr.GetMRVersionString(),
        "buildMs": build_ms,
        "firstMs": first_ms,
        "builds": median(builds),
        "warm": median(warm),
        "cpu": {"build": build_cpu, "first": first_cpu, "builds": median(builds_cpu), "warm": median(warm_cpu)},
        "threads": len(os.listdir("/proc/self/task")),
        "trianglesA": a.topology.numValidFaces(),
        "trianglesB": b.topology.numValidFaces(),
        "pairs": len(pairs),
        "pairList": [[int(p.aFace), int(p.bFace)] for p in pairs],
    }))


if __name__ == "__main__":
    main()
