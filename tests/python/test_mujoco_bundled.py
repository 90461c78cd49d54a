"""validate(..., simulator="mujoco") on every bundled hand and every bundled object: a planned
grasp is built into a MuJoCo scene with the planning object's mass, runs the protocol to a judged
outcome, and a force-closure grasp's fingers close onto the object (not past it)."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from taskwrench import _core, planning
from taskwrench.experiments.common import TASKS, load_task, split_demonstrations
from taskwrench.simulators.mujoco_exec import _Context, closing_diagnosis
from taskwrench.simulators.requests import as_perturbation, mujoco_requests
from taskwrench.validation import validate

# One recorded task per bundled object (butter spreading shares the knife).
TASK_OF_OBJECT = {}
for _task, _spec in TASKS.items():
    TASK_OF_OBJECT.setdefault(_spec.tool, _task)


@pytest.fixture(scope="module", params=["barrett", "shadow"])
def hand(request):
    return planning.load_hand(request.param)


# The scene's object is its convex hull by default, which fills a hammer's head-handle corner:
# the Shadow hand's best hammer grasp wraps a finger into that corner (its middle phalanx 25 mm
# inside the hull), so the hull kicks the object out while closing (0.4 m), where its CoACD
# pieces let six links press on it. The knife likewise: the true-shape Barrett's best knife grasp
# pinches the blade beside the handle with its pads, where the hull puts F1's pad 4.7 mm inside
# the object (planned: 0.12 mm), so closing pushes the knife 21 mm away; on its pieces four links
# press on it. Both run with their decomposition.
COLLISION = {"hammer": {"object_collision": "coacd"}, "knife": {"object_collision": "coacd"}}
# MuJoCo's distance from a planned contact link to the object at the planned pose against the
# planner's depth there (m): the two scenes' frames and sizes agree (CoACD's pieces stand off the
# mesh by up to ~1 mm).
GAP_TOL = 1.5e-3


def _planned_gaps(hand, obj, grasp, options: dict) -> dict[str, float]:
    """Per planned contact link, MuJoCo's signed distance (m) from its geoms to the object's at
    the planned joints and object pose (no closing, no perturbation)."""
    request, settings = mujoco_requests(dict(options))
    setup, backend = _Context(hand, obj, request, settings).backend(
        np.asarray(grasp.wrist, dtype=float),
        np.asarray(grasp.joints, dtype=float),
        as_perturbation(None),
    )
    scene, model, data = backend.scene, backend.model, backend.data
    data.qpos[scene.qpos_adr] = np.asarray(setup.joints, dtype=float)[scene.joints]
    mujoco.mj_forward(model, data)
    fromto = np.zeros(6)
    gaps = {}
    for link in set(grasp.contact_link_names):
        body = scene.link_bodies[link]
        geoms = [i for i in range(model.ngeom) if model.geom_bodyid[i] == body]
        gaps[link] = min(
            mujoco.mj_geomDistance(model, data, i, j, 0.05, fromto)
            for i in geoms
            for j in scene.object_geoms
        )
    return gaps


@pytest.mark.parametrize("tool", sorted(TASK_OF_OBJECT))
def test_a_planned_grasp_of_every_bundled_object_runs_in_mujoco(hand, tool):
    obj, twc, _ = load_task(TASK_OF_OBJECT[tool])
    request = planning.PlanRequest(
        objective="coverage", top=1, max_candidates=400, threads=1, progress=False
    )
    result = planning.plan(hand, obj, twc, request)
    assert result.grasps, f"{tool}: the planner found no valid grasp in 400 candidates"
    grasp = result.grasps[0]
    _, held_out, _, _ = split_demonstrations(twc)
    outcome = validate(
        hand,
        obj,
        [grasp],
        held_out,
        trials=1,
        seed=0,
        simulator="mujoco",
        protocol="directions",
        progress=False,
        **COLLISION.get(tool, {}),
    )
    assert outcome.simulator == "mujoco"
    trial = outcome.grasps[0].trials[0]
    # The free body is the planning object: its mass from the same mass properties.
    assert trial.object_mass == pytest.approx(obj.mass.mass, rel=1e-12)
    assert trial.failure in ("", *_core.protocol.FAILURE_PHASES)
    # "closing" exactly when the fingers pushed the object beyond a closing-drift threshold.
    defaults = _core.ExecutionRequest()
    drifted = (
        trial.close_slip_distance > defaults.close_slip_distance
        or trial.close_slip_angle > defaults.close_slip_angle
    )
    assert (trial.failure == "closing") == drifted
    assert trial.success == (trial.failure == "")
    close_time = defaults.close_time
    assert close_time - 1e-9 <= trial.close_duration <= defaults.max_close_time + 1e-9
    # At the planned pose every planned contact link is where the planner put it (a frame or
    # size error between the planner and the scene, a capsule's length or a hull's placement,
    # moves it by millimetres).
    gaps = _planned_gaps(hand, obj, grasp, COLLISION.get(tool, {}))
    for link, gap in gaps.items():
        depth = max(d for n, d in zip(grasp.contact_link_names, grasp.contact_depths) if n == link)
        assert gap == pytest.approx(-depth, abs=GAP_TOL), (tool, link, gap, depth)
    if grasp.force_closure:
        # Under the trial's own placement error, the fingers stop on the object unless their
        # squeeze pushes it away while closing (the true-shape Shadow's best plug grasp, four
        # proximal phalanges and the thumb's pad, moves the plug 55 mm and drops it in both
        # simulators: a fragile grasp, not a scene error, which the drift says).
        state = closing_diagnosis(
            hand, obj, grasp.wrist, grasp.joints, COLLISION.get(tool, {}), trial.perturbation
        )
        # MuJoCo holds the worm-gear ratchet: no closing joint stands open past it by more than
        # its stiff soft limit lets through (0.00-0.10 degrees measured on the agreement
        # bench's grasps; Bullet's sequential impulses let the Shadow's reopen by up to 63).
        assert 0.0 <= state["ratchet_reopening"] < math.radians(0.5), (tool, state)
        if state["close_slip_distance"] <= defaults.slip_distance:
            assert len(state["links"]) >= 2, (tool, sorted(state["links"]))
            assert all(v["force"] > 0 and v["points"] >= 1 for v in state["links"].values())
