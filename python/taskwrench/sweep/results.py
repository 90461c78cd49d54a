"""The results table: one row per finished unit, rebuilt from the unit files.

``results.parquet`` is written to a temporary file and renamed (with the umask's permissions), from the ``unit.json`` records of
the spec's units only: units of an earlier spec in the same folder never leak in, and an
interrupted sweep leaves a table of the units that did finish.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from taskwrench import __version__
from taskwrench.io import atomic_output
from taskwrench.sweep.unit import read_record

__all__ = ["COLUMNS", "collect_records", "results_table", "write_parquet"]

RESULTS_FORMAT = "taskwrench.sweep.results/1"
#: (name, Arrow type) of every column, in order: the unit's parameters, its status, the best
#: grasp's metrics, the search's counts and times, and the validation.
COLUMNS: tuple[tuple[str, str], ...] = (
    ("unit_id", "string"),
    ("index", "int64"),
    ("pair", "int64"),
    ("pair_name", "string"),
    ("object", "string"),
    ("task", "string"),
    ("hand", "string"),
    ("objective", "string"),
    ("seed", "int64"),
    ("friction", "float64"),
    ("f_max", "float64"),
    ("status", "string"),
    ("error", "string"),
    ("k", "float64"),
    ("q", "float64"),
    ("epsilon", "float64"),
    ("volume", "float64"),
    ("k_m", "float64"),
    ("force_closure", "bool"),
    ("n_contacts", "int64"),
    ("contact_links", "string"),
    ("best_candidate", "int64"),
    ("candidates", "int64"),
    ("evaluated", "int64"),
    ("valid", "int64"),
    ("screened", "int64"),
    ("grasps", "int64"),
    ("n_disturbances", "int64"),
    ("rho", "float64"),
    ("plan_seconds", "float64"),
    ("wall_seconds", "float64"),
    ("success_rate", "float64"),
    ("validated_grasps", "int64"),
    ("trials", "int64"),
)
#: Columns that measure time (or place), not results: two runs of one spec agree on all others.
TIMING_COLUMNS = ("plan_seconds", "wall_seconds")


def collect_records(units_dir: Path, units: list[Any]) -> dict[str, dict[str, Any]]:
    """The readable records of ``units`` under ``units_dir``, by unit id."""
    records = {}
    for unit in units:
        record = read_record(units_dir / unit.uid)
        if record is not None and record.get("parameters", {}).get("unit_id") == unit.uid:
            records[unit.uid] = record
    return records


def _row(record: dict[str, Any]) -> dict[str, Any]:
    row = dict(record["parameters"])
    row["status"] = record["status"]
    row["error"] = record.get("error")
    row.update(record.get("summary") or {})
    row["wall_seconds"] = record.get("wall_seconds")
    return row


def results_table(records: list[dict[str, Any]], metadata: dict[str, str] | None = None) -> Any:
    """A ``pyarrow.Table`` of the records, in unit order, with the :data:`COLUMNS` schema.

    ``metadata`` goes into the schema's key-value metadata (with ``format`` and the version).
    """
    import pyarrow as pa

    rows = sorted((_row(r) for r in records), key=lambda row: row["index"])
    meta = {"format": RESULTS_FORMAT, "taskwrench": __version__, **(metadata or {})}
    schema = pa.schema(
        [(name, getattr(pa, kind + "_" if kind == "bool" else kind)()) for name, kind in COLUMNS],
        metadata=meta,
    )
    columns = {name: [row.get(name) for row in rows] for name, _ in COLUMNS}
    return pa.Table.from_pydict(columns, schema=schema)


def write_parquet(table: Any, path: Path) -> Path:
    """Write ``table`` to ``path`` atomically (:func:`taskwrench.io.atomic_output`: a temporary
    file in the same folder, renamed; the umask's permissions, like every other output)."""
    import pyarrow.parquet as pq

    with atomic_output(path, "wb") as handle:
        pq.write_table(table, handle)
    return path
