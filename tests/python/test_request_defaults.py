"""What still guards a boundary between the native request objects and Python, now that every
default is read from them: the Python face of PlanRequest exposes every native field (None for
the C++ empty values), the conversions of the mm / degree keywords of validation back to the
native m / rad are exact, the CLI shows the native defaults, the native setters name the field,
and requests travel by value. The values chosen in C++ that the paper fixes are pinned once."""

from __future__ import annotations

import inspect
import math

import numpy as np
import pytest

from taskwrench import _core, validation
from taskwrench.planning import PlanRequest
from taskwrench.planning.request import NATIVE_FIELDS

# Fields whose C++ "empty" value the Python face spells None.
EMPTY = {"objectives": [], "k": None, "ks": [], "grasp_type": "", "preshapes": None, "threads": 0}


def _native_fields(obj) -> set[str]:
    return {
        n
        for n in dir(obj)
        if not n.startswith("_") and not callable(getattr(obj, n)) and n != "default_pitches"
    }


def test_every_native_plan_field_is_on_the_python_face():
    assert _native_fields(_core.PlanRequest()) == set(NATIVE_FIELDS)


@pytest.mark.parametrize("name", NATIVE_FIELDS)
def test_plan_request_default(name):
    native, face = getattr(_core.PlanRequest(), name), getattr(PlanRequest(), name)
    if name in EMPTY:
        assert native == EMPTY[name]
        assert face is None
    elif isinstance(native, list):
        assert face == tuple(native)
    else:
        assert face == native and type(face) is type(native)


def test_the_chosen_plan_defaults():
    """The Python dataclass's values before the request was defined once in C++: 1 cm sites,
    five pitches (numpy.deg2rad, bit for bit), friction 1 (and > 0 required)."""
    r = _core.PlanRequest()
    assert r.site_spacing == 0.01
    assert r.pitches == np.deg2rad([-30.0, -15.0, 0.0, 15.0, 30.0]).tolist()
    assert (r.objective, r.f_max, r.friction, r.cone_edges, r.top) == ("coverage", 20.0, 1.0, 8, 10)
    assert (r.max_penetration, r.contact_distance, r.closing_tolerance) == (1e-3, 4e-4, 2e-4)
    assert r.screen is True and r.seed == 0 and r.max_candidates == 0
    assert _core.DEFAULT_DENSITY == 1000.0  # kg/m^3, water: every object without a density
    r.friction = 0.0
    with pytest.raises(ValueError, match="^friction: expected a finite value > 0, got 0"):
        r.validate()


def test_the_default_scales_are_eq10_and_the_documented_curve():
    w = np.zeros((3, 6))
    w[:, 0] = [1.0, -2.5, 0.5]
    k, ks = _core.plan_scales(_core.PlanRequest(), w)
    assert k == _core.select_k(_core.Disturbances(w), 20.0) == 2.5
    assert ks == np.linspace(k / 20, 3 * k, 40).tolist()  # bit for bit
    r = _core.PlanRequest()
    r.k, r.ks = 4.0, [3.0, 1.0, 2.0]
    assert _core.plan_scales(r, w) == (4.0, [1.0, 2.0, 3.0])


def _signature_defaults(function) -> dict:
    return {
        n: p.default
        for n, p in inspect.signature(function).parameters.items()
        if p.default is not inspect.Parameter.empty
    }


@pytest.mark.parametrize("function", [validation.validate, validation.execute_grasp])
def test_millimetre_and_degree_defaults_convert_back_to_the_native_ones(function):
    """validate() and execute_grasp() take thresholds in mm and degrees, read from the native
    requests; converted back as they convert them, they are the native values bit for bit."""
    native = _core.ExecutionRequest()
    d = _signature_defaults(function)
    assert d["slip_mm"] / 1000.0 == native.slip_distance
    assert math.radians(d["slip_deg"]) == native.slip_angle
    if function is validation.validate:
        trial = _core.TrialRequest()
        assert d["pose_jitter_mm"] / 1000.0 == trial.pose_jitter
        assert math.radians(d["pose_jitter_deg"]) == trial.angle_jitter
        assert d["threads"] is None and trial.threads == 0  # None: every core


def _cli_defaults(argv: list[str]) -> dict:
    from taskwrench.cli import build_parser

    return vars(build_parser().parse_args(argv))


def test_the_command_line_shows_the_native_defaults():
    plan = _core.PlanRequest()
    trial, execution = _core.TrialRequest(), _core.ExecutionRequest()
    d = _cli_defaults(["plan", "--object", "o", "--hand", "h", "--task", "t", "--out", "x"])
    assert (d["top"], d["seed"], d["density"]) == (plan.top, plan.seed, _core.DEFAULT_DENSITY)
    assert d["objective"] == plan.objective and d["max_candidates"] == plan.max_candidates
    d = _cli_defaults(["validate", "--grasps", "g"])
    assert (d["trials"], d["seed"], d["density"]) == (
        trial.trials,
        trial.seed,
        _core.DEFAULT_DENSITY,
    )
    assert d["slip_mm"] / 1000.0 == execution.slip_distance
    assert math.radians(d["slip_deg"]) == execution.slip_angle
    d = _cli_defaults(["quality", "--contacts", "c", "--disturbances", "d"])
    assert (d["f_max"], d["cone_edges"]) == (plan.f_max, plan.cone_edges)


def test_native_setters_name_the_field():
    r = _core.PlanRequest()
    with pytest.raises(ValueError, match=r"^top: expected an integer >= 0, got -1$"):
        r.top = -1
    with pytest.raises(ValueError, match=r"^screen: expected True or False, got 'yes'$"):
        r.screen = "yes"
    e = _core.ExecutionRequest()
    with pytest.raises(ValueError, match=r"^settle_time: expected a number, got None$"):
        e.settle_time = None
    e.settle_time = -1.0
    with pytest.raises(ValueError, match=r"^request\.settle_time: expected a finite value > 0"):
        e.validate()


def test_a_request_pickles_and_copies_by_value():
    import copy
    import pickle

    r = PlanRequest(objective="epsilon", k=2.5, ks=(1.0, 2.0), preshapes=np.ones((2, 4)), top=3)
    for back in (pickle.loads(pickle.dumps(r)), copy.deepcopy(r), copy.copy(r)):
        assert back == r and back is not r
        np.testing.assert_array_equal(back.preshapes, r.preshapes)
    assert r.replace(top=4) != r and r.replace(top=4).top == 4 and r.top == 3
    with pytest.raises(AttributeError):
        r.top = 5
