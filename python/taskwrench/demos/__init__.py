"""Task demonstrations in Bullet (paper sec. 2.2, eq. 7): operator trajectories to task wrench
clusters.

The paper records disturbances with a haptic device driving a virtual tool in Chai3D/ODE. Here a
Bullet dynamics world does the same: the tool (compound convex parts, mass properties of its
mesh) is coupled to an operator trajectory by a 6-DOF virtual spring-damper and touches a static
environment; the recorder samples, at 100 Hz, the contact wrench w_c and the non-contact wrench
w_n (gravity and inertia) in the object frame about the COM. Their sum is the disturbance a
grasp must resist (DESIGN.md).

* :func:`record` - scripted, seeded demonstrations of a task -> TaskWrenchCluster
* :data:`TASKS` - the tasks (pencil writing, knife cutting, butter spreading, hammer striking,
  screwdriver driving, mouse sliding, plug insertion, bulb screwing)
* :func:`record_trajectory` - one operator trajectory (e.g. :func:`load_pose_csv`) -> Recording
* :func:`load_tool` - a bundled tool with its collision parts and mass properties

Quick tour::

    from taskwrench import demos
    twc = demos.record("pencil_writing", demos=5, seed=0)
    twc.summary()["max_force"]
    traj = demos.load_pose_csv("my_capture.csv")            # t, x, y, z, qw, qx, qy, qz
    task = demos.TASKS["pencil_writing"]
    tool = demos.load_tool(task.tool)
    rec = demos.record_trajectory(tool, task.environment(tool), traj, task.coupling(tool))
    rec.to_twc(task="my writing")
"""

from __future__ import annotations

import numpy as np

from taskwrench import __version__
from taskwrench.demos.recorder import SOURCE, Recording, record_trajectory
from taskwrench.demos.tasks import TASKS, Task, resolve_task
from taskwrench.demos.tools import TOOLS, Tool, load_tool
from taskwrench.demos.trajectory import POSE_COLUMNS, Trajectory, load_pose_csv
from taskwrench.twc import TaskWrenchCluster, concatenate

__all__ = [
    "POSE_COLUMNS",
    "SOURCE",
    "TASKS",
    "TOOLS",
    "Recording",
    "Task",
    "Tool",
    "Trajectory",
    "generate",
    "load_pose_csv",
    "load_tool",
    "record",
    "record_trajectory",
    "resolve_task",
]


def generate(task: str | Task, demos: int = 5, seed: int = 0) -> list[Trajectory]:
    """The operator trajectories of ``demos`` scripted demonstrations (no simulation).

    Demonstration i draws from ``numpy.random.default_rng([seed, i])``.
    """
    t = task if isinstance(task, Task) else resolve_task(task)
    n, s = _check_counts(demos, seed)
    tool = load_tool(t.tool)
    return [t.generate(tool, np.random.default_rng([s, i])) for i in range(n)]


def record(
    task: str | Task,
    demos: int = 5,
    seed: int = 0,
    *,
    progress: bool = True,
    sample_rate: float = 100.0,
) -> TaskWrenchCluster:
    """Record ``demos`` seeded demonstrations of a task as one task wrench cluster.

    Parameters
    ----------
    task : str or Task
        A name in :data:`TASKS` (e.g. "pencil_writing"; "pencil" also works).
    demos : int >= 1
        Number of demonstrations; each is a different scripted performance.
    seed : int >= 0
        Seed of the whole recording; demonstration i uses ``default_rng([seed, i])``.
    progress : bool
        Show a tqdm progress bar (simulated steps over all demonstrations).
    sample_rate : float, Hz

    Returns
    -------
    TaskWrenchCluster
        Disturbances w = w_c + w_n (eq. 7), N and N m, object frame, torques about the COM
        (``metadata.reference_point``), only the samples in contact; ``labels`` index
        ``metadata.demonstrations``; metadata records the task, tool, seed, coupling gains and
        recorder settings.

    Raises
    ------
    ValueError
        Unknown task (the message lists the known ones), demos < 1, seed < 0.
    """
    t = task if isinstance(task, Task) else resolve_task(task)
    n, s = _check_counts(demos, seed)
    tool = load_tool(t.tool)
    env = t.environment(tool)
    coupling = t.coupling(tool)
    trajectories = [t.generate(tool, np.random.default_rng([s, i])) for i in range(n)]
    total = sum(
        int(np.floor(tr.duration * sample_rate + 1e-9)) * int(round(1000 / sample_rate))
        for tr in trajectories
    )
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=total, desc=f"record {t.name}", unit="step", unit_scale=True)
    clusters, offset = [], 0
    try:
        for tr in trajectories:

            def report(done: int, base: int = offset) -> None:
                if bar is not None:
                    bar.n = base + int(done)
                    bar.refresh()

            rec = record_trajectory(
                tool,
                env,
                tr,
                coupling,
                sample_rate=sample_rate,
                on_progress=report if bar is not None else None,
            )
            offset += int(np.floor(tr.duration * sample_rate + 1e-9)) * int(
                round(1000 / sample_rate)
            )
            clusters.append(rec.to_twc(task=t.name, object=t.tool))
    finally:
        if bar is not None:
            bar.n = total
            bar.close()
    labels = [f"{t.name}-{i}" for i in range(n)]
    mp = tool.mass_properties
    twc = concatenate(
        clusters,
        labels,
        task=t.name,
        object=t.tool,
        source=SOURCE,
        seed=s,
        extra={
            "generator": f"taskwrench.demos.tasks:{t.name}",
            "description": t.description,
            "demos": n,
            "tool": {
                "mesh": tool.mesh,
                "density": tool.density,
                "mass": mp.mass,
                "inertia": mp.inertia.tolist(),
                "friction": tool.model.friction,
            },
            "coupling": {
                "linear_stiffness": coupling.linear_stiffness,
                "linear_damping": coupling.linear_damping,
                "angular_frequency": t.angular_frequency,
                "damping_ratio": 1.0,
            },
            "recorder": {
                "engine": "bullet",
                "internal_step": 1e-3,
                "sample_rate": sample_rate,
                "samples": "in contact only",
                "wrench": "w_c + w_n (eq. 7)",
            },
            "paper_force": t.paper_force,
            "taskwrench_version": __version__,
        },
    )
    return twc


def _check_counts(demos, seed) -> tuple[int, int]:
    if isinstance(demos, bool) or int(demos) != demos or demos < 1:
        raise ValueError(f"demos: expected an integer >= 1, got {demos!r}")
    if isinstance(seed, bool) or int(seed) != seed or seed < 0:
        raise ValueError(f"seed: expected an integer >= 0, got {seed!r}")
    return int(demos), int(seed)
