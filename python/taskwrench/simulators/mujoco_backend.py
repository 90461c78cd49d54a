"""MuJoCo as a backend of the one execution protocol (``cpp/include/taskwrench/execution_protocol.hpp``).

:class:`MujocoBackend` implements the small ``_core.ExecutionBackend`` interface on one compiled
scene (:mod:`taskwrench.simulators.mujoco_scene`); the protocol itself -- the phases, the stall
rule, the ratchet and the servo, the palm clearance, the disturbance schedule, the slip judgement,
the perturbations -- is the C++ one, which ``_core._run_protocol`` runs and which calls this
backend step by step. Nothing here decides a trial: the backend only moves MuJoCo's state as it
is told and reports it.

How each call maps onto MuJoCo:

* ``command_joints``: each listed joint's motor is a DC motor against the joint's viscous
  damping (``limit / (rate x closing_speed)``, see the scene), so a velocity target v is the
  control ``damping x v``, capped at the torque limit by the actuator's force range; the range
  given is written into ``jnt_range`` (the worm-gear ratchet moves it).
* ``set_object_regime``: weight on or off through ``body_gravcomp`` (compiled in at 1); held:
  the free joint's state is pinned after every step and the body is made heavy meanwhile; damping: the free joint's velocity is scaled
  by ``(1 - damping) ** h`` after every step (what Bullet's body damping does).
* ``save_state`` / ``restore_state`` (the coverage protocol's snapshot): a copy of ``MjData``
  and the object's regime, put back with ``mj_copyData``.
* ``object_pose``: the COM and the axes from the free joint's ``qpos`` (the state after the last
  step), not from ``xipos``/``xmat``, which ``mj_step`` leaves at the positions before its
  integration.
"""

from __future__ import annotations

import copy

import numpy as np

from taskwrench import _core
from taskwrench._extras import import_extra
from taskwrench.simulators.mujoco_scene import Scene

mujoco = import_extra("mujoco", "mujoco", "the MuJoCo simulator")

__all__ = ["HELD_MASS_FACTOR", "MujocoBackend"]

#: How much heavier the held (pinned) object is made while it is held (see set_object_regime).
HELD_MASS_FACTOR = 1e4


