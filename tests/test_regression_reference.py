"""Every ready scenario against its reference run, recorded before the device blocks.

tests/regression/reference.json.gz holds, per scenario, the events, part counts, cycle times and
the whole signal log of a capped run (tests/regression/record.py) made with the code as it was
before the plant was split into device blocks. The cell must reproduce it: the same signal
changes at the same times, the same events, the same counts and cycle times.

One change is by design: a cell with one machining centre names its machine jobs as a cell with
several does (`load` became `load.mc1`), so the reference's job names are renamed before the
comparison (`_renamed`); nothing else is.
"""

from __future__ import annotations

import gzip
import json
import math
import re
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent / "regression"
sys.path.insert(0, str(HERE))
from record import record  # noqa: E402

with gzip.open(HERE / "reference.json.gz", "rt") as _f:
    REFERENCE: dict = json.load(_f)

# The machine jobs that took their machine's name in one-machine cells.
MACHINE_JOBS = ("wait_machine", "load", "load_retract", "unload", "unload_retract")


def _renamed(ref: dict) -> dict:
    """The reference run with one-machine job names as they are now (`load` -> `load.mc1`)."""
    changes = [[t, n, f"{v}.mc1" if n == "r1.job" and v in MACHINE_JOBS else v]
               for t, n, v in ref["changes"]]
    return {**ref, "changes": changes}


def _same_number(a, b) -> bool:
    if isinstance(a, float) or isinstance(b, float):
        return math.isclose(a, b, rel_tol=0.0, abs_tol=1e-9)
    return a == b


@pytest.fixture(scope="module", params=sorted(REFERENCE))
def pair(request):
    name = request.param
    return name, _renamed(REFERENCE[name]), json.loads(json.dumps(record(name)))


def test_same_counts_and_cycle_times(pair):
    name, ref, now = pair
    for key, value in ref["report"].items():
        if isinstance(value, dict):
            for k, v in value.items():
                assert _same_number(now["report"][key][k], v), (name, key, k)
        else:
            assert _same_number(now["report"][key], value), (name, key)


def _events(run: dict) -> list:
    """Events with the scenario file's folder dropped (the reference was made in another checkout)."""
    return [[t, kind, re.sub(r"\S*/scenarios/", "scenarios/", detail)] for t, kind, detail in run["events"]]


def test_same_events(pair):
    name, ref, now = pair
    assert _events(now) == _events(ref), name


def test_same_signal_log(pair):
    name, ref, now = pair
    assert len(now["changes"]) == len(ref["changes"]), name
    for i, (a, b) in enumerate(zip(now["changes"], ref["changes"])):
        assert a == b, (name, i, a, b)
