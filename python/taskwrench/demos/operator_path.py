"""Operator paths: the knots a scripted demonstration's hand follows, and their trajectory.

A path accumulates (time, contact point, pressing depth, rotation) knots segment by segment
(minimum-jerk moves, pauses, explicit knots); :func:`path_trajectory` turns it into the tool's
object-frame :class:`~taskwrench.demos.trajectory.Trajectory`, pushing the contact point
``depth`` behind the surface and adding slow tremor from the caller's random stream.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from taskwrench.demos.trajectory import Trajectory, smooth_noise

__all__ = ["KNOT_RATE", "OperatorPath", "ease", "path_trajectory", "place", "time_warp"]

KNOT_RATE = 200.0  # Hz: operator knots (the recorder interpolates between them)


def place(R: Rotation, local: np.ndarray, world: np.ndarray) -> np.ndarray:
    """Object-frame origin that puts the object point ``local`` (N, 3) at ``world`` (N, 3)."""
    return world - R.apply(local)


def time_warp(rng: np.random.Generator, duration: float, spread: float = 0.25) -> np.ndarray:
    """Knot times of a segment whose speed wanders by about +-spread (a monotone time warp)."""
    n = max(int(round(duration * KNOT_RATE)), 2)
    s = np.linspace(0.0, 1.0, n)
    rate = 1.0 + spread * smooth_noise(rng, s * duration, 1.0, 1.5)[:, 0]
    rate = np.clip(rate, 0.4, None)
    u = np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(s))])
    return u / u[-1]


def ease(s: np.ndarray) -> np.ndarray:
    """Smooth 0 -> 1 (zero velocity at both ends), like a hand's minimum-jerk reach."""
    return s**3 * (10 - 15 * s + 6 * s**2)


class OperatorPath:
    """Accumulates segments of (time, tip point, depth, rotation) knots."""

    def __init__(self, point, rotation: Rotation, depth: float = -0.005):
        self.t = [0.0]
        self.p = [np.asarray(point, float)]
        self.d = [depth]
        self.r = [rotation]

    def move(
        self, duration, point=None, depth=None, rotation: Rotation | None = None, profile=None
    ):
        """Go to a new point/depth/rotation over ``duration`` s (minimum-jerk by default)."""
        n = max(int(round(duration * KNOT_RATE)), 2)
        s = np.linspace(0, 1, n)[1:]
        w = ease(s) if profile is None else profile(s)
        p0, d0, r0 = self.p[-1], self.d[-1], self.r[-1]
        p1 = p0 if point is None else np.asarray(point, float)
        d1 = d0 if depth is None else depth
        r1 = r0 if rotation is None else rotation
        slerp = Slerp([0, 1], Rotation.concatenate([r0, r1]))
        t0 = self.t[-1]
        for si, wi in zip(s, w):
            self.t.append(t0 + si * duration)
            self.p.append(p0 + wi * (p1 - p0))
            self.d.append(d0 + wi * (d1 - d0))
            self.r.append(slerp([wi])[0])
        return self

    def pause(self, duration):
        return self.move(duration)

    def follow(self, times, points, depths=None, rotations=None):
        """Append explicit knots (times relative to now)."""
        t0 = self.t[-1]
        for i in range(len(times)):
            self.t.append(t0 + float(times[i]))
            self.p.append(np.asarray(points[i], float))
            self.d.append(self.d[-1] if depths is None else float(depths[i]))
            self.r.append(self.r[-1] if rotations is None else rotations[i])
        return self

    def arrays(self):
        return (np.array(self.t), np.array(self.p), np.array(self.d), Rotation.concatenate(self.r))


def path_trajectory(
    path: OperatorPath,
    local_contact,
    rng,
    *,
    noise_m=0.0003,
    noise_rad=0.01,
    pressure_noise=0.12,
    down=(0.0, 0.0, 1.0),
) -> Trajectory:
    """Operator trajectory that puts the tool's ``local_contact`` point at the path point pushed
    ``depth`` behind the surface (along -down), with slow tremor added."""
    t, p, d, R = path.arrays()
    # Pressure variation: the pressing depth breathes by about +-pressure_noise (relative).
    wobble = 1.0 + pressure_noise * smooth_noise(rng, t, 1.0, 2.0)[:, 0]
    d = np.where(d > 0, d * np.clip(wobble, 0.3, None), d)
    target = p - np.outer(d, down) + smooth_noise(rng, t, noise_m, 3.0, 3)
    tremor = Rotation.from_rotvec(smooth_noise(rng, t, noise_rad, 2.0, 3))
    R = tremor * R
    origin = place(R, np.tile(local_contact, (len(t), 1)), target)
    return Trajectory.from_rotations(t, origin, R)
