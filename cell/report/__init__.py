"""The run's report: assembled in one place, described by one JSON Schema, printed as text.

- `make_report(cell, wall_time_s)` (cell.report.assemble) puts the sections together, each from
  the piece that owns its data; every key is always present (a cell without safety devices has
  `"safety": {"enabled": false, ...}` with the keys of an enabled one).
- `schema.json` is the report's JSON Schema (draft 2020-12); `report_schema()` loads it and
  `workcell schema` prints it.
- `format_report(report)` is the text `workcell run` prints.
The JSON keys are a contract users script against: extend them, never rename or drop them.
"""

from cell.report.assemble import build_report, make_report, safety_section
from cell.report.format import WAIT_SHOWN_S, format_report
from cell.report.production import cycle_times, production_section, scrapped_parts, stats
from cell.report.schema import SCHEMA_FILE, report_schema, schema_text

__all__ = ["SCHEMA_FILE", "WAIT_SHOWN_S", "build_report", "cycle_times", "format_report",
           "make_report", "production_section", "report_schema", "safety_section", "schema_text",
           "scrapped_parts", "stats"]
