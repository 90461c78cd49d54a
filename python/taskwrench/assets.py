"""Finding the bundled assets (hands, objects, tasks) from a source checkout or an install."""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["asset_path", "assets_root"]


def assets_root() -> Path:
    """The folder holding the bundled assets.

    Looked up in order: the ``TASKWRENCH_ASSETS`` environment variable, the ``assets/`` folder of
    the source checkout this package runs from, and the copy installed beside the package.
    """
    env = os.environ.get("TASKWRENCH_ASSETS")
    if env:
        return Path(env)
    here = Path(__file__).resolve().parent
    for candidate in (here.parent.parent / "assets", here / "assets"):
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError("taskwrench assets not found; set TASKWRENCH_ASSETS")


def asset_path(*parts: str) -> Path:
    """Path of a bundled asset, e.g. ``asset_path("tasks", "pencil_writing_model.csv")``.

    Raises
    ------
    FileNotFoundError
        If no such asset is bundled.
    """
    path = assets_root().joinpath(*parts)
    if not path.exists():
        raise FileNotFoundError(f"no bundled asset {'/'.join(parts)} under {assets_root()}")
    return path
