"""Grasp execution in MuJoCo: the Bullet harness's protocol, seeds and outcome, another engine.

The protocol is the one ``cpp/include/taskwrench/execution.hpp`` documents, step for step:

1. **Closing** (``close_time``, default 0.25 s, then until the fingers stall, at most
   ``max_close_time``, default 1 s): the object starts at the grasp pose composed with the
   trial's perturbation, moved out of the palm if it overlaps it; the closing joints start
   ``preopen`` rad more open than the grasp and close at ``closing_speed`` until contact stalls
   them. After ``close_time`` the phase goes on while any closing joint still moves (it ends at
   the first check, every :data:`STALL_TIME`, where each moved less than
   :data:`STALL_FRACTION` of its free closing speed times that time): a finger whose planned contact only grazed a corner is otherwise still
   wrapping round the object when its weight comes on. The length is recorded
   (``close_duration``). The object is free but weightless (``gravcomp`` 1) and its velocity is damped by
   ``closing_damping`` (the fraction lost per second), so the squeezes push it to where they
   balance. Its drift is recorded (``close_slip_*``), not judged. With
   ``hold_object_while_closing`` the object is pinned where it was placed instead (the earlier
   Bullet protocol, kept to compare: in MuJoCo it drops more, too -- every top-5 force-closure
   plug grasp at settle, against 12 of 20 trials with the free object).
2. **Holding** (``settle_time``, 0.5 s): the object's weight acts, undamped. The pose at the end is
   the reference; the drift must stay within the thresholds (else failure ``"settle"``).
3. **Disturbance**: sample k (object frame, about the COM) is applied during [k/rate,
   (k+1)/rate) as a force at the COM and a torque (``xfrc_applied``, rotated into the world with
   the object's current orientation every step). When the sequence includes gravity, the object's
   weight is switched off for this phase so it acts once. Failure ``"disturbance"`` when the COM
   leaves ``slip_distance`` or the orientation ``slip_angle`` of the reference.

Non-backdrivable joints (the default, the Barrett's worm gears): a closing joint's range is moved
every step so it cannot reopen past the most closed value it has reached (the ratchet), and joints
that only hold are welded at the grasp value (:mod:`taskwrench.simulators.mujoco_scene`).
Backdrivable: no ratchet, and held joints track their grasp value with a velocity servo (50 rad/s
bandwidth, clamped at ``closing_speed``) under the same torque cap.

Trials use the perturbations of the Bullet harness bit for bit (:func:`trial_perturbation`
reimplements its splitmix64 streams), so trial i meets the same placement and friction error in
both simulators, and run in parallel threads (MuJoCo releases the GIL inside ``mj_step``; one
``MjModel`` copy and ``MjData`` per run). A run is deterministic: the same inputs repeat exactly.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import numpy as np

from taskwrench import _core
from taskwrench._extras import import_extra
from taskwrench.simulators.decomposition import COACD_DEFAULTS, OBJECT_COLLISIONS, convex_pieces
from taskwrench.simulators.hand_adapter import hand_description
from taskwrench.simulators.mujoco_scene import SCENE_DEFAULTS, build_scene

mujoco = import_extra("mujoco", "mujoco", "the MuJoCo simulator")

__all__ = [
    "EXECUTION_DEFAULTS",
    "check_options",
    "closing_diagnosis",
    "execute",
    "run_trials",
    "trial_perturbation",
]

# The protocol's defaults are the Bullet harness's, read from the native ExecutionRequest (defined
# once, in C++); the scene's own settings (SCENE_DEFAULTS) are MuJoCo's.
_NATIVE_REQUEST = _core.ExecutionRequest()
_PROTOCOL_KEYS = (
    "fingertip_force",
    "closing_speed",
    "preopen",
    "close_time",
    "max_close_time",
    "closing_damping",
    "settle_time",
    "object_density",
    "backdrivable",
    "stop_at_failure",
    "hold_object_while_closing",
)
EXECUTION_DEFAULTS = {
    "gravity": tuple(float(v) for v in _NATIVE_REQUEST.gravity),
    **{key: getattr(_NATIVE_REQUEST, key) for key in _PROTOCOL_KEYS},
    **SCENE_DEFAULTS,
}
# Bullet-only knobs: refused with a message, not silently ignored.
_BULLET_ONLY = ("object_margin",)
_REQUEST_KEYS = (
    "slip_distance",
    "slip_angle",
    "friction",
    "sample_rate",
    "disturbances_include_gravity",
)
_MASK = (1 << 64) - 1
# A closing joint has stalled when it moved less than this fraction of its free closing speed
# times STALL_TIME over the last STALL_TIME (s); the fingers have, when every closing joint has.
STALL_FRACTION = 0.02
STALL_TIME = 0.02
# The outcome fields each judged phase records its largest drift in (distance, angle).
_SLIP_KEYS = {
    "settle": ("settle_slip_distance", "settle_slip_angle"),
    "disturbance": ("max_slip_distance", "max_slip_angle"),
}


def check_options(options: dict[str, Any]) -> dict[str, Any]:
    """The MuJoCo execution options with defaults filled in (ValueError naming a bad one)."""
    out = {**{key: getattr(_NATIVE_REQUEST, key) for key in _REQUEST_KEYS}, **EXECUTION_DEFAULTS}
    for key, value in options.items():
        if key in _REQUEST_KEYS:
            out[key] = value
            continue
        if key in _BULLET_ONLY:
            raise ValueError(
                f"{key}: a Bullet-only execution option; simulator='mujoco' does not take it"
            )
        if key not in EXECUTION_DEFAULTS:
            raise ValueError(
                f"{key}: unknown execution option for simulator='mujoco' (expected one of "
                f"{', '.join(sorted(EXECUTION_DEFAULTS))})"
            )
        if value is None:
            continue
        out[key] = value
    g = np.asarray(out["gravity"], dtype=float)
    if g.shape != (3,) or not np.all(np.isfinite(g)):
        raise ValueError(f"gravity: expected 3 finite values (m/s^2), got {out['gravity']!r}")
    out["gravity"] = g
    for key in (
        "fingertip_force",
        "closing_speed",
        "settle_time",
        "internal_step",
        "torsional",
        "impratio",
        "solref_time",
        "link_density",
        "armature",
    ):
        v = out[key]
        if isinstance(v, bool) or not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise ValueError(f"{key}: expected a number > 0, got {v!r}")
    for key in ("preopen", "close_time", "max_close_time", "object_density"):
        v = out[key]
        if isinstance(v, bool) or not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
            raise ValueError(f"{key}: expected a number >= 0, got {v!r}")
    if float(out["max_close_time"]) < float(out["close_time"]):
        raise ValueError(
            f"max_close_time: expected a value >= close_time ({out['close_time']} s), got "
            f"{out['max_close_time']!r}"
        )
    if not (0.0 <= float(out["closing_damping"]) <= 1.0):
        raise ValueError(
            f"closing_damping: expected a value in [0, 1], got {out['closing_damping']!r}"
        )
    if out["object_collision"] not in OBJECT_COLLISIONS:
        raise ValueError(
            f"object_collision: expected one of {', '.join(OBJECT_COLLISIONS)}, got "
            f"{out['object_collision']!r}"
        )
    v = out["coacd_threshold"]
    if isinstance(v, bool) or not (isinstance(v, (int, float)) and 0 < v <= 1):
        raise ValueError(f"coacd_threshold: expected a number in (0, 1], got {v!r}")
    if out["condim"] not in (3, 4):
        raise ValueError(
            f"condim: expected 3 (sliding friction) or 4 (and torsional), got {out['condim']!r}"
        )
    it = out["solver_iterations"]
    if isinstance(it, bool) or int(it) != it or it < 1:
        raise ValueError(f"solver_iterations: expected an integer >= 1, got {it!r}")
    it = out["noslip_iterations"]
    if isinstance(it, bool) or int(it) != it or it < 0:
        raise ValueError(f"noslip_iterations: expected an integer >= 0, got {it!r}")
    if "sample_rate" in out and float(out["internal_step"]) * float(out["sample_rate"]) > 1 + 1e-12:
        raise ValueError(
            f"internal_step: expected at most one sample period ({1 / out['sample_rate']} s), "
            f"got {out['internal_step']}"
        )
    return out


# --------------------------------------------------------------------------- perturbations
class _SplitMix:
    """splitmix64, as the C++ harness's (so both simulators meet the same perturbations)."""

    def __init__(self, state: int) -> None:
        self.state = state & _MASK

    def next(self) -> int:
        self.state = (self.state + 0x9E3779B97F4A7C15) & _MASK
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _MASK
        return z ^ (z >> 31)

    def uniform(self) -> float:
        return (self.next() >> 11) * 2.0**-53

    def in_unit_ball(self) -> np.ndarray:
        while True:
            # The C++ Vec3(a, b, c) constructor evaluates its arguments last to first (GCC).
            c, b, a = (2 * self.uniform() - 1 for _ in range(3))
            v = np.array([a, b, c])
            if v @ v <= 1.0:
                return v

    def on_unit_sphere(self) -> np.ndarray:
        while True:
            v = self.in_unit_ball()
            n = float(np.linalg.norm(v))
            if n > 1e-3:
                return v / n


