"""Defensive readers for the package's text inputs (task wrench clusters, F/T logs, wrench
tables, contact sets): CSV tables and JSON.

Untrusted files must end in a ValueError that names the file and the line, never in a
``_csv.Error``, a ``UnicodeDecodeError`` without a position, a ``RecursionError`` or an
``OverflowError``. Sizes are bounded so that no file exhausts memory.
"""

from __future__ import annotations

import codecs
import csv
import json
import math
import re
from array import array
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "MAX_FILE_BYTES",
    "MAX_JSON_DEPTH",
    "check_file",
    "iter_csv_rows",
    "load_json",
    "parse_float",
    "read_csv_columns",
    "read_text",
]

# A TWC or F/T log larger than this is refused rather than read: rows are parsed into packed
# doubles as they stream, so memory stays a small multiple of the values, not of the text.
MAX_FILE_BYTES = 2**30
MAX_LINE_BYTES = 2**20  # a row of numbers is a few hundred bytes; this bounds one row's cells
MAX_SIDECAR_BYTES = 16 * 2**20
MAX_JSON_DEPTH = 64  # sidecars are a few levels deep; this leaves room and bounds recursion
MAX_CELL_CHARS = 1000  # a number never needs more; a longer cell is refused with its line
_MAX_INT_DIGITS = 30
_LONG_INT = re.compile(r"(?<![\w.\"])-?\d{" + str(_MAX_INT_DIGITS + 1) + r",}(?![\w.])")


def _line_of(data: bytes | str, offset: int) -> int:
    return data.count(b"\n" if isinstance(data, bytes) else "\n", 0, offset) + 1


def read_text(path: str | Path, what: str, max_bytes: int = MAX_FILE_BYTES) -> str:
    """The UTF-8 text of ``path`` (a BOM is dropped), or a ValueError naming file and line."""
    p = check_file(path, what, max_bytes)
    try:
        data = p.read_bytes()
    except OSError as error:
        raise ValueError(f"{what}: cannot read {p}: {error.strerror or error}") from None
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        raise ValueError(
            f"{what}: {p} line {_line_of(data, error.start)}: expected UTF-8 text, got the "
            f"byte 0x{data[error.start]:02x} at offset {error.start}"
        ) from None


def check_file(path: str | Path, what: str, max_bytes: int = MAX_FILE_BYTES) -> Path:
    """``path`` as a Path, after checking that it is a non-empty file of at most ``max_bytes``."""
    p = Path(path)
    if not p.is_file():
        raise ValueError(f"{what}: no such file: {p}")
    size = p.stat().st_size
    if size == 0:
        raise ValueError(f"{what}: {p} is empty")
    if size > max_bytes:
        raise ValueError(f"{what}: {p} is {size} bytes; expected at most {max_bytes}")
    return p


def _lines(p: Path, what: str) -> Iterator[str]:
    # Line by line, each bounded, so that no line (and no row the CSV reader builds from it)
    # can take more than MAX_LINE_BYTES, and a decoding error knows its line.
    try:
        handle = p.open("rb")
    except OSError as error:
        raise ValueError(f"{what}: cannot read {p}: {error.strerror or error}") from None
    with handle:
        number = 0
        while True:
            raw = handle.readline(MAX_LINE_BYTES + 1)
            if not raw:
                return
            number += 1
            if len(raw) > MAX_LINE_BYTES:
                raise ValueError(f"{what}: {p} line {number}: longer than {MAX_LINE_BYTES} bytes")
            if number == 1 and raw.startswith(codecs.BOM_UTF8):
                raw = raw[len(codecs.BOM_UTF8) :]
            try:
                yield raw.decode("utf-8")
            except UnicodeDecodeError as error:
                raise ValueError(
                    f"{what}: {p} line {number}: expected UTF-8 text, got the byte "
                    f"0x{raw[error.start]:02x} at column {error.start + 1}"
                ) from None


def iter_csv_rows(path: str | Path, what: str) -> Iterator[tuple[int, list[str]]]:
    """Non-empty, non-comment (``#``) rows of a CSV file with their line numbers, streamed.

    Cells are stripped. Raises ValueError naming the file and line for a missing, empty or
    oversized file, undecodable text, a malformed quote, a line longer than ``MAX_LINE_BYTES``
    or a cell longer than ``MAX_CELL_CHARS``.
    """
    p = check_file(path, what)
    reader = csv.reader(_lines(p, what), strict=True)
    line = 0
    try:
        for row in reader:
            line = reader.line_num
            if not row or (len(row) == 1 and not row[0].strip()):
                continue
            if row[0].lstrip().startswith("#"):
                continue
            for j, cell in enumerate(row):
                if len(cell) > MAX_CELL_CHARS:
                    raise ValueError(
                        f"{what}: {p} line {line}: cell {j + 1} has {len(cell)} characters; "
                        f"expected at most {MAX_CELL_CHARS}"
                    )
            yield line, [c.strip() for c in row]
    except csv.Error as error:
        text = str(error)
        if "field larger than field limit" in text:
            text = f"a cell longer than {csv.field_size_limit()} characters"
        raise ValueError(f"{what}: {p} line {reader.line_num or line + 1}: {text}") from None


