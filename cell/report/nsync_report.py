"""The `transfer` section of a non-synchronous (power-and-free) line.

Buffer occupancy before each station over time (its capacity, time-weighted mean, maximum and
every change `[t_s, carriers]`, measured on the carriers' poses in MuJoCo: the loop block);
per station the time blocked (work done, no room downstream) and starved (no carrier), from its
stop's controller; the carriers' laps; the measured cycle (mean time between parts finished,
the first part left out: the line filling) and throughput; the analytic estimate: each
station's mean time over the mix (its programs, planned from home, plus a carrier exchange),
the bottleneck the slowest, Tc its mean time (buffers decouple the stations).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from cell.sim.parts import FINISHED


def _cycle_s(cell: Any) -> float | None:
    done = sorted(p.completed_s for p in cell.plant.ledger.parts
                  if p.state == FINISHED and p.completed_s is not None)
    return float((done[-1] - done[0]) / (len(done) - 1)) if len(done) > 1 else None


def nsync_transfer_section(cell: Any, stations: dict[str, Any]) -> dict[str, Any]:
    """The figures of `transfer` of kind non_synchronous (see the module docstring; the report
    adds `kind`)."""
    from cell.compose.inline_nsync import handling_time_s, shares
    sc, tf = cell.scenario, cell.scenario.transfer
    loop = cell.loop.report(float(cell.sim.t))
    times = cell.station_times_s()
    analytic, _ = cell.analytic()
    cycle = _cycle_s(cell)
    released: dict[str, int] = {}
    for part in cell.plant.ledger.parts:
        kind = getattr(part, "part_type", "")
        released[kind] = released.get(kind, 0) + 1
    per_station = {}
    for stop in cell.stops:
        cats = stop.time_by_category()
        per_station[stop.config.station] = {
            "blocked_s": cats["blocked"], "starved_s": cats["starved"], "busy_s": cats["busy"],
            "passed": stop.passed,
            "parts_by_type": {k: len(v) for k, v in sorted(stop.work_s.items())},
            "work_by_type_s": {k: float(np.mean(v)) for k, v in sorted(stop.work_s.items())}}
    return {
        "name": tf.name,
        "pitch_m": tf.pitch_m,
        "speed_mps": tf.speed_mps,
        "carriers": tf.carriers,
        "carrier_laps": int(cell.units[0].carried),
        "buffer_capacity": tf.buffer_capacity,
        "buffers": loop["buffers"],
        "stations": per_station,
        "mix": shares(sc),
        "parts_by_type": released,
        "handling_time_s": handling_time_s(sc),
        "station_times_analytic_s": times,
        "station_times_by_type_analytic_s": cell.type_times_s(),
        "bottleneck": max(times, key=times.get) if times else None,
        "cycle_s": cycle,
        "throughput_per_h": 3600.0 / cycle if cycle else None,
        "analytic_cycle_s": analytic,
        "analytic_throughput_per_h": 3600.0 / analytic if analytic > 0 else None,
    }


def nsync_summary(tf: dict[str, Any]) -> str:
    """The printed report's lines for the `transfer` of kind non_synchronous."""
    def f(v: float | None, unit: str = " s") -> str:
        return "-" if v is None else f"{v:.2f}{unit}"
    bufs = ", ".join(f"{st} mean {b['mean']:.2f} max {b['max']}/{b['capacity']}"
                     for st, b in tf["buffers"].items())
    stations = ", ".join(f"{st} blocked {f(v['blocked_s'])} starved {f(v['starved_s'])}"
                         for st, v in tf["stations"].items())
    return (f"transfer {tf['name']} non_synchronous: {tf['carriers']} carriers, "
            f"{tf['carrier_laps']} laps; buffers: {bufs}\n"
            f"  {stations}\n"
            f"  bottleneck {tf['bottleneck']}; cycle {f(tf['cycle_s'])} "
            f"({f(tf['throughput_per_h'], ' parts/h')}), analytic Tc = the bottleneck's mean over "
            f"the mix = {f(tf['analytic_cycle_s'])} (carrier exchange {f(tf['handling_time_s'])})")
