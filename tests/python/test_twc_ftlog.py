"""F/T sensor logs to clusters: gravity compensation on a known rotating mass, tare, units."""

from __future__ import annotations

import hashlib

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from taskwrench.twc import (
    ft_to_twc,
    gravity_wrench,
    invert_pose,
    read_ft_log,
    transform_wrenches,
)

MASS = 0.35  # kg
COM = np.array([0.01, -0.02, 0.12])  # m, object frame
R_OS = Rotation.from_euler("zyx", [30, -20, 10], degrees=True).as_matrix()
P_OS = np.array([0.0, 0.005, 0.04])
OFFSET = np.array([0.3, -0.2, 0.5, 0.01, 0.02, -0.005])  # N, N*m: sensor bias (SI)
N = 400


def _rotating_mass_log():
    """Sensor readings (mN, N*mm) of a mass turning in the air, no contact, plus a bias.

    The first 50 samples are still (the unloaded tare window). What the sensor sees is the
    weight of the mass expressed in the sensor frame about its origin.
    """
    t = np.arange(N) * 0.01
    still = np.zeros(N)
    still[50:] = np.linspace(0, 1, N - 50)
    rotvec = still[:, None] * np.array([2.0, -1.0, 1.5])
    orient = Rotation.from_rotvec(rotvec)
    weight_o = gravity_wrench(orient.as_matrix(), MASS, COM, reference_point=(0, 0, 0))
    weight_s = transform_wrenches(weight_o, *invert_pose(R_OS, P_OS))
    raw_si = weight_s + OFFSET
    raw = raw_si.copy()
    raw[:, :3] *= 1e3  # N -> mN
    raw[:, 3:] *= 1e3  # N*m -> N*mm
    return t, raw, orient.as_quat()[:, [3, 0, 1, 2]], weight_o  # (w, x, y, z), the API's order


def _convert(gravity):
    t, raw, quat, _ = _rotating_mass_log()
    return ft_to_twc(
        raw,
        timestamps=t,
        force_unit="mN",
        torque_unit="N*mm",
        sensor_rotation=R_OS,
        sensor_translation=P_OS,
        bias_window=(0.0, 0.49),
        mass=MASS,
        com=COM,
        orientations=quat,
        gravity=gravity,
        task="spin",
    )


def test_gravity_removed_leaves_zero_for_a_rotating_mass_without_contact():
    twc = _convert("removed")
    np.testing.assert_allclose(twc.wrenches, 0.0, atol=1e-12)
    assert twc.metadata.gravity == "removed"
    assert twc.metadata.reference_point == tuple(COM)
    assert twc.metadata.sample_rate == pytest.approx(100.0)
    np.testing.assert_allclose(
        twc.metadata.history[-1]["bias"],
        np.r_[R_OS @ OFFSET[:3], R_OS @ OFFSET[3:] + np.cross(P_OS - COM, R_OS @ OFFSET[:3])],
        atol=1e-12,
    )


def test_gravity_kept_is_the_weight_about_the_com():
    twc = _convert("kept")
    _, _, quat, _ = _rotating_mass_log()
    expected = gravity_wrench(quat, MASS, COM)  # about the COM: zero torque
    np.testing.assert_allclose(twc.wrenches, expected, atol=1e-12)
    np.testing.assert_allclose(twc.torques, 0.0, atol=1e-12)
    assert twc.metadata.gravity == "included"


def test_naive_tare_without_a_mass_model_is_recorded():
    t, raw, _, weight_o = _rotating_mass_log()
    twc = ft_to_twc(
        raw,
        timestamps=t,
        force_unit="mN",
        torque_unit="N*mm",
        sensor_rotation=R_OS,
        sensor_translation=P_OS,
        bias_window=slice(0, 50),
    )
    assert twc.metadata.gravity == "tared"
    # The tare took away the weight at the still pose along with the offset.
    np.testing.assert_allclose(twc.wrenches, weight_o - weight_o[:50].mean(axis=0), atol=1e-12)


def test_contact_wrench_passes_through_sign_and_units():
    # A contact force of 1 lbf along the sensor's x at its origin, sensor = object frame.
    raw = np.array([[1.0, 0, 0, 0, 0, 0]])
    twc = ft_to_twc(raw, force_unit="lbf", torque_unit="lbf*in", reference_point=(0, 0, 0.1))
    np.testing.assert_allclose(
        twc.wrenches, [[4.4482216152605, 0, 0, 0, -0.1 * 4.4482216152605, 0]], atol=1e-12
    )
    flipped = ft_to_twc(raw, sensor_sign=-1)
    np.testing.assert_allclose(flipped.wrenches, -raw)


def test_read_ft_log_and_bad_logs(tmp_path):
    path = tmp_path / "log.csv"
    path.write_text(
        "t,fx,fy,fz,tx,ty,tz,qx,qy,qz,qw\n0,1,2,3,4,5,6,0,0,0,1\n0.01,1,2,3,4,5,6,0,0,0,1\n"
    )
    log = read_ft_log(path)
    assert log["wrenches"].shape == (2, 6) and log["orientations"].shape == (2, 4)
    bad = tmp_path / "bad.csv"
    for text, match in [
        ("t,fx,fy,fz,tx,ty,tz,qx,qy,qz\n0,1,2,3,4,5,6,0,0,0\n", "but no qw"),
        ("t,fx,fy,fz,tx,ty,tz\n0,1,2,3,4,5,6\n0.01,1,2,x,4,5,6\n", "line 3: column 'fz'"),
        ("t,fx,fy,tx,ty,tz\n0,1,2,4,5,6\n", r"line 1: no column for fz"),
    ]:
        bad.write_text(text)
        before = hashlib.sha256(bad.read_bytes()).hexdigest()
        with pytest.raises(ValueError, match=match):
            read_ft_log(bad)
        assert hashlib.sha256(bad.read_bytes()).hexdigest() == before


def test_ft_bad_arguments():
    raw = np.zeros((5, 6))
    with pytest.raises(ValueError, match="sensor_rotation: expected a rotation"):
        ft_to_twc(raw, sensor_rotation=np.diag([1.0, -1.0, 1.0]))
    with pytest.raises(ValueError, match="gravity: 'removed' needs mass"):
        ft_to_twc(raw, gravity="removed")
    with pytest.raises(ValueError, match="needs com and orientations"):
        ft_to_twc(raw, mass=1.0)
    with pytest.raises(ValueError, match="bias_window: expected at least one sample"):
        ft_to_twc(raw, timestamps=np.arange(5.0), bias_window=(10.0, 11.0))
    with pytest.raises(ValueError, match="needs timestamps"):
        ft_to_twc(raw, bias_window=(0.0, 1.0))
    with pytest.raises(ValueError, match="force_unit"):
        ft_to_twc(raw, force_unit="kp*s")
    with pytest.raises(ValueError, match="gravity: expected 'kept' or 'removed'"):
        ft_to_twc(raw, gravity="half")
