"""The MuJoCo scene of one execution, built with :class:`mujoco.MjSpec` from a hand and an object.

World frame = the object's nominal frame (the frame its mesh, the grasp and the disturbances are
written in), as in the Bullet harness.

* **Hand.** The root link is a body fixed at the grasp's wrist pose (the arm holds it). Every
  link is a body; a revolute / continuous joint is a hinge, a prismatic joint a slide, a fixed
  joint none (the child is welded to its parent). Collision shapes map one to one: box, capsule,
  cylinder, sphere, convex mesh (MuJoCo takes the hull of the points). Link masses come from the
  shapes at ``link_density`` (MuJoCo integrates each geom's volume). Hand geoms collide with the
  object only (``contype`` 1, ``conaffinity`` 0; the object the other way round), as Bullet's
  self-collision is off.
* **Joints that only hold** (rate 0 in every finger's closing, e.g. the Barrett spread) are
  welded at their grasp value when the hand is not backdrivable (the Barrett's worm gears lock
  them); when it is, they are hinges held by the velocity servo described below.
* **Drive.** Every moving joint is a DC motor: a constant torque toward "closed" equal to the
  joint's torque limit (``_core._joint_torque_limits``: fingertip force x lever, the numbers the
  Bullet harness uses) against the joint's viscous damping ``limit / (rate x closing_speed)``, so
  a free joint closes at its rate x ``closing_speed`` and a stalled one squeezes with exactly its
  limit, as Bullet's impulse-capped velocity motor does. (A stiff velocity servo would be closer
  to Bullet's motor while moving, but MuJoCo integrates a saturated servo explicitly and the
  light links chattered between the force limits; damping is integrated implicitly.) Mimic couplings are not constraints: each mimic
  joint is driven at ``multiplier`` x its leader's speed, so once a proximal link stalls, its
  distal joint closes on alone -- the Barrett clutch (TorqueSwitch) breaking away, the same
  equivalent the Bullet harness uses. The worm-gear ratchet (a closing joint never reopens past the
  most closed value it reached) is applied by the executor each step by moving the joint's range
  (:mod:`taskwrench.simulators.mujoco_exec`).
* **Object.** A free body whose frame is the object frame, with the PlanningObject's mass, COM
  and inertia (explicit inertial: COM and principal axes). Its collision geometry is one
  convex-hull geom of the mesh (``object_collision="hull"``, the default) or one geom per piece
  of its CoACD convex decomposition (``"coacd"``, :mod:`taskwrench.simulators.decomposition`),
  which leaves concavities empty (the gap between the plug's blades, a hammer's head-handle
  corner). The hull stays the default: on the top-5 force-closure grasps of the three Table 1
  tasks (10 trials each) the decomposition changed no settle outcome (140 of 150 survive with
  either) while the plug's decomposition alone took 14 s, and the Bullet harness collides with
  the hull too, so the two simulators meet the same object.
  ``gravcomp`` is compiled in (1: weightless while the fingers close), so the executor can switch
  the object's weight on and off without rebuilding.
* **Contacts.** Elliptic friction cones, ``condim`` 3 (sliding friction) by default or 4 (plus
  torsional friction, coefficient ``torsional`` in metres: the radius of the contact patch the
  spin resistance corresponds to). 3 stays the default because the planner scores grasps with
  hard-finger contacts (no spin resistance), so execution should not grant what the planner
  did not count; with 4, the top-5 force-closure plug grasps that end as a two-fingertip pinch
  mostly hold (settle survival on the three Table 1 tasks, 10 trials per grasp: 98.0 % against
  93.3 %). MuJoCo's multi-point convex collision (MultiCCD, on by
  default) gives a flat link on a face several contact points, the patch the planner models by
  its corners; Bullet's GJK/EPA gives one.

Solver settings and why
-----------------------
``timestep`` 1 ms (Bullet: 0.5 ms): with the implicit-in-velocity integrator (``implicitfast``)
the stiff velocity servos are stable at this step, and halving it does not change the outcome of
the bundled grasps (``benchmarks/mujoco_convergence.py`` and the convergence test). Newton solver
(exact second-order, converges in a few iterations on contact-rich grasps) with up to 100
iterations and tolerance 1e-10. ``impratio`` 10: the frictional part of an elliptic cone is made
10 times stiffer than the normal part, which MuJoCo's documentation recommends against the slow
creep of soft friction in grasping. ``noslip_iterations`` 10: MuJoCo's friction is soft, and a held object crept under a steady load
without it -- the best-Q mouse grasp (force closure, Q 0.80) turned 1.3 degrees per second
under the sliding task's 3.7 N and crossed the 10 degree threshold after 7 s (Bullet's
sequential-impulse solver creeps the same way, 1.1 degrees per second); the noslip pass, the
remedy MuJoCo documents, leaves 0.09 degrees after 8.4 s. ``solref`` (4 ms, 1): contacts twice as
stiff as the default
(20 ms) but still at least four steps, so a 20 N squeeze sinks well under 1 mm into a face.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from taskwrench import _core
from taskwrench._extras import import_extra
from taskwrench.simulators.hand_adapter import HandDescription, joint_transform

mujoco = import_extra("mujoco", "mujoco", "the MuJoCo simulator")

__all__ = [
    "SCENE_DEFAULTS",
    "Scene",
    "build_scene",
    "closing_rates",
    "contact_friction",
    "mat_to_quat",
    "scene_settings",
    "set_contact",
    "set_solver",
]


def scene_settings(settings: _core.MujocoSettings, link_density: float) -> dict:
    """The scene's settings as the builders read them: the native MujocoSettings (one definition
    of their defaults) and the hand links' density of the protocol's ExecutionRequest, kg/m^3."""
    names = (
        "internal_step",
        "condim",
        "torsional",
        "impratio",
        "solref_time",
        "solver_iterations",
        "armature",
        "noslip_iterations",
        "object_collision",
        "coacd_threshold",
    )
    return {**{n: getattr(settings, n) for n in names}, "link_density": float(link_density)}


#: The default scene settings (see the module docstring for why each value).
SCENE_DEFAULTS = scene_settings(_core.MujocoSettings(), _core.ExecutionRequest().link_density)


def mat_to_quat(R: np.ndarray) -> np.ndarray:
    """(w, x, y, z) unit quaternion of a rotation matrix (MuJoCo's order)."""
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(R, dtype=float).ravel())
    return q


