"""The core API target: seeded calls with one argument (sometimes two) replaced by an odd value.

A call must return or raise ValueError or TypeError naming the argument; anything else (a crash,
a hang, another exception) is a finding.
"""

from __future__ import annotations

import random
from collections.abc import Callable
from typing import Any

import numpy as np


def odd_values(rng: random.Random) -> list[Any]:
    nan, inf = float("nan"), float("inf")
    return [
        None,
        "1",
        b"1",
        "L1\x00",
        True,
        0,
        -1,
        2**31,
        2**32,
        2**63,
        10**400,
        -(2**63) - 1,
        nan,
        inf,
        -inf,
        1e308,
        -1e308,
        1e-320,
        0.0,
        -0.0,
        3.5,
        complex(1, 2),
        [],
        [[]],
        {},
        object(),
        np.array(["a", "b"]),
        np.zeros((0, 3)),
        np.zeros((0, 6)),
        np.ones((2, 3, 4)),
        np.full((3, 3), nan),
        np.full((3, 3), 1e308),
        np.full((3, 6), 1e308),
        np.full(3, inf),
        np.int64(2**62),
        np.float32(1.5),
        np.ones((3, 3), dtype=np.int8),
        np.ones((4, 6)),
        [[1, 2], [3]],
        np.array([1e308] * 3),
        np.eye(6) * 1e308,
        np.ones((rng.randrange(1, 5), 6)),
    ]


def _contacts_args(rng: random.Random) -> dict[str, Any]:
    n = rng.randrange(1, 7)
    d = np.array([[rng.gauss(0, 1) for _ in range(3)] for _ in range(n)])
    d /= np.linalg.norm(d, axis=1, keepdims=True) + 1e-12
    return {"points": 0.03 * d, "normals": -d, "friction": rng.choice((0.0, 0.3, 1.0))}


def _wrenches(rng: random.Random, n: int | None = None) -> np.ndarray:
    n = n or rng.randrange(1, 40)
    return np.array(
        [[rng.gauss(0, 1) * (1 if c < 3 else 0.03) for c in range(6)] for _ in range(n)]
    )


def build_call(rng: random.Random) -> tuple[str, Callable[[], Any]]:
    """A description and a thunk for one seeded API call."""
    from taskwrench import _core, evaluate_grasps

    odd = odd_values(rng)
    contacts_kw = _contacts_args(rng)
    good_contacts = _core.Contacts(**contacts_kw)
    w = _wrenches(rng)
    calls: dict[str, tuple[Callable[..., Any], dict[str, Any]]] = {
        "Contacts": (_core.Contacts, {**contacts_kw, "tangents": None}),
        "GraspWrenchSpace": (
            _core.GraspWrenchSpace,
            {
                "contacts": good_contacts,
                "center": (0.0, 0.0, 0.0),
                "torque_scale": None,
                "cone_edges": 8,
                "norm": rng.choice(("L1", "Linf")),
                "max_minkowski_points": 20000,
                "max_hull_points": 1024,
            },
        ),
        "Disturbances": (_core.Disturbances, {"wrenches": w, "weights": None}),
        "select_k": (_core.select_k, {"disturbances": w, "f_max": 20.0}),
        "primitive_wrenches": (
            _core.primitive_wrenches,
            {"contacts": good_contacts, "center": (0, 0, 0), "torque_scale": 0.05, "cone_edges": 8},
        ),
        "resolve_threads": (_core.resolve_threads, {"threads": 2}),
        "evaluate_grasps": (
            evaluate_grasps,
            {
                "contact_sets": [good_contacts] * rng.randrange(1, 4),
                "disturbances": w,
                "k": 1.0,
                "threads": 2,
                "cone_edges": 8,
            },
        ),
        "TriangleMesh": (
            _core.TriangleMesh,
            {"vertices": np.eye(3), "triangles": np.array([[0, 1, 2]]), "colors": None},
        ),
    }
    gws_methods = {
        "gauge": {"disturbances": w},
        "coverage": {"disturbances": w, "k": 1.0, "weights": None},
        "coverage_curve": {"disturbances": w, "ks": [0.5, 1.0], "weights": None},
        "k_m": {"disturbances": w},
        "km_ball": {"radius": 0.1},
        "km_ellipsoid": {"center": np.zeros(6), "shape": np.eye(6) * 0.01},
        "km_polytope": {"vertices": _wrenches(rng, 8)},
    }
    names = list(calls) + [f"GraspWrenchSpace.{m}" for m in gws_methods]
    name = rng.choice(names)
    if name.startswith("GraspWrenchSpace."):
        method = name.split(".", 1)[1]
        gws = _core.GraspWrenchSpace(good_contacts)
        fn, kwargs = getattr(gws, method), dict(gws_methods[method])
    else:
        fn, kwargs = calls[name][0], dict(calls[name][1])
    keys = list(kwargs)
    changed = []
    for _ in range(rng.choice((0, 1, 1, 1, 2))):
        key = rng.choice(keys)
        kwargs[key] = rng.choice(odd)
        changed.append(key)
    if rng.random() < 0.1 and "weights" in kwargs:  # the overflow-normalisation class
        kwargs["weights"] = np.full(len(w), 1e308)
    desc = f"{name}({', '.join(f'{k}={_short(kwargs[k])}' for k in keys)}) changed={changed}"
    return desc, lambda: fn(**kwargs)


def _short(v: Any) -> str:
    if isinstance(v, np.ndarray):
        return f"array{v.shape}:{v.dtype}"
    text = repr(v)
    return text if len(text) < 40 else text[:37] + "..."
