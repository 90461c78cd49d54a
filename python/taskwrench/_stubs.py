"""Generates the typing stub of the native module: ``python -m taskwrench._stubs OUTDIR``.

The stub is generated, never hand-written, so it cannot drift; tests/python/test_stubs.py checks
that the committed ``_core.pyi`` matches a fresh generation.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path


def generate() -> str:
    """The text of ``_core.pyi`` for the installed native module."""
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run(
            [
                sys.executable,
                "-m",
                "pybind11_stubgen",
                "taskwrench._core",
                "-o",
                tmp,
                "--numpy-array-use-type-var",
            ],
            check=True,
            capture_output=True,
            text=True,
        )
        return (Path(tmp) / "taskwrench" / "_core.pyi").read_text()


def main(argv: list[str]) -> int:
    out = Path(argv[0] if argv else Path(__file__).parent)
    (out / "_core.pyi").write_text(generate())
    print(f"wrote {out / '_core.pyi'}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
