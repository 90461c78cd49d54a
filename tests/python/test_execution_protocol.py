"""The one execution protocol seen from Python: a backend written in Python (a toy of a few lines)
is driven by the native ``_run_protocol`` through each way a trial ends; the perturbation draw
both simulators use is the native one; an outcome has one serializer."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest

from taskwrench import _core
from taskwrench.assets import asset_path
from taskwrench.simulators.requests import as_perturbation, execution_request, mujoco_requests


class ToyBackend(_core.ExecutionBackend):
    """Joints move at their commanded velocity up to ``contact``; the object drifts along x at
    ``drift`` m/s while its weight acts (at ``close_drift`` m/s while it does not: the fingers
    pushing it while they close), and by ``push`` m per N of applied force per step."""

    def __init__(self, setup, contact=0.0, drift=0.0, push=0.0, close_drift=0.0):
        super().__init__()
        self.q = np.array(setup.start_joints)
        self.contact, self.drift, self.push = contact, drift, push
        self.close_drift = close_drift
        self.com = np.array(setup.object_com)
        self.weight = False
        self.v = np.zeros_like(self.q)
        self.force = np.zeros(3)
        self.regimes = []

    def step_size(self):
        return 1e-3

    def joint_positions(self):
        return self.q

    def command_joints(self, velocity, lower, upper):
        self.v = np.array(velocity)

    def set_object_regime(self, regime):
        self.weight = regime.weight
        self.regimes.append((regime.held, regime.weight, regime.damping))

    def apply_object_wrench(self, force, torque):
        self.force = np.array(force)

    def step(self):
        self.q = np.where(self.v > 0, np.minimum(self.contact, self.q + self.v * 1e-3), self.q)
        if self.weight:
            self.com[0] += self.drift * 1e-3
        elif len(self.regimes) == 1:
            self.com[0] += self.close_drift * 1e-3
        self.com[0] += self.push * float(np.linalg.norm(self.force))
        self.force[:] = 0.0

    def object_pose(self):
        return _core.ObjectPose(self.com, np.eye(3))

    def palm_overlap(self):
        return _core.PalmOverlap(0.0, np.zeros(3))

    def translate_object(self, shift):
        self.com += shift

    def link_contacts(self):
        return [_core.LinkContact("finger", 2.0, 3)]


@pytest.fixture(scope="module")
def hand_and_object():
    hand = _core.load_hand(str(asset_path("hands", "barrett_bh8_280.urdf")), None, [])
    from taskwrench.planning import load_object

    obj = load_object(asset_path("objects", "pencil.ply"))
    return hand, obj


def _setup(hand, obj, request):
    return _core._execution_setup(hand, obj, np.eye(4), np.zeros(len(hand.joint_names)), request)


@pytest.mark.parametrize(
    ("drift", "push", "failure"),
    [(0.0, 0.0, ""), (0.15, 0.0, "settle"), (0.0, 1.1e-4, "disturbance")],
)
def test_a_python_backend_is_driven_through_each_ending(hand_and_object, drift, push, failure):
    hand, obj = hand_and_object
    req = _core.ExecutionRequest()
    req.settle_time = 0.1
    setup = _setup(hand, obj, req)
    backend = ToyBackend(setup, contact=0.1, drift=drift, push=push)
    w = np.zeros((10, 6))
    w[:, 0] = 5.0
    r = _core._run_protocol(backend, hand, setup, w, req)
    assert r.failure == failure
    assert r.success == (failure == "")
    # Closing (weightless, damped), settle (weight), then the sequence (weight: none in it).
    assert backend.regimes[0] == (False, False, req.closing_damping)
    assert backend.regimes[1] == (False, True, 0.0)
    if failure == "settle":
        assert r.failure_time == pytest.approx(0.067)  # 0.15 mm a step crosses 10 mm at step 67
        assert len(backend.regimes) == 2
    if failure == "disturbance":
        assert r.failure_time == pytest.approx(0.019)  # 5 N x 0.11 mm/N a step: step 19
    if failure == "":
        assert math.isnan(r.failure_time) and r.slip_trace.shape == (10, 2)


def test_a_grasp_pushed_beyond_the_closing_drift_fails_at_closing(hand_and_object):
    hand, obj = hand_and_object
    req = _core.ExecutionRequest()
    setup = _setup(hand, obj, req)
    w = np.zeros((10, 6))
    # 0.05 m/s for the 0.25 s the fingers take to stall: 12.5 mm, beyond the 10 mm default.
    backend = ToyBackend(setup, contact=0.1, close_drift=0.05)
    r = _core._run_protocol(backend, hand, setup, w, req)
    assert r.failure == "closing" and not r.success
    assert r.failure_time == pytest.approx(r.close_duration)
    assert r.close_slip_distance == pytest.approx(0.05 * r.close_duration, rel=1e-9)
    assert r.close_slip_distance_threshold == req.close_slip_distance
    assert len(backend.regimes) == 1  # stopped before settling
    # Within the threshold (20 mm), or not judged (inf): the run goes on and holds.
    for value in (0.02, math.inf):
        req.close_slip_distance = value
        backend = ToyBackend(setup, contact=0.1, close_drift=0.05)
        r = _core._run_protocol(backend, hand, setup, w, req)
        assert r.success and r.failure == "" and len(backend.regimes) == 3
    d = r.to_dict()
    assert d["close_slip_distance_threshold"] is None  # inf: JSON has none
    assert math.isinf(_core.ExecutionResult.from_dict(d).close_slip_distance_threshold)
    for bad in (0.0, -1.0, math.nan):
        req.close_slip_distance = bad
        with pytest.raises(ValueError, match="request.close_slip_distance"):
            req.validate()


def test_a_backend_that_breaks_the_interface_is_refused_by_name(hand_and_object):
    hand, obj = hand_and_object
    req = _core.ExecutionRequest()
    setup = _setup(hand, obj, req)

    class Short(ToyBackend):
        def joint_positions(self):
            return self.q[:2]

    with pytest.raises(ValueError, match="backend.joint_positions: expected"):
        _core._run_protocol(Short(setup), hand, setup, np.zeros((3, 6)), req)

    class Missing(_core.ExecutionBackend):
        pass

    with pytest.raises(RuntimeError, match="pure virtual function"):
        _core._run_protocol(Missing(), hand, setup, np.zeros((3, 6)), req)


def test_the_closing_diagnosis_keeps_links_that_press(hand_and_object):
    hand, obj = hand_and_object
    req = _core.ExecutionRequest()
    setup = _setup(hand, obj, req)
    state = _core._run_closing(ToyBackend(setup, contact=0.1), hand, setup, req)
    assert [(c.link, c.force, c.points) for c in state.links] == [("finger", 2.0, 3)]
    assert state.close_duration >= req.close_time
    assert state.weight == pytest.approx(setup.object_mass * 9.80665)


def test_trial_perturbations_are_the_golden_native_draws():
    req = _core.TrialRequest()
    req.seed = 11
    (p, s), *_ = _core._trial_perturbations(req)
    # The same golden values as tests/cpp/test_execution_protocol.cpp.
    assert s == 0x9FEFBAE6B6CB6C20
    assert p.translation[2] == float.fromhex("-0x1.92b3ed436d492p-10")
    assert p.friction_scale == float.fromhex("0x1.2eee591c73575p+0")


def test_an_outcome_has_one_serializer(hand_and_object):
    hand, obj = hand_and_object
    req = _core.ExecutionRequest()
    req.settle_time = 0.1
    setup = _setup(hand, obj, req)
    r = _core._run_protocol(ToyBackend(setup), hand, setup, np.zeros((4, 6)), req)
    doc = r.to_dict(trace=True)
    back = _core.ExecutionResult.from_dict(doc)
    assert back.to_dict(trace=True) == doc
    assert doc["failure_time"] is None and "slip_trace" not in r.to_dict()
    assert pickle.loads(pickle.dumps(r)).to_dict(trace=True) == doc
    bad = dict(doc)
    del bad["seed"]
    with pytest.raises(ValueError, match="expected a field 'seed'"):
        _core.ExecutionResult.from_dict(bad)
    with pytest.raises(ValueError, match="perturbation: unknown field 'spin'"):
        as_perturbation({"spin": 1.0})


def test_mujoco_options_go_to_the_native_struct_that_owns_them():
    req, settings = mujoco_requests({"internal_step": 2e-3, "condim": 4, "fingertip_force": 10.0})
    assert settings.internal_step == 2e-3 and settings.condim == 4
    assert req.fingertip_force == 10.0
    assert req.internal_step == _core.ExecutionRequest().internal_step  # Bullet's, untouched
    with pytest.raises(ValueError, match="object_margin: a Bullet-only"):
        mujoco_requests({"object_margin": 1e-3})
    with pytest.raises(ValueError, match="settings.coacd_threshold: expected a value in"):
        mujoco_requests({"coacd_threshold": 2.0})
    with pytest.raises(ValueError, match="unknown field 'timestep'"):
        mujoco_requests({"timestep": 1e-3})


def test_a_validation_says_how_to_replay_its_runs():
    from taskwrench.validation import ValidationResult

    v = ValidationResult(
        grasps=[],
        success_rates=np.zeros(0),
        trials=1,
        seed=0,
        slip_mm=5.0,
        slip_deg=7.0,
        friction=0.8,
        friction_jitter=0.2,
        pose_jitter_mm=3.0,
        pose_jitter_deg=3.0,
        task_gravity="included",
        sample_rate=50.0,
        n_disturbances=3,
        options={"fingertip_force": 10.0, "condim": 4, "demonstration": 2, "shift_to_com": False},
    )
    opts = v.replay_options()
    assert "demonstration" not in opts and "shift_to_com" not in opts
    req, settings = mujoco_requests(opts)
    req.validate()
    assert req.slip_distance == 0.005 and req.slip_angle == pytest.approx(np.radians(7.0))
    assert req.friction == 0.8 and req.sample_rate == 50.0 and req.disturbances_include_gravity
    assert req.fingertip_force == 10.0 and settings.condim == 4


def test_the_new_execution_options_refuse_impossible_values_by_name():
    """equalize_time (s, >= 0, finite) and link_contact_pieces (>= 1; Bullet's only); MuJoCo
    refuses the Bullet-only ones (link_contact_pieces, split_impulse) by name."""
    for name, bad in (("equalize_time", -0.1), ("equalize_time", float("nan")),
                      ("link_contact_pieces", 0)):  # fmt: skip
        req = _core.ExecutionRequest()
        setattr(req, name, bad)
        with pytest.raises(ValueError, match=f"request.{name}: expected"):
            req.validate()
    with pytest.raises(ValueError, match="link_contact_pieces: a Bullet-only"):
        mujoco_requests({"link_contact_pieces": 4})
    with pytest.raises(ValueError, match="split_impulse: a Bullet-only"):
        mujoco_requests({"split_impulse": False})


@pytest.mark.parametrize("bad", ["no", 2, None])
def test_split_impulse_refuses_a_non_bool_by_name(bad):
    """The Bullet-only split_impulse is True or False on the native request; through the options
    a non-bool is refused the same way, and None keeps the default (execution_request's rule)."""
    with pytest.raises(ValueError, match=r"split_impulse: expected True or False, got"):
        _core.ExecutionRequest().split_impulse = bad
    if bad is None:
        assert execution_request({"split_impulse": None}).split_impulse is True
    else:
        with pytest.raises(ValueError, match=r"split_impulse: expected True or False, got"):
            execution_request({"split_impulse": bad})