def set_solver(spec: mujoco.MjSpec, settings: dict) -> None:
    """The solver options every execution scene uses (see the module docstring for why)."""
    opt = spec.option
    opt.timestep = float(settings["internal_step"])
    opt.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    opt.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    opt.solver = mujoco.mjtSolver.mjSOL_NEWTON
    opt.iterations = int(settings["solver_iterations"])
    opt.tolerance = 1e-10
    opt.impratio = float(settings["impratio"])
    opt.noslip_iterations = int(settings["noslip_iterations"])
    opt.gravity = [0.0, 0.0, 0.0]  # set by the executor (the request's gravity)


def contact_friction(mu: float, settings: dict) -> np.ndarray:
    """A geom's (sliding, torsional, rolling) friction: torsional = ``torsional`` (m) x mu with
    condim 4, 0 with condim 3; no rolling friction."""
    mu_t = float(settings["torsional"]) * mu if int(settings["condim"]) >= 4 else 0.0
    return np.array([float(mu), mu_t, 0.0])


def set_contact(geom, mu: float, settings: dict) -> None:
    """The contact parameters of a hand or object geom (condim, friction, solref)."""
    geom.friction = contact_friction(mu, settings)
    geom.condim = int(settings["condim"])
    geom.solref = [float(settings["solref_time"]), 1.0]


def closing_rates(hand, desc: HandDescription | None = None) -> np.ndarray:
    """Closing rate of every joint (``hand.joint_names`` order): the protocol's rule
    (``_core._closing_rates``), 0 for joints that only hold and for fixed joints."""
    return np.asarray(_core._closing_rates(hand), dtype=float)