def parse_float(cell: str, where: str) -> float:
    """A finite float from a CSV cell, or a ValueError naming ``where``."""
    try:
        value = float(cell)
    except ValueError:
        raise ValueError(f"{where}: expected a number, got {cell!r}") from None
    if not math.isfinite(value):
        raise ValueError(f"{where}: expected a finite number, got {cell!r}")
    return value


def read_csv_columns(
    path: str | Path, required: Sequence[str], optional: Sequence[str], what: str
) -> dict[str, np.ndarray]:
    """Float columns of a CSV table with a header line, streamed into packed doubles.

    Parameters
    ----------
    path : path
        CSV with a header naming the columns (any order, any case; ``#`` lines are comments).
    required : sequence of str
        Lower-case column names that must be present.
    optional : sequence of str
        Lower-case column names read when present.
    what : str
        How messages name the file (e.g. ``"wrench file"``).

    Returns
    -------
    dict of str to (N,) float
        One entry per column read, in the order required then optional.

    Raises
    ------
    ValueError
        Naming the file and the line: the errors of :func:`iter_csv_rows`, no header, a missing
        or repeated column, a row with another cell count, a non-numeric or non-finite cell, no
        data rows.
    """
    p = check_file(path, what)
    rows = iter_csv_rows(p, what)
    first = next(rows, None)
    if first is None:
        raise ValueError(f"{what}: {p} has no header line")
    header_line, header = first
    names = [h.lower() for h in header]
    missing = [c for c in required if c not in names]
    if missing:
        raise ValueError(
            f"{what}: {p} line {header_line}: missing column(s) {', '.join(missing)}; "
            f"expected a header with {', '.join(required)}, got {', '.join(names)}"
        )
    dup = sorted({n for n in names if n and names.count(n) > 1})
    if dup:
        raise ValueError(f"{what}: {p} line {header_line}: column(s) {', '.join(dup)} twice")
    wanted = [c for c in (*required, *optional) if c in names]
    index = [names.index(c) for c in wanted]
    values = array("d")  # row-major, len(wanted) per row: packed, whatever the file's size
    width = len(names)
    for line, row in rows:
        if len(row) != width:
            raise ValueError(f"{what}: {p} line {line}: expected {width} cells, got {len(row)}")
        values.extend(
            parse_float(row[j], f"{what}: {p} line {line}: column {c}")
            for c, j in zip(wanted, index)
        )
    if not values:
        raise ValueError(f"{what}: {p} has a header but no data rows")
    table = np.frombuffer(values, dtype=float).reshape(-1, len(wanted))
    return {c: table[:, k].copy() for k, c in enumerate(wanted)}


def _depth_check(text: str, p: Path, what: str) -> None:
    # The C scanner recurses per nesting level; find a too-deep document before it does.
    depth, in_string, escape = 0, False, False
    for i, ch in enumerate(text):
        if in_string:
            if escape:
                escape = False
            elif ch == "\\":
                escape = True
            elif ch == '"':
                in_string = False
        elif ch == '"':
            in_string = True
        elif ch in "[{":
            depth += 1
            if depth > MAX_JSON_DEPTH:
                raise ValueError(
                    f"{what}: {p} line {_line_of(text, i)}: nested more than {MAX_JSON_DEPTH} "
                    "levels deep"
                )
        elif ch in "]}":
            depth -= 1


def load_json(path: str | Path, what: str, text: str | None = None) -> Any:
    """Parse a JSON file defensively (depth, integer size, NaN), naming file and line."""
    p = Path(path)
    if text is None:
        text = read_text(p, what, max_bytes=MAX_SIDECAR_BYTES)
    _depth_check(text, p, what)

    def integer(digits: str) -> int:
        count = len(digits.lstrip("-"))
        if count > _MAX_INT_DIGITS:
            match = _LONG_INT.search(text)
            line = f"line {_line_of(text, match.start())}: " if match else ""
            raise ValueError(
                f"{line}an integer of {count} digits; expected at most {_MAX_INT_DIGITS}"
            )
        return int(digits)

    def number(digits: str) -> float:
        value = float(digits)
        if not math.isfinite(value):
            raise ValueError(f"expected a finite number, got {digits[:40]}")
        return value

    def constant(name: str) -> Any:
        raise ValueError(f"expected a finite number, got {name}")

    try:
        return json.loads(text, parse_int=integer, parse_float=number, parse_constant=constant)
    except json.JSONDecodeError as error:
        raise ValueError(f"{what}: {p} line {error.lineno}: not valid JSON: {error.msg}") from None
    except (ValueError, RecursionError) as error:
        raise ValueError(f"{what}: {p}: {error}") from None
