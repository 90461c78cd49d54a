"""Optional dependencies: one way to import them and one message when they are missing.

The core install (``pip install taskwrench``) plans, evaluates coverage, records Bullet
demonstrations and reads CSV/NPZ task wrench clusters. Features beyond that need an extra of the
package (``pyproject.toml``, ``[project.optional-dependencies]``):

=============== ==================================================================
extra           what needs it
=============== ==================================================================
``mujoco``      MJCF hands, the MuJoCo execution simulator (mujoco, coacd)
``rosbag``      reading ROS 1/2 bags (rosbags)
``sweep``       sweeps on Dask (dask[distributed], pyarrow, pandas, bokeh)
``interactive`` interactive 3-D grasp views (plotly)
=============== ==================================================================

A feature imports its optional modules through :func:`import_extra` (or checks them all with
:func:`require_extra`). When one is missing it raises :class:`MissingExtraError`, an
``ImportError`` whose message is one line naming the extra to install; the command line prints it
as ``taskwrench: error: ...`` and exits 2.
"""

from __future__ import annotations

import importlib
from types import ModuleType

__all__ = ["EXTRAS", "MissingExtraError", "import_extra", "require_extra"]

# The extras a feature may name, as pyproject.toml defines them.
EXTRAS = ("mujoco", "rosbag", "sweep", "interactive", "docs")


class MissingExtraError(ModuleNotFoundError):
    """An optional dependency is not installed; the message names the extra that brings it.

    Attributes
    ----------
    extra : str
        The extra of the package to install, e.g. ``"mujoco"``.
    name : str
        The module that could not be imported (``ModuleNotFoundError.name``).
    """

    def __init__(self, message: str, *, extra: str, name: str | None) -> None:
        super().__init__(message, name=name)
        self.extra = extra


def _check_extra(extra: str) -> None:
    if extra not in EXTRAS:
        raise ValueError(f"extra: expected one of {', '.join(EXTRAS)}, got {extra!r}")


def import_extra(module: str, extra: str, feature: str) -> ModuleType:
    """Import an optional module, or raise :class:`MissingExtraError` naming the extra.

    Parameters
    ----------
    module : str
        The module to import, e.g. ``"mujoco"`` or ``"rosbags.highlevel"``.
    extra : str
        The extra of taskwrench that installs it (one of :data:`EXTRAS`).
    feature : str
        What needs it, as the start of the message: ``"loading an MJCF hand"``.

    Returns
    -------
    types.ModuleType
        The imported module.

    Raises
    ------
    MissingExtraError
        If the module (or a module it imports) is not installed. The message is one line:
        ``loading an MJCF hand needs the 'mujoco' extra (no module named 'mujoco'): pip install
        'taskwrench[mujoco]'``.
    """
    _check_extra(extra)
    try:
        return importlib.import_module(module)
    except ImportError as error:
        missing = getattr(error, "name", None) or module
        raise MissingExtraError(
            f"{feature} needs the '{extra}' extra (no module named '{missing}'): "
            f"pip install 'taskwrench[{extra}]'",
            extra=extra,
            name=missing,
        ) from error


def require_extra(extra: str, *modules: str, feature: str) -> None:
    """Check that every module of an extra imports, or raise :class:`MissingExtraError`.

    Parameters
    ----------
    extra : str
        The extra of taskwrench (one of :data:`EXTRAS`).
    *modules : str
        The modules the feature imports (at least one).
    feature : str
        What needs them, as the start of the message: ``"running a sweep"``.

    Raises
    ------
    MissingExtraError
        For the first module that does not import.
    ValueError
        If no module is given or the extra is unknown.
    """
    if not modules:
        raise ValueError("modules: expected at least one module name, got none")
    for module in modules:
        import_extra(module, extra, feature)