@dataclass
class Scene:
    """A compiled scene and the indices the executor needs.

    Attributes
    ----------
    model : mujoco.MjModel
    joints : list of int
        Hand joint index (``hand.joint_names`` order) of every MuJoCo hinge/slide, in MuJoCo
        joint order (MuJoCo joint id = position in this list; the object's free joint is last).
    qpos_adr, dof_adr : (n,) int
        Addresses of those joints in qpos and qvel.
    rates : (n,) float
        Closing rate of each (0: held).
    actuator_of : (n,) int
        Actuator id per listed joint.
    object_body : int
    object_qpos, object_dof : int
        Addresses of the free joint (7 qpos, 6 dof).
    object_geoms : set of int
        The object's geoms (one per convex piece).
    base_geoms : set of int
        Geoms of the fixed root body (the palm).
    mass : float, kg
    link_bodies : dict of str to int
        MuJoCo body id of every hand link (by link name). A body carries its link's name unless
        that name is MuJoCo's own (``world``) or one the scene already uses (``object``), when
        it gets a suffix (:class:`_Names`).
    """

    model: mujoco.MjModel
    joints: list[int]
    qpos_adr: np.ndarray
    dof_adr: np.ndarray
    rates: np.ndarray
    actuator_of: np.ndarray
    object_body: int
    object_qpos: int
    object_dof: int
    object_geoms: set[int]
    base_geoms: set[int]
    mass: float
    link_bodies: dict[str, int] = field(default_factory=dict)


class _Names:
    """Unique MuJoCo names per object kind: a wanted name is kept when it is free, else it gets
    the first free suffix ``_1``, ``_2``, ... . ``world`` is always taken (MuJoCo's body 0), and
    the scene's own names (the object's body, free joint, meshes and geoms) are claimed before
    any hand name, so no file's names can collide with them or with each other."""

    def __init__(self) -> None:
        self.taken: dict[str, set[str]] = {"body": {"world"}}

    def claim(self, kind: str, name: str) -> str:
        used = self.taken.setdefault(kind, set())
        out, k = name, 0
        while out in used or not out:
            k += 1
            out = f"{name}_{k}"
        used.add(out)
        return out


def _add_shape(
    spec: mujoco.MjSpec,
    body,
    shape,
    name: str,
    friction: np.ndarray,
    contact: dict,
    names: _Names,
):
    g = body.add_geom()
    g.name = name
    g.pos = shape.pose[:3, 3]
    g.quat = mat_to_quat(shape.pose[:3, :3])
    h = shape.half_sizes
    if shape.type == "box":
        g.type = mujoco.mjtGeom.mjGEOM_BOX
        g.size = h
    elif shape.type == "cylinder":
        g.type = mujoco.mjtGeom.mjGEOM_CYLINDER
        g.size = [h[0], h[1], 0.0]
    elif shape.type == "capsule":
        g.type = mujoco.mjtGeom.mjGEOM_CAPSULE
        g.size = [h[0], h[1], 0.0]
    elif shape.type == "sphere":
        g.type = mujoco.mjtGeom.mjGEOM_SPHERE
        g.size = [h[0], 0.0, 0.0]
    else:
        if shape.points.shape[0] < 4:
            raise ValueError(f"hand: convex mesh shape {name!r} has fewer than 4 points")
        mesh = spec.add_mesh()
        mesh.name = names.claim("mesh", f"{name}_mesh")
        mesh.uservert = shape.points.ravel().tolist()
        mesh.inertia = mujoco.mjtMeshInertia.mjMESH_INERTIA_CONVEX
        g.type = mujoco.mjtGeom.mjGEOM_MESH
        g.meshname = mesh.name
    g.contype, g.conaffinity = 1, 0
    g.friction = friction
    g.condim = contact["condim"]
    g.solref = [contact["solref_time"], 1.0]
    g.density = contact["link_density"]
    return g