def trial_perturbation(
    seed: int, trial: int, pose_jitter: float, angle_jitter: float, friction_jitter: float
) -> tuple[dict[str, Any], int]:
    """The perturbation of trial ``trial`` and that trial's seed, as the Bullet harness draws it.

    Returns
    -------
    (dict with ``translation`` (3,) m, ``rotation`` (3,) rad, ``friction_scale``; trial seed)
    """
    mix = _SplitMix(int(seed) ^ ((0xD1B54A32D192ED03 * (int(trial) + 1)) & _MASK))
    s = mix.next()
    rng = _SplitMix(s)
    translation = pose_jitter * rng.in_unit_ball()
    axis = rng.on_unit_sphere()
    rotation = angle_jitter * rng.uniform() * axis
    scale = 1.0 + friction_jitter * (2.0 * rng.uniform() - 1.0)
    return {"translation": translation, "rotation": rotation, "friction_scale": scale}, s


# --------------------------------------------------------------------------- one run
def _rotvec(w: np.ndarray) -> np.ndarray:
    a = float(np.linalg.norm(w))
    if a < 1e-15:
        return np.eye(3)
    k = w / a
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(a) * K + (1 - math.cos(a)) * K @ K


def _angle(R: np.ndarray) -> float:
    return math.acos(max(-1.0, min(1.0, 0.5 * (float(np.trace(R)) - 1.0))))


