"""The documentation site builds with warnings as errors and renders in a browser.

A fast build (``TASKWRENCH_DOCS_EXECUTE=0``: no notebook, executable page or reproduction run is
executed) of the whole site, with the API reference, the CLI, the C++ headers and the formats
pages whose example files the current code writes. ``make docs`` builds the full site.
"""

from __future__ import annotations

import importlib
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import require

require("sphinx")

# A whole Sphinx build of the site (the slowest part of the suite): make test only.
pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
ARTIFACTS = ROOT / "build" / "test-artifacts"
# The modules whose __all__ the API reference lists (docs/conf.py); the sweep API may be absent.
API_MODULES = [
    "taskwrench",
    "taskwrench.twc",
    "taskwrench.planning",
    "taskwrench.demos",
    "taskwrench.validation",
    "taskwrench.tolerances",
    "taskwrench.sweep",
]


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    out = tmp_path_factory.mktemp("docs")
    html = out / "html"
    env = dict(os.environ, TASKWRENCH_DOCS_EXECUTE="0", MPLBACKEND="Agg")
    cmd = [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html"]
    cmd += ["-d", str(out / "doctrees"), str(DOCS), str(html)]
    done = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True)
    return done, html


def test_builds_without_warnings(site):
    done, html = site
    assert done.returncode == 0, done.stderr[-5000:]
    # Sphinx's own warnings ("WARNING: ..."); -W already turns each into a failed build.
    assert "WARNING:" not in done.stderr, done.stderr[-5000:]
    assert (html / "index.html").is_file()


def test_every_public_name_has_a_page(site):
    done, html = site
    assert done.returncode == 0, done.stderr[-2000:]
    pages = {p.stem for p in (html / "api" / "generated").glob("*.html")}
    missing = []
    documented = 0
    for name in API_MODULES:
        try:
            module = importlib.import_module(name)
        except ImportError:
            continue
        documented += 1
        assert (html / "api" / f"{name}.html").is_file(), name
        for attr in module.__all__:
            if not any(p == f"{name}.{attr}" or p.endswith(f".{attr}") for p in pages):
                missing.append(f"{name}.{attr}")
    assert documented >= 5
    assert not missing, missing


def _subcommands(parser, prefix="taskwrench"):
    """(anchor, parser) of every subcommand, recursively (``taskwrench-twc-convert``)."""
    for action in parser._actions:
        if action.__class__.__name__ == "_SubParsersAction":
            for name, sub in action.choices.items():
                anchor = f"{prefix}-{name}"
                yield anchor, sub
                yield from _subcommands(sub, anchor)


def test_cli_page_documents_every_subcommand_and_option(site):
    done, html = site
    assert done.returncode == 0, done.stderr[-2000:]
    from taskwrench.cli import build_parser

    text = (html / "cli.html").read_text()
    commands = list(_subcommands(build_parser()))
    assert len(commands) >= 7
    for anchor, sub in commands:
        assert f'id="{anchor}"' in text, anchor
        for action in sub._actions:
            for option in action.option_strings:
                if option.startswith("--") and option != "--help":
                    assert option in text, (anchor, option)


def test_formats_pages_show_what_the_code_writes(site):
    done, html = site
    assert done.returncode == 0, done.stderr[-2000:]
    plan = (html / "formats" / "plan.html").read_text()
    assert "taskwrench.plan/" in plan and "grasps" in plan
    validation = (html / "formats" / "validation.html").read_text()
    assert "taskwrench.validation/" in validation and "success_rates" in validation
    twc = (html / "formats" / "twc.html").read_text()
    assert "taskwrench.twc/1" in twc and "fx,fy,fz,tx,ty,tz" in twc
    cpp = (html / "cpp.html").read_text()
    assert "GraspWrenchSpace" in cpp and "evaluate_grasps" in cpp


def _chromium() -> str:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    pytest.fail("headless Chromium is not installed: run `make setup` (debian-packages-docs.txt)")


def _browse(url: str, *args: str) -> subprocess.CompletedProcess:
    cmd = [
        _chromium(),
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-dev-shm-usage",
        "--enable-logging=stderr",
        "--v=0",
        "--allow-file-access-from-files",
        "--virtual-time-budget=15000",
        "--window-size=1280,900",
        *args,
        url,
    ]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=180)


def _console_errors(stderr: str) -> list[str]:
    return [line for line in stderr.splitlines() if ":CONSOLE(" in line]


def test_site_renders_in_chromium(site):
    done, html = site
    assert done.returncode == 0, done.stderr[-2000:]
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    index = (html / "index.html").as_uri()
    shot = ARTIFACTS / "docs-index.png"
    if shot.exists():
        shot.unlink()
    run = _browse(index, f"--screenshot={shot}")
    assert shot.is_file() and shot.stat().st_size > 10_000, run.stderr[-2000:]
    assert not _console_errors(run.stderr)

    page = _browse(
        (html / "api" / "generated" / "taskwrench.GraspWrenchSpace.html").as_uri(), "--dump-dom"
    )
    assert re.search(r"<title>[^<]*GraspWrenchSpace[^<]*taskwrench", page.stdout), page.stdout[:500]
    assert "coverage_curve" in page.stdout
    assert not _console_errors(page.stderr)

    search = _browse((html / "search.html").as_uri() + "?q=gauge", "--dump-dom")
    results = re.findall(r'href="([^"]*generated/taskwrench[^"]*)"', search.stdout)
    assert any("GraspWrenchSpace" in r for r in results), search.stdout[-2000:]
    assert not _console_errors(search.stderr)
