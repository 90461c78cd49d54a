"""The end of closing in either simulator, in one shape, for the benchmark scripts: which links
press on the object (normal force N, contact points), the object's drift while closing, how
long closing took and how far a ratcheted closing joint stood open past its ratchet. MuJoCo's is
``simulators.mujoco_exec.closing_diagnosis`` (which adds the net hand force and the weight),
Bullet's ``_core._closing_state``."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from taskwrench import _core
from taskwrench.simulators.mujoco_exec import closing_diagnosis
from taskwrench.simulators.requests import execution_request


@dataclass(frozen=True)
class Closed:
    links: dict[str, tuple[float, int]]  # link name -> (normal force N, contact points)
    drift: float  # m, the object's move while closing
    turn: float  # rad, its turn
    duration: float  # s of closing
    reopening: float  # rad, the most a ratcheted closing joint stood open past its ratchet
    net_force: Any = None  # (3,) N, MuJoCo only: the hand's net force on the object
    weight: float | None = None  # N, MuJoCo only


def closing_state(
    sim: str, hand: Any, obj: Any, wrist: Any, joints: Any, options: dict[str, Any],
    perturbation: Any = None,
) -> Closed:  # fmt: skip
    """Phase 1 of one run in ``sim`` ("mujoco" or "bullet") with execution ``options`` by name
    and the trial's ``perturbation`` (None: the nominal pose)."""
    if sim == "mujoco":
        d = closing_diagnosis(hand, obj, wrist, joints, options, perturbation)
        return Closed(
            {k: (c["force"], c["points"]) for k, c in d["links"].items()},
            d["close_slip_distance"], d["close_slip_angle"], d["close_duration"],
            d["ratchet_reopening"], d["net_force"], d["weight"],
        )  # fmt: skip
    req = execution_request(options)
    args = () if perturbation is None else (perturbation,)
    s = _core._closing_state(hand, obj, wrist, joints, req, *args)
    return Closed(
        {c.link: (c.force, c.points) for c in s.links},
        s.close_slip_distance, s.close_slip_angle, s.close_duration, s.ratchet_reopening,
    )  # fmt: skip
