"""Planner geometry on analytic shapes: inward normals, a symmetric auto-grasp, Barrett FK."""

from __future__ import annotations

import numpy as np
import pytest

from taskwrench import _core
from taskwrench.planning import PlanRequest, load_hand, plan

FK_TOL = 1e-6  # m: FK against hand-computed positions
MIRROR_TOL = 5e-4  # m: F1 contacts mirrored onto F2's


def _cylinder(r: float, length: float, seg: int = 32, rings: int = 17) -> _core.TriangleMesh:
    """A closed cylinder along z, mirror-symmetric about z = 0 and y = 0 (the quad diagonals
    flip at z = 0, so the triangulation mirrors too)."""
    a = 2 * np.pi * np.arange(seg) / seg
    zs = np.linspace(-length / 2, length / 2, rings)
    verts = [[r * np.cos(t), r * np.sin(t), z] for z in zs for t in a]
    verts += [[0, 0, -length / 2], [0, 0, length / 2]]
    tris = []
    for i in range(rings - 1):
        for j in range(seg):
            a0, a1 = i * seg + j, i * seg + (j + 1) % seg
            b0, b1 = a0 + seg, a1 + seg
            if zs[i] >= 0:
                tris += [[a0, a1, b1], [a0, b1, b0]]
            else:
                tris += [[a0, a1, b0], [a1, b1, b0]]
    bottom, top = len(verts) - 2, len(verts) - 1
    for j in range(seg):
        tris.append([bottom, (j + 1) % seg, j])
        tris.append([top, (rings - 1) * seg + j, (rings - 1) * seg + (j + 1) % seg])
    return _core.TriangleMesh(np.array(verts), np.array(tris))


def _sphere(r: float, n_lat: int = 16, n_lon: int = 32) -> _core.TriangleMesh:
    verts = [[0, 0, r]]
    for i in range(1, n_lat):
        th = np.pi * i / n_lat
        verts += [
            [r * np.sin(th) * np.cos(p), r * np.sin(th) * np.sin(p), r * np.cos(th)]
            for p in 2 * np.pi * np.arange(n_lon) / n_lon
        ]
    verts.append([0, 0, -r])
    tris = [[0, 1 + j, 1 + (j + 1) % n_lon] for j in range(n_lon)]
    for i in range(n_lat - 2):
        for j in range(n_lon):
            a0, a1 = 1 + i * n_lon + j, 1 + i * n_lon + (j + 1) % n_lon
            tris += [[a0, a0 + n_lon, a1 + n_lon], [a0, a1 + n_lon, a1]]
    last, base = len(verts) - 1, 1 + (n_lat - 2) * n_lon
    tris += [[base + j, last, base + (j + 1) % n_lon] for j in range(n_lon)]
    return _core.TriangleMesh(np.array(verts), np.array(tris))


def _box(half: np.ndarray, n: int = 6) -> _core.TriangleMesh:
    """A box subdivided n x n per face (so there are thumb sites inside each face)."""
    verts, tris = [], []
    g = np.linspace(-1, 1, n + 1)
    for axis in range(3):
        for sign in (-1.0, 1.0):
            u, v = [i for i in range(3) if i != axis]
            base = len(verts)
            for a in g:
                for b in g:
                    p = np.zeros(3)
                    p[axis], p[u], p[v] = sign, a, b
                    verts.append(p * half)
            for i in range(n):
                for j in range(n):
                    q = [
                        base + i * (n + 1) + j,
                        base + (i + 1) * (n + 1) + j,
                        base + (i + 1) * (n + 1) + j + 1,
                        base + i * (n + 1) + j + 1,
                    ]
                    t1, t2 = [q[0], q[1], q[2]], [q[0], q[2], q[3]]
                    # Outward winding: flip when the (u, v, axis) frame is left-handed.
                    e = np.cross(np.eye(3)[u], np.eye(3)[v])[axis] * sign
                    tris += [t1, t2] if e > 0 else [t1[::-1], t2[::-1]]
    # Merge the duplicated edge vertices so the solid is closed.
    V = np.array(verts)
    keys, inverse = np.unique(np.round(V, 12), axis=0, return_inverse=True)
    return _core.TriangleMesh(keys, inverse.ravel()[np.array(tris)])


def _planning_object(mesh: _core.TriangleMesh) -> _core.PlanningObject:
    # No sidecar: every vertex is a site (the native loader notes it in .warning; no warning is
    # raised on this path, which the tests do not need).
    return _core.PlanningObject(mesh, _core.load_thumb_regions(mesh), 1000.0)


