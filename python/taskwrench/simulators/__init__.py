"""Execution simulators beside the native Bullet harness, and the protocols they share.

``bullet`` is the native harness (``taskwrench._core``); ``mujoco`` builds the same scene in
MuJoCo (:mod:`taskwrench.simulators.mujoco_exec`). ``task`` applies a task's recorded
disturbance sequence; ``directions`` is the benchmark test of DexGraspBench / BODex
(:mod:`taskwrench.simulators.protocols`).
"""

from __future__ import annotations

from taskwrench._extras import require_extra

__all__ = ["PROTOCOLS", "SIMULATORS", "check_protocol", "check_simulator"]

SIMULATORS = ("bullet", "mujoco")
PROTOCOLS = ("task", "directions")


def check_simulator(simulator: object, allow_both: bool = False) -> str:
    """The simulator name, or ValueError naming what is accepted.

    ``mujoco`` (and ``both``) also need the ``mujoco`` extra: without it,
    :class:`taskwrench._extras.MissingExtraError` before any work starts.
    """
    known = SIMULATORS + (("both",) if allow_both else ())
    if not isinstance(simulator, str) or simulator not in known:
        raise ValueError(f"simulator: expected one of {', '.join(known)}, got {simulator!r}")
    if simulator in ("mujoco", "both"):
        require_extra("mujoco", "mujoco", feature="the MuJoCo simulator")
    return simulator


def check_protocol(protocol: object) -> str:
    """The protocol name, or ValueError naming what is accepted."""
    if not isinstance(protocol, str) or protocol not in PROTOCOLS:
        raise ValueError(f"protocol: expected one of {', '.join(PROTOCOLS)}, got {protocol!r}")
    return protocol


def protocol_sequence(
    protocol, task, obj, sample_rate, task_gravity, demonstration, options, shift_to_com=False
):
    """The disturbance sequence of a protocol: (wrenches (K, 6), rate Hz, task gravity, the
    options left for the simulator, the protocol's parameters as used).

    ``task``: the task's sequence (see :func:`taskwrench.validation.task_sequence`).
    ``directions``: :func:`taskwrench.simulators.protocols.directions_sequence` for the object's
    mass (``object_density`` x volume when that option is set), with ``directions_factor`` and
    ``direction_seconds`` taken from ``options``; ``task`` may then be None.
    """
    from taskwrench.simulators.protocols import (
        DIRECTION_SECONDS,
        DIRECTIONS_FACTOR,
        directions_sequence,
    )
    from taskwrench.validation import task_sequence

    options = dict(options)
    factor = options.pop("directions_factor", None)
    seconds = options.pop("direction_seconds", None)
    if check_protocol(protocol) == "task":
        if factor is not None or seconds is not None:
            raise ValueError(
                "directions_factor, direction_seconds: only protocol='directions' takes them"
            )
        if task is None:
            raise ValueError("task: protocol='task' needs a disturbance sequence, got None")
        return (
            *task_sequence(task, obj, sample_rate, task_gravity, demonstration, shift_to_com),
            options,
            {"demonstration": demonstration, "shift_to_com": bool(shift_to_com)},
        )
    density = options.get("object_density") or 0.0
    mass = density * float(obj.mass.volume) if density > 0 else float(obj.mass.mass)
    factor = DIRECTIONS_FACTOR if factor is None else factor
    seconds = DIRECTION_SECONDS if seconds is None else seconds
    w, rate, gravity = directions_sequence(mass, options.get("gravity"), factor, seconds)
    params = {"directions_factor": float(factor), "direction_seconds": float(seconds)}
    return w, rate, gravity, options, params
