"""The task wrench cluster notebook runs top to bottom without errors."""

from __future__ import annotations

from pathlib import Path

import pytest
from conftest import require

pytestmark = pytest.mark.slow

nbformat = require("nbformat")
nbclient = require("nbclient")

NOTEBOOK = Path(__file__).resolve().parents[2] / "notebooks" / "01_task_wrench_clusters.ipynb"


def test_notebook_runs():
    nb = nbformat.read(NOTEBOOK, as_version=4)
    nbclient.NotebookClient(nb, timeout=120, kernel_name="python3").execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    assert sum(o.output_type == "display_data" for o in outputs) >= 6  # the figures
