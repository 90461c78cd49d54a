"""The coverage and planning notebooks run top to bottom without errors (small searches)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from conftest import require

pytestmark = pytest.mark.slow

nbformat = require("nbformat")
nbclient = require("nbclient")

NOTEBOOKS = Path(__file__).resolve().parents[2] / "notebooks"


@pytest.mark.parametrize(
    ("name", "figures"), [("02_coverage_quality.ipynb", 2), ("03_grasp_planning.ipynb", 3)]
)
def test_notebook_runs(name, figures, monkeypatch):
    monkeypatch.setenv("TASKWRENCH_NOTEBOOK_QUICK", "1")  # the kernel inherits it
    nb = nbformat.read(NOTEBOOKS / name, as_version=4)
    assert all(not c.get("outputs") for c in nb.cells if c.cell_type == "code")  # saved clean
    nbclient.NotebookClient(
        nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(NOTEBOOKS)}}
    ).execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    errors = [o for o in outputs if o.output_type == "error"]
    assert not errors, errors[0].get("evalue") if errors else None
    assert (
        sum(
            o.output_type in ("display_data", "execute_result") and "image/png" in o.get("data", {})
            for o in outputs
        )
        >= figures
    )
    assert os.environ["TASKWRENCH_NOTEBOOK_QUICK"] == "1"
