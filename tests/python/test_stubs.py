"""The committed typing stub matches the native module (regenerate with `make stubs`)."""

from pathlib import Path

import taskwrench
from taskwrench._stubs import generate


def test_committed_stub_is_current():
    committed = Path(taskwrench.__file__).with_name("_core.pyi").read_text()
    assert committed == generate(), "python/taskwrench/_core.pyi is stale: run `make stubs`"
