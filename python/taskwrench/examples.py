"""Built-in example data: a pencil, two grasps on it, and a modelled writing task.

The writing task follows the paper's description of Fig. 10 (section 3.1): the environment
pushes on the pencil tip with pressure along +z and friction biased to +y, and the largest force
magnitude is 2.6 N (so k0 = 2.6 with the Barrett hand's f_max = 20 N). It is a *model* built from
that description, seeded, until recorded demonstrations replace it.

Frame: the pencil's axis is z, its centre of mass at the origin, its tip at z = -PENCIL_LENGTH/2.
"""

from __future__ import annotations

import numpy as np

from taskwrench import _core

__all__ = [
    "PENCIL_LENGTH",
    "PENCIL_RADIUS",
    "pencil_pinch",
    "pencil_writing_disturbances",
]

PENCIL_LENGTH = 0.175  # m (FACTS.md: 175 to 190 mm)
PENCIL_RADIUS = 0.0035  # m (about 7 mm across)
TIP = np.array([0.0, 0.0, -PENCIL_LENGTH / 2])


def pencil_writing_disturbances(n: int = 2000, seed: int = 0, f_peak: float = 2.6) -> np.ndarray:
    """Disturbances of a writing task at the pencil tip, (n, 6), N and N*m about the COM.

    Pressure (+z) follows a skewed stroke profile, friction opposes the stroke (mostly +y, some
    -y on return strokes), lateral friction (x) is small; the contact point jitters over the
    cone tip. Forces are scaled so the largest magnitude is ``f_peak``.
    """
    if n < 1:
        raise ValueError(f"n: expected an integer >= 1, got {n}")
    rng = np.random.default_rng(seed)
    pressure = rng.gamma(shape=3.0, scale=1.0, size=n)
    direction = np.where(rng.random(n) < 0.85, 1.0, -0.4)  # strokes mostly one way
    friction_y = pressure * rng.uniform(0.2, 0.6, size=n) * direction
    friction_x = pressure * 0.12 * rng.standard_normal(n)
    forces = np.column_stack([friction_x, friction_y, pressure])
    forces *= f_peak / np.linalg.norm(forces, axis=1).max()
    points = TIP + rng.normal(scale=[3e-4, 3e-4, 2e-4], size=(n, 3))
    torques = np.cross(points, forces)
    return np.column_stack([forces, torques])


def pencil_pinch(z: float, friction: float = 1.0, fingers: int = 3) -> _core.Contacts:
    """A pinch of ``fingers`` contacts evenly around the pencil at height ``z`` (m).

    Contacts are staggered by 4 mm along the axis, the way a Barrett hand's fingers sit, so the
    grasp can resist torques about the radial axes.
    """
    angles = 2 * np.pi * np.arange(fingers) / fingers
    radial = np.column_stack([np.cos(angles), np.sin(angles), np.zeros(fingers)])
    heights = z + 0.004 * (np.arange(fingers) - (fingers - 1) / 2)
    points = PENCIL_RADIUS * radial + np.column_stack([np.zeros((fingers, 2)), heights])
    return _core.Contacts(points, -radial, friction)
