"""The test suite's own rules: a missing test dependency fails, it never skips a whole file."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest
from conftest import require

TESTS = Path(__file__).resolve().parent


def _module_level_importorskips(path: Path) -> list[int]:
    """Lines of the ``pytest.importorskip(...)`` calls of a file outside any function or class."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    lines = []
    for stmt in tree.body:
        if isinstance(stmt, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            continue
        for node in ast.walk(stmt):
            if (
                isinstance(node, ast.Call)
                and isinstance(node.func, ast.Attribute)
                and node.func.attr == "importorskip"
            ):
                lines.append(node.lineno)
    return lines


def test_no_test_file_skips_itself_when_a_dependency_is_missing():
    files = sorted(TESTS.rglob("*.py"))
    assert len(files) > 30
    found = [f"{p.relative_to(TESTS)}:{n}" for p in files for n in _module_level_importorskips(p)]
    assert not found, "module-level importorskip (use conftest.require): " + ", ".join(found)


def test_require_imports_or_fails_naming_the_module():
    assert require("numpy") is np
    with pytest.raises(pytest.fail.Exception, match=r"taskwrench_absent: a dependency of the test"):
        require("taskwrench_absent")


def test_the_checker_sees_a_module_level_importorskip(tmp_path):
    p = tmp_path / "t.py"
    p.write_text(
        "import pytest\nx = pytest.importorskip('a')\n\ndef test():\n    pytest.importorskip('b')\n"
    )
    assert _module_level_importorskips(p) == [2]
