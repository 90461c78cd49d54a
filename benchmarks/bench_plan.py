"""Benchmark of the grasp planner (issue 4, section 6). Prints one table.

    .venv/bin/python benchmarks/bench_plan.py [--candidates N] [--quick]

The Barrett BH8-280 on the bundled pencil against a 5,000-wrench TWC (the bundled writing model,
2,000 samples, tiled and jittered to 5,000, torques moved to the COM), on a seeded subset of the
default candidate grid, with 1 thread and with every thread: grasps evaluated per second, the
split of worker time between contact sampling (placing and closing the hand, reading contacts),
hull (Qhull) and coverage (gauge and Q), and the speed-up. Targets are printed beside the figures
(>= 200 grasps/s per core, >= 1.8x on 2 cores); the script never fails on them.
"""

from __future__ import annotations

import argparse
import os
import platform

import numpy as np

from taskwrench import gauge_kernel_variant
from taskwrench.assets import asset_path
from taskwrench.planning import PlanRequest, load_hand, load_object, plan
from taskwrench.twc import TaskWrenchCluster, load_twc

TARGET_PER_CORE = 200.0  # grasps / s / core
TARGET_SPEEDUP_2 = 1.8


def task_5000(center: np.ndarray, seed: int = 0) -> TaskWrenchCluster:
    """The bundled writing model tiled to 5,000 disturbances with a small seeded jitter (so the
    samples are distinct), about the pencil's COM."""
    base = load_twc(asset_path("tasks", "pencil_writing_model.csv")).shifted(center)
    rng = np.random.default_rng(seed)
    w = np.tile(base.wrenches, (3, 1))[:5000]
    w = w * (1 + 0.01 * rng.standard_normal(w.shape))
    return TaskWrenchCluster(w, reference_point=tuple(center), task="pencil writing x5000")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--candidates",
        type=int,
        default=1500,
        help="seeded subset of the default grid (default 1500)",
    )
    ap.add_argument("--quick", action="store_true", help="300 candidates")
    args = ap.parse_args()
    n = 300 if args.quick else args.candidates
    hand = load_hand("barrett")
    obj = load_object(asset_path("objects", "pencil.ply"))
    task = task_5000(obj.center)
    cores = os.cpu_count() or 1
    req = PlanRequest(max_candidates=n, seed=0, progress=False, top=10)
    plan(hand, obj, task, req.replace(max_candidates=50, threads=1))  # warm-up
    runs = {}
    for threads in sorted({1, cores}):
        runs[threads] = plan(hand, obj, task, req.replace(threads=threads))
    print(
        f"bench_plan: {hand.name} on pencil.ply, {len(task)} disturbances, {n} candidates "
        f"(seed 0), {platform.processor() or platform.machine()}, {cores} cores, gauge "
        f"kernel {gauge_kernel_variant()}"
    )
    print(
        f"{'threads':>7} {'wall s':>7} {'grasps/s':>9} {'/s/core':>8} {'valid':>6} "
        f"{'contact':>8} {'hull':>6} {'coverage':>8}   ms per grasp (contact/hull/cov)"
    )
    for threads, r in runs.items():
        busy = r.contact_seconds + r.hull_seconds + r.coverage_seconds
        rate = r.evaluated / r.wall_seconds
        split = [100 * s / busy for s in (r.contact_seconds, r.hull_seconds, r.coverage_seconds)]
        per = [
            1000 * r.contact_seconds / r.evaluated,
            1000 * r.hull_seconds / max(r.valid, 1),
            1000 * r.coverage_seconds / max(r.valid, 1),
        ]
        print(
            f"{threads:>7} {r.wall_seconds:7.2f} {rate:9.1f} {rate / threads:8.1f} "
            f"{r.valid:>6} {split[0]:7.1f}% {split[1]:5.1f}% {split[2]:7.1f}%   "
            f"{per[0]:.2f} / {per[1]:.2f} / {per[2]:.2f}"
        )
    one = runs[1]
    rate1 = one.evaluated / one.wall_seconds
    print(
        f"target: >= {TARGET_PER_CORE:.0f} grasps/s per core -> {rate1:.1f} on 1 thread "
        f"({'met' if rate1 >= TARGET_PER_CORE else 'NOT met'})"
    )
    if cores > 1:
        many = runs[cores]
        speedup = one.wall_seconds / many.wall_seconds
        same = [g.candidate_index for g in one.grasps] == [g.candidate_index for g in many.grasps]
        print(
            f"target: >= {TARGET_SPEEDUP_2:.1f}x on 2 cores -> {speedup:.2f}x on {cores} "
            f"threads ({'met' if speedup >= TARGET_SPEEDUP_2 else 'NOT met'}); same ranking "
            f"with 1 and {cores} threads: {same}"
        )
    print(
        "hull and coverage ms are per valid grasp (only valid grasps reach them); contact ms "
        "per candidate. Worker seconds are summed over threads."
    )


if __name__ == "__main__":
    main()
