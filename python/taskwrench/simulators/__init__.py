"""Execution simulators beside the native Bullet harness, and the protocols they share.

``bullet`` is the native harness (``taskwrench._core``); ``mujoco`` builds the same scene in
MuJoCo (:mod:`taskwrench.simulators.mujoco_exec`), both backends of the one C++ protocol
(``cpp/include/taskwrench/execution_protocol.hpp``). ``task`` applies a task's recorded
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
