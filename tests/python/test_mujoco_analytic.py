"""The MuJoCo execution scene's contact and solver settings on cases with analytic answers.

Each scene is built with the same solver options and contact parameters as the execution scenes
(``set_solver``, ``set_contact``, ``SCENE_DEFAULTS``), so these check what the harness relies on:
Coulomb friction that holds below its limit and slips above it, and torsional friction that only
a flat patch (condim 4) gives.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from taskwrench.simulators.mujoco_scene import SCENE_DEFAULTS, set_contact, set_solver

G = 9.81
MASS = 0.2  # kg
SQUEEZE = 5.0  # N per pad


def _pads_scene(mu: float, settings: dict, tips: bool = False) -> tuple[mujoco.MjModel, int]:
    """A 4 cm cube (or, with ``tips``, a 4 cm ball) squeezed along x by two slide-driven pads,
    each pushed with SQUEEZE newtons; gravity along -z. ``tips``: the pads are 2 mm spheres
    (point-like fingertips), else 2 x 30 x 30 mm flat boxes."""
    spec = mujoco.MjSpec()
    set_solver(spec, settings)
    spec.option.gravity = [0.0, 0.0, -G]
    for side in (1.0, -1.0):
        b = spec.worldbody.add_body()
        b.name = f"pad{int(side)}"
        b.pos = [side * (0.021 + (0.002 if tips else 0.001)), 0.0, 0.0]
        j = b.add_joint()
        j.name = f"slide{int(side)}"
        j.type = mujoco.mjtJoint.mjJNT_SLIDE
        j.axis = [-side, 0.0, 0.0]  # positive = towards the object
        g = b.add_geom()
        if tips:
            g.type, g.size = mujoco.mjtGeom.mjGEOM_SPHERE, [0.002, 0, 0]
        else:
            g.type, g.size = mujoco.mjtGeom.mjGEOM_BOX, [0.001, 0.015, 0.015]
        g.density = 2700.0
        set_contact(g, mu, settings)
        a = spec.add_actuator()
        a.target, a.trntype = j.name, mujoco.mjtTrn.mjTRN_JOINT
        a.gainprm[0] = 1.0  # a motor: ctrl = force, N
    o = spec.worldbody.add_body()
    o.name = "object"
    o.add_freejoint()
    g = o.add_geom()
    if tips:
        g.type, g.size = mujoco.mjtGeom.mjGEOM_SPHERE, [0.02, 0, 0]
    else:
        g.type, g.size = mujoco.mjtGeom.mjGEOM_BOX, [0.02, 0.02, 0.02]
    g.mass = MASS
    set_contact(g, mu, settings)
    model = spec.compile()
    return model, mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "object")


def _run(model, body, seconds: float, torque_about_x: float = 0.0, gravity: bool = True):
    data = mujoco.MjData(model)
    if not gravity:
        model.opt.gravity[:] = 0.0
    data.ctrl[:] = SQUEEZE
    for _ in range(int(0.1 / model.opt.timestep)):  # the squeeze builds up first, weightless
        data.qvel[-6:] = 0.0
        data.qpos[-7:-4] = 0.0
        mujoco.mj_step(model, data)
    start_p = data.xpos[body].copy()
    start_R = data.xmat[body].reshape(3, 3).copy()
    data.xfrc_applied[body, 3] = torque_about_x
    for _ in range(int(seconds / model.opt.timestep)):
        mujoco.mj_step(model, data)
    R = data.xmat[body].reshape(3, 3) @ start_R.T
    angle = np.arccos(np.clip(0.5 * (np.trace(R) - 1), -1, 1))
    return data.xpos[body] - start_p, angle


@pytest.mark.parametrize("condim", [3, 4])
def test_a_box_between_two_flat_pads_holds_above_and_slips_below_mg_over_2n(condim):
    settings = {**SCENE_DEFAULTS, "condim": condim}
    limit = MASS * G / (2 * SQUEEZE)  # 0.196: friction needed to carry the weight
    model, body = _pads_scene(2.0 * limit, settings)
    moved, _ = _run(model, body, 0.5)
    assert abs(moved[2]) < 1e-3, moved  # held: less than 1 mm in 0.5 s
    model, body = _pads_scene(0.5 * limit, settings)
    moved, _ = _run(model, body, 0.5)
    # Slipping at a = g (1 - mu 2N / mg) = g / 2 for 0.5 s: about 0.6 m; more than 5 cm is a slip.
    assert moved[2] < -0.05, moved


def test_a_pinch_between_point_tips_rotates_about_the_pinch_line_and_flat_pads_resist():
    torque = 0.02  # N m about x, the line through both contacts
    settings = {**SCENE_DEFAULTS, "condim": 4}
    model, body = _pads_scene(1.0, settings, tips=True)
    _, spun = _run(model, body, 0.3, torque_about_x=torque, gravity=False)
    assert spun > np.radians(30), np.degrees(spun)
    # Flat pads with torsional friction: at most torsional x mu x N per pad = 0.005 x 5 x 2 =
    # 0.05 N m, above the applied 0.02 N m.
    model, body = _pads_scene(1.0, settings)
    _, spun = _run(model, body, 0.3, torque_about_x=torque, gravity=False)
    assert spun < np.radians(2), np.degrees(spun)
    # Without torsional friction (condim 3) the flat pads still resist, unlike Bullet's one point
    # per pair: MuJoCo's face-face contact is the patch's corner points, whose sliding friction
    # resists spin (the planner's patch model), while the point tips above have one point each.
    model, body = _pads_scene(1.0, {**SCENE_DEFAULTS, "condim": 3})
    _, spun3 = _run(model, body, 0.3, torque_about_x=torque, gravity=False)
    assert spun3 < np.radians(2), np.degrees(spun3)
