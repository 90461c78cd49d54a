"""The public Python API of the core: shapes, views, batch evaluation, and bad input."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from conftest import random_contacts_arrays

import taskwrench as tw
import taskwrench.io
from taskwrench.examples import pencil_pinch


def test_primitive_wrenches_match_an_independent_construction():
    points = np.array([[0.01, 0.02, 0.03], [-0.02, 0.0, 0.01]])
    normals = np.array([[0.0, 0.0, -1.0], [1.0, 0.0, 0.0]])
    tangents = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    c = tw.Contacts(points, normals, [0.5, 0.3], tangents=tangents)
    center = np.array([0.001, 0.0, -0.002])
    gws = tw.GraspWrenchSpace(c, center=center, torque_scale=0.04, cone_edges=6)
    expected = []
    for p, n, t1, mu in zip(points, normals, tangents, [0.5, 0.3]):
        t2 = np.cross(n, t1)
        for j in range(6):
            a = 2 * np.pi * j / 6
            f = n + mu * (np.cos(a) * t1 + np.sin(a) * t2)
            expected.append(np.concatenate([f, np.cross(p - center, f) / 0.04]))
    np.testing.assert_allclose(gws.primitive_wrenches, expected, rtol=0, atol=1e-15)
    assert gws.primitive_wrenches.shape == (12, 6)
    assert not gws.primitive_wrenches.flags.writeable  # a read-only view


def test_gws_properties_shapes_and_defaults(rng):
    points, normals = random_contacts_arrays(rng, 4)
    gws = tw.GraspWrenchSpace(tw.Contacts(points, normals))
    assert gws.torque_scale == pytest.approx(np.linalg.norm(points, axis=1).max())
    assert gws.facet_normals.shape == (len(gws.facet_offsets), 6)
    np.testing.assert_allclose(np.linalg.norm(gws.facet_normals, axis=1), 1.0, atol=1e-12)
    assert (gws.facet_offsets >= 0).all()
    assert gws.span_basis.shape == (6, gws.rank)
    w = rng.normal(size=(50, 6))
    g = gws.gauge(w)
    assert g.shape == (50,)
    ks = np.linspace(0.1, 5, 7)
    curve = gws.coverage_curve(w, ks)
    assert curve.shape == (7,)
    assert np.all(np.diff(curve) >= 0)
    assert curve[3] == pytest.approx(gws.coverage(w, ks[3]))
    assert curve[3] == pytest.approx(np.mean(g <= ks[3]))
    weights = rng.uniform(0, 1, 50)
    assert gws.coverage(w, 2.0, weights=weights) == pytest.approx(
        weights[g <= 2.0].sum() / weights.sum()
    )
    # A Disturbances object gives the same numbers as the array.
    d = tw.Disturbances(w)
    np.testing.assert_array_equal(gws.gauge(d), g)


def test_evaluate_grasps_matches_single_grasps_and_thread_counts(pencil_task):
    sets = [pencil_pinch(z) for z in np.linspace(-0.07, 0.07, 15)]
    one = tw.evaluate_grasps(sets, pencil_task, [1.0, 2.6], threads=1)
    two = tw.evaluate_grasps(sets, pencil_task, [1.0, 2.6], threads=2, progress=True)
    assert one["Q"].shape == (15, 2)
    for key in ("Q", "epsilon", "k_m", "volume"):
        np.testing.assert_array_equal(one[key], two[key])
    np.testing.assert_array_equal(one["force_closure"], two["force_closure"])
    rho = one["torque_scale"]
    for g, c in enumerate(sets):
        gws = tw.GraspWrenchSpace(c, torque_scale=rho)
        assert one["Q"][g, 1] == gws.coverage(pencil_task, 2.6)
        assert one["epsilon"][g] == gws.epsilon
    scalar = tw.evaluate_grasps(sets[:3], pencil_task, 2.6)
    assert scalar["Q"].shape == (3,)
    # Tuples are accepted in place of Contacts.
    tup = tw.evaluate_grasps([(sets[0].points, sets[0].normals, 1.0)], pencil_task, 2.6)
    assert tup["Q"][0] == pytest.approx(scalar["Q"][0])


def test_the_tip_grasp_covers_the_writing_task_better(pencil_task):
    """The paper's finding for the pencil (sec. 3.1): grasps near the tip score higher."""
    k0 = tw.select_k(pencil_task, 20.0)
    assert k0 == pytest.approx(2.6)
    q = tw.evaluate_grasps([pencil_pinch(-0.06), pencil_pinch(0.03)], pencil_task, k0)["Q"]
    assert q[0] > q[1] + 0.2


def bad(call, *needles):
    with pytest.raises(ValueError) as info:
        call()
    for needle in needles:
        assert needle in str(info.value), str(info.value)