class _Context:
    """What every run of one hand and object shares (parsed once)."""

    def __init__(self, hand, obj, options: dict[str, Any]) -> None:
        self.hand = hand
        self.obj = obj
        self.options = options
        self.desc = hand_description(hand)
        self.limits = np.asarray(
            _core._joint_torque_limits(hand, float(options["fingertip_force"])), dtype=float
        )
        from taskwrench.simulators.mujoco_scene import closing_rates

        self.rates = closing_rates(hand, self.desc)
        m = obj.mass
        if not (m.volume > 0 and m.mass > 0):
            raise ValueError(
                f"object: expected a solid with positive volume and mass, got volume "
                f"{m.volume} m^3, mass {m.mass} kg"
            )
        d = float(options["object_density"])
        self.mass = d * float(m.volume) if d > 0 else float(m.mass)
        self.com = np.asarray(m.center_of_mass, dtype=float)
        # The decomposition is the same for every run: made (or taken from the cache) once.
        self.pieces = None
        if options["object_collision"] == "coacd":
            self.pieces = convex_pieces(
                np.asarray(obj.mesh.vertices, dtype=float),
                np.asarray(obj.mesh.triangles),
                threshold=float(options["coacd_threshold"]),
                seed=COACD_DEFAULTS["seed"],
            )


