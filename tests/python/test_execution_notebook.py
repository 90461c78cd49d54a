"""The simulated-execution notebook (Table 1 analogue) runs top to bottom at a small size."""

from __future__ import annotations

from pathlib import Path

import pytest
from conftest import require

pytestmark = pytest.mark.slow

nbformat = require("nbformat")
nbclient = require("nbclient")

NOTEBOOK = Path(__file__).resolve().parents[2] / "notebooks" / "04_simulated_execution.ipynb"


def test_notebook_runs(monkeypatch):
    monkeypatch.setenv("TASKWRENCH_NOTEBOOK_QUICK", "1")  # the kernel inherits it
    nb = nbformat.read(NOTEBOOK, as_version=4)
    assert all(not c.get("outputs") for c in nb.cells if c.cell_type == "code")  # saved clean
    nbclient.NotebookClient(
        nb,
        timeout=300,
        kernel_name="python3",
        resources={"metadata": {"path": str(NOTEBOOK.parent)}},
    ).execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    errors = [o for o in outputs if o.output_type == "error"]
    assert not errors, errors[0].get("evalue") if errors else None
    figures = sum(
        o.output_type in ("display_data", "execute_result") and "image/png" in o.get("data", {})
        for o in outputs
    )
    assert figures >= 3
    text = "".join(o.get("text", "") for o in outputs if o.output_type == "stream")
    assert "overall" in text and "rho(Q(k0), success)" in text
