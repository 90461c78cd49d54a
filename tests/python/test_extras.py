"""The missing-extra helper (taskwrench._extras) and how the command line reports it.

The real check, in a venv with the core dependencies only, is scripts/check_wheel.sh (make
wheel-check): validate --simulator mujoco, twc convert X.bag, sweep and hand init of an MJCF file
each print one line and exit 2. Here the import of one module is made to fail, so the rest of the
environment (with every extra installed) stays as it is.
"""

from __future__ import annotations

import builtins
import importlib
import sys
from pathlib import Path

import pytest

from taskwrench import cli
from taskwrench._extras import EXTRAS, MissingExtraError, import_extra, require_extra

REAL_IMPORT = builtins.__import__


def hide(monkeypatch: pytest.MonkeyPatch, *prefixes: str) -> None:
    """Make ``import X`` fail as if X (and its submodules) were not installed."""

    def fake_import(name, *args, **kwargs):
        if any(name == p or name.startswith(p + ".") for p in prefixes):
            raise ModuleNotFoundError(f"No module named '{name}'", name=name)
        return REAL_IMPORT(name, *args, **kwargs)

    for mod in list(sys.modules):
        if any(mod == p or mod.startswith(p + ".") for p in prefixes):
            monkeypatch.delitem(sys.modules, mod)
    monkeypatch.setattr(builtins, "__import__", fake_import)
    real_import_module = importlib.import_module

    def fake_import_module(name, package=None):
        if any(name == p or name.startswith(p + ".") for p in prefixes):
            raise ModuleNotFoundError(f"No module named '{name}'", name=name)
        return real_import_module(name, package)

    monkeypatch.setattr(importlib, "import_module", fake_import_module)


def test_import_extra_returns_the_module():
    json = import_extra("json", "sweep", "a test")
    assert json is sys.modules["json"]


def test_missing_module_names_the_extra(monkeypatch):
    hide(monkeypatch, "mujoco")
    with pytest.raises(MissingExtraError) as info:
        import_extra("mujoco", "mujoco", "the MuJoCo simulator")
    error = info.value
    assert isinstance(error, ImportError)
    assert error.extra == "mujoco" and error.name == "mujoco"
    text = str(error)
    assert "\n" not in text
    assert text.startswith("the MuJoCo simulator needs the 'mujoco' extra")
    assert text.endswith("pip install 'taskwrench[mujoco]'")


def test_missing_submodule_reports_the_module_that_failed(monkeypatch):
    hide(monkeypatch, "rosbags")
    with pytest.raises(MissingExtraError, match=r"no module named 'rosbags\.highlevel'"):
        import_extra("rosbags.highlevel", "rosbag", "reading a ROS bag")


def test_require_extra_stops_at_the_first_missing_module(monkeypatch):
    hide(monkeypatch, "pyarrow")
    require_extra("sweep", "json", feature="x")  # present: no error
    with pytest.raises(MissingExtraError, match="'pyarrow'.*taskwrench\\[sweep\\]"):
        require_extra("sweep", "json", "pyarrow", "csv", feature="running a sweep")


def test_unknown_extra_and_no_module_are_refused():
    with pytest.raises(ValueError, match="extra: expected one of"):
        import_extra("json", "nosuchextra", "x")
    with pytest.raises(ValueError, match="modules: expected at least one"):
        require_extra("sweep", feature="x")


def test_every_extra_named_is_one_of_pyproject():
    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10: the same parser from PyPI (in the sweep extra)
        import tomli as tomllib
    pyproject = Path(__file__).resolve().parents[2] / "pyproject.toml"
    extras = tomllib.loads(pyproject.read_text())["project"]["optional-dependencies"]
    assert set(EXTRAS) <= set(extras)
    # [all] is every feature extra; [test] brings [all] and [docs] (the suite runs every feature).
    all_ = extras["all"][0].removeprefix("taskwrench[").removesuffix("]").split(",")
    assert set(all_) == set(extras) - {"all", "docs", "test"}
    assert "taskwrench[all,docs]" in extras["test"]


@pytest.mark.parametrize(
    ("argv", "hidden", "extra"),
    [
        (["validate", "--grasps", "plan.json", "--simulator", "mujoco"], "mujoco", "mujoco"),
        (["sweep", "spec.toml", "--out", "out"], "distributed", "sweep"),
    ],
)
def test_cli_prints_one_line_and_exits_2(monkeypatch, capsys, argv, hidden, extra):
    hide(monkeypatch, hidden)
    assert cli.main(argv) == 2
    out, err = capsys.readouterr()
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1
    assert lines[0].startswith("taskwrench: error: ")
    assert lines[0].endswith(f"pip install 'taskwrench[{extra}]'")
