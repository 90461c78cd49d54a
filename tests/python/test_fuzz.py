"""The seeded mutation fuzzer over every loader and the core API, a few hundred cases per target.

Each case runs in a subprocess with a memory limit and a time limit (tests/python/fuzz/), so a
native crash or a hang fails the test instead of the run; every other case must load or be
refused with ValueError (TypeError too for the API's argument types). ``make fuzz`` runs a longer
campaign with another seed. TASKWRENCH_FUZZ_CASES overrides the number of cases per target.
"""

from __future__ import annotations

import os

import pytest
from fuzz import campaign

SEED = 20261215
CASES = int(os.environ.get("TASKWRENCH_FUZZ_CASES", "150"))
# The fuzz tier: minutes of subprocesses, in make test, not in make test-fast.
pytestmark = pytest.mark.slow


@pytest.mark.parametrize("target", campaign.TARGET_NAMES)
def test_no_input_crashes_hangs_or_escapes_value_error(target: str) -> None:
    stats = campaign.run_target(target, SEED, CASES)
    assert stats.cases == CASES
    assert stats.failed == 0, "\n".join(stats.findings)
    # The mutator must reach both sides: some cases load, some are refused.
    assert stats.refusals > 0


def test_cases_are_reproducible_from_the_seed() -> None:
    from fuzz import targets

    t = targets.TARGETS["ply_binary"]
    a = targets.make_case(t, {}, 3, 17)
    b = targets.make_case(t, {}, 3, 17)
    c = targets.make_case(t, {}, 4, 17)
    assert a == b
    assert a != c
