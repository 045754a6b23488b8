"""The mobile cell over the number of machines (cell.mobile_sweep): throughput rises with the
machines until the robot saturates, and the interference estimate n = (Tm + Ts) / (Ts + Tr)
beside the simulated optimum.

Short runs of scenarios/mobile_rail.toml with short machining (MACHINING_S), so one robot
saturates at two machines: the estimate from the measured times says so too (the README,
"Mobile work cell", says why the two may differ by a machine).
"""

from __future__ import annotations

import dataclasses
import math

import pytest

from cell.mobile_sweep import machines_variant, run_count, simulated_optimum
from cell.scenario import load, resolve_path

MACHINING_S = 8.0
DURATION_S = 100.0
COUNTS = (1, 2, 3)


@pytest.fixture(scope="module")
def rows(tmp_path_factory: pytest.TempPathFactory) -> list[dict]:
    text = resolve_path("mobile_rail").read_text().replace("machining_time_s = 30.0",
                                                           f"machining_time_s = {MACHINING_S}")
    path = tmp_path_factory.mktemp("mobile_sweep") / "short.toml"
    path.write_text(text)
    return [run_count((str(path), n, DURATION_S, 1)) for n in COUNTS]


def test_variants_place_machines_along_the_track():
    base = load("mobile_rail")
    six = machines_variant(base, 6)
    xs = [mc.xyz[0] for mc in six.all_machines]
    assert xs == pytest.approx([0.6 + 1.2 * k for k in range(6)])
    assert six.rail.length_m == pytest.approx(xs[-1])
    one = machines_variant(base, 1)
    assert [mc.name for mc in one.all_machines] == ["mc1"]
    assert one.rail.length_m == base.rail.length_m


def test_throughput_rises_until_the_robot_saturates(rows):
    tp = {r["machines"]: r["throughput_per_hour"] for r in rows}
    busy = {r["machines"]: r["robot_busy"] for r in rows}
    assert all(r["contacts"] == 0 for r in rows)
    assert tp[2] > 1.3 * tp[1]            # a second machine nearly doubles the output
    assert tp[3] < 1.1 * tp[2]            # a third adds little: the robot is the bottleneck
    assert busy[1] < busy[2] < 1.0 and busy[3] > 0.85


def test_interference_estimate_beside_the_simulated_optimum(rows):
    """The estimate from the saturated run's measured times lies within a machine of the
    simulated optimum (the fewest machines reaching 95 % of the highest throughput)."""
    best = simulated_optimum(rows)
    estimate = rows[-1]["interference_n"]
    assert best == 2
    assert math.floor(estimate) <= best <= math.ceil(estimate) + 1
