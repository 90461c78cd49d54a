"""Which column of an F/T log is which: header spellings, units in headers, explicit maps.

A header cell is split into a name and an optional unit in parentheses or brackets, or as a
last word (``Force X (N)``, ``torque_z [N*m]``, ``Fx_N``). The name is lower-cased and split
into words at every non-alphanumeric character, so ``fx``, ``Force X``, ``force_x``,
``force.x``, ``wrench.force.x``, ``/ft/wrench/force/x`` and ``field.wrench.force.x`` (rostopic
CSV) all end in the words ``force x`` or ``fx`` and become the role ``fx``.

Roles
-----
``fx fy fz tx ty tz``
    Force (N, mN, lbf) and torque (N*m, N*mm, lbf*in) in the sensor frame.
``t``
    Time: ``t``, ``time``, ``timestamp``, ``%time`` (rostopic, ns), ``header.stamp`` (ns).
``qx qy qz qw``
    Orientation as a unit quaternion, each component found by its name (``orientation.x``,
    ``quat w``, ``qw``...); the reader returns it as (w, x, y, z), the project's one order.
``roll pitch yaw``
    Orientation as fixed-axis roll (x), pitch (y), yaw (z): R = Rz(yaw) Ry(pitch) Rx(roll),
    the ROS/URDF convention; radians unless the header says ``(deg)``.
``px py pz``
    Position of the pose (``pose x``, ``position.x``); recognised so that the summary can say
    so, not used (the disturbance needs the orientation only).
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from taskwrench.twc.frames import FORCE_UNITS, RAW_UNIT_WORDS, TORQUE_UNITS, unit_factor

__all__ = [
    "ORIENTATION_SETS",
    "ROLES",
    "ColumnMap",
    "detect_columns",
    "parse_column_map",
]

WRENCH = ("fx", "fy", "fz", "tx", "ty", "tz")
QUATERNION = ("qx", "qy", "qz", "qw")
RPY = ("roll", "pitch", "yaw")
POSITION = ("px", "py", "pz")
ROLES = ("t", *WRENCH, *QUATERNION, *RPY, *POSITION)
ORIENTATION_SETS = {"quaternion": QUATERNION, "rpy": RPY}

TIME_UNITS = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "ns": 1e-9}
_TIME_ALIASES = {
    "sec": "s",
    "secs": "s",
    "second": "s",
    "seconds": "s",
    "msec": "ms",
    "µs": "us",
    "μs": "us",
    "usec": "us",
    "nsec": "ns",
    "nanoseconds": "ns",
}
ANGLE_UNITS = {"rad": 1.0, "deg": 3.141592653589793 / 180.0}
_ANGLE_ALIASES = {"radian": "rad", "radians": "rad", "degree": "deg", "degrees": "deg", "°": "deg"}
_UNIT = re.compile(r"^(?P<name>.*?)[\s_]*[\(\[](?P<unit>[^()\[\]]*)[\)\]]\s*$")
_FORCE_WORDS = {"force", "f"}
_TORQUE_WORDS = {"torque", "moment", "m", "tau", "t"}


@dataclass
class ColumnMap:
    """The roles found in a header, with units.

    Attributes
    ----------
    index : dict of role to int
        0-based column of each role found.
    header : list of str
        The header cells as written.
    units : dict of role to str
        The unit written in the header of that role's column, when there is one.
    ignored : list of str
        Header cells that took no role (sample counters, positions are reported apart).
    explicit : set of str
        Roles mapped with ``columns=...`` rather than recognised.
    """

    index: dict[str, int]
    header: list[str]
    units: dict[str, str] = field(default_factory=dict)
    ignored: list[str] = field(default_factory=list)
    explicit: set[str] = field(default_factory=set)

    def describe(self) -> list[str]:
        """One line per role: ``fx <- 'Force X (N)'`` (and ``[mapped]`` for explicit ones)."""
        lines = []
        for role in ROLES:
            if role in self.index:
                tag = " [mapped]" if role in self.explicit else ""
                lines.append(f"{role:<5} <- {self.header[self.index[role]]!r}{tag}")
        return lines


# Units written as a last word (``Fx_N``, ``time_ns``), lower-cased, to their usual spelling.
_SUFFIX_UNITS = {
    "n": "N",
    "mn": "mN",
    "lbf": "lbf",
    "nm": "N*m",
    "nmm": "N*mm",
    "s": "s",
    "sec": "s",
    "ms": "ms",
    "us": "us",
    "ns": "ns",
    "rad": "rad",
    "deg": "deg",
    "m": "m",
    "mm": "mm",
}


def split_header(cell: str) -> tuple[list[str], str | None]:
    """Words of a header cell's name (lower case) and its unit, if any.

    The unit is the text in a trailing pair of parentheses or brackets (as written), or a last
    word that is a unit when the words before it name a role (``Fx_N``, ``time_ns``).
    """
    text = cell.strip()
    unit = None
    m = _UNIT.match(text)
    if m:
        text, unit = m.group("name"), m.group("unit").strip()
    words = re.findall(r"[a-z]+|[0-9]+", text.lower())
    if unit is None and len(words) > 1 and words[-1] in _SUFFIX_UNITS:
        if _role_of(words[:-1]) is not None and _role_of(words) is None:
            unit = _SUFFIX_UNITS[words[-1]]
            words = words[:-1]
    return words, unit


def _role_of(words: list[str]) -> str | None:
    if not words:
        return None
    last = words[-1]
    prev = words[-2] if len(words) > 1 else ""
    if len(last) == 2 and last[0] in "ftm" and last[1] in "xyz":
        return ("f" if last[0] == "f" else "t") + last[1]
    if last in ("qx", "qy", "qz", "qw"):
        return last
    if last in RPY:
        return last
    if last in ("x", "y", "z", "w"):
        if prev in _FORCE_WORDS and last != "w":
            return "f" + last
        if prev in _TORQUE_WORDS and last != "w":
            return "t" + last
        if prev in ("orientation", "quaternion", "quat", "q", "rotation"):
            return "q" + last
        if prev in ("position", "pose", "pos", "translation", "p") and last != "w":
            return "p" + last
        return None
    if words == ["t"] or last in ("time", "timestamp", "stamp", "times"):
        return "t"
    return None


def _time_priority(words: list[str]) -> int:
    # A header stamp is when the sensor measured; rostopic's %time is when the recorder got it.
    return 2 if "stamp" in words and words != ["timestamp"] else 1


def _default_time_unit(cell: str, words: list[str]) -> str | None:
    # rostopic echo -p writes both %time and header.stamp as integer nanoseconds.
    if cell.startswith("%") or "stamp" in words and words != ["timestamp"]:
        return "ns"
    return None


def parse_column_map(text: str | Mapping[str, Any] | None) -> dict[str, str]:
    """``"fx=COL,fy=COL,...,t=COL"`` (or a mapping) to {role: column}, checked.

    Raises
    ------
    ValueError
        A part without ``=``, an unknown role, or a role given twice.
    """
    if text is None:
        return {}
    if isinstance(text, Mapping):
        items = [(str(k), str(v)) for k, v in text.items()]
    else:
        items = []
        for part in str(text).split(","):
            if not part.strip():
                continue
            if "=" not in part:
                raise ValueError(
                    f"--columns: expected ROLE=COLUMN pairs separated by commas, got {part.strip()!r}"
                )
            role, col = part.split("=", 1)
            items.append((role.strip(), col.strip()))
    out: dict[str, str] = {}
    for role, col in items:
        key = role.lower()
        if key not in ROLES:
            raise ValueError(
                f"--columns: unknown role {role!r}; expected one of {', '.join(ROLES)}"
            )
        if key in out:
            raise ValueError(f"--columns: role {key} given twice ({out[key]!r} and {col!r})")
        if not col:
            raise ValueError(
                f"--columns: role {key}: expected a column name or number, got nothing"
            )
        out[key] = col
    return out


def detect_columns(
    header: Sequence[str], mapping: Mapping[str, str] | None = None, where: str = "header"
) -> ColumnMap:
    """Give each header cell its role.

    Parameters
    ----------
    header : sequence of str
        The header cells as written.
    mapping : dict of role to column, optional
        Explicit roles: a column is a header cell (case-insensitive, trimmed) or a 1-based
        column number. Explicit roles win over recognised ones.
    where : str
        "FILE line N", for the error messages.

    Raises
    ------
    ValueError
        An explicit column that is not in the header, a column mapped twice, two columns that
        both look like the same role, or a missing wrench component.
    """
    cells = [h.strip() for h in header]
    lowered = [c.lower() for c in cells]
    index: dict[str, int] = {}
    explicit: set[str] = set()
    for role, col in (mapping or {}).items():
        key = col.strip().lower()
        if key in lowered:
            if lowered.count(key) > 1:
                raise ValueError(f"{where}: --columns {role}={col}: the header has {col!r} twice")
            j = lowered.index(key)
        elif key.isdigit() and 1 <= int(key) <= len(cells):
            j = int(key) - 1
        else:
            raise ValueError(
                f"{where}: --columns {role}={col}: no such column; the header has "
                f"{', '.join(repr(c) for c in cells)}"
            )
        for other, k in index.items():
            if k == j:
                raise ValueError(
                    f"{where}: column {cells[j]!r} mapped twice (to {other} and to {role})"
                )
        index[role] = j
        explicit.add(role)
    found: dict[str, list[int]] = {}
    time_rank: dict[int, int] = {}
    ignored: list[str] = []
    units: dict[str, str] = {}
    for j, cell in enumerate(cells):
        if j in index.values():
            continue
        words, _ = split_header(cell)
        role = _role_of(words)
        if role is None or role in explicit:
            if cell:
                ignored.append(cell)
            continue
        found.setdefault(role, []).append(j)
        if role == "t":
            time_rank[j] = _time_priority(words)
    for role, js in found.items():
        if role == "t" and len(js) > 1:
            best = max(time_rank[j] for j in js)
            top = [j for j in js if time_rank[j] == best]
            ignored.extend(cells[j] for j in js if time_rank[j] != best)
            js = top
        if len(js) > 1:
            raise ValueError(
                f"{where}: columns {', '.join(repr(cells[j]) for j in js)} all look like {role}; "
                f"choose one with --columns {role}=COLUMN"
            )
        index[role] = js[0]
    missing = [c for c in WRENCH if c not in index]
    if missing:
        raise ValueError(
            f"{where}: no column for {', '.join(missing)}; expected headers such as fx, Force X, "
            f"force_x, wrench.force.x (and torque/moment for tx..tz), got "
            f"{', '.join(repr(c) for c in cells)}; map them with --columns fx=COLUMN,..."
        )
    for role, j in index.items():
        words, unit = split_header(cells[j])
        if unit:
            units[role] = unit
        elif role == "t" and _default_time_unit(cells[j], words):
            units[role] = _default_time_unit(cells[j], words)
    return ColumnMap(index=index, header=cells, units=units, ignored=ignored, explicit=explicit)


def _normal_unit(text: str) -> str:
    return text.strip().replace("·", "*").replace("⋅", "*").replace("×", "*")


def wrench_units(
    cmap: ColumnMap,
    force_unit: str | None,
    torque_unit: str | None,
    where: str,
    notes: list[str] | None = None,
    raw: bool = False,
) -> tuple[str, str, dict[str, str]]:
    """Force and torque units: the options when given, else the header's, else N and N*m.

    Returns the two units and, per kind, where each came from ("option", "header", "default").
    An option overrides the header; when the header names a unit of another size, a line
    saying so is appended to ``notes`` (the header is not read when an option is given, so an
    option also rescues a header unit that is unknown). With ``raw`` (the values are sensor
    counts that a calibration or scale converts) the header's units are not read: the result is
    N and N*m, from "calibration".

    Raises
    ------
    ValueError
        An unknown unit in a header (naming the column) without the option of its kind, or
        columns of one kind that disagree.
    """
    out = []
    origin = {}
    for kind, roles, given, default in (
        ("force", WRENCH[:3], force_unit, "N"),
        ("torque", WRENCH[3:], torque_unit, "N*m"),
    ):
        if raw:
            out.append(given or default)
            origin[kind] = "calibration"
            continue
        if given is not None:
            factor = unit_factor(given, kind)
            out.append(given)
            origin[kind] = "option"
            written = {cmap.header[cmap.index[r]]: cmap.units[r] for r in roles if r in cmap.units}
            for column, unit in written.items():
                try:
                    same = unit_factor(_normal_unit(unit), kind) == factor
                except ValueError:
                    same = False
                if not same and notes is not None:
                    notes.append(
                        f"--{kind}-unit {given} overrides the header's unit {unit!r} "
                        f"(column {column!r}): the values are read as {given}"
                    )
                    break
            continue
        seen: dict[str, str] = {}
        for role in roles:
            if role not in cmap.units:
                continue
            unit = _normal_unit(cmap.units[role])
            try:
                unit_factor(unit, kind)
            except ValueError:
                table = FORCE_UNITS if kind == "force" else TORQUE_UNITS
                if unit.strip().lower() in RAW_UNIT_WORDS:
                    raise ValueError(
                        f"{where}: column {cmap.header[cmap.index[role]]!r}: {cmap.units[role]!r} "
                        "is raw sensor output, not a unit: convert it with --calibration FILE, "
                        "or --force-scale and --torque-scale (counts per N and per N*m)"
                    ) from None
                raise ValueError(
                    f"{where}: column {cmap.header[cmap.index[role]]!r}: unknown {kind} unit "
                    f"{cmap.units[role]!r}; expected {', '.join(table)}, or give the unit the "
                    f"values are in with --{kind}-unit (which overrides the header)"
                ) from None
            seen[role] = unit
        factors = {unit_factor(u, kind) for u in seen.values()}
        if len(factors) > 1:
            raise ValueError(
                f"{where}: the {kind} columns disagree on the unit "
                f"({', '.join(f'{r}: {u}' for r, u in seen.items())}); give --{kind}-unit"
            )
        if seen:
            out.append(next(iter(seen.values())))
            origin[kind] = "header"
        else:
            out.append(default)
            origin[kind] = "default"
    return out[0], out[1], origin


def other_unit(
    cmap: ColumnMap,
    role: str,
    table: dict[str, float],
    aliases: dict[str, str],
    default: str,
    kind: str,
    where: str,
) -> tuple[str, float]:
    """The unit of a time or angle column (from its header) and its factor to SI."""
    unit = cmap.units.get(role)
    if unit is None:
        return default, table[default]
    key = aliases.get(unit.strip().lower(), unit.strip().lower())
    if key not in table:
        raise ValueError(
            f"{where}: column {cmap.header[cmap.index[role]]!r}: unknown {kind} unit {unit!r}; "
            f"expected {', '.join(table)}"
        )
    return key, table[key]


def time_unit(cmap: ColumnMap, where: str) -> tuple[str, float]:
    """The time column's unit and its factor to seconds."""
    return other_unit(cmap, "t", TIME_UNITS, _TIME_ALIASES, "s", "time", where)


def angle_unit(cmap: ColumnMap, where: str) -> tuple[str, float]:
    """The roll/pitch/yaw columns' unit and its factor to radians (they must agree)."""
    results = set()
    for role in RPY:
        if role in cmap.index:
            results.add(other_unit(cmap, role, ANGLE_UNITS, _ANGLE_ALIASES, "rad", "angle", where))
    if len(results) > 1:
        raise ValueError(f"{where}: the roll, pitch and yaw columns disagree on the angle unit")
    return results.pop() if results else ("rad", 1.0)
