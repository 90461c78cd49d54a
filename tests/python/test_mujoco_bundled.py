"""validate(..., simulator="mujoco") on every bundled hand and every bundled object: a planned
grasp is built into a MuJoCo scene with the planning object's mass, runs the protocol to a judged
outcome, and a force-closure grasp's fingers close onto the object (not past it)."""

from __future__ import annotations

import pytest

from taskwrench import _core, planning
from taskwrench.experiments.common import TASKS, load_task, split_demonstrations
from taskwrench.simulators.mujoco_exec import closing_diagnosis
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
# pieces let six links press on it. The hammer runs with its decomposition.
COLLISION = {"hammer": {"object_collision": "coacd"}}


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
    if grasp.force_closure:
        # Under the trial's own placement error, the fingers stop on the object: a frame or size
        # error between the planner and the scene leaves fewer than two links touching it.
        state = closing_diagnosis(
            hand, obj, grasp.wrist, grasp.joints, COLLISION.get(tool, {}), trial.perturbation
        )
        assert len(state["links"]) >= 2, (tool, sorted(state["links"]))
        assert all(v["force"] > 0 and v["points"] >= 1 for v in state["links"].values())