def build_scene(
    hand,
    desc: HandDescription,
    obj,
    wrist: np.ndarray,
    q_start: np.ndarray,
    q_grasp: np.ndarray,
    torque_limits: np.ndarray,
    *,
    friction: float,
    closing_speed: float,
    locked: list[bool],
    mass: float,
    settings: dict,
    object_pieces: list[np.ndarray] | None = None,
) -> Scene:
    """Compile the scene of one execution.

    Parameters
    ----------
    hand : HandModel
    desc : HandDescription
        From :func:`taskwrench.simulators.hand_adapter.hand_description`.
    obj : PlanningObject
    wrist : (4, 4) float, m
        Root link pose in the object frame.
    q_start : (n_joints,) float
        Every joint's starting value (the closing joints pre-opened).
    q_grasp : (n_joints,) float
        The planned values (held joints are welded here when not backdrivable).
    torque_limits : (n_joints,) float, N m
    friction : float
        Coulomb mu of every hand-object contact.
    closing_speed : float, rad/s
    locked : (n_joints,) bool
        Joints locked at their planned value for the whole run (welded here): the protocol's
        ``ExecutionSetup.locked``.
    mass : float, kg
        Object mass (inertia scaled with it).
    settings : dict
        ``internal_step``, ``condim``, ``torsional``, ``impratio``, ``solref_time``,
        ``solver_iterations``, ``link_density`` (see :data:`SCENE_DEFAULTS`).
    object_pieces : list of (P_i, 3) float, m, optional
        The object's convex pieces in its frame (:func:`taskwrench.simulators.decomposition.
        convex_pieces`); None: one piece, the hull of the mesh's vertices.
    """
    rates = closing_rates(hand)
    spec = mujoco.MjSpec()
    spec.modelname = "taskwrench_execution"
    spec.compiler.degree = False  # joint ranges in radians, as the HandModel gives them
    set_solver(spec, settings)
    condim = int(settings["condim"])
    fr = contact_friction(friction, settings)
    contact = {
        "condim": condim,
        "solref_time": float(settings["solref_time"]),
        "link_density": float(settings["link_density"]),
    }

    # The object's names first: a hand link called "object" is the one renamed.
    pieces = (
        [np.asarray(obj.mesh.vertices, dtype=float)] if object_pieces is None else object_pieces
    )
    names = _Names()
    object_body = names.claim("body", "object")
    object_free = names.claim("joint", "object_free")
    object_meshes = [names.claim("mesh", f"object_mesh{k}") for k in range(len(pieces))]
    object_names = [names.claim("geom", f"object_geom{k}") for k in range(len(pieces))]
    joint_name: dict[int, str] = {}
    motor_name: dict[int, str] = {}
    link_body: dict[int, str] = {}

    bodies: dict[int, object] = {}
    root = spec.worldbody.add_body()
    root.name = link_body[desc.root] = names.claim("body", desc.links[desc.root].name)
    root.pos = wrist[:3, 3]
    root.quat = mat_to_quat(wrist[:3, :3])
    bodies[desc.root] = root
    base_names = []
    for s, shape in enumerate(desc.links[desc.root].shapes):
        base_names.append(names.claim("geom", f"{root.name}_geom{s}"))
        _add_shape(spec, root, shape, base_names[-1], fr, contact, names)

    listed: list[int] = []
    pending = list(range(len(desc.joints)))
    while pending:
        rest = []
        for j in pending:
            info = desc.joints[j]
            parent = bodies.get(info.parent)
            if parent is None:
                rest.append(j)
                continue
            held = bool(locked[j])
            b = parent.add_body()
            b.name = link_body[info.child] = names.claim("body", desc.links[info.child].name)
            T = joint_transform(info, q_grasp[j]) if (info.type == "fixed" or held) else info.origin
            T = info.origin if info.type == "fixed" else T
            b.pos = T[:3, 3]
            b.quat = mat_to_quat(T[:3, :3])
            if info.type != "fixed" and not held:
                jt = b.add_joint()
                jt.name = joint_name[j] = names.claim("joint", info.name)
                jt.type = (
                    mujoco.mjtJoint.mjJNT_SLIDE
                    if info.type == "prismatic"
                    else mujoco.mjtJoint.mjJNT_HINGE
                )
                jt.axis = info.axis
                if math.isfinite(info.lower) and math.isfinite(info.upper):
                    jt.limited = mujoco.mjtLimited.mjLIMITED_TRUE
                    jt.range = [min(info.lower, q_start[j]), max(info.upper, q_start[j])]
                else:
                    jt.limited = mujoco.mjtLimited.mjLIMITED_TRUE  # the ratchet moves it
                    jt.range = [-1e6, 1e6]
                # Reflected motor inertia (the Barrett drives every joint through a worm gear):
                # it keeps the light links' constraint rows well-conditioned.
                jt.armature = float(settings["armature"])
                # The range is the worm-gear ratchet's stop: nearly hard (impedance 0.9999).
                # MuJoCo scales a constraint's softness by the joint's own small inertia, so at
                # the default (0.9, 0.95) impedance the object's squeeze pushed a finger a tenth
                # of a radian through its stop.
                jt.solref_limit = [2.0 * float(settings["internal_step"]), 1.0]
                jt.solimp_limit = [0.99, 0.9999, 0.001, 0.5, 2.0]
                # A DC motor: constant torque toward "closed" (the limit) against the joint's
                # own viscous damping, so the free joint runs at rate x closing_speed and a
                # stalled one squeezes with exactly its limit. Joint damping is integrated
                # implicitly (a velocity servo's gain is not once its force saturates: the
                # light links then chatter between the force limits at any useful gain).
                speed = abs(rates[j]) * closing_speed if rates[j] != 0.0 else closing_speed
                jt.damping = [float(torque_limits[j]) / speed, 0.0, 0.0]
                a = spec.add_actuator()
                a.name = motor_name[j] = names.claim("actuator", f"{info.name}_motor")
                a.target = jt.name
                a.trntype = mujoco.mjtTrn.mjTRN_JOINT
                a.gaintype = mujoco.mjtGain.mjGAIN_FIXED
                a.gainprm[0] = 1.0
                a.biastype = mujoco.mjtBias.mjBIAS_NONE
                a.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
                a.forcerange = [-float(torque_limits[j]), float(torque_limits[j])]
                a.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
                listed.append(j)
            for s, shape in enumerate(desc.links[info.child].shapes):
                geom = names.claim("geom", f"{b.name}_geom{s}")
                _add_shape(spec, b, shape, geom, fr, contact, names)
            if info.type != "fixed" and not held and not desc.links[info.child].shapes:
                # A moving link without geometry still needs a mass (Bullet's floor, too).
                b.explicitinertial = True
                b.mass = _core.protocol.MIN_LINK_MASS
                b.inertia = [_core.protocol.MIN_LINK_INERTIA] * 3
            bodies[info.child] = b
        if len(rest) == len(pending):
            raise ValueError("hand: the joint tree has a link that no chain reaches")
        pending = rest

    # The object: body frame = object frame, explicit inertial at the COM / principal axes.
    m_obj = obj.mass
    inertia = np.asarray(m_obj.inertia, dtype=float) * (mass / float(m_obj.mass))
    evals, V = np.linalg.eigh(inertia)
    if np.linalg.det(V) < 0:
        V[:, 2] = -V[:, 2]
    ob = spec.worldbody.add_body()
    ob.name = object_body
    ob.add_freejoint().name = object_free
    ob.explicitinertial = True
    ob.mass = float(mass)
    ob.ipos = np.asarray(m_obj.center_of_mass, dtype=float)
    ob.iquat = mat_to_quat(V)
    ob.inertia = np.maximum(evals, 1e-12)
    ob.gravcomp = 1.0
    # One convex geom per piece: the mesh's hull, or the pieces of its decomposition.
    for k, points in enumerate(pieces):
        mesh = spec.add_mesh()
        mesh.name = object_meshes[k]
        mesh.uservert = np.asarray(points, dtype=float).ravel().tolist()
        mesh.inertia = mujoco.mjtMeshInertia.mjMESH_INERTIA_CONVEX
        og = ob.add_geom()
        og.name = object_names[k]
        og.type = mujoco.mjtGeom.mjGEOM_MESH
        og.meshname = mesh.name
        og.contype, og.conaffinity = 0, 1
        og.friction = fr
        og.condim = condim
        og.solref = [contact["solref_time"], 1.0]
        og.density = 1.0  # unused: the body's inertial is explicit
    try:
        model = spec.compile()
    except Exception as error:  # MuJoCo raises its own error type; make it a ValueError
        raise ValueError(f"MuJoCo scene: the compiler refused the scene: {error}") from None

    jid = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, joint_name[j]) for j in listed]
    aid = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, motor_name[j]) for j in listed]
    free = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, object_free)
    return Scene(
        model=model,
        joints=listed,
        qpos_adr=np.array([model.jnt_qposadr[i] for i in jid], dtype=int),
        dof_adr=np.array([model.jnt_dofadr[i] for i in jid], dtype=int),
        rates=np.array([rates[j] for j in listed]),
        actuator_of=np.array(aid, dtype=int),
        object_body=mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, object_body),
        object_qpos=int(model.jnt_qposadr[free]),
        object_dof=int(model.jnt_dofadr[free]),
        object_geoms={mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, n) for n in object_names},
        base_geoms={mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, n) for n in base_names},
        mass=float(mass),
        link_bodies={
            desc.links[i].name: mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, n)
            for i, n in link_body.items()
        },
    )
