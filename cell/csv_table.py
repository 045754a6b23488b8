"""Rows of nested figures written as one CSV table (`workcell sweep --csv`, `compare --csv`).

A nested dict becomes dotted columns (`cycle_time_s.mean`, `utilization.r1.busy`); a list (a
position, the scrapped parts) is one cell holding its JSON; None is an empty cell. Columns are
in the order they first appear, so rows of different cells (other devices) share one header.
"""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path
from typing import Any, Iterable

from cell.errors import CellError


def flatten(row: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """`{"a": {"b": 1}}` -> `{"a.b": 1}`; lists as JSON text."""
    out: dict[str, Any] = {}
    for k, v in row.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(flatten(v, key + "."))
        elif isinstance(v, (list, tuple)):
            out[key] = json.dumps(list(v))
        else:
            out[key] = v
    return out


def _cell(v: Any) -> Any:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    return v


def csv_text(rows: Iterable[dict[str, Any]]) -> str:
    """The rows as CSV text with one header line."""
    flat = [flatten(r) for r in rows]
    columns: dict[str, None] = {}
    for r in flat:
        columns.update(dict.fromkeys(r))
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(list(columns))
    for r in flat:
        w.writerow([_cell(r.get(c)) for c in columns])
    return buf.getvalue()


def write_csv(rows: Iterable[dict[str, Any]], path: str) -> None:
    """Write the rows as CSV to `path` ('-' for stdout)."""
    text = csv_text(rows)
    if path == "-":
        print(text, end="")
        return
    try:
        Path(path).write_text(text)
    except OSError as exc:
        raise CellError(f"{path}: cannot write the CSV: {exc.strerror}") from None