class MujocoBackend(_core.ExecutionBackend):
    """One run's MuJoCo state behind the protocol.

    Parameters
    ----------
    scene : Scene
        The compiled scene of this run (:func:`taskwrench.simulators.mujoco_scene.build_scene`,
        built from the run's ``_core.ExecutionSetup``).
    setup : _core.ExecutionSetup
        The protocol's setup of the run (start values, planned values, perturbed placement).
    gravity : (3,) float, m/s^2
        The world's gravity, object nominal frame.
    """

    def __init__(self, scene: Scene, setup, gravity: np.ndarray) -> None:
        super().__init__()
        self.scene = scene
        self.model = model = scene.model
        self.data = data = mujoco.MjData(model)
        model.opt.gravity[:] = gravity
        self._h = float(model.opt.timestep)
        self._planned = np.asarray(setup.joints, dtype=float)
        self._listed = np.asarray(scene.joints, dtype=int)
        self._qadr = scene.qpos_adr
        self._jid = np.array([list(model.jnt_qposadr).index(a) for a in scene.qpos_adr], dtype=int)
        # The control of a velocity target v is damping x v (the scene's DC motor).
        self._damping = model.dof_damping[scene.dof_adr].copy()
        self._obj_q = slice(scene.object_qpos, scene.object_qpos + 7)
        self._obj_v = slice(scene.object_dof, scene.object_dof + 6)
        self._body = scene.object_body
        self._ipos = model.body_ipos[self._body].copy()
        self._mass = (float(model.body_mass[self._body]), model.body_inertia[self._body].copy())
        # The start: the closing joints preopened, the object turned about its COM and moved.
        data.qpos[self._qadr] = np.asarray(setup.start_joints, dtype=float)[self._listed]
        R = np.asarray(setup.object_rotation, dtype=float)
        com = np.asarray(setup.object_com, dtype=float)
        data.qpos[scene.object_qpos : scene.object_qpos + 3] = com - R @ self._ipos
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, np.ascontiguousarray(R).ravel())
        data.qpos[scene.object_qpos + 3 : scene.object_qpos + 7] = quat
        # Link names by body id (a body's own name may carry a suffix that keeps it unique).
        self._link_of = {b: name for name, b in scene.link_bodies.items()}
        self._held = False
        self._pinned = None
        self._keep = 1.0
        self._wrench_set = False

    # ------------------------------------------------------------------ the interface
    def step_size(self) -> float:
        """MuJoCo's fixed step (s)."""
        return self._h

    def joint_positions(self) -> np.ndarray:
        """(n_joints,) joint values now (welded joints report their planned value)."""
        q = self._planned.copy()
        q[self._listed] = self.data.qpos[self._qadr]
        return q

    def command_joints(self, velocity: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> None:
        """Velocity targets (n_joints,) as motor controls, ranges (n_joints,) into jnt_range."""
        self.data.ctrl[self.scene.actuator_of] = self._damping * velocity[self._listed]
        jrange = self.model.jnt_range
        jrange[self._jid, 0] = lower[self._listed]
        jrange[self._jid, 1] = upper[self._listed]

    def set_object_regime(self, regime) -> None:
        """The object's weight (gravcomp), pinning and velocity damping from now on."""
        self.model.body_gravcomp[self._body] = 0.0 if regime.weight else 1.0
        self._held = bool(regime.held)
        # Held: pinned, and heavy (HELD_MASS_FACTOR x its mass and inertia) while pinned. A light
        # body put back after every step still takes the contact impulses as a light body: the
        # solver lets the fingers push it (then it is reset), so they meet no stiff reaction and
        # pass through a thin object (a 7 mm pencil: every Barrett finger closed through it).
        mass, inertia = self._mass
        factor = HELD_MASS_FACTOR if self._held else 1.0
        self.model.body_mass[self._body] = mass * factor
        self.model.body_inertia[self._body] = inertia * factor
        self._pinned = self.data.qpos[self._obj_q].copy() if self._held else None
        d = float(regime.damping)
        self._keep = (1.0 - d) ** self._h if d > 0 else 1.0

    def apply_object_wrench(self, force: np.ndarray, torque: np.ndarray) -> None:
        """(3,) N at the COM and (3,) N m, world frame, for the next step (xfrc_applied)."""
        xfrc = self.data.xfrc_applied[self._body]
        xfrc[:3] = force
        xfrc[3:] = torque
        self._wrench_set = True

    def step(self) -> None:
        """One mj_step, then the regime's pinning or damping of the object."""
        data = self.data
        mujoco.mj_step(self.model, data)
        if self._held:  # the object stays where it was while the fingers close on it
            data.qpos[self._obj_q] = self._pinned
            data.qvel[self._obj_v] = 0.0
        elif self._keep != 1.0:
            data.qvel[self._obj_v] *= self._keep
        if self._wrench_set:  # an applied wrench lasts one step
            data.xfrc_applied[self._body] = 0.0
            self._wrench_set = False

    def object_pose(self):
        """The object's COM and axes (``_core.ObjectPose``) from its free joint's state."""
        q = self.data.qpos[self._obj_q]
        R = np.empty(9)
        mujoco.mju_quat2Mat(R, q[3:7])
        R = R.reshape(3, 3)
        return _core.ObjectPose(q[:3] + R @ self._ipos, R)

    def palm_overlap(self):
        """The deepest object-palm contact (``_core.PalmOverlap``): depth m, way out."""
        model, data, scene = self.model, self.data, self.scene
        mujoco.mj_forward(model, data)
        deepest, normal = 0.0, np.zeros(3)
        for i in range(data.ncon):
            c = data.contact[i]
            pair = {int(c.geom1), int(c.geom2)}
            if not (pair & scene.object_geoms) or not (pair & scene.base_geoms):
                continue
            if -c.dist > deepest:
                deepest = -float(c.dist)
                n = np.array(c.frame[:3])  # from geom1 to geom2
                normal = n if int(c.geom2) in scene.object_geoms else -n
        return _core.PalmOverlap(deepest, normal)

    def translate_object(self, shift: np.ndarray) -> None:
        """Move the object rigidly by (3,) m, world frame."""
        self.data.qpos[self.scene.object_qpos : self.scene.object_qpos + 3] += shift

    def link_contacts(self) -> list:
        """Every hand body touching the object at the last step: summed normal force, points."""
        model, data, scene = self.model, self.data, self.scene
        found: dict[str, list[float]] = {}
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
            body = int(model.geom_bodyid[other])
            name = self._link_of.get(body, model.body(body).name)
            entry = found.setdefault(name, [0.0, 0])
            entry[0] += float(f[0])
            entry[1] += 1
        return [_core.LinkContact(k, v[0], int(v[1])) for k, v in found.items()]

    def save_state(self) -> None:
        """Keep the whole state now in the one snapshot slot: a copy of ``MjData`` (positions,
        velocities, actuator state, the solver's warm start) and the object's regime."""
        self._snapshot = (
            copy.copy(self.data),
            self._held,
            None if self._pinned is None else self._pinned.copy(),
            self._keep,
            float(self.model.body_gravcomp[self._body]),
        )

    def restore_state(self) -> None:
        """Back to the snapshot (``mj_copyData``): runs from it repeat bit for bit."""
        snap = getattr(self, "_snapshot", None)
        if snap is None:
            raise ValueError("backend.restore_state: no state saved (call save_state first)")
        data, self._held, pinned, self._keep, gravcomp = snap
        mujoco.mj_copyData(self.data, self.model, data)
        self._pinned = None if pinned is None else pinned.copy()
        self.model.body_gravcomp[self._body] = gravcomp
        self._wrench_set = False

    # ------------------------------------------------------------------ diagnosis only
    def hand_force(self) -> np.ndarray:
        """Net force (3,) N, world frame, that the hand's contacts apply to the object: what the
        squeezes leave unbalanced (zero for a balanced grasp of a weightless object at rest)."""
        mujoco.mj_rnePostConstraint(self.model, self.data)
        # cfrc_ext holds (torque, force) about the subtree COM; the force part is frame-free.
        return self.data.cfrc_ext[self._body][3:].copy()
