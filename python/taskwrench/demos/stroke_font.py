"""A single-stroke handwriting font for the pencil-writing demonstrations.

Letters are polylines on a unit grid (x-height 0.55, ascender 1), written pen down; the letters
of a word are joined (cursive), words are separated by a lift.
"""

from __future__ import annotations

import numpy as np

__all__ = ["GLYPHS", "WORDS", "resample_polyline", "word_polyline"]


def _arc(cx, cy, rx, ry, a0, a1, n=10):
    a = np.radians(np.linspace(a0, a1, n))
    return np.column_stack([cx + rx * np.cos(a), cy + ry * np.sin(a)])


# Each letter: (polyline on the unit grid, advance width).
GLYPHS = {
    "o": (_arc(0.25, 0.275, 0.25, 0.275, 90, 450, 16), 0.5),
    "a": (
        np.vstack([_arc(0.25, 0.275, 0.25, 0.275, 30, 390, 14), [[0.5, 0.55], [0.5, 0.0]]]),
        0.55,
    ),
    "c": (_arc(0.25, 0.275, 0.25, 0.275, 60, 300, 12), 0.45),
    "e": (
        np.vstack([[[0.02, 0.28], [0.5, 0.28]], _arc(0.26, 0.275, 0.24, 0.275, 0, 320, 14)]),
        0.5,
    ),
    "i": (np.array([[0.05, 0.55], [0.05, 0.0]]), 0.15),
    "l": (np.array([[0.05, 0.0], [0.1, 1.0], [0.05, 0.0]]), 0.2),
    "t": (np.array([[0.15, 0.9], [0.15, 0.0], [0.15, 0.55], [0.0, 0.55], [0.35, 0.55]]), 0.4),
    "n": (
        np.vstack(
            [[[0.0, 0.0], [0.0, 0.55]], _arc(0.22, 0.35, 0.22, 0.2, 180, 0, 8), [[0.44, 0.0]]]
        ),
        0.5,
    ),
    "u": (
        np.vstack(
            [
                [[0.0, 0.55], [0.0, 0.2]],
                _arc(0.22, 0.2, 0.22, 0.2, 180, 360, 8),
                [[0.44, 0.55], [0.44, 0.0]],
            ]
        ),
        0.5,
    ),
    "s": (
        np.array([[0.45, 0.5], [0.1, 0.52], [0.03, 0.38], [0.42, 0.2], [0.38, 0.03], [0.0, 0.05]]),
        0.5,
    ),
    "w": (np.array([[0.0, 0.55], [0.15, 0.0], [0.3, 0.4], [0.45, 0.0], [0.6, 0.55]]), 0.65),
}
WORDS = (
    "neat",
    "lion",
    "case",
    "wait",
    "sun",
    "coin",
    "tile",
    "snow",
    "cute",
    "stew",
    "one",
    "it",
    "sail",
    "ounce",
    "toast",
)


def word_polyline(word: str, height: float, slant: float) -> np.ndarray:
    """The polyline (n, 2) of a word in this font, ``height`` per unit of the grid (m), letters
    sheared by ``slant`` (x += slant y)."""
    pts, x = [], 0.0
    for ch in word:
        g, w = GLYPHS[ch]
        q = g.copy()
        q[:, 0] += x + slant * q[:, 1]
        pts.append(q)
        x += w + 0.12
    return np.vstack(pts) * height


def resample_polyline(poly: np.ndarray, spacing: float) -> np.ndarray:
    """Points evenly spaced along a polyline (n, d), about ``spacing`` apart (at least 2)."""
    seg = np.linalg.norm(np.diff(poly, axis=0), axis=1)
    s = np.concatenate([[0], np.cumsum(seg)])
    n = max(int(s[-1] / spacing), 2)
    u = np.linspace(0, s[-1], n)
    return np.column_stack([np.interp(u, s, poly[:, k]) for k in range(poly.shape[1])])
