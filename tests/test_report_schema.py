"""The run report against its JSON Schema (cell/report/schema.json): every ready scenario's report
validates, every key is always present, and a broken report fails.

One short run (one finished part) of every scenario in scenarios/, module-scoped. References
from outside the code under test: the schema file itself (draft 2020-12 metaschema, via the
jsonschema package), hand-made breakages of a valid report, and the throughput formula worked by
hand (finished parts over the run, per hour).
"""

from __future__ import annotations

import copy
import tomllib
from pathlib import Path
from typing import Any, Callable

import jsonschema
import pytest
from report_contract import schema_problems

from cell.report import format_report, report_schema
from cell.runner import run_scenario
from cell.scenario.loader import SCENARIOS_DIR

SCENARIOS = sorted(p.stem for p in SCENARIOS_DIR.glob("*.toml"))
PARTS = 1                      # one finished part: every section filled, the run short
WITHOUT_SAFETY = "robot_centred"
WITH_SAFETY = "safety_estop"
SECONDS_PER_HOUR = 3600.0
PYPROJECT = Path(__file__).resolve().parent.parent / "pyproject.toml"


@pytest.fixture(scope="module")
def reports() -> dict[str, dict[str, Any]]:
    return {name: run_scenario(str(SCENARIOS_DIR / f"{name}.toml"), parts=PARTS)
            for name in SCENARIOS}


def test_the_schema_is_a_valid_draft_2020_12_schema() -> None:
    schema = report_schema()
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    jsonschema.Draft202012Validator.check_schema(schema)


def _fixed_objects(node: Any, path: str = "$") -> list[tuple[str, dict[str, Any]]]:
    """Every object schema with named properties (not the `if`/`then` of a condition)."""
    out: list[tuple[str, dict[str, Any]]] = []
    if isinstance(node, dict):
        if "properties" in node:
            out.append((path, node))
        for k, v in node.items():
            if k not in ("if", "then"):
                out += _fixed_objects(v, f"{path}.{k}")
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out += _fixed_objects(v, f"{path}[{i}]")
    return out


def test_every_object_with_named_keys_requires_them_all_and_no_other() -> None:
    fixed = _fixed_objects(report_schema())
    assert {"$", "$.properties.safety", "$.properties.faults", "$.$defs.iso13855",
            "$.$defs.timeline_interval"} <= {path for path, _ in fixed}
    for path, node in fixed:
        assert sorted(node["required"]) == sorted(node["properties"]), path
        assert node["additionalProperties"] is False, path


def test_the_schema_ships_as_package_data() -> None:
    pyproject = tomllib.loads(PYPROJECT.read_text())
    assert "schema.json" in pyproject["tool"]["setuptools"]["package-data"]["cell.report"]
    assert any(dep.startswith("jsonschema")
               for dep in pyproject["project"]["optional-dependencies"]["test"])


@pytest.mark.parametrize("name", SCENARIOS)
def test_every_ready_scenario_report_validates(name: str, reports: dict[str, dict]) -> None:
    assert reports[name]["parts_completed"] == PARTS
    assert schema_problems(reports[name]) == []


def _key_tree(value: Any) -> Any:
    """The nested key names of the fixed-key objects of a report section."""
    if isinstance(value, dict):
        return {k: _key_tree(v) for k, v in value.items()}
    return None


def test_every_report_has_the_same_top_level_keys_in_the_same_order(
        reports: dict[str, dict]) -> None:
    first = list(reports[SCENARIOS[0]])
    for name in SCENARIOS:
        assert list(reports[name]) == first, name
    assert {"safety", "faults", "timeline", "contacts"} <= set(first)


def test_a_cell_without_safety_devices_reports_safety_disabled_with_the_same_keys(
        reports: dict[str, dict]) -> None:
    off = reports[WITHOUT_SAFETY]["safety"]
    on = reports[WITH_SAFETY]["safety"]
    assert off["enabled"] is False and on["enabled"] is True
    assert list(off) == list(on)
    for key in ("time_in_state_s", "time_lost_s", "iso13855"):
        assert sorted(_key_tree(off[key])) == sorted(_key_tree(on[key])), key


def test_a_disabled_safety_section_loses_nothing(reports: dict[str, dict]) -> None:
    r = reports[WITHOUT_SAFETY]
    s = r["safety"]
    assert s["time_lost_total_s"] == 0.0 and s["stops"] == 0 and s["power_cuts"] == 0
    assert set(s["time_lost_s"].values()) == {0.0}
    assert s["time_in_state_s"]["normal"] == r["sim_time_s"]
    by_hand = round(r["parts_completed"] / r["sim_time_s"] * SECONDS_PER_HOUR, 3)
    assert s["throughput_parts_per_h"] == by_hand == s["throughput_without_losses_parts_per_h"]
    assert s["events"] == [] and s["log"] == [] and s["iso13855"]["ok"] is None


def test_the_printed_report_says_safety_not_enabled_in_one_line(reports: dict[str, dict]) -> None:
    off = format_report(reports[WITHOUT_SAFETY]).splitlines()
    on = format_report(reports[WITH_SAFETY]).splitlines()
    assert [line for line in off if line.startswith("safety:")] == ["safety: not enabled"]
    [line] = [line for line in on if line.startswith("safety:")]
    assert "stops 1" in line and "enabled" not in line


def _drop(*path: str | int) -> Callable[[dict], None]:
    def go(r: dict) -> None:
        node = r
        for k in path[:-1]:
            node = node[k]
        del node[path[-1]]
    return go


def _set(value: Any, *path: str | int) -> Callable[[dict], None]:
    def go(r: dict) -> None:
        node = r
        for k in path[:-1]:
            node = node[k]
        node[path[-1]] = value
    return go


BREAKAGES: dict[str, tuple[Callable[[dict], None], str]] = {
    "top-level key dropped": (_drop("timeline"), "$"),
    "safety.enabled dropped": (_drop("safety", "enabled"), "$.safety"),
    "cycle-time figure dropped": (_drop("cycle_time_s", "p95"), "$.cycle_time_s"),
    "event level dropped": (_drop("events", 0, "level"), "$.events[0]"),
    "ISO 13855 figure dropped": (_drop("safety", "iso13855", "ok"), "$.safety.iso13855"),
    "count as text": (_set("1", "parts_completed"), "$.parts_completed"),
    "count as a bool": (_set(True, "parts_scrapped"), "$.parts_scrapped"),
    "count as a fraction": (_set(2.5, "parts_released"), "$.parts_released"),
    "time negative": (_set(-1.0, "sim_time_s"), "$.sim_time_s"),
    "fraction over one": (_set(1.5, "utilization", "r1", "busy"), "$.utilization.r1.busy"),
    "unknown key in a fixed section": (_set(0, "safety", "stop_count"), "$.safety"),
    "unknown utilization category": (_set("working", "timeline", 0, "category"),
                                     "$.timeline[0].category"),
    "MTBF as text": (_set("none", "faults", "mtbf_s"), "$.faults.mtbf_s"),
    "stops in a disabled safety section": (_set(2, "safety", "stops"), "$.safety.stops"),
}


@pytest.mark.parametrize("breakage", sorted(BREAKAGES))
def test_a_broken_report_fails_validation_where_it_is_broken(breakage: str,
                                                             reports: dict[str, dict]) -> None:
    broken = copy.deepcopy(reports[WITHOUT_SAFETY])
    change, where = BREAKAGES[breakage]
    change(broken)
    problems = schema_problems(broken)
    assert problems, breakage
    assert any(p.startswith(f"{where}: ") for p in problems), problems
