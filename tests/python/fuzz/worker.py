"""Runs a batch of fuzz cases of one target in this (sub)process; see campaign.py.

argv[1] is a JSON object: target, seed, first, stop (case range), timeout (s per case),
memory (bytes of address space). Prints ``S <case>`` before and ``D <case> <json>`` after each
case, flushed, so the parent knows which case a crash or a hang belongs to.
"""

from __future__ import annotations

import faulthandler
import json
import resource
import sys
import tempfile
import traceback
from pathlib import Path


def main() -> int:
    spec = json.loads(sys.argv[1])
    limit = int(spec["memory"])
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    import random

    from fuzz import api, targets

    name = spec["target"]
    with tempfile.TemporaryDirectory(prefix=f"fuzz-{name}-") as tmp:
        folder = Path(tmp)
        if name == "core_api":
            target = None
            ctx: dict = {}
        else:
            target = targets.TARGETS[name]
            ctx = target.prepare(folder)
        for case in range(int(spec["first"]), int(spec["stop"])):
            print(f"S {case}", flush=True)
            faulthandler.dump_traceback_later(float(spec["timeout"]), exit=True)
            outcome, detail = "ok", ""
            try:
                if target is None:
                    rng = random.Random(f"taskwrench-fuzz:{spec['seed']}:core_api:{case}")
                    detail, call = api.build_call(rng)
                    allowed: tuple[type[BaseException], ...] = (ValueError, TypeError)
                    call()
                else:
                    data = targets.make_case(target, ctx, int(spec["seed"]), case)
                    allowed = target.allowed
                    target.run_case(folder, data, ctx)
            except allowed:
                outcome = "refused"
            except RecursionError as error:
                outcome, detail = "other", f"RecursionError: {str(error)[:200]} {detail}"
            except Exception as error:
                tb = traceback.extract_tb(error.__traceback__)[-1]
                outcome = "other"
                detail = (
                    f"{type(error).__name__}: {' '.join(str(error).split())[:300]} "
                    f"[{Path(tb.filename).name}:{tb.lineno}] {detail}"
                )
            finally:
                faulthandler.cancel_dump_traceback_later()
            print(f"D {case} " + json.dumps({"outcome": outcome, "detail": detail}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