def _push_out_of_palm(model, data, scene, com_world: np.ndarray) -> None:
    """Move the object along the deepest palm contact's normal until it only touches the palm
    (the planner accepts contacts slightly inside the surfaces; a rigid palm cannot hold an object
    inside it, and the solver would kick it out at once)."""
    for _ in range(8):
        mujoco.mj_forward(model, data)
        deepest, normal = 0.0, None
        for i in range(data.ncon):
            c = data.contact[i]
            pair = {int(c.geom1), int(c.geom2)}
            if not (pair & scene.object_geoms) or not (pair & scene.base_geoms):
                continue
            if -c.dist > deepest:
                deepest = -float(c.dist)
                n = np.array(c.frame[:3])  # from geom1 to geom2
                normal = n if int(c.geom2) in scene.object_geoms else -n
        if normal is None or deepest < 1e-6:
            return
        data.qpos[scene.object_qpos : scene.object_qpos + 3] += deepest * normal


def _link_contacts(model, data, scene) -> dict[str, dict[str, float]]:
    """Every hand body touching the object: ``{"force": summed normal force N, "points": contact
    points}`` (bodies pressing less than 0.05 N are left out)."""
    out: dict[str, dict[str, float]] = {}
    f = np.zeros(6)
    for i in range(data.ncon):
        c = data.contact[i]
        if int(c.geom1) in scene.object_geoms:
            other = int(c.geom2)
        elif int(c.geom2) in scene.object_geoms:
            other = int(c.geom1)
        else:
            continue
        mujoco.mj_contactForce(model, data, i, f)
        name = model.body(int(model.geom_bodyid[other])).name
        entry = out.setdefault(name, {"force": 0.0, "points": 0})
        entry["force"] += float(f[0])
        entry["points"] += 1
    return {k: v for k, v in out.items() if v["force"] > 0.05}


def _hand_force(model, data, scene) -> np.ndarray:
    """Net force (3,) N, world frame, that the hand's contacts apply to the object: what the
    squeezes leave unbalanced (zero for a balanced grasp of a weightless object at rest)."""
    total = np.zeros(6)
    mujoco.mj_rnePostConstraint(model, data)
    total[:] = data.cfrc_ext[scene.object_body]
    # cfrc_ext holds (torque, force) about the subtree COM; the force part is frame-free.
    return total[3:].copy()


