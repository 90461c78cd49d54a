"""TaskWrenchCluster: contents, files (exact round trips, refused bad input), utilities."""

from __future__ import annotations

import hashlib
import json

import numpy as np
import pytest

import taskwrench as tw
from taskwrench.twc import TaskWrenchCluster, TWCMetadata, concatenate, load_twc, sidecar_path


def _cluster(n=50, seed=0, **kwargs):
    rng = np.random.default_rng(seed)
    return TaskWrenchCluster(rng.normal(size=(n, 6)) * [1, 2, 3, 0.1, 0.2, 0.3], **kwargs)


def _digest(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


@pytest.mark.parametrize("suffix", [".csv", ".npz"])
def test_round_trip_is_exact(tmp_path, suffix):
    rng = np.random.default_rng(1)
    n = 40
    c = TaskWrenchCluster(
        rng.normal(size=(n, 6)) * 10.0 ** rng.integers(-12, 6, size=(n, 6)),
        timestamps=np.cumsum(rng.uniform(0.001, 0.02, n)),
        weights=rng.uniform(0.1, 3.0, n),
        labels=rng.integers(0, 3, n),
        task="writing",
        object="pencil",
        reference_point=(0.01, -0.002, 0.3),
        sample_rate=100.0,
        source="test",
        seed=7,
        gravity="included",
        demonstrations=["a", "b", "c"],
        extra={"subject": 3},
    )
    path = c.save(tmp_path / f"twc{suffix}")
    back = load_twc(path)
    assert np.array_equal(back.wrenches, c.wrenches)
    assert np.array_equal(back.timestamps, c.timestamps)
    assert np.array_equal(back.weights, c.weights)
    assert np.array_equal(back.labels, c.labels)
    assert back.metadata == c.metadata
    if suffix == ".csv":
        assert sidecar_path(path).is_file()


def test_csv_without_sidecar_and_in_other_units(tmp_path):
    path = tmp_path / "mn.csv"
    path.write_text("# comment\nfx,fy,fz,tx,ty,tz\n1000,0,-2000,5,0,0\n")
    c = TaskWrenchCluster.from_csv(path, force_unit="mN", torque_unit="N*mm")
    assert np.array_equal(c.wrenches, [[1.0, 0.0, -2.0, 0.005, 0.0, 0.0]])
    assert c.metadata.source == str(path)
    assert c.timestamps is None and c.weights is None and c.labels is None


def test_from_contact_forces_is_eq7_contact_wrench():
    rng = np.random.default_rng(2)
    p = rng.normal(size=(20, 3))
    f = rng.normal(size=(20, 3))
    c0 = np.array([0.1, -0.2, 0.05])
    twc = TaskWrenchCluster.from_contact_forces(p, f, c0)
    for i in range(20):
        d = p[i] - c0
        tau = [
            d[1] * f[i, 2] - d[2] * f[i, 1],
            d[2] * f[i, 0] - d[0] * f[i, 2],
            d[0] * f[i, 1] - d[1] * f[i, 0],
        ]
        np.testing.assert_allclose(twc.wrenches[i], np.r_[f[i], tau], rtol=0, atol=1e-14)
    assert twc.metadata.reference_point == tuple(c0)


def test_subspaces_components_and_readonly():
    c = _cluster()
    assert np.array_equal(c.forces, c.wrenches[:, :3])
    assert np.array_equal(c.torques, c.wrenches[:, 3:])
    assert np.array_equal(c.subspace(("fz", "tx")), c.wrenches[:, [2, 3]])
    assert np.array_equal(c.component("ty"), c.wrenches[:, 4])
    with pytest.raises(ValueError):
        c.wrenches[0, 0] = 1.0
    with pytest.raises(ValueError, match="which"):
        c.subspace("forces")
    with pytest.raises(ValueError, match="component"):
        c.subspace(("fx", "fw"))


def test_summary_matches_numpy_and_select_k_is_eq10():
    c = _cluster(200, seed=3)
    s = c.summary(f_max=2.0)
    w = c.wrenches
    for j, row in enumerate(s["components"]):
        assert row["mean"] == pytest.approx(w[:, j].mean(), abs=1e-12)
        assert row["std"] == pytest.approx(w[:, j].std(), rel=1e-12)
        assert row["min"] == w[:, j].min() and row["max"] == w[:, j].max()
    max_f = np.linalg.norm(w[:, :3], axis=1).max()
    assert s["max_force"] == pytest.approx(max_f)
    assert s["k0"] == pytest.approx(min(max_f, 2.0))
    assert c.select_k(1e6) == pytest.approx(max_f)
    # weighted moments
    weights = np.linspace(0.1, 1, 200)
    cw = TaskWrenchCluster(w, weights=weights)
    assert cw.summary()["components"][0]["mean"] == pytest.approx(
        np.average(w[:, 0], weights=weights)
    )


def test_concatenate_labels_demonstrations():
    a = _cluster(10, seed=1, task="a", timestamps=np.arange(10) * 0.01, sample_rate=100.0)
    b = _cluster(5, seed=2, task="b", timestamps=np.arange(5) * 0.01, sample_rate=100.0)
    both = concatenate([a, b], labels=["subject1", "subject2"], task="writing")
    assert len(both) == 15
    assert both.labels.tolist() == [0] * 10 + [1] * 5
    assert both.metadata.demonstrations == ["subject1", "subject2"]
    assert both.metadata.task == "writing"
    assert np.array_equal(both.demonstration("subject2").wrenches, b.wrenches)
    assert np.all(np.diff(both.timestamps) > 0)
    assert both.summary()["demonstrations"] == {"subject1": 10, "subject2": 5}
    shifted = b.shifted((0.0, 0.0, 0.1))
    with pytest.raises(ValueError, match="reference point"):
        concatenate([a, shifted])
    with pytest.raises(ValueError, match="labels"):
        concatenate([a, b], labels=["only one"])


def test_shift_and_transform_keep_the_physical_wrench():
    c = _cluster(30, seed=4, reference_point=(0.1, 0.0, 0.0))
    back = c.shifted((0.0, 0.2, -0.1)).shifted((0.1, 0.0, 0.0))
    np.testing.assert_allclose(back.wrenches, c.wrenches, rtol=0, atol=1e-12)
    angle = 0.7
    R = np.array([[np.cos(angle), -np.sin(angle), 0], [np.sin(angle), np.cos(angle), 0], [0, 0, 1]])
    moved = c.transformed(R, (0.3, -0.1, 0.2), frame="world")
    # Forces and torques about the same physical point just rotate.
    np.testing.assert_allclose(moved.forces, c.forces @ R.T, atol=1e-12)
    np.testing.assert_allclose(moved.torques, c.torques @ R.T, atol=1e-12)
    np.testing.assert_allclose(moved.reference_point, R @ [0.1, 0, 0] + [0.3, -0.1, 0.2])


def test_disturbances_feed_the_core():
    c = _cluster(100, seed=5, weights=np.ones(100))
    assert isinstance(c.disturbances, tw.Disturbances)
    assert c.disturbances is c.disturbances  # cached


@pytest.mark.parametrize(
    "text, message",
    [
        ("fx,fy,fz,tx,ty\n1,2,3,4,5\n", r"line 1: missing column\(s\) tz"),
        (
            "fx,fy,fz,tx,ty,tz\n1,2,3,4,5,6\n1,2,abc,4,5,6\n",
            r"line 3: column fz: expected a number",
        ),
        (
            "fx,fy,fz,tx,ty,tz\n1,2,3,4,5,6\n\n1,2,3,nan,5,6\n",
            r"line 4: column tx: expected a finite",
        ),
        ("", r"is empty"),
        ("fx,fy,fz,tx,ty,tz\n", r"header but no data rows"),
        ("t,fx,fy,fz,tx,ty,tz\n0.2,1,2,3,4,5,6\n0.1,1,2,3,4,5,6\n", r"timestamps"),
        ("fx,fy,fz,tx,ty,tz,weight\n1,2,3,4,5,6,-1\n", r"weights"),
        ("fx,fy,fz,tx,ty,tz,label\n1,2,3,4,5,6,0.5\n", r"labels"),
    ],
)
def test_bad_csv_is_refused_and_left_untouched(tmp_path, text, message):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    before = _digest(path)
    with pytest.raises(ValueError, match=message) as info:
        load_twc(path)
    assert str(path) in str(info.value)
    assert _digest(path) == before
    assert not sidecar_path(path).exists()


def test_bad_units_sidecar_and_npz(tmp_path):
    path = tmp_path / "ok.csv"
    path.write_text("fx,fy,fz,tx,ty,tz\n1,2,3,4,5,6\n")
    with pytest.raises(
        ValueError, match="force_unit: expected one of N, mN, kN, lbf, kgf, got 'MN'"
    ):
        TaskWrenchCluster.from_csv(path, force_unit="MN")
    with pytest.raises(ValueError, match="torque_unit"):
        TaskWrenchCluster.from_csv(path, torque_unit="kg")
    sidecar_path(path).write_text("{not json")
    with pytest.raises(ValueError, match="not valid JSON"):
        load_twc(path)
    sidecar_path(path).write_text(json.dumps({"reference_point": [0, 0]}))
    with pytest.raises(ValueError, match="reference_point"):
        load_twc(path)
    npz = tmp_path / "x.npz"
    np.savez(npz, other=np.zeros(3))
    with pytest.raises(ValueError, match="expected an array 'wrenches'"):
        load_twc(npz)
    with pytest.raises(ValueError, match=r"\.csv or \.npz"):
        load_twc(tmp_path / "x.json")


@pytest.mark.parametrize(
    "wrenches, match",
    [
        (np.zeros((3, 5)), r"expected shape \(N >= 1, 6\), got \(3, 5\)"),
        (np.zeros((0, 6)), r"got \(0, 6\)"),
        (np.array([[0, 0, 0, 0, 0, 0], [0, np.nan, 0, 0, 0, 0]]), "NaN or inf in row 1"),
    ],
)
def test_bad_arrays(wrenches, match):
    with pytest.raises(ValueError, match=match):
        TaskWrenchCluster(wrenches)


def test_bad_metadata():
    with pytest.raises(ValueError, match="gravity"):
        TWCMetadata(gravity="sometimes")
    with pytest.raises(ValueError, match="sample_rate"):
        TWCMetadata(sample_rate=-1)
    with pytest.raises(ValueError, match="timestamps: expected shape"):
        TaskWrenchCluster(np.zeros((3, 6)), timestamps=[0, 1])
    with pytest.raises(ValueError, match="labels: expected indices below 1"):
        TaskWrenchCluster(np.zeros((2, 6)), labels=[0, 1], demonstrations=["only"])
