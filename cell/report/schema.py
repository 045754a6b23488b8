"""The report's JSON Schema (`schema.json`, package data of cell.report), read from the package.

Read through importlib.resources, so it is found in a checkout, an editable install and a wheel.
"""

from __future__ import annotations

import json
from importlib import resources
from typing import Any

SCHEMA_FILE = "schema.json"


def schema_text() -> str:
    """The JSON Schema of the report as text (what `workcell schema` prints)."""
    return resources.files("cell.report").joinpath(SCHEMA_FILE).read_text(encoding="utf-8")


def report_schema() -> dict[str, Any]:
    """The JSON Schema of the report as a dict."""
    return json.loads(schema_text())
