"""Run a continuous in-line line over belt speeds and show where its analytic estimate stops holding.

    python bench/continuous_speed.py [--scenario in_line_continuous] [--speeds 0.04,0.06,0.08,0.09]
                                     [--duration S] [--workers N] [--json PATH]

Each point is the scenario with `transfer.speed_mps` set, run for --duration simulated seconds.
A row gives the analytic rate (speed / pitch, parts per hour) beside the simulated one (parts
completed over the run after the first), the parts each station missed and why, the tracking
error while in sync (RMS over the parts, largest) and the seam deviation's largest, and the
speed up to which the estimate holds (the lowest station limit) with the station and limit.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from typing import Any

from cell.runner import build_cell, run_cell
from cell.scenario import load, resolve_path

SECONDS_PER_HOUR = 3600.0


def point(path: str, speed: float, duration_s: float) -> dict[str, Any]:
    """One run of the scenario at belt speed `speed` (m/s)."""
    sc = load(path)
    sc = dataclasses.replace(sc, transfer=dataclasses.replace(sc.transfer, speed_mps=speed))
    r = run_cell(build_cell(sc), 0, duration_s)
    tf = r["transfer"]
    return {"speed_mps": speed, "analytic_per_hour": tf["analytic"]["parts_per_s"] * SECONDS_PER_HOUR,
            "throughput_per_hour": r["throughput_per_hour"],
            "parts_completed": r["parts_completed"], "parts_missed": r["parts_missed"],
            "missed": {st: {c: n for c, n in v["missed_by_cause"].items() if n}
                       for st, v in tf["per_station"].items()},
            "tracking_rms_mm": tf["tracking_rms_mm"], "tracking_max_mm": tf["tracking_max_mm"],
            "seam_max_mm": max((s["seam_max_mm"] or 0.0) for s in r["stations"].values()),
            "holds_up_to_mps": tf["analytic"]["holds_up_to_mps"],
            "limited_by": f"{tf['analytic']['limited_by']} {tf['analytic']['limit']}"}


def format_rows(rows: list[dict[str, Any]]) -> str:
    head = (f"{'speed m/s':>9}  {'analytic/h':>10}  {'sim/h':>7}  {'done':>4}  {'missed':>6}  "
            f"{'track RMS/max mm':>16}  {'seam max mm':>11}  missed by station and cause")
    lines = [head]
    for p in rows:
        why = "; ".join(f"{st}: " + ", ".join(f"{c} {n}" for c, n in m.items())
                        for st, m in p["missed"].items() if m) or "-"
        lines.append(f"{p['speed_mps']:>9.3f}  {p['analytic_per_hour']:>10.1f}  "
                     f"{p['throughput_per_hour']:>7.1f}  {p['parts_completed']:>4}  "
                     f"{p['parts_missed']:>6}  {p['tracking_rms_mm']:>7.2f} / {p['tracking_max_mm']:<6.2f}"
                     f"  {p['seam_max_mm']:>11.2f}  {why}")
    last = rows[-1]
    lines.append(f"the estimate holds up to {last['holds_up_to_mps']:.4f} m/s ({last['limited_by']})")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="in_line_continuous")
    ap.add_argument("--speeds", default="0.04,0.06,0.08,0.09", help="belt speeds, m/s")
    ap.add_argument("--duration", type=float, default=120.0, help="simulated seconds per point")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    speeds = [float(v) for v in args.speeds.split(",")]
    path = str(resolve_path(args.scenario))
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        rows = list(pool.map(point, [path] * len(speeds), speeds, [args.duration] * len(speeds)))
    print(format_rows(rows), file=sys.stdout)
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"scenario": args.scenario, "duration_s": args.duration, "rows": rows}, fh,
                      indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
