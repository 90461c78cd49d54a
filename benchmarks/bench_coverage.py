"""The coverage protocol's cost per grasp and its convergence (issue 23, section 3).

Cost: the hand closes and settles once per grasp, then every hold (0.4 s of simulated time by
default) starts from the settled snapshot. The wall time of one grasp is split into that fixed
part and a per-hold part by two runs of the same grasp: one wrench with one halving, and every
wrench with the default halvings (a least-squares line through the two (holds, seconds) points).

Convergence: the same grasps and wrenches with the timestep halved, the hold time doubled, and
both (the issue's check); the share of wrenches whose breaking scale moves by less than the
bisection's resolution (the larger of the two runs' bracket widths), and the mean log change (its
sign says which way s* moves). The issue asks for 90 %. Whatever it gives is printed.

Usage::

    python benchmarks/bench_coverage.py [--task mouse_sliding] [--simulator mujoco]
        [--grasps 3] [--wrenches 8] [--candidates 400] [--no-convergence] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np

from taskwrench import _core, planning
from taskwrench.experiments.common import load_task
from taskwrench.validation import measure_coverage


def planned_grasps(task: str, hand: str, grasps: int, candidates: int, seed: int):
    """The task's object and cluster, and the top force-closure grasps by coverage."""
    obj, twc, _ = load_task(task)
    h = planning.load_hand(hand)
    request = planning.PlanRequest(
        objective="coverage", top=4 * grasps, max_candidates=candidates, threads=1,
        progress=False, seed=seed,
    )  # fmt: skip
    result = planning.plan(h, obj, twc, request)
    chosen = [g for g in result.grasps if g.force_closure][:grasps]
    return h, obj, twc, chosen


def timed(hand, obj, grasps, twc, **kw):
    t = time.perf_counter()
    out = measure_coverage(hand, obj, grasps, twc, progress=False, **kw)
    return out, time.perf_counter() - t


def cost(hand, obj, grasp, twc, simulator: str, wrenches: int, seed: int) -> dict:
    """Seconds of the close + settle and of one hold, from two runs of one grasp."""
    one, t1 = timed(hand, obj, [grasp], twc, wrenches=1, halvings=1, seed=seed,
                    simulator=simulator)  # fmt: skip
    full, tn = timed(hand, obj, [grasp], twc, wrenches=wrenches, seed=seed, simulator=simulator)
    h1, hn = int(one.grasps[0].holds.sum()), int(full.grasps[0].holds.sum())
    if not full.grasps[0].executed_as_planned or hn == h1:
        return {"executed_as_planned": False, "seconds": tn}
    per_hold = (tn - t1) / (hn - h1)
    return {
        "executed_as_planned": True,
        "seconds": tn,
        "holds": hn,
        "close_settle_seconds": t1 - h1 * per_hold,
        "hold_seconds": per_hold,
    }


def compare(base, fine) -> dict:
    """Share of breaking scales moving less than the resolution (the larger bracket width), over
    the wrenches of grasps executed as planned in both runs."""
    within, rel = 0, []
    for a, b in zip(base.grasps, fine.grasps):
        if not (a.executed_as_planned and b.executed_as_planned):
            continue
        res = np.maximum(a.resolution, b.resolution)
        d = np.abs(a.breaking_scales - b.breaking_scales)
        within += int((d <= res).sum())  # censored at max_scale in both: d 0 <= inf
        rel += (d / np.where(a.breaking_scales > 0, a.breaking_scales, np.nan)).tolist()
    n = len(rel)
    return {
        "wrenches_compared": n,
        "share_within_resolution": within / n if n else math.nan,
        "median_relative_change": float(np.nanmedian(rel)) if n else math.nan,
        "mean_signed_log_change": float(
            np.nanmean(
                [
                    np.log(b_ / a_)
                    for ga, gb in zip(base.grasps, fine.grasps)
                    if ga.executed_as_planned and gb.executed_as_planned
                    for a_, b_ in zip(ga.breaking_scales, gb.breaking_scales)
                    if a_ > 0 and b_ > 0
                ]
            )
        )
        if n
        else math.nan,
        "spearman": [g.spearman for g in fine.grasps],
    }


def convergence(hand, obj, grasps, twc, simulator: str, wrenches: int, seed: int) -> dict:
    """The base run against the timestep halved, the hold doubled, and both (the issue's check)."""
    step = (
        _core.MujocoSettings() if simulator == "mujoco" else _core.ExecutionRequest()
    ).internal_step
    hold = _core.CoverageRequest().hold_time
    kw = dict(wrenches=wrenches, seed=seed, simulator=simulator)
    base, tb = timed(hand, obj, grasps, twc, **kw)
    out = {"base_step": step, "base_hold": hold, "base_seconds": tb,
           "spearman_base": [g.spearman for g in base.grasps]}  # fmt: skip
    for name, extra in (
        ("step_halved", {"internal_step": step / 2}),
        ("hold_doubled", {"hold_time": 2 * hold}),
        ("both", {"internal_step": step / 2, "hold_time": 2 * hold}),
    ):
        fine, tf = timed(hand, obj, grasps, twc, **extra, **kw)
        out[name] = {**compare(base, fine), "seconds": tf}
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--task", nargs="+", default=["mouse_sliding"])
    p.add_argument("--hand", default="barrett")
    p.add_argument("--simulator", default="mujoco")
    p.add_argument("--grasps", type=int, default=3)
    p.add_argument("--wrenches", type=int, default=8)
    p.add_argument("--candidates", type=int, default=400)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--no-convergence", action="store_true")
    p.add_argument("--json", default=None)
    args = p.parse_args()
    report = {}
    for task in args.task:
        hand, obj, twc, grasps = planned_grasps(
            task, args.hand, args.grasps, args.candidates, args.seed
        )
        entry = {"cost": cost(hand, obj, grasps[0], twc, args.simulator, args.wrenches, args.seed)}
        c = entry["cost"]
        print(f"{task} ({args.simulator}, {args.hand}): one grasp, {args.wrenches} wrenches: "
              f"{c['seconds']:.1f} s", end="")  # fmt: skip
        if c["executed_as_planned"]:
            print(f" = close + settle {c['close_settle_seconds']:.2f} s + {c['holds']} holds x "
                  f"{c['hold_seconds']:.3f} s")  # fmt: skip
        else:
            print(" (not executed as planned)")
        if not args.no_convergence:
            conv = convergence(hand, obj, grasps, twc, args.simulator, args.wrenches, args.seed)
            entry["convergence"] = conv
            print(f"  within-grasp Spearman, base: {np.round(conv['spearman_base'], 3).tolist()}")
            for name in ("step_halved", "hold_doubled", "both"):
                c = conv[name]
                print(f"  {name} (base step {conv['base_step']:g} s, hold {conv['base_hold']:g} "
                      f"s): {100 * c['share_within_resolution']:.0f} % of "
                      f"{c['wrenches_compared']} wrenches within the resolution; median relative "
                      f"change {c['median_relative_change']:.3f}, mean log change "
                      f"{c['mean_signed_log_change']:+.3f}; Spearman "
                      f"{np.round(c['spearman'], 3).tolist()}")  # fmt: skip
        report[task] = entry
    if args.json:
        with open(args.json, "w") as f:
            json.dump(report, f, indent=1, default=float)


if __name__ == "__main__":
    main()