def closing_diagnosis(
    hand,
    obj,
    wrist: np.ndarray,
    joints: np.ndarray,
    request: dict[str, Any],
    perturbation: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """The state when the fingers have closed (phase 1 only): which hand links touch the object,
    how hard and at how many contact points, and how balanced the squeeze is -- to say why a
    grasp dropped.

    Returns
    -------
    dict
        ``links`` {link name: {"force": normal force N, "points": contact points}},
        ``net_force`` (3,) N (the hand's net force on the object, world frame), ``weight`` N,
        ``close_slip_distance`` m and ``close_slip_angle`` rad (the object's drift while closing),
        ``close_duration`` s.
    """
    ctx = _Context(hand, obj, check_options(request))
    return execute(
        ctx,
        np.asarray(wrist, dtype=float),
        np.asarray(joints, dtype=float),
        np.zeros((1, 6)),
        perturbation,
        close_only=True,
    )


def execute(
    ctx: _Context,
    wrist: np.ndarray,
    joints: np.ndarray,
    disturbances: np.ndarray,
    perturbation: dict[str, Any] | None = None,
    seed: int = 0,
    close_only: bool = False,
) -> dict[str, Any]:
    """One run of the protocol; returns the fields of :class:`~taskwrench.validation.ExecutionOutcome`
    (``close_only``: stop after closing and return what :func:`closing_diagnosis` describes)."""
    o = ctx.options
    p = perturbation or {}
    t_off = np.asarray(p.get("translation", np.zeros(3)), dtype=float)
    r_off = np.asarray(p.get("rotation", np.zeros(3)), dtype=float)
    f_scale = float(p.get("friction_scale", 1.0))
    if (
        t_off.shape != (3,)
        or r_off.shape != (3,)
        or not (np.all(np.isfinite(t_off)) and np.all(np.isfinite(r_off)))
    ):
        raise ValueError("perturbation: expected finite (3,) translation and rotation")
    if not (math.isfinite(f_scale) and f_scale > 0):
        raise ValueError(f"perturbation.friction_scale: expected a number > 0, got {f_scale!r}")
    h = float(o["internal_step"])
    friction = float(o["friction"]) * f_scale
    desc, rates = ctx.desc, ctx.rates
    q0 = np.asarray(joints, dtype=float)
    q_start = q0 - float(o["preopen"]) * rates
    for j, info in enumerate(desc.joints):
        if math.isfinite(info.lower) and math.isfinite(info.upper):
            q_start[j] = min(max(q_start[j], min(info.lower, q0[j])), max(info.upper, q0[j]))
    scene = build_scene(
        ctx.hand,
        desc,
        ctx.obj,
        wrist,
        q_start,
        q0,
        ctx.limits,
        friction=friction,
        closing_speed=float(o["closing_speed"]),
        backdrivable=bool(o["backdrivable"]),
        mass=ctx.mass,
        settings=o,
        object_pieces=ctx.pieces,
    )
    model = scene.model
    data = mujoco.MjData(model)
    model.opt.gravity[:] = o["gravity"]
    data.qpos[scene.qpos_adr] = q_start[scene.joints]
    # The object's frame: rotated about the COM by the perturbation, COM shifted.
    Rp = _rotvec(r_off)
    com0 = ctx.com + t_off
    data.qpos[scene.object_qpos : scene.object_qpos + 3] = com0 - Rp @ ctx.com
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, Rp.ravel())
    data.qpos[scene.object_qpos + 3 : scene.object_qpos + 7] = quat
    _push_out_of_palm(model, data, scene, com0)

    body = scene.object_body
    qadr, jrange = scene.qpos_adr, model.jnt_range
    jid = np.array([model.jnt_qposadr.tolist().index(a) for a in qadr], dtype=int)
    closing = scene.rates != 0.0
    sign = np.sign(scene.rates)
    limits = ctx.limits[scene.joints]
    ctrl_closing = sign * limits
    damping = model.dof_damping[scene.dof_adr].copy()
    held_target = q0[scene.joints]
    backdrivable = bool(o["backdrivable"])
    most_closed = data.qpos[qadr].copy()
    range_lo, range_hi = jrange[jid, 0].copy(), jrange[jid, 1].copy()
    speed = float(o["closing_speed"])

    # The drive's per-step work is in Python beside mj_step, so it is kept to a few array
    # operations: constant motor commands are set once, and the ratchet touches only the closing
    # joints of each sign.
    ratchet = not backdrivable
    up, down = closing & (sign > 0), closing & (sign < 0)
    up_q, down_q, up_j, down_j = qadr[up], qadr[down], jid[up], jid[down]
    up_hi, down_lo = range_hi[up], range_lo[down]
    up_mc, down_mc = most_closed[up].copy(), most_closed[down].copy()
    servo = backdrivable and bool((~closing).any())
    data.ctrl[scene.actuator_of] = np.where(closing, ctrl_closing, 0.0)

    def drive() -> None:
        if servo:
            # Held joints (backdrivable hands only): a velocity target of 50 rad/s per rad of
            # error, capped at closing_speed, through the same motor and damping.
            q = data.qpos[qadr]
            held = damping * np.clip(50.0 * (held_target - q), -speed, speed)
            data.ctrl[scene.actuator_of] = np.where(closing, ctrl_closing, held)
        if ratchet:
            if up_q.size:
                np.maximum(up_mc, data.qpos[up_q], out=up_mc)
                jrange[up_j, 0] = np.minimum(up_mc, up_hi)
            if down_q.size:
                np.minimum(down_mc, data.qpos[down_q], out=down_mc)
                jrange[down_j, 1] = np.maximum(down_mc, down_lo)

    def slip(p, R, p_ref, R_ref) -> tuple[float, float]:
        d = p - p_ref
        return math.sqrt(float(d.dot(d))), _angle(R @ R_ref.T)

    def pose() -> tuple[np.ndarray, np.ndarray]:
        return data.xipos[body].copy(), data.xmat[body].reshape(3, 3).copy()

    res: dict[str, Any] = {
        "success": False,
        "failure": "",
        "failure_time": math.nan,
        "max_slip_distance": 0.0,
        "max_slip_angle": 0.0,
        "settle_slip_distance": 0.0,
        "settle_slip_angle": 0.0,
        "close_slip_distance": 0.0,
        "close_slip_angle": 0.0,
        "close_duration": 0.0,
        "slip_distance_threshold": float(o["slip_distance"]),
        "slip_angle_threshold": float(o["slip_angle"]),
        "perturbation": {"translation": t_off, "rotation": r_off, "friction_scale": f_scale},
        "friction": friction,
        "seed": int(seed),
        "torque_limits": ctx.limits.copy(),
        "fingertip_force": float(o["fingertip_force"]),
        "object_mass": ctx.mass,
        "internal_step": h,
        "sequence_duration": disturbances.shape[0] / float(o["sample_rate"]),
    }
    d_lim, a_lim = float(o["slip_distance"]), float(o["slip_angle"])
    stop = bool(o["stop_at_failure"])

    def step_and_check(p_ref, R_ref, phase: str, i: int) -> tuple[float, float, bool]:
        """One step of a judged phase: drive, step, record the drift from the reference in that
        phase's maxima, and fail the run at the first crossing of a threshold. Returns the drift
        (m, rad) and whether the run stops here."""
        drive()
        mujoco.mj_step(model, data)
        p, R = pose()
        d, a = slip(p, R, p_ref, R_ref)
        keys = _SLIP_KEYS[phase]
        res[keys[0]] = max(res[keys[0]], d)
        res[keys[1]] = max(res[keys[1]], a)
        if not res["failure"] and (d > d_lim or a > a_lim):
            res["failure"], res["failure_time"] = phase, (i + 1) * h
            return d, a, stop
        return d, a, False

    # ---- phase 1: closing, weightless and damped
    mujoco.mj_forward(model, data)
    p_ref, R_ref = pose()
    keep = (1.0 - float(o["closing_damping"])) ** h
    dof = slice(scene.object_dof, scene.object_dof + 6)
    held = bool(o["hold_object_while_closing"])
    pinned = data.qpos[scene.object_qpos : scene.object_qpos + 7].copy()
    # close_time, then until every closing joint has stalled (checked every STALL_TIME: moved
    # less than STALL_FRACTION of its free closing speed times STALL_TIME), at most
    # max_close_time: the Bullet harness's rule. Positions, not velocities, as in Bullet, whose
    # stalled fingers' velocities jitter in its solver.
    min_steps = int(round(float(o["close_time"]) / h))
    max_steps = max(min_steps, int(round(float(o["max_close_time"]) / h)))
    window = max(1, int(round(STALL_TIME / h)))
    closing_q = qadr[closing]
    stall_travel = STALL_FRACTION * np.abs(scene.rates[closing]) * speed * window * h
    mark = data.qpos[closing_q].copy()
    steps = 0
    while steps < max_steps:
        drive()
        mujoco.mj_step(model, data)
        steps += 1
        if held:  # the object stays where it was placed while the fingers close on it
            data.qpos[scene.object_qpos : scene.object_qpos + 7] = pinned
            data.qvel[dof] = 0.0
        else:
            data.qvel[dof] *= keep
        if steps % window:
            continue
        stalled = bool(np.all(np.abs(data.qpos[closing_q] - mark) <= stall_travel))
        mark = data.qpos[closing_q].copy()
        if steps >= min_steps and stalled:
            break
    if held:
        mujoco.mj_forward(model, data)
    p, R = pose()
    res["close_slip_distance"], res["close_slip_angle"] = slip(p, R, p_ref, R_ref)
    res["close_duration"] = steps * h
    if close_only:
        return {
            "links": _link_contacts(model, data, scene),
            "net_force": _hand_force(model, data, scene),
            "weight": ctx.mass * float(np.linalg.norm(o["gravity"])),
            "close_slip_distance": res["close_slip_distance"],
            "close_slip_angle": res["close_slip_angle"],
            "close_duration": res["close_duration"],
        }

    # ---- phase 2: the weight acts, undamped
    model.body_gravcomp[body] = 0.0
    mujoco.mj_forward(model, data)
    p_ref, R_ref = pose()
    for i in range(max(1, int(round(float(o["settle_time"]) / h)))):
        if step_and_check(p_ref, R_ref, "settle", i)[2]:
            break

    # ---- phase 3: the disturbance sequence
    trace: list[tuple[float, float]] = []
    if not res["failure"] or not stop:
        mujoco.mj_forward(model, data)
        p_ref, R_ref = pose()
        if o["disturbances_include_gravity"]:
            model.body_gravcomp[body] = 1.0
        K = disturbances.shape[0]
        rate = float(o["sample_rate"])
        total = int(round(K / (rate * h)))
        last, sd, sa = 0, 0.0, 0.0
        xfrc = data.xfrc_applied[body]
        for i in range(total):
            k = min(K - 1, int(math.floor(i * h * rate + 1e-9)))
            if k != last:
                trace.append((sd, sa))
                last = k
            R = data.xmat[body].reshape(3, 3)
            xfrc[:3] = R @ disturbances[k, :3]
            xfrc[3:] = R @ disturbances[k, 3:]
            sd, sa, halt = step_and_check(p_ref, R_ref, "disturbance", i)
            if halt:
                break
        trace.append((sd, sa))
    res["slip_trace"] = np.array(trace, dtype=float).reshape(-1, 2)
    res["success"] = not res["failure"]
    return res


