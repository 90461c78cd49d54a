"""Frames, units and the non-contact wrench: identities and analytic cases."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from taskwrench.twc import (
    STANDARD_GRAVITY,
    angular_velocity_from_orientations,
    check_rotation,
    convert_units,
    gravity_wrench,
    invert_pose,
    noncontact_wrench,
    shift_reference,
    transform_wrenches,
)

ATOL = 1e-12


def _random_pose(seed):
    rng = np.random.default_rng(seed)
    return Rotation.random(random_state=seed).as_matrix(), rng.normal(size=3)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_frame_there_and_back_is_identity(seed):
    w = np.random.default_rng(seed + 10).normal(size=(25, 6))
    R, p = _random_pose(seed)
    there = transform_wrenches(w, R, p)
    back = transform_wrenches(there, *invert_pose(R, p))
    np.testing.assert_allclose(back, w, rtol=0, atol=ATOL)


def test_adjoint_moves_a_pure_force_to_the_right_torque():
    # A force of 2 N along A's x, acting at A's origin; A sits at p = (0, 0.5, 0) in B, turned
    # 90 degrees about z, so the force points along B's y and has no lever about B's z but
    # p x f = (0, 0.5, 0) x (0, 2, 0) = 0; put A at (0.3, 0, 0) instead: torque 0.3 * 2 about z.
    Rz = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    w = np.array([[2.0, 0, 0, 0, 0, 0]])
    out = transform_wrenches(w, Rz, (0.3, 0.0, 0.0))
    np.testing.assert_allclose(out, [[0, 2.0, 0, 0, 0, 0.6]], atol=ATOL)
    out = transform_wrenches(w, np.eye(3), (0.0, 0.0, 0.1))  # lever along z, force along x
    np.testing.assert_allclose(out, [[2.0, 0, 0, 0, 0.2, 0]], atol=ATOL)


def test_transform_per_sample_rotations_matches_loop():
    w = np.random.default_rng(3).normal(size=(6, 6))
    Rs = Rotation.random(6, random_state=4).as_matrix()
    stacked = transform_wrenches(w, Rs, (0.1, 0.2, 0.3))
    for i in range(6):
        np.testing.assert_allclose(
            stacked[i], transform_wrenches(w[i : i + 1], Rs[i], (0.1, 0.2, 0.3))[0], atol=ATOL
        )


def test_shift_reference_there_and_back_and_known_value():
    w = np.array([[0, 0, -1.0, 0, 0, 0]])  # 1 N down, no torque about the origin
    out = shift_reference(w, (0, 0, 0), (0.2, 0, 0))
    # about (0.2, 0, 0) the force at the origin has lever (-0.2, 0, 0): (-0.2,0,0) x (0,0,-1)
    np.testing.assert_allclose(out, [[0, 0, -1.0, 0, -0.2, 0]], atol=ATOL)
    np.testing.assert_allclose(shift_reference(out, (0.2, 0, 0), (0, 0, 0)), w, atol=ATOL)


@pytest.mark.parametrize(
    "matrix, match",
    [
        (np.diag([1.0, 1.0, -1.0]), r"det R = -1"),
        (np.eye(3) * 1.1, "rotation"),
        (np.eye(2), r"shape \(3, 3\)"),
        (np.full((3, 3), np.nan), "finite"),
        ([[1, 0.1, 0], [0, 1, 0], [0, 0, 1]], "R\\^T R = I"),
    ],
)
def test_not_a_rotation_is_refused(matrix, match):
    with pytest.raises(ValueError, match=match):
        check_rotation(matrix)
    with pytest.raises(ValueError, match="rotation"):
        transform_wrenches(np.zeros((1, 6)), matrix)


def test_units_convert_to_si():
    w = np.ones((1, 6))
    np.testing.assert_allclose(
        convert_units(w, "lbf", "lbf*in"),
        [[4.4482216152605] * 3 + [4.4482216152605 * 0.0254] * 3],
        rtol=1e-15,
    )
    np.testing.assert_allclose(convert_units(w, "mN", "N*mm"), [[1e-3] * 6], rtol=1e-15)
    np.testing.assert_allclose(convert_units(w, "N", "Nm"), w)
    with pytest.raises(
        ValueError, match="force_unit: expected one of N, mN, kN, lbf, kgf, got 'MN'"
    ):
        convert_units(w, "MN")
    with pytest.raises(ValueError, match="torque_unit"):
        convert_units(w, "N", "N*cm")


def test_gravity_wrench_known_orientations():
    m, com = 0.5, np.array([0.0, 0.0, 0.1])
    # identity: weight along -z of the object; turned upside down (180 deg about x): along +z.
    flip = Rotation.from_euler("x", 180, degrees=True).as_matrix()
    w = gravity_wrench(np.stack([np.eye(3), flip]), m, com)
    np.testing.assert_allclose(w[0], [0, 0, -m * STANDARD_GRAVITY, 0, 0, 0], atol=ATOL)
    np.testing.assert_allclose(w[1], [0, 0, m * STANDARD_GRAVITY, 0, 0, 0], atol=ATOL)
    # About the origin, a COM lying on its side (object x up) gives torque com x f.
    side = Rotation.from_euler("y", -90, degrees=True).as_matrix()  # object x -> world z
    w = gravity_wrench(side[None], m, com, reference_point=(0, 0, 0))
    f = side.T @ [0, 0, -m * STANDARD_GRAVITY]
    np.testing.assert_allclose(w[0], np.r_[f, np.cross(com, f)], atol=1e-12)


def test_free_fall_has_no_noncontact_wrench():
    # A body in free fall feels no net non-contact disturbance: m g - m a = 0.
    R = Rotation.random(20, random_state=5).as_matrix()
    a = np.tile([0.0, 0.0, -STANDARD_GRAVITY], (20, 1))
    w = noncontact_wrench(R, 2.0, accelerations=a)
    np.testing.assert_allclose(w, 0.0, atol=1e-12)


def test_inertial_force_from_a_quadratic_path_is_exact():
    t = np.sort(np.random.default_rng(6).uniform(0, 2, 40))
    a_world = np.array([0.3, -1.2, 2.0])
    x = 0.5 * t[:, None] ** 2 * a_world + t[:, None] * [1.0, 0, 0]
    R = np.tile(np.eye(3), (40, 1, 1))
    w = noncontact_wrench(R, 1.5, timestamps=t, positions=x)
    expected = 1.5 * (np.array([0, 0, -STANDARD_GRAVITY]) - a_world)
    np.testing.assert_allclose(w[:, :3], np.tile(expected, (40, 1)), atol=1e-9)
    np.testing.assert_allclose(w[:, 3:], 0.0, atol=1e-12)


def test_rotational_term_of_a_steady_spin():
    # Steady body rate omega about a non-principal axis: alpha = 0, the torque needed is
    # omega x I omega, so the disturbance is its opposite.
    inertia = np.diag([1e-3, 2e-3, 4e-3])
    omega = np.array([1.0, 0.0, 2.0])
    t = np.linspace(0, 1, 101)
    R = Rotation.from_rotvec(t[:, None] * omega).as_matrix()  # R(t) = exp(t [omega]), body rate
    np.testing.assert_allclose(
        angular_velocity_from_orientations(R, t), np.tile(omega, (101, 1)), atol=1e-9
    )
    w = noncontact_wrench(R, 0.2, timestamps=t, inertia=inertia, g=STANDARD_GRAVITY)
    expected = -np.cross(omega, inertia @ omega)
    np.testing.assert_allclose(w[:, 3:], np.tile(expected, (101, 1)), atol=1e-9)
    np.testing.assert_allclose(np.linalg.norm(w[:, :3], axis=1), 0.2 * STANDARD_GRAVITY)


def test_noncontact_bad_input():
    R = np.tile(np.eye(3), (3, 1, 1))
    with pytest.raises(ValueError, match="mass"):
        noncontact_wrench(R, -1.0)
    with pytest.raises(ValueError, match="timestamps"):
        noncontact_wrench(R, 1.0, positions=np.zeros((3, 3)))
    with pytest.raises(ValueError, match="inertia"):
        noncontact_wrench(R, 1.0, inertia=np.ones((2, 2)), angular_velocity=np.zeros((3, 3)))
    with pytest.raises(ValueError, match="unit quaternions"):
        noncontact_wrench(np.array([[0, 0, 0, 2.0]]), 1.0)
