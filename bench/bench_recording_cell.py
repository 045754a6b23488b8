"""Recording overhead of a whole cell run: the default scenario with and without `--rrd`.

Two copies of the default scenario run side by side in one process, one with a recorder and one
without, advancing in alternating 1 s chunks of simulated time (the order swapped every chunk),
so that both see the same load on a shared machine; the runs are deterministic, so both simulate
exactly the same thing. The recorded copy's extra time in the loop (frames, `due` calls, cache
effects) is the difference of the two loop totals; to it are added the once-per-run costs of a
recording, each timed directly: importing Rerun (in a fresh process, as `workcell run --rrd`
pays it), `attach_recorder` (the static geometry) and `finish_recording` (the discrete series and
writing the .rrd). Issue 5's target: at most 10 % extra wall time.

    /tmp/venv/bin/python bench/bench_recording_cell.py [--parts 10] [--json PATH]

Not a test: nothing here asserts on wall time.
"""

from __future__ import annotations

import argparse
import json
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import mujoco

from cell.runner import build_cell, make_report, scenario_with
from cell.scenario import load

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_JSON = ROOT / "bench" / "results" / "bench_recording_cell.json"
PARTS = 10              # the brief: the default scenario, 10 parts
CHUNK_S = 1.0           # simulated seconds per alternation (cell.runner.run_cell's chunk)
TARGET_RATIO = 1.10     # issue 5: recording adds at most 10 % to the wall time
IMPORT_PROBE = ("import time; import cell.runner; t0 = time.perf_counter(); "
                "import cell.recording.session; print(time.perf_counter() - t0)")
IMPORT_REPEATS = 3


def import_cost_s() -> float:
    """Wall time to import the recording (Rerun) after the runner, in a fresh process (min)."""
    runs = [float(subprocess.run([sys.executable, "-c", IMPORT_PROBE], capture_output=True,
                                 text=True, check=True, cwd=ROOT).stdout.strip())
            for _ in range(IMPORT_REPEATS)]
    return min(runs)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--parts", type=int, default=PARTS)
    parser.add_argument("--json", type=Path, default=DEFAULT_JSON)
    args = parser.parse_args()
    import_s = import_cost_s()
    from cell.recording.session import attach_recorder, finish_recording, make_recorder

    scenario = scenario_with(load(None), args.parts, None, None)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "run.rrd"
        plain = build_cell(scenario)
        recorder = make_recorder(scenario, path)
        recorded = build_cell(scenario, recorder=recorder)
        t0 = time.perf_counter()
        attach_recorder(recorded, recorder)
        attach_s = time.perf_counter() - t0
        loop = {"plain": 0.0, "recorded": 0.0}
        cells = [("plain", plain), ("recorded", recorded)]
        chunk = 0
        while plain.plant.ledger.counts()["parts_completed"] < args.parts \
                and plain.sim.t < scenario.run.duration_s - 1e-9:
            until = plain.sim.t + CHUNK_S
            for key, c in (cells if chunk % 2 == 0 else cells[::-1]):
                t0 = time.perf_counter()
                c.sim.advance(until)
                loop[key] += time.perf_counter() - t0
            chunk += 1
        report = make_report(recorded, loop["recorded"])
        t0 = time.perf_counter()
        finish_recording(recorded, recorder, report, path)
        finish_s = time.perf_counter() - t0
        rrd_bytes = path.stat().st_size
    frames = recorder.recorder.frame_count
    in_loop = loop["recorded"] - loop["plain"]
    extra = import_s + attach_s + in_loop + finish_s
    ratio = (loop["plain"] + extra) / loop["plain"]
    result = {
        "bench": "recording_cell", "scenario": scenario.name, "parts": args.parts,
        "parts_completed": report["parts_completed"], "sim_s": report["sim_time_s"],
        "frames": frames, "rate_hz": recorder.rate_hz, "chunks": chunk,
        "loop_plain_s": loop["plain"], "loop_recorded_s": loop["recorded"],
        "loop_ratio": loop["recorded"] / loop["plain"], "in_loop_extra_s": in_loop,
        "in_loop_per_frame_us": in_loop / frames * 1e6,
        "recorder_frames_s": recorded.sim.wall_record_s,
        "import_rerun_s": import_s, "attach_s": attach_s, "finish_s": finish_s,
        "extra_s": extra, "ratio": ratio, "target_ratio": TARGET_RATIO, "rrd_bytes": rrd_bytes,
        "python": platform.python_version(), "mujoco": mujoco.__version__,
    }
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(result, indent=2) + "\n")
    print(f"{scenario.name}, {report['parts_completed']} parts, {report['sim_time_s']:.1f} s sim, "
          f"{frames} frames at {recorder.rate_hz:g} Hz, two copies interleaved in {chunk} chunks")
    print(f"loop: plain {loop['plain']:.2f} s, recorded {loop['recorded']:.2f} s "
          f"(+{in_loop:.2f} s = {in_loop / frames * 1e6:.0f} us per frame; the loop's own "
          f"record timer {recorded.sim.wall_record_s:.2f} s)")
    print(f"once per run: import Rerun {import_s:.2f} s, attach (geometry) {attach_s:.2f} s, "
          f"finish (series + save) {finish_s:.2f} s")
    print(f"overhead ratio {ratio:.3f} (target <= {TARGET_RATIO:.2f}); .rrd {rrd_bytes / 1e6:.1f} MB; "
          f"wrote {args.json}")


if __name__ == "__main__":
    main()
