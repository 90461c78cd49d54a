"""Bullet against MuJoCo on the user's world: the bundled hands on generated third-party-style
meshes (STL files as a newcomer brings them), the same seeded trials in both simulators, with
the agreement table and, for every Bullet failure, the Bullet closing state (which links press,
with what force; the drift while closing; how far a ratcheted joint was let reopen).

    .venv/bin/python benchmarks/bench_agreement.py [--trials N] [--grasps G] [--seed S]
        [--hands barrett,shadow] [--objects handle,block,bottle] [--candidates C]
        [--pieces 1,4] [--set NAME=VALUE ...] [--bullet-set NAME=VALUE ...]

Each object is written as a binary STL (a cylinder handle r 16 mm x 110 mm, a rounded block
50 x 35 x 90 mm, a bottle of two radii), planned with the bundled hand (seeded, ``--candidates``
per posture), and its top G force-closure grasps by Q are executed with N trials each under a
seeded push sequence (the same in both simulators). "Held grasps" are those MuJoCo holds in
the majority of trials; the agreement is over their trials (the issue's figure), and over all.
``--pieces`` runs Bullet once per value of ``ExecutionRequest.link_contact_pieces`` (1, the
default: each link one Bullet shape, one contact point per link; 4 cuts links into pieces so that
a line or face contact holds at several points) and prints the agreement of each. ``--set``
passes an execution option to both simulators (``--set backdrivable=True``: the torque-limited
servo hand instead of the worm-gear ratchet; ``--set closing_speed=0.25``), ``--bullet-set`` to
Bullet only (``--bullet-set solver_iterations=1000``: in MuJoCo that name is its own solver's).

The script prints the figures and never fails on them.
"""

from __future__ import annotations

import argparse
import math
import tempfile
import time
from pathlib import Path
from typing import NamedTuple

from closing_state import closing_state
from set_options import parse_set
from taskwrench.example_objects import push_task, write_objects
from taskwrench.planning import PlanRequest, load_hand, load_object, plan
from taskwrench.validation import validate


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--trials", type=int, default=5)
    ap.add_argument("--grasps", type=int, default=3)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--hands", default="barrett,shadow")
    ap.add_argument("--objects", default="handle,block,bottle")
    ap.add_argument("--candidates", type=int, default=400)
    ap.add_argument("--pieces", default="1,4")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    ap.add_argument("--bullet-set", action="append", default=[], metavar="NAME=VALUE")
    args = ap.parse_args()
    options = parse_set(args.set)
    bullet_options = {**options, **parse_set(args.bullet_set, "--bullet-set")}
    pieces = [int(v) for v in args.pieces.split(",")]
    rows: list[Row] = []
    with tempfile.TemporaryDirectory() as tmp:
        objects = write_objects(Path(tmp))
        for hand_name in args.hands.split(","):
            hand = load_hand(hand_name)
            for obj_name in args.objects.split(","):
                obj = load_object(str(objects[obj_name]))
                task = push_task(args.seed, obj.center)
                t0 = time.perf_counter()
                result = plan(
                    hand,
                    obj,
                    task,
                    PlanRequest(
                        seed=args.seed, max_candidates=args.candidates, top=50, progress=False
                    ),
                )
                fc = [g for g in result.grasps if g.force_closure][: args.grasps]
                t_plan = time.perf_counter() - t0
                if not fc:
                    print(f"{hand_name} / {obj_name}: no force-closure grasp ({t_plan:.1f} s)")
                    continue
                mujoco = validate(
                    hand, obj, fc, task, trials=args.trials, seed=args.seed,
                    simulator="mujoco", progress=False, **options,
                )  # fmt: skip
                for n_pieces in pieces:
                    runs = {
                        "bullet": validate(
                            hand, obj, fc, task, trials=args.trials, seed=args.seed,
                            simulator="bullet", progress=False, link_contact_pieces=n_pieces,
                            **bullet_options,
                        ),
                        "mujoco": mujoco,
                    }  # fmt: skip
                    rows += _report(hand, obj, hand_name, obj_name, fc, runs, n_pieces)
                print(f"{hand_name} / {obj_name}: planned in {t_plan:.1f} s, {len(fc)} grasps")
    for n_pieces in pieces:
        print()
        print(f"Bullet with link_contact_pieces = {n_pieces}")
        print("hand     object  grasp  Q(k0)   MuJoCo-held  agree  bullet | mujoco outcomes")
        mine = [r for r in rows if r.pieces == n_pieces]
        for r in mine:
            print(
                f"{r.hand:8s} {r.object:7s} {r.grasp:5d}  {r.q:6.3f}  "
                f"{'yes' if r.held else 'no ':11s}  {r.agree}/{r.trials}"
                f"    {r.phases['bullet']} | {r.phases['mujoco']}"
            )
        held = [r for r in mine if r.held]
        if held:
            _print_agreement("agreement on MuJoCo-held grasps", held)
            for hand_name in args.hands.split(","):
                _print_agreement(f"  {hand_name}", [r for r in held if r.hand == hand_name])
        _print_agreement("agreement on all", mine)


class Row(NamedTuple):
    """One grasp's trials at one ``link_contact_pieces``."""

    hand: str
    object: str
    grasp: int
    q: float
    held: bool  # MuJoCo holds it in the majority of its trials
    agree: int  # trials where both simulators have the same outcome
    trials: int
    phases: dict  # simulator -> the trials' outcomes, comma-separated
    pieces: int


def _print_agreement(label: str, rows: list[Row]) -> None:
    """``label: agree/trials = P %`` over ``rows`` (nothing when they hold no trial)."""
    agree, total = sum(r.agree for r in rows), sum(r.trials for r in rows)
    if total:
        print(f"{label}: {agree}/{total} = {100 * agree / total:.0f} %")


def _report(hand, obj, hand_name, obj_name, fc, runs, n_pieces) -> list[Row]:
    """The rows of one hand and object at one ``link_contact_pieces``; prints the Bullet closing
    state of every Bullet failure of a MuJoCo-held grasp."""
    rows = []
    for gi in range(len(fc)):
        mj = runs["mujoco"].grasps[gi].trials
        bt = runs["bullet"].grasps[gi].trials
        agree = sum(a.success == b.success for a, b in zip(bt, mj))
        held = sum(t.success for t in mj) * 2 > len(mj)
        phases = {
            sim: ",".join(t.failure or "ok" for t in runs[sim].grasps[gi].trials) for sim in runs
        }
        rows.append(Row(hand_name, obj_name, gi, fc[gi].q, held, agree, len(mj), phases, n_pieces))
        for ti, t in enumerate(bt):
            if t.success or not held:
                continue
            state = closing_state(
                "bullet", hand, obj, fc[gi].wrist, fc[gi].joints,
                runs["bullet"].replay_options(), t.perturbation,
            )  # fmt: skip
            links = ", ".join(f"{k} {f:.1f} N" for k, (f, _) in state.links.items())
            print(
                f"  bullet (pieces {n_pieces}) {hand_name}/{obj_name} grasp {gi} trial {ti}: "
                f"{t.failure} after {1000 * t.failure_time:.0f} ms; closing drift "
                f"{1000 * t.close_slip_distance:.1f} mm / "
                f"{math.degrees(t.close_slip_angle):.1f} deg; ratchet reopened "
                f"{math.degrees(state.reopening):.1f} deg; pressing: "
                f"{links or 'none'}; planned: {sorted(set(fc[gi].contact_link_names))}"
            )
    return rows


if __name__ == "__main__":
    main()
