"""``taskwrench validate``: planned grasps executed in Bullet or MuJoCo under a task's disturbances.

``--simulator both`` runs the same trials in both and reports the agreement (per grasp, per trial,
and every disagreement with its failure phases); ``--protocol directions`` replaces the task's
sequence by the benchmark's six directional forces (:mod:`taskwrench.simulators.protocols`).

Reads a grasp file written by ``taskwrench.planning`` (``PlanResult.save_json``): a JSON object
with a ``"grasps"`` list whose entries hold ``"wrist"`` (4 x 4 nested list, the hand's root link
in the object frame, m) and ``"joints"`` (every joint, rad), plus ``"hand"`` and ``"object"``
identifiers when present. It is read defensively (only those fields are used), so any file of
that shape works. A file planned for another hand (another name or joint count) is refused.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from taskwrench import _core
from taskwrench.assets import asset_path
from taskwrench.io import atomic_write, check_output
from taskwrench.twc import load_twc

# Hand names the CLI resolves to bundled URDFs (the names the planner's JSON records, too).
HANDS = {
    "barrett": "barrett_bh8_280.urdf",
    "barrett_bh8_280": "barrett_bh8_280.urdf",
    "shadow": "shadow_hand.urdf",
    "shadow_hand": "shadow_hand.urdf",
}


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "validate",
        help="execute planned grasps in Bullet or MuJoCo under a task's disturbances (Table 1)",
        description="Seeded trials of every grasp in a plan file: the hand closes on the object, "
        "holds it against gravity, and the task's disturbance sequence is applied; a trial "
        "succeeds when the object slips less than the thresholds relative to the hand.",
    )
    p.add_argument("--grasps", required=True, help="plan JSON (PlanResult.save_json)")
    p.add_argument(
        "--task",
        default=None,
        help="disturbance sequence: a TWC file (CSV + sidecar, NPZ) or a bundled task "
        "name (assets/tasks/NAME.csv); required by --protocol task",
    )
    p.add_argument(
        "--simulator",
        default="bullet",
        help="bullet (default), mujoco, or both (the same trials in each, with their agreement)",
    )
    p.add_argument(
        "--protocol",
        default="task",
        help="task (default: the task's disturbance sequence) or directions (a force of "
        "--directions-factor x the weight along +-x, +-y, +-z of the object frame in turn)",
    )
    p.add_argument(
        "--directions-factor",
        type=float,
        default=None,
        help="force of the directions protocol, in object weights (default 1)",
    )
    p.add_argument("--trials", type=int, default=10, help="trials per grasp (default 10)")
    p.add_argument(
        "--hand", default=None, help="barrett, shadow or a URDF path (default: the plan's hand)"
    )
    p.add_argument("--object", default=None, help="object mesh (default: the plan's object)")
    p.add_argument("--density", type=float, default=1000.0, help="object density, kg/m^3")
    p.add_argument("--seed", type=int, default=0, help="base seed (default 0)")
    p.add_argument("--slip-mm", type=float, default=10.0, help="position threshold (10 mm)")
    p.add_argument("--slip-deg", type=float, default=10.0, help="orientation threshold (10 deg)")
    p.add_argument(
        "--demonstration",
        type=int,
        default=None,
        help="use only this demonstration of the task (a held-out one)",
    )
    p.add_argument(
        "--task-gravity",
        choices=["included", "removed"],
        default=None,
        help="override the task's metadata: does it hold the object's weight?",
    )
    p.add_argument(
        "--shift-to-com",
        action="store_true",
        help="move the TWC's torques from its reference point to the object's COM (as plan)",
    )
    p.add_argument("--top", type=int, default=None, help="validate only the first N grasps")
    p.add_argument("--threads", type=int, default=None, help="worker threads (default: all)")
    p.add_argument("--out", default=None, help="write the result JSON here")
    p.add_argument("--force", action="store_true", help="replace an existing --out file")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(run=run)


def read_grasp_file(path: str | Path) -> dict[str, Any]:
    """The plan document, checked for the fields validation needs (ValueError naming the file)."""
    p = Path(path)
    if not p.is_file():
        raise ValueError(f"grasps: no such file: {p}")
    try:
        doc = json.loads(p.read_text())
    except json.JSONDecodeError as error:
        raise ValueError(f"grasps: {p} is not valid JSON: {error}") from None
    if not isinstance(doc, dict) or not isinstance(doc.get("grasps"), list):
        raise ValueError(f"grasps: {p}: expected a JSON object with a 'grasps' list")
    if not doc["grasps"]:
        raise ValueError(f"grasps: {p} holds no grasp")
    for i, g in enumerate(doc["grasps"]):
        if not isinstance(g, dict) or "wrist" not in g or "joints" not in g:
            raise ValueError(f"grasps: {p}: grasp {i} lacks 'wrist' or 'joints'")
    return doc


def resolve_hand(name: str) -> _core.HandModel:
    key = name.lower()
    if key in HANDS:
        return _core.load_hand(str(asset_path("hands", HANDS[key])), None, [])
    if Path(name).is_file():
        return _core.load_hand(name, None, [])
    raise ValueError(f"hand: expected barrett, shadow or a URDF file, got {name!r}")


def resolve_task(task: str):
    if Path(task).is_file():
        return load_twc(task)
    try:
        return load_twc(asset_path("tasks", f"{task}.csv"))
    except FileNotFoundError:
        raise ValueError(
            f"task: {task!r} is neither a file nor a bundled task (assets/tasks/NAME.csv)"
        ) from None


def check_hand(hand: _core.HandModel, doc: dict[str, Any], path: str) -> None:
    """Refuse a plan made for another hand: by name when the file records one, and always by the
    joint count of its grasps."""
    planned = doc.get("hand") or doc["grasps"][0].get("hand")
    if planned and planned != hand.name and HANDS.get(str(planned).lower()) != HANDS.get(hand.name):
        raise ValueError(f"grasps: {path} was planned for hand {planned!r}, not {hand.name!r}")
    n = len(hand.joint_names)
    for i, g in enumerate(doc["grasps"]):
        got = len(g["joints"])
        if got != n:
            raise ValueError(
                f"grasps: {path}: grasp {i} has {got} joint values, hand "
                f"{hand.name!r} has {n} joints (a plan for another hand?)"
            )


def run(args: argparse.Namespace) -> int:
    from taskwrench.simulators import check_protocol, check_simulator
    from taskwrench.validation import validate

    simulator = check_simulator(args.simulator, allow_both=True)
    protocol = check_protocol(args.protocol)
    if args.out:
        # Refused before any trial runs: never an input, and an existing file only with --force.
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        inputs = [a for a in (args.grasps, args.task) if a]
        check_output(args.out, force=args.force, inputs=inputs, what="--out")
    if protocol == "task" and args.task is None:
        raise ValueError("task: --protocol task needs --task (a TWC file or a bundled task name)")
    doc = read_grasp_file(args.grasps)
    hand_name = args.hand or doc.get("hand") or doc["grasps"][0].get("hand")
    if not hand_name:
        raise ValueError("hand: the plan file names no hand; pass --hand")
    hand = resolve_hand(str(hand_name))
    check_hand(hand, doc, args.grasps)
    mesh_path = args.object or doc.get("object") or doc["grasps"][0].get("object")
    if not mesh_path:
        raise ValueError("object: the plan file names no object mesh; pass --object")
    if not Path(mesh_path).is_file():
        try:
            mesh_path = str(asset_path("objects", Path(mesh_path).name))
        except FileNotFoundError:
            raise ValueError(f"object: no such mesh: {mesh_path}") from None
    mesh = _core.load_mesh(str(mesh_path), "m")
    obj = _core.PlanningObject(mesh, _core.load_thumb_regions(mesh), args.density)
    grasps = doc["grasps"][: args.top] if args.top else doc["grasps"]
    task = resolve_task(args.task) if args.task is not None else None
    extra = {}
    if args.directions_factor is not None:
        extra["directions_factor"] = args.directions_factor
    runs = {}
    for sim in ("bullet", "mujoco") if simulator == "both" else (simulator,):
        runs[sim] = validate(
            hand,
            obj,
            grasps,
            task,
            trials=args.trials,
            seed=args.seed,
            slip_mm=args.slip_mm,
            slip_deg=args.slip_deg,
            threads=args.threads,
            progress=not args.no_progress,
            task_gravity=args.task_gravity,
            demonstration=args.demonstration,
            shift_to_com=args.shift_to_com,
            simulator=sim,
            protocol=protocol,
            **extra,
        )
    if simulator == "both":
        from taskwrench.simulators.agreement import compare, table

        doc = compare(runs)
        print(table(doc))
        if args.out:
            out = atomic_write(args.out, json.dumps(doc, indent=1, allow_nan=False) + "\n")
            print(f"wrote {out}")
        return 0
    result = runs[simulator]
    print(f"simulator: {simulator}, protocol: {protocol}")
    print(result.table())
    if args.out:
        print(f"wrote {result.save_json(args.out)}")
    return 0
