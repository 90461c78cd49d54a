"""MuJoCo execution: timestep convergence and per-trial time against Bullet. Prints one table.

    .venv/bin/python benchmarks/bench_mujoco_exec.py [--trials N] [--grasps G] [--samples K]

On the three Table 1 tasks (mouse sliding, plug insertion, bulb screwing), the planner's top G
force-closure grasps (quick search, seed 0) are executed for N seeded trials under the first K
samples of the held-out demonstration:

* in MuJoCo at the default 1 ms step and at 0.5 ms (the convergence check: success and the failure
  phase of every trial should not change when the step is halved; the script prints how many
  trials changed and which);
* in Bullet at its default 0.5 ms step, for the wall time per trial beside MuJoCo's (both with
  every thread; the same perturbations in both simulators).

The script prints the figures and never fails on them.
"""

from __future__ import annotations

import argparse
import time

from taskwrench.experiments.common import QUICK, plan_held_out
from taskwrench.planning import load_hand, rerank
from taskwrench.validation import validate

TASKS = ("mouse_sliding", "plug_insertion", "bulb_screwing")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--trials", type=int, default=4)
    ap.add_argument("--grasps", type=int, default=5)
    ap.add_argument("--samples", type=int, default=100)
    args = ap.parse_args()
    hand = load_hand("barrett")
    rows = []
    changed_all = []
    for task in TASKS:
        p = plan_held_out(hand, task, QUICK, 0)
        fc = [g for g in rerank(p.result, "coverage").grasps if g.force_closure][: args.grasps]
        seq = p.held.subset(slice(0, args.samples))
        out = {}
        for label, sim, step in (
            ("mujoco 1 ms", "mujoco", 1e-3),
            ("mujoco 0.5 ms", "mujoco", 5e-4),
            ("bullet 0.5 ms", "bullet", 5e-4),
        ):
            t = time.perf_counter()
            v = validate(
                hand,
                p.obj,
                fc,
                seq,
                trials=args.trials,
                seed=0,
                progress=False,
                simulator=sim,
                internal_step=step,
            )
            wall = time.perf_counter() - t
            out[label] = (
                [("ok" if tr.success else tr.failure) for g in v.grasps for tr in g.trials],
                wall / (len(fc) * args.trials),
            )
        a, b = out["mujoco 1 ms"][0], out["mujoco 0.5 ms"][0]
        changed = [
            (i // args.trials, i % args.trials, x, y)
            for i, (x, y) in enumerate(zip(a, b))
            if x != y
        ]
        changed_all += [(task, *c) for c in changed]
        rows.append(
            (
                task,
                len(a),
                sum(x == "ok" for x in a),
                sum(x == "ok" for x in b),
                sum(x == "ok" for x in out["bullet 0.5 ms"][0]),
                len(changed),
                out["mujoco 1 ms"][1],
                out["mujoco 0.5 ms"][1],
                out["bullet 0.5 ms"][1],
            )
        )
    print(
        f"{'task':<16} {'trials':>6} {'ok 1ms':>7} {'ok .5ms':>8} {'ok bullet':>9} {'changed':>8}"
        f" {'s/trial mj 1ms':>15} {'mj .5ms':>8} {'bullet':>8} {'bullet/mj':>9}"
    )
    for r in rows:
        print(
            f"{r[0]:<16} {r[1]:>6} {r[2]:>7} {r[3]:>8} {r[4]:>9} {r[5]:>8} {r[6]:>15.3f} "
            f"{r[7]:>8.3f} {r[8]:>8.3f} {r[8] / r[6]:>9.1f}"
        )
    for c in changed_all:
        print(f"  changed with the step halved: {c[0]} grasp {c[1]} trial {c[2]}: {c[3]} -> {c[4]}")


if __name__ == "__main__":
    main()
