"""The native requests of an execution from keyword options: one place that routes each option
to the C++ struct that owns it (``_core.ExecutionRequest`` for the protocol, ``_core.MujocoSettings``
for MuJoCo's scene, ``_core.Perturbation``), refusing unknown and misplaced ones by name. Every
default is the native struct's; every value check is its ``validate()``.
"""

from __future__ import annotations

from typing import Any

from taskwrench import _core

__all__ = ["BULLET_ONLY", "MUJOCO_OWN", "as_perturbation", "execution_request", "mujoco_requests"]


def _fields(native: Any) -> tuple[str, ...]:
    """The settable fields of a bound native request."""
    return tuple(n for n in dir(native) if not n.startswith("_") and n != "validate")


#: Options MuJoCo's scene has its own version of (``internal_step`` and ``solver_iterations`` are
#: MuJoCo's there, not Bullet's).
MUJOCO_OWN = _fields(_core.MujocoSettings())
#: ExecutionRequest fields only the Bullet backend uses.
BULLET_ONLY = ("object_margin", "link_contact_pieces", "split_impulse")
_PERTURBATION = ("translation", "rotation", "friction_scale")


def execution_request(
    options: dict[str, Any], reserved: tuple[str, ...] = ()
) -> _core.ExecutionRequest:
    """The native ExecutionRequest: its C++ defaults with ``options`` set by name (None keeps the
    default). ``reserved`` fields are refused here (the caller sets them from its own arguments).
    Not validated yet: the caller sets the rest, then calls ``validate()``."""
    req = _core.ExecutionRequest()
    known = [n for n in _fields(req) if n not in reserved]
    for name, value in options.items():
        if name not in known:
            raise ValueError(
                f"options: unknown field {name!r} (execution options: {', '.join(known)})"
            )
        if value is not None:
            setattr(req, name, value)
    return req


def mujoco_requests(
    options: dict[str, Any], reserved: tuple[str, ...] = ()
) -> tuple[_core.ExecutionRequest, _core.MujocoSettings]:
    """MuJoCo's two requests from one options dict: the scene's MujocoSettings (validated) and the
    protocol's ExecutionRequest (as :func:`execution_request` leaves it); Bullet-only options are
    refused by name."""
    settings = _core.MujocoSettings()
    rest = {}
    for name, value in options.items():
        if name in BULLET_ONLY:
            raise ValueError(
                f"{name}: a Bullet-only execution option; simulator='mujoco' does not take it"
            )
        if name in MUJOCO_OWN:
            if value is not None:
                setattr(settings, name, value)
        else:
            rest[name] = value
    settings.validate()
    return execution_request(rest, reserved), settings


def as_perturbation(doc: Any) -> _core.Perturbation:
    """A native Perturbation from one, from a dict (``translation`` (3,) m, ``rotation`` (3,) rad
    rotation vector about the COM, ``friction_scale``) or from None (no perturbation)."""
    if isinstance(doc, _core.Perturbation):
        return doc
    if doc is not None and not isinstance(doc, dict):
        raise ValueError(f"perturbation: expected a dict or a Perturbation, got {doc!r}")
    p = _core.Perturbation()
    for name, value in (doc or {}).items():
        if name not in _PERTURBATION:
            raise ValueError(f"perturbation: unknown field {name!r} ({', '.join(_PERTURBATION)})")
        setattr(p, name, value)
    p.validate()
    return p
