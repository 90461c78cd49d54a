"""Regenerates assets/tasks/pencil_writing_model.csv, the modelled writing task of the demo.

python scripts/make_example_task.py
"""

from pathlib import Path

import numpy as np

from taskwrench.examples import pencil_writing_disturbances

SEED = 0
COUNT = 2000

out = Path(__file__).resolve().parent.parent / "assets" / "tasks" / "pencil_writing_model.csv"
out.parent.mkdir(parents=True, exist_ok=True)
w = pencil_writing_disturbances(COUNT, seed=SEED)
header = (
    f"# pencil writing, modelled from Lin & Sun 2015 sec. 3.1 (seed {SEED}); "
    "N and N*m about the COM, pencil axis z, tip at z = -0.0875 m\nfx,fy,fz,tx,ty,tz"
)
np.savetxt(out, w, delimiter=",", header=header, comments="", fmt="%.9g")
print(f"wrote {out} ({COUNT} rows)")
