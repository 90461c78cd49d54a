"""``--set KEY=VALUE`` of the benchmark scripts: execution options by name, each value read as a
Python literal (``True``, ``0.25``, ``"coacd"``) or else kept as the text."""

from __future__ import annotations

import ast


def parse_set(items: list[str], flag: str = "--set") -> dict[str, object]:
    """``["backdrivable=True", "closing_speed=0.25"]`` -> {"backdrivable": True, ...}; an item
    without ``=`` or without a key is an error naming ``flag``."""
    out: dict[str, object] = {}
    for item in items:
        key, sep, text = item.partition("=")
        if not sep or not key:
            raise SystemExit(f"{flag}: expected KEY=VALUE, got {item!r}")
        try:
            out[key] = ast.literal_eval(text)
        except (ValueError, SyntaxError):
            out[key] = text
    return out
