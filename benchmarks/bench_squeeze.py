"""How hard the closed hand squeezes, and what sets it: the links pressing on the object at the
end of closing (phase 1) in both simulators, for the default worm-gear ratchet and for variants
of the closing, on the generated handle of ``bench_agreement.py``.

    .venv/bin/python benchmarks/bench_squeeze.py [--hand barrett] [--object handle] [--grasps 3]

Per grasp (the top force-closure grasps by Q of a seeded search) and variant, it prints each
pressing link's normal force (N), the object's drift while closing and how far a ratcheted
closing joint stood open past its ratchet (``ratchet_reopening``; the worm gear allows none), from
``simulators.mujoco_exec.closing_diagnosis`` (MuJoCo) and ``_core._closing_state`` (Bullet).
The variants: the defaults; ``backdrivable`` (every joint a torque-limited servo: the squeeze
is the motors' own, ``fingertip_force`` per finger); ``closing_speed`` 0.25 rad/s (a slower
impact); ``solver_iterations`` 1000 (Bullet only: a stiffer contact solve); ``equalize_time``
0.1 s (the ratchet released for 0.1 s after the stall, then locked again), alone and with the
1000 iterations; and the object held at its pose while the fingers close.

What it showed (docs/howto/bullet_and_mujoco.md): with the ratchet, the squeeze is what the
impact of the closing finger locks in, not the motors' force: it halves in MuJoCo when the
fingers close four times slower and grows five-fold in Bullet with ten times the solver
iterations, while the backdrivable hand squeezes with its fingertip force in both; equalizing
brings MuJoCo's to the fingertip force and Bullet's near it.

The script prints the figures and never fails on them.
"""

from __future__ import annotations

import argparse
import math
import tempfile
from pathlib import Path

from closing_state import closing_state
from taskwrench import _core
from taskwrench.example_objects import push_task, write_objects
from taskwrench.planning import PlanRequest, load_hand, load_object, plan
from taskwrench.simulators.requests import BULLET_ONLY, MUJOCO_OWN

# (label, ExecutionRequest fields). solver_iterations varies Bullet's solver: in MuJoCo that name
# is MuJoCo's own scene setting (requests.MUJOCO_OWN), another solver, so a variant setting a
# field of MUJOCO_OWN or BULLET_ONLY is not run in MuJoCo.
VARIANTS = (
    ("defaults (ratchet)", {}),
    ("backdrivable", {"backdrivable": True}),
    ("closing_speed 0.25", {"closing_speed": 0.25}),
    ("solver_iterations 1000", {"solver_iterations": 1000}),
    ("equalize_time 0.1", {"equalize_time": 0.1}),
    ("equalize + iters 1000", {"equalize_time": 0.1, "solver_iterations": 1000}),
    ("object held while closing", {"hold_object_while_closing": True}),
)
NOT_MUJOCOS = set(MUJOCO_OWN) | set(BULLET_ONLY)


def _drift(c) -> str:
    """The closing state's drift and how far a ratcheted joint was let reopen."""
    return (
        f"drift {1000 * c.drift:.1f} mm / {math.degrees(c.turn):.1f} deg; ratchet reopened "
        f"{math.degrees(c.reopening):.2f} deg"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--hand", default="barrett")
    ap.add_argument("--object", default="handle", choices=("handle", "block", "bottle"))
    ap.add_argument("--grasps", type=int, default=3)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    hand = load_hand(args.hand)
    print(f"fingertip_force (the backdrivable squeeze per finger): "
          f"{_core.ExecutionRequest().fingertip_force:.0f} N")  # fmt: skip
    with tempfile.TemporaryDirectory() as tmp:
        _run(hand, load_object(str(write_objects(Path(tmp))[args.object])), args)


def _run(hand, obj, args) -> None:
    """Plan, then print every variant's closing state of each top grasp."""
    task = push_task(args.seed, obj.center)
    result = plan(hand, obj, task, PlanRequest(seed=args.seed, max_candidates=400, top=50,
                                               progress=False))  # fmt: skip
    grasps = [g for g in result.grasps if g.force_closure][: args.grasps]
    for gi, g in enumerate(grasps):
        print(f"{args.hand} / {args.object} grasp {gi}: Q {g.q:.3f}, planned "
              f"{sorted(set(g.contact_link_names))}")  # fmt: skip
        for label, fields in VARIANTS:
            bt = closing_state("bullet", hand, obj, g.wrist, g.joints, fields)
            bullet = ", ".join(f"{k} {f:.0f}" for k, (f, _) in bt.links.items()) or "none"
            if not set(fields) & NOT_MUJOCOS:
                mj = closing_state("mujoco", hand, obj, g.wrist, g.joints, fields)
                mujoco = ", ".join(f"{k} {f:.0f}" for k, (f, _) in mj.links.items())
                mujoco = f"{mujoco or 'none'}; " + _drift(mj)
            else:
                mujoco = "(a Bullet variant)"
            print(f"  {label:24s} mujoco: {mujoco}")
            print(f"  {'':24s} bullet: {bullet}; {_drift(bt)}")


if __name__ == "__main__":
    main()
