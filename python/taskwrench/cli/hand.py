"""``taskwrench hand``: bring your own hand. ``hand init`` drafts the sidecar of a URDF or MJCF
hand (and a picture to check it by eye); ``hand check`` validates a hand and its sidecar."""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

from taskwrench.io import atomic_write
from taskwrench.planning.draft import (
    check_sidecar,
    default_palm,
    draft_sidecar,
    joints_above,
    sidecar_notices,
    sidecar_text,
)
from taskwrench.planning.models import load_hand, load_hand_kinematics


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "hand",
        help="draft or check the sidecar of your own URDF or MJCF hand",
        description="Bring your own hand: 'hand init' drafts its sidecar (palm, fingers, "
        "closing joints, thumb pad, couplings, grasp types) and a check picture; 'hand check' "
        "validates the pair. Then: taskwrench plan --hand HAND_FILE --hand-sidecar SIDECAR.",
    )
    hs = p.add_subparsers(dest="hand_command", metavar="ACTION")
    init = hs.add_parser("init", help="draft a sidecar from the hand file")
    init.add_argument("hand_file", metavar="HAND_FILE", help="the hand's .urdf or MJCF .xml")
    init.add_argument("--thumb", required=True, metavar="LINK", help="a link of the thumb")
    init.add_argument(
        "--palm", metavar="LINK", help="the palm link (default: where the fingers branch)"
    )
    init.add_argument(
        "--body",
        metavar="BODY",
        help="MJCF: the body the hand hangs from "
        "(default: the parent of the first body with joints)",
    )
    init.add_argument("--out", required=True, metavar="SIDECAR", help="sidecar to write (.json)")
    init.add_argument("--no-picture", action="store_true", help="skip the check picture")
    init.add_argument("--force", action="store_true", help="overwrite an existing sidecar")
    init.set_defaults(run=run_init)
    check = hs.add_parser(
        "check",
        help="validate a hand and its sidecar",
        description="Checks a hand and its sidecar. Prints problems (something to change: exit "
        "1) and notices (worth knowing, nothing wrong: exit 0).",
    )
    check.add_argument("hand_file", metavar="HAND_FILE")
    check.add_argument(
        "--hand-sidecar",
        metavar="SIDECAR",
        help="the sidecar (default: <hand stem>.hand.json beside the hand file)",
    )
    check.set_defaults(run=run_check)
    p.set_defaults(run=lambda args: p.print_help() or 0)


def run_init(args: argparse.Namespace) -> int:
    hand_file = Path(args.hand_file)
    out = Path(args.out)
    if out.suffix.lower() != ".json":
        raise ValueError(f"--out: expected a .json sidecar path, got {str(out)!r}")
    if out.exists() and not args.force:
        raise ValueError(f"--out: {out} exists (pass --force to overwrite it)")
    if out.exists() and hand_file.exists() and out.samefile(hand_file):
        raise ValueError("--out: is the hand file itself")
    hand, couplings, root_body = load_hand_kinematics(hand_file, body=args.body)
    if args.body is None and root_body is not None:
        # An MJCF scene may mount the hand on an arm: joints above the palm only move the palm,
        # so the hand is read again from the palm's body.
        palm = args.palm or default_palm(hand)
        above = joints_above(hand, palm)
        if above:
            verb = "moves" if len(above) == 1 else "move"
            print(
                f"note: {', '.join(above)} only {verb} the palm: reading the hand from body "
                f"{palm!r} (--body chooses another)"
            )
            hand, couplings, root_body = load_hand_kinematics(hand_file, body=palm)
    doc = draft_sidecar(
        hand,
        thumb=args.thumb,
        palm=args.palm,
        couplings=couplings,
        model_file=os.path.relpath(hand_file.resolve(), out.resolve().parent),
        mjcf_body=root_body,
    )
    out.parent.mkdir(parents=True, exist_ok=True)
    text = sidecar_text(doc)
    atomic_write(out, text)
    # The draft must load: the native loader checks every name and member again.
    full = load_hand(hand_file, sidecar=out)
    print(
        f"wrote {out}: palm {doc['palm_link']!r}, thumb {doc['thumb']['tip_link']!r}, "
        f"{len(doc['fingers'])} fingers, {full.n_dofs} DOFs"
        + (f", {len(doc['couplings'])} couplings" if doc.get("couplings") else "")
        + (", clutch" if doc.get("clutch") else "")
    )
    for finger in doc["fingers"]:
        closing = ", ".join(f"{j} {'+' if r > 0 else '-'}" for j, r in finger["closing"].items())
        print(f"  finger {finger['name']}: closes {closing}")
    lines = text.splitlines()
    for joint, c in (doc.get("couplings") or {}).items():
        if not str(c.get("note", "")).startswith("assumed"):
            continue
        number = next(
            i for i, line in enumerate(lines, 1) if line.startswith(f"    {json.dumps(joint)}:")
        )
        print(
            f"  coupling {joint} = {c['ratio']:g} x {c['follows']} (assumed: "
            f"{c['note'].split(': ', 1)[1].split(';')[0]}); if the real hand differs, delete "
            f"line {number} of {out}"
        )
    if doc.get("clutch"):
        print(
            "  clutch on "
            + ", ".join(p["distal"] for p in doc["clutch"]["pairs"])
            + f' (from the model\'s couplings); delete the "clutch" block of {out} if the hand '
            "has none"
        )
    t = doc["thumb"]
    print(
        f"  thumb pad at {t['contact_point']} m, normal {t['contact_normal']}, pointing "
        f"{t['pointing']} (tip link frame)"
    )
    if not args.no_picture:
        from taskwrench.planning.plotting import plot_hand_check

        picture = plot_hand_check(full, out.with_suffix(".png"))
        print(f"wrote {picture}: open and closed preshapes, pad frame and closing directions")
    for line in check_sidecar(full):
        print(f"check: problem: {line}")
    for line in sidecar_notices(full):
        if not line.startswith("couplings."):  # the assumed couplings are printed above
            print(f"check: notice: {line}")
    print(f"next: taskwrench plan --hand {hand_file} --hand-sidecar {out} --object ... --task ...")
    return 0


def run_check(args: argparse.Namespace) -> int:
    hand = load_hand(args.hand_file, sidecar=args.hand_sidecar)
    problems = check_sidecar(hand)
    notices = sidecar_notices(hand)
    for line in problems:
        print(f"problem: {line}")
    for line in notices:
        print(f"notice: {line}")
    tail = f", {len(notices)} notice(s)" if notices else ""
    if problems:
        print(f"{len(problems)} problem(s){tail} in {hand.sidecar_path}")
        return 1
    print(f"{hand.sidecar_path}: ok ({hand.n_dofs} DOFs, {len(hand.fingers)} fingers{tail})")
    return 0
