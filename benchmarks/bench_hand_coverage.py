"""What the hand-aware prediction costs next to the paper's gauge. One table; no thresholds.

    .venv/bin/python benchmarks/bench_hand_coverage.py [--task mouse_sliding] [-n 32] [--grasps 8]

Plans the task's object with the bundled Barrett (a small seeded search), draws ``-n`` task
wrenches (``twc.resample``, the default stratified resample, seed 0) and times, per grasp:

* ``hand_gauges``: one HiGHS LP per wrench (``taskwrench.planning.hand_coverage``);
* the paper's gauge: ``GraspResult.wrench_space()`` (the Qhull hull) plus ``GraspWrenchSpace.gauge``,
  and the gauge call alone on the built hull;

with the ratios LP / (hull + gauge) and LP / gauge. Each time is the best of ``--repeat`` runs.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from taskwrench import load_twc, twc
from taskwrench.assets import asset_path
from taskwrench.planning import (
    PlanRequest,
    hand_gauges,
    load_hand,
    load_object,
    plan,
    resolve_task,
)

OBJECTS = {
    "mouse_sliding": "mouse",
    "bulb_screwing": "bulb",
    "plug_insertion": "plug",
    "pencil_writing": "pencil",
    "hammer_striking": "hammer",
}


def best_of(repeat: int, fn) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", default="mouse_sliding", choices=sorted(OBJECTS))
    parser.add_argument("-n", type=int, default=32, help="task wrenches per grasp (default 32)")
    parser.add_argument("--grasps", type=int, default=8, help="planned grasps (default 8)")
    parser.add_argument("--repeat", type=int, default=3, help="runs per timing (default 3)")
    args = parser.parse_args()

    hand = load_hand("barrett")
    obj = load_object(asset_path("objects", f"{OBJECTS[args.task]}.ply"))
    cluster = load_twc(asset_path("tasks", f"{args.task}.csv"))
    request = PlanRequest(max_candidates=400, top=args.grasps, progress=False)
    grasps = plan(hand, obj, cluster, request).grasps
    # The planner's disturbances (about the COM), resampled as the coverage protocol draws them.
    w = np.asarray(resolve_task(twc.resample(cluster, args.n, seed=0), obj)[0].wrenches)

    print(f"{args.task}: {len(grasps)} Barrett grasps, {len(w)} wrenches, best of {args.repeat}")
    header = (
        f"{'grasp':>5}{'contacts':>9}{'LP (ms)':>10}{'hull+gauge':>12}{'gauge':>9}"
        f"{'LP/(hull+g)':>12}{'LP/gauge':>10}{'Q_hand(20)':>11}{'Q(20)':>7}"
    )
    print(header)
    print("-" * len(header))
    lp_all, hull_all, gauge_all = [], [], []
    for g in grasps:
        t_lp = best_of(args.repeat, lambda g=g: hand_gauges(g, hand, w))
        t_hull = best_of(args.repeat, lambda g=g: g.wrench_space().gauge(w))
        gws = g.wrench_space()
        t_gauge = best_of(args.repeat, lambda gws=gws: gws.gauge(w))
        q_hand_20 = float(np.mean(hand_gauges(g, hand, w) <= 20.0))
        q_20 = float(np.mean(np.asarray(gws.gauge(w)) <= 20.0))
        lp_all.append(t_lp)
        hull_all.append(t_hull)
        gauge_all.append(t_gauge)
        print(
            f"{g.position:>5}{g.n_contacts:>9}{1e3 * t_lp:>10.2f}{1e3 * t_hull:>12.3f}"
            f"{1e3 * t_gauge:>9.4f}{t_lp / t_hull:>12.1f}{t_lp / t_gauge:>10.0f}"
            f"{q_hand_20:>11.3f}{q_20:>7.3f}"
        )
    lp, hull, gauge = (float(np.median(x)) for x in (lp_all, hull_all, gauge_all))
    print(
        f"median: LP {1e3 * lp:.2f} ms per grasp ({1e3 * lp / len(w):.3f} ms per wrench), "
        f"hull + gauge {1e3 * hull:.3f} ms, gauge {1e3 * gauge:.4f} ms; "
        f"LP / (hull + gauge) {lp / hull:.1f}x, LP / gauge {lp / gauge:.0f}x"
    )


if __name__ == "__main__":
    main()