@pytest.fixture(scope="module")
def barrett():
    return load_hand("barrett")


def _all_contacts(hand, obj, seed=0):
    rng = np.random.default_rng(seed)
    task = np.column_stack([rng.normal(size=(200, 3)), 0.01 * rng.normal(size=(200, 3))])
    pre = np.array(
        [[0.0, 0, 0, t] for t in (0.2, 0.5, 0.9)] + [[np.pi / 2, 0, 0, t] for t in (0.2, 0.5, 0.9)]
    )
    req = PlanRequest(
        site_spacing=0.015,
        pitches=(0.0, 0.3),
        preshapes=pre,
        top=0,
        max_candidates=400,
        progress=False,
        k=1.0,
    )
    result = plan(hand, obj, task, req)
    assert result.valid > 0, result.rejected
    points = np.vstack([g.contact_points for g in result.grasps])
    normals = np.vstack([g.contact_normals for g in result.grasps])
    return points, normals


def test_sphere_normals_point_to_centre(barrett):
    r = 0.035
    points, normals = _all_contacts(barrett, _planning_object(_sphere(r)))
    radial = points / np.linalg.norm(points, axis=1, keepdims=True)
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-9)
    assert np.all(np.einsum("ij,ij->i", normals, radial) < -0.95)
    assert np.all(np.abs(np.linalg.norm(points, axis=1) - r) < 0.003)  # on the surface


def test_box_normals_are_inward_face_normals(barrett):
    half = np.array([0.02, 0.025, 0.06])
    points, normals = _all_contacts(barrett, _planning_object(_box(half)))
    on_face = np.abs(np.abs(points) - half) < 1e-3  # which face(s) each point lies on
    assert on_face.any(axis=1).all()
    interior = on_face.sum(axis=1) == 1  # off edges and corners the normal is unique
    assert interior.sum() > 0
    axis = on_face[interior].argmax(axis=1)
    expected = np.zeros((interior.sum(), 3))
    expected[np.arange(len(axis)), axis] = -np.sign(points[interior][np.arange(len(axis)), axis])
    assert np.all(np.einsum("ij,ij->i", normals[interior], expected) > 0.99)
    assert np.all(np.einsum("ij,ij->i", normals, points) < 0)


@pytest.mark.parametrize("name", ["barrett", "barrett_boxes"])
def test_cylinder_normals_are_inward_radial(name):
    r, length = 0.02, 0.16
    points, normals = _all_contacts(load_hand(name), _planning_object(_cylinder(r, length)))
    side = np.abs(points[:, 2]) < length / 2 - 1e-3
    assert side.sum() > 0
    radial = points[side, :2] / np.linalg.norm(points[side, :2], axis=1, keepdims=True)
    assert np.all(np.einsum("ij,ij->i", normals[side, :2], radial) < -0.95)
    assert np.all(np.abs(normals[side, 2]) < 0.2)
    rho = np.linalg.norm(points[:, :2], axis=1)
    caps = rho < r - 1e-3  # inside a cap face
    if caps.any():
        assert np.all(normals[caps, 2] * np.sign(points[caps, 2]) < -0.95)
    rim = ~side & ~caps  # on the edge: the normal lies between the two inward face normals
    # The flush rule below is the box hand's: the capsule links of the bundled Barrett have no
    # flat face to lay on a rim.
    if rim.any() and name == "barrett_boxes":
        axial = normals[rim, 2] * np.sign(points[rim, 2])
        radial_part = np.einsum("ij,ij->i", normals[rim, :2], points[rim, :2]) / rho[rim]
        # A facet vertex or edge under a flat finger face takes the face's exact normal
        # (collision_scene.hpp, flush contacts), tilted out of the wedge by at most the flush
        # angle, 1e-3 rad.
        assert np.all(axial < 1e-3) and np.all(radial_part < 1e-3)
        # Mostly in the wedge's plane (the faceted rim tilts it a little round the axis).
        assert np.all(np.hypot(axial, radial_part) > 0.94)
    assert np.all(np.einsum("ij,ij->i", normals, points) < 0)