def test_bad_input_raises_value_error_naming_the_argument(rng):
    p, n = random_contacts_arrays(rng, 3)
    good = tw.Contacts(p, n)
    gws = tw.GraspWrenchSpace(good)
    w = rng.normal(size=(10, 6))
    bad(lambda: tw.Contacts(p[:, :2], n), "points", "(n, 3)", "(3, 2)")
    bad(lambda: tw.Contacts(p, n[:2]), "normals", "(3, 3)")
    bad(lambda: tw.Contacts(p * np.nan, n), "points", "finite")
    bad(lambda: tw.Contacts(p, n * 0), "normals", "non-zero")
    bad(lambda: tw.Contacts(p, n, -0.5), "friction", "mu >= 0")
    bad(lambda: tw.Contacts(p, n, [1.0, 2.0]), "friction")
    bad(lambda: tw.Contacts(np.zeros((0, 3)), np.zeros((0, 3))), "points")
    bad(lambda: tw.Contacts("abc", n), "points", "real numbers")
    bad(lambda: tw.GraspWrenchSpace(good, cone_edges=2), "cone_edges", ">= 3")
    bad(lambda: tw.GraspWrenchSpace(good, torque_scale=0.0), "torque_scale", "> 0")
    bad(lambda: tw.GraspWrenchSpace(good, torque_scale=-1.0), "torque_scale")
    bad(lambda: tw.GraspWrenchSpace(good, norm="L2"), "norm", "'L1' or 'Linf'", "L2")
    bad(lambda: tw.GraspWrenchSpace(good, center=(0, 0)), "center", "(3,)")
    bad(lambda: gws.gauge(np.zeros((0, 6))), "disturbances", "empty")
    bad(lambda: gws.gauge(w[:, :5]), "disturbances", "(L, 6)", "(10, 5)")
    bad(lambda: gws.gauge(np.full((2, 6), np.inf)), "disturbances", "finite")
    bad(lambda: gws.coverage(w, 0.0), "k", "> 0")
    bad(lambda: gws.coverage(w, np.nan), "k")
    bad(lambda: gws.coverage(w, 1.0, weights=-np.ones(10)), "weights", ">= 0")
    bad(lambda: gws.coverage(w, 1.0, weights=np.ones(3)), "weights", "(10,)")
    bad(lambda: gws.coverage_curve(w, [1.0, -2.0]), "ks")
    bad(lambda: tw.select_k(w, 0.0), "f_max")
    bad(lambda: tw.evaluate_grasps([], w, 1.0), "contact_sets")
    bad(lambda: tw.evaluate_grasps([good, "x"], w, 1.0), "contact_sets[1]")
    bad(lambda: tw.evaluate_grasps([good], w, 1.0, threads=0), "threads")
    bad(
        lambda: tw.GraspWrenchSpace(
            tw.Contacts(np.tile(p, (3, 1)), np.tile(n, (3, 1))), norm="Linf"
        ),
        "max_minkowski_points",
    )


def test_cli_version_and_quality(tmp_path, pencil_task):
    exe = [sys.executable, "-m", "taskwrench"]
    out = subprocess.run(exe + ["--version"], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == f"taskwrench {tw.__version__}"
    contacts = tmp_path / "grasp.json"
    tw.io.save_contacts(pencil_pinch(-0.06), contacts)
    task = tmp_path / "task.csv"
    np.savetxt(task, pencil_task[:500], delimiter=",", header="fx,fy,fz,tx,ty,tz", comments="")
    res = subprocess.run(
        exe + ["quality", "--contacts", str(contacts), "--disturbances", str(task), "--json"],
        capture_output=True,
        text=True,
        check=True,
    )
    report = json.loads(res.stdout)
    gws = tw.GraspWrenchSpace(pencil_pinch(-0.06))
    k0 = tw.select_k(pencil_task[:500], 20.0)
    assert report["k"] == pytest.approx(k0)
    assert report["Q"] == pytest.approx(gws.coverage(pencil_task[:500], k0))
    assert report["epsilon"] == pytest.approx(gws.epsilon)
    text = subprocess.run(
        exe + ["quality", "--contacts", str(contacts), "--disturbances", str(task), "--k", "1.5"],
        capture_output=True,
        text=True,
    )
    assert text.returncode == 0 and "Q(k)" in text.stdout
    broken = tmp_path / "broken.csv"
    broken.write_text("fx,fy,fz,tx,ty\n1,2,3,4,5\n")
    before = broken.read_bytes()
    res = subprocess.run(
        exe + ["quality", "--contacts", str(contacts), "--disturbances", str(broken)],
        capture_output=True,
        text=True,
    )
    assert res.returncode == 2
    assert "missing column(s) tz" in res.stderr and "Traceback" not in res.stderr
    assert broken.read_bytes() == before


def test_qhull_errors_are_typed():
    assert issubclass(tw.QhullError, tw.TaskwrenchError)
    assert issubclass(tw.TaskwrenchError, RuntimeError)


def test_qhull_failure_carries_qhulls_message():
    # Three points cannot span a 6-D hull: Qhull refuses the input itself.
    with pytest.raises(tw.QhullError, match="QH"):
        tw._core._convex_hull(np.eye(6)[:3])