def run_trials(
    hand,
    obj,
    wrists: Sequence[np.ndarray],
    joints: Sequence[np.ndarray],
    disturbances: np.ndarray,
    request: dict[str, Any],
    trials: dict[str, Any],
    on_progress: Callable[[int], None] | None = None,
) -> list[dict[str, Any]]:
    """Every grasp x every trial in MuJoCo; the same shape of result as the native ``_run_trials``
    (a list per grasp of ``{"trials": [outcome dicts], "success_rate", "seed"}``).

    Parameters
    ----------
    request : dict
        Execution options plus ``slip_distance``, ``slip_angle``, ``friction``, ``sample_rate``,
        ``disturbances_include_gravity`` (as :func:`taskwrench.validation.validate` builds it).
    trials : dict
        ``trials``, ``seed``, ``pose_jitter`` (m), ``angle_jitter`` (rad), ``friction_jitter``,
        ``threads`` (0: one per core).
    """
    options = check_options(request)
    ctx = _Context(hand, obj, options)
    w = np.ascontiguousarray(disturbances, dtype=float)
    n = int(trials["trials"])
    perts = [
        trial_perturbation(
            trials["seed"],
            t,
            trials["pose_jitter"],
            trials["angle_jitter"],
            trials["friction_jitter"],
        )
        for t in range(n)
    ]
    items = [(g, t) for g in range(len(wrists)) for t in range(n)]
    out: list[list[dict[str, Any] | None]] = [[None] * n for _ in wrists]
    threads = int(trials.get("threads") or 0)
    import os

    threads = threads if threads > 0 else (os.cpu_count() or 1)
    done = 0

    def one(item: tuple[int, int]) -> tuple[int, int, dict[str, Any]]:
        g, t = item
        pert, s = perts[t]
        return g, t, execute(ctx, np.asarray(wrists[g]), np.asarray(joints[g]), w, pert, s)

    with ThreadPoolExecutor(max_workers=threads) as pool:
        for g, t, r in pool.map(one, items):
            out[g][t] = r
            done += 1
            if on_progress is not None:
                on_progress(done)
    result = []
    for runs in out:
        ok = sum(bool(r["success"]) for r in runs)
        result.append({"trials": runs, "success_rate": ok / n, "seed": int(trials["seed"])})
    return result


def execute_one(
    hand,
    obj,
    wrist: np.ndarray,
    joints: np.ndarray,
    disturbances: np.ndarray,
    request: dict[str, Any],
    perturbation: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """One MuJoCo run (behind ``validation.execute_grasp(..., simulator="mujoco")``)."""
    if perturbation is not None:
        unknown = set(perturbation) - {"translation", "rotation", "friction_scale"}
        if unknown:
            raise ValueError(f"perturbation: unknown field {sorted(unknown)[0]!r}")
    ctx = _Context(hand, obj, check_options(request))
    w = np.ascontiguousarray(disturbances, dtype=float)
    return execute(
        ctx, np.asarray(wrist, dtype=float), np.asarray(joints, dtype=float), w, perturbation
    )
