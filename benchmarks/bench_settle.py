"""Planner-execution consistency: the share of trials of the planner's top force-closure grasps
that survive settling under gravity, per task and simulator, and why each drop dropped.

    .venv/bin/python benchmarks/bench_settle.py [--quick] [--trials N] [--grasps G] [--hand NAME]
        [--robust N]
        [--simulator both|bullet|mujoco] [--seed S] [--set KEY=VALUE ...] [--mujoco-set KEY=VALUE ...]

On the three Table 1 tasks (mouse sliding, plug insertion, bulb screwing) the Barrett is planned
as ``taskwrench reproduce`` plans it (the full search by default, ``--quick`` for the small one),
the top G force-closure grasps by Q are taken (default 5) and each is executed for N seeded trials
(default 10) through closing and settling (one disturbance sample; settling does not depend on the
sequence) with the Table 1 thresholds (10 mm, 10 degrees). This is the figure of the consistency
table in ``table1.json``, at more trials. ``--set`` passes execution options to both simulators
(e.g. ``--set max_close_time=0.25``, the fixed-time closing of before), ``--mujoco-set`` to MuJoCo
only (e.g. ``--mujoco-set condim=4``, ``--mujoco-set object_collision=coacd``). ``--hand`` takes
a bundled hand's name: ``barrett_boxes`` runs the box-link Barrett against the default true shapes.

For every trial lost before the disturbance (phase "closing": pushed beyond the closing-drift
thresholds; or "settle") the closing phase is replayed with the trial's perturbation and the
script prints the links touching the object after closing (normal force N and contact points
each), the planned contact links that did not form and the object's drift while closing; MuJoCo
(``closing_diagnosis``) adds the net hand force on it at the end of closing (the squeeze balance:
a balanced grasp pushes the object nowhere), Bullet uses ``_core._closing_state``.

The script prints the figures and never fails on them.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from closing_state import closing_state
from set_options import parse_set
from taskwrench.experiments.common import FULL, QUICK, plan_held_out
from taskwrench.experiments.table1 import SLIP_DEG, SLIP_MM
from taskwrench.experiments.table1.diagnosis import lost_before_disturbance
from taskwrench.planning import BUNDLED_HANDS, PlanRequest, load_hand, plan, rerank
from taskwrench.validation import validate

TASKS = ("mouse_sliding", "plug_insertion", "bulb_screwing")


def _diagnosis(hand, p, g, t, i: int, sim: str, v, extra: dict) -> str:
    """One lost trial replayed to the end of closing with its perturbation: the links pressing
    (force, contact points), the planned links missing and the drift while closing (MuJoCo adds
    the net hand force; ``closing_state``)."""
    options = {**v.replay_options(), **extra} if sim == "mujoco" else v.replay_options()
    c = closing_state(sim, hand, p.obj, g.wrist, g.joints, options, t.perturbation)
    net = (
        ""
        if c.net_force is None
        else f"; net hand force {np.linalg.norm(c.net_force):.2f} N (weight {c.weight:.2f} N)"
    )
    links = ", ".join(f"{k} {f:.1f} N/{n} pt" for k, (f, n) in c.links.items())
    missing = sorted(set(g.contact_link_names) - set(c.links))
    return (
        f"      trial {i}: {t.failure} at {1000 * t.failure_time:.0f} ms; closed in "
        f"{1000 * c.duration:.0f} ms; after closing [{links}]; missing {missing or 'none'}; close "
        f"drift {1000 * c.drift:.1f} mm {math.degrees(c.turn):.1f} deg{net}"
    )


def robust_ranking(p, hand, samples: int) -> list:
    """The held-out plan's search again (the same request as ``plan_task``), ranked by
    ``robust_q`` over ``samples`` perturbations of the best ``robust_pool`` grasps by Q."""
    nominal = PlanRequest.from_dict(p.result.request)
    request = nominal.replace(
        objective="robust_q", robust_samples=samples, top=nominal.robust_pool, progress=False
    )
    return plan(hand, p.obj, p.planning_twc, request).grasps


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="the quick search (default: the full)")
    ap.add_argument("--trials", type=int, default=10)
    ap.add_argument("--grasps", type=int, default=5)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--hand", choices=sorted(BUNDLED_HANDS), default="barrett")
    ap.add_argument(
        "--robust",
        type=int,
        default=0,
        metavar="N",
        help="rank by robust_q over N seeded object-pose perturbations (the planner's robust "
        "ranking of the best robust_pool grasps by coverage); default 0: by Q",
    )
    ap.add_argument("--simulator", choices=("both", "bullet", "mujoco"), default="both")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--mujoco-set", action="append", default=[], metavar="KEY=VALUE")
    args = ap.parse_args()
    both = parse_set(args.set)
    extra = {**both, **parse_set(args.mujoco_set, "--mujoco-set")}
    sims = ("bullet", "mujoco") if args.simulator == "both" else (args.simulator,)
    hand = load_hand(args.hand)
    settings = QUICK if args.quick else FULL
    totals = {s: [0, 0, 0] for s in sims}
    walls = {s: 0.0 for s in sims}
    lines = []
    for task in TASKS:
        p = plan_held_out(hand, task, settings, args.seed)
        if args.robust:
            t0 = time.perf_counter()
            ranked = robust_ranking(p, hand, args.robust)
            lines.append(f"{task:<16} robust ranking: {time.perf_counter() - t0:.1f} s")
        else:
            ranked = rerank(p.result, "coverage").grasps
        fc = [g for g in ranked if g.force_closure][: args.grasps]
        seq = p.held.subset(slice(0, 1))
        for sim in sims:
            kw = extra if sim == "mujoco" else both
            t0 = time.perf_counter()
            v = validate(
                hand,
                p.obj,
                fc,
                seq,
                trials=args.trials,
                seed=args.seed,
                slip_mm=SLIP_MM,
                slip_deg=SLIP_DEG,
                progress=False,
                simulator=sim,
                **kw,
            )
            walls[sim] += time.perf_counter() - t0
            trials = [(g, i, t) for g, gv in zip(fc, v.grasps) for i, t in enumerate(gv.trials)]
            # Survived settling: held through it; a closing failure (pushed beyond the closing
            # drift thresholds: not the planned grasp) never got there and is counted apart.
            ok = sum(not lost_before_disturbance(t) for _, _, t in trials)
            closing = sum(t.failure == "closing" for _, _, t in trials)
            totals[sim][0] += ok
            totals[sim][1] += len(trials)
            totals[sim][2] += closing
            close = np.array([t.close_duration for _, _, t in trials])
            lines.append(
                f"{task:<16} {sim:<7} {ok:>4}/{len(trials):<4} {100 * ok / len(trials):6.1f} %"
                f"   ({closing} failed at closing) closing lasted {1000 * np.median(close):.0f} ms median, "
                f"{1000 * close.max():.0f} ms max"
            )
            for rank, (g, gv) in enumerate(zip(fc, v.grasps)):
                drops = [i for i, t in enumerate(gv.trials) if lost_before_disturbance(t)]
                if not drops:
                    continue
                phases = [gv.trials[i].failure for i in drops]
                lines.append(
                    f"    grasp {rank} (candidate {g.candidate_index}, Q {g.q:.3f}, eps "
                    f"{g.epsilon:.4f}, planned links {sorted(set(g.contact_link_names))}): "
                    f"{len(drops)} lost ({phases.count('closing')} closing, "
                    f"{phases.count('settle')} settle)"
                )
                for i in drops:
                    lines.append(_diagnosis(hand, p, g, gv.trials[i], i, sim, v, extra))
    print("\n".join(lines))
    for sim in sims:
        ok, n, closing = totals[sim]
        print(
            f"ALL {sim:<7} {ok}/{n} = {100 * ok / n:.1f} % survive settling, {closing} failed "
            f"at closing ({walls[sim]:.1f} s wall)"
        )
    if extra:
        print(f"options: {both} (both simulators), {extra} (MuJoCo)")


if __name__ == "__main__":
    main()
