"""Sweep the mobile cell over the number of machines (1..6) and draw where the robot saturates.

    python bench/mobile_machines.py [--scenario mobile_rail] [--counts 1-6] [--duration S]
                                    [--workers N] [--png docs/mobile_machines.png] [--json PATH]

Each point is scenarios/mobile_rail.toml with n machining centres along the track
(cell.mobile_sweep.machines_variant) run for --duration simulated seconds; the table gives the
steady throughput, the busy shares and the run's interference estimate n = (Tm + Ts) / (Ts + Tr)
beside the simulated optimum.
"""

from __future__ import annotations

import argparse
import json
import sys

from cell.mobile_sweep import draw, format_rows, simulated_optimum, sweep_machines
from cell.scenario import resolve_path


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="mobile_rail")
    ap.add_argument("--counts", default="1-6", help="machine counts, e.g. 1-6 or 1,2,4")
    ap.add_argument("--duration", type=float, default=600.0, help="simulated seconds per point")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--png", default=None)
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    if "-" in args.counts:
        lo, hi = (int(v) for v in args.counts.split("-"))
        counts = list(range(lo, hi + 1))
    else:
        counts = [int(v) for v in args.counts.split(",")]
    path = str(resolve_path(args.scenario))
    rows = sweep_machines(path, counts, args.duration, args.seed, args.workers)
    print(format_rows(rows), file=sys.stdout)
    if args.png:
        draw(rows, args.png)
        print(f"wrote {args.png}", file=sys.stdout)
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"scenario": args.scenario, "duration_s": args.duration, "rows": rows,
                       "simulated_optimum": simulated_optimum(rows)}, fh, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
