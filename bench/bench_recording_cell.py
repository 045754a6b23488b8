"""Recording overhead of a whole cell run: the default scenario with and without `--rrd`.

Each repeat runs `run_scenario(None, parts=N)` once without and once with a recording (in
alternating order, so both see the same machine load) and times the whole call: build, run,
and for the recorded one, the static geometry, the frames and writing the .rrd. The recorded
run's time is split into the part spent at the end (`finish_recording`: discrete series and
save) and the rest. Issue 5's target: at most 10 % extra wall time.

    /tmp/venv/bin/python bench/bench_recording_cell.py [--parts 10] [--repeats 1] [--json PATH]

Not a test: nothing here asserts on wall time.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import tempfile
import time
from pathlib import Path

import mujoco
import rerun as rr

import cell.recording.session as session
from cell.runner import run_scenario

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_JSON = ROOT / "bench" / "results" / "bench_recording_cell.json"
PARTS = 10              # the brief: the default scenario, 10 parts
TARGET_RATIO = 1.10     # issue 5: recording adds at most 10 % to the wall time


def timed_run(parts: int, rrd: Path | None) -> dict:
    """Wall time of one run_scenario call, and of its finish_recording part."""
    spent = {"finish_s": 0.0}
    real = session.finish_recording

    def finish(cell, recorder, report, path):
        t0 = time.perf_counter()
        out = real(cell, recorder, report, path)
        spent["finish_s"] = time.perf_counter() - t0
        spent["frames"] = recorder.recorder.frame_count
        return out

    session.finish_recording = finish
    try:
        t0 = time.perf_counter()
        report = run_scenario(None, parts=parts, rrd=None if rrd is None else str(rrd))
        wall = time.perf_counter() - t0
    finally:
        session.finish_recording = real
    return {"wall_s": wall, "sim_s": report["sim_time_s"], "parts": report["parts_completed"],
            "loop_wall_s": report["wall_time_s"], **spent,
            "rrd_bytes": rrd.stat().st_size if rrd is not None else 0}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--parts", type=int, default=PARTS)
    parser.add_argument("--repeats", type=int, default=1)
    parser.add_argument("--json", type=Path, default=DEFAULT_JSON)
    args = parser.parse_args()
    base, recorded = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.repeats):
            path = Path(tmp) / f"run{i}.rrd"
            if i % 2 == 0:
                base.append(timed_run(args.parts, None))
                recorded.append(timed_run(args.parts, path))
            else:
                recorded.append(timed_run(args.parts, path))
                base.append(timed_run(args.parts, None))
    b = statistics.median(r["wall_s"] for r in base)
    r = statistics.median(x["wall_s"] for x in recorded)
    loop_b = statistics.median(x["loop_wall_s"] for x in base)
    loop_r = statistics.median(x["loop_wall_s"] for x in recorded)
    fin = statistics.median(x["finish_s"] for x in recorded)
    last = recorded[-1]
    result = {
        "bench": "recording_cell", "scenario": "robot_centred (default)", "parts": args.parts,
        "repeats": args.repeats, "sim_s": last["sim_s"], "frames": last["frames"],
        "baseline_wall_s": [x["wall_s"] for x in base],
        "recorded_wall_s": [x["wall_s"] for x in recorded],
        "baseline_median_s": b, "recorded_median_s": r, "ratio": r / b,
        "loop_ratio": loop_r / loop_b, "finish_recording_median_s": fin,
        "rrd_bytes": last["rrd_bytes"], "target_ratio": TARGET_RATIO,
        "python": platform.python_version(), "mujoco": mujoco.__version__,
        "rerun": rr.__version__,
    }
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(result, indent=2) + "\n")
    print(f"default scenario, {args.parts} parts, {last['sim_s']:.1f} s sim, {last['frames']} "
          f"frames: without --rrd {b:.2f} s, with --rrd {r:.2f} s (wall, whole run_scenario)")
    print(f"overhead ratio {r / b:.3f} (target <= {TARGET_RATIO:.2f}); run loop alone "
          f"{loop_r / loop_b:.3f}; finish_recording (series + save) {fin:.2f} s; "
          f".rrd {last['rrd_bytes'] / 1e6:.1f} MB")
    print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
