"""Record the reference runs of every ready scenario (events, part counts, cycle times, signal log).

    python tests/regression/record.py OUT.json.gz

Each scenario runs as `workcell run` would with its own seed, capped at `CAP_S` simulated seconds
and `CAP_PARTS` finished parts so the comparison stays quick. The file holds what a later version of
the cell must reproduce (tests/test_regression_reference.py); it was made with the code before
the device blocks, so it is a reference the current code did not compute.
"""

from __future__ import annotations

import gzip
import json
import sys
from pathlib import Path

CAP_S = 90.0
CAP_PARTS = 4
SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def record(name: str) -> dict:
    from cell.runner import build_cell, run_cell, scenario_with
    from cell.scenario import load
    sc = load(name)
    parts = min(sc.run.parts, CAP_PARTS) if sc.run.parts else 0
    sc = scenario_with(sc, parts, min(sc.run.duration_s, CAP_S), None)
    cell = build_cell(sc)
    rep = run_cell(cell, sc.run.parts, sc.run.duration_s)
    keep = ("parts_released", "parts_completed", "parts_in_process", "parts_waiting",
            "parts_scrapped", "cycle_time_s", "sim_time_s")
    return {"parts": sc.run.parts, "duration_s": sc.run.duration_s,
            "report": {k: rep[k] for k in keep if k in rep},
            "events": [[e["t"], e["kind"], e["detail"]] for e in rep["events"]],
            "changes": [[round(t, 6), n, v] for t, n, v in cell.image.changes]}


def main(out: str) -> None:
    data = {p.stem: record(p.stem) for p in sorted(SCENARIOS.glob("*.toml"))}
    with gzip.open(out, "wt") as f:
        json.dump(data, f, separators=(",", ":"))


if __name__ == "__main__":
    main(sys.argv[1])