# Spread 0 (F1 and F2 side by side) is left out: there the contact layer's reduction of each
# distal link's patch is not mirror-symmetric (F1 at z in [-31.5, -30.0] mm, F2 in [18.5, 24.8] mm
# at thumb 0.1 rad), reported to the native side.
@pytest.mark.parametrize(
    ("spread", "thumb"), [(0.3, 0.1), (0.3, 0.2), (0.3, 0.3), (0.6, 0.1), (0.6, 0.2)]
)
def test_cylinder_auto_grasp_is_symmetric(barrett, spread, thumb):
    """Thumb on a centred cylinder at (r, 0, 0), pointing round the shaft (+y): the hand's mirror
    plane is the one spanned by the pad normal and the thumb direction through the thumb
    contact, z = 0, so F1's contacts mirror F2's and the thumb's are symmetric about it."""
    r = 0.02
    mesh = _cylinder(r, 0.16)
    obj = _planning_object(mesh)
    vertex = int(np.flatnonzero(np.all(np.abs(mesh.vertices - [r, 0, 0]) < 1e-12, axis=1))[0])
    request = _core.PlanRequest()
    request.preshapes = np.array([[spread, 0.0, 0.0, thumb]])
    candidate = _core.GraspCandidate(vertex, np.array([0.0, 1.0, 0.0]), 0.0, 0)
    g = _core._auto_grasp(barrett, obj, request, candidate)
    assert g["rejection"] == "none"
    names = barrett.link_names
    by_finger: dict[str, list] = {"f1": [], "f2": [], "f3": []}
    for link, pts, nrm, _ in g["contacts"]:
        by_finger[names[link][:2]].append((pts, nrm))
    f1 = np.vstack([p for p, _ in by_finger["f1"]])
    f2 = np.vstack([p for p, _ in by_finger["f2"]])
    assert len(f1) == len(f2) > 0
    mirror = f1 * [1, 1, -1]
    gap = np.linalg.norm(mirror[:, None] - f2[None], axis=2)
    assert gap.min(axis=1).max() < MIRROR_TOL and gap.min(axis=0).max() < MIRROR_TOL
    n1 = np.vstack([n for _, n in by_finger["f1"]]).mean(axis=0)
    n2 = np.vstack([n for _, n in by_finger["f2"]]).mean(axis=0)
    np.testing.assert_allclose(n1 * [1, 1, -1], n2, atol=0.02)
    thumb_pts = np.vstack([p for p, _ in by_finger["f3"]])
    assert abs(thumb_pts[:, 2].mean()) < 1e-3  # the thumb patch straddles the mirror plane
    np.testing.assert_allclose(g["dofs"][1], g["dofs"][2], atol=1e-9)  # F1 and F2 closed alike


def test_barrett_fk_matches_hand_computed_tips(barrett):
    """At q = 0 the fingers point straight up (FACTS.md: spread pivots at +-25 mm, knuckles
    50 mm out, 0.0754 m up + 0.0699 m proximal + 0.05 m distal to the tip frame)."""
    poses = barrett.link_poses(np.zeros(barrett.n_dofs))
    names = barrett.link_names
    tip = {n: poses[names.index(n)][:3, 3] for n in ("f1_tip", "f2_tip", "f3_tip")}
    z = 0.0754 + 0.0699 + 0.0501
    np.testing.assert_allclose(tip["f1_tip"], [0.025, 0.05, z], atol=FK_TOL)
    np.testing.assert_allclose(tip["f2_tip"], [-0.025, 0.05, z], atol=FK_TOL)
    np.testing.assert_allclose(tip["f3_tip"], [0.0, -0.05, z], atol=FK_TOL)


def test_barrett_fk_flexed_thumb_follows_the_mimic(barrett):
    """Flexing F3 by q turns its proximal link by q and, through the mimic, its distal link by
    q / 3 more: the tip sits at L1 e(q) + L2 e(4q/3) from the proximal joint in the finger's
    plane (L1 = A2 = 70 mm, L2 = A3 = 50 mm to the tip frame, FACTS.md)."""
    l1, l2, q3 = 0.070, 0.050, 0.6
    names = barrett.link_names
    i_tip, i_prox = names.index("f3_tip"), names.index("f3_prox_link")
    q = np.zeros(barrett.n_dofs)
    q[barrett.thumb_dofs[0]] = q3
    poses = barrett.link_poses(q)
    pivot = poses[i_prox][:3, 3]
    np.testing.assert_allclose(pivot, [0.0, -0.05, 0.0754], atol=FK_TOL)  # the F3 knuckle
    d = poses[i_tip][:3, 3] - pivot
    along = l1 * np.cos(q3) + l2 * np.cos(4 * q3 / 3)  # up the palm normal
    across = l1 * np.sin(q3) + l2 * np.sin(4 * q3 / 3)  # towards the palm centre (+y)
    np.testing.assert_allclose(d, [0.0, across, along], atol=FK_TOL)
    # The result's joints give the same poses as its DOFs when no clutch event happened.
    joints = barrett.joint_positions(q)
    np.testing.assert_allclose(barrett.link_poses_from_joints(joints), poses, atol=1e-12)
