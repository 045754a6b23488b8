"""Recording overhead of a whole cell run: the default scenario with and without `--rrd`.

Three copies of the default scenario run side by side in one process, two without a recorder and
one with, advancing in 1 s chunks of simulated time (the order rotated every chunk), so that all
see the same load on a shared machine; the runs are deterministic, so all simulate exactly the
same thing. The recorded copy's extra time in the loop (frames, `due` calls, cache effects) is its
loop total minus the plain copies' mean; the two plain copies' difference is the noise floor of
that figure (measured: 1-4 % on this 2-core machine shared with other jobs). The loop's own
record timer around each frame gives the in-loop part directly. To either are added the once-per-run costs of a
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

BENCH_DIR = Path(__file__).resolve().parent
DEFAULT_JSON = BENCH_DIR / "results" / "bench_recording_cell.json"
PARTS = 10              # the brief: the default scenario, 10 parts
CHUNK_S = 1.0           # simulated seconds per alternation (cell.runner.run_cell's chunk)
TARGET_RATIO = 1.10     # issue 5: recording adds at most 10 % to the wall time
IMPORT_PROBE = ("import time; import cell.runner; t0 = time.perf_counter(); "
                "import cell.recording.session; print(time.perf_counter() - t0)")
IMPORT_REPEATS = 3


def import_cost_s() -> float:
    """Wall time to import the recording (Rerun) after the runner, in a fresh process (min)."""
    runs = [float(subprocess.run([sys.executable, "-c", IMPORT_PROBE], capture_output=True,
                                 text=True, check=True, cwd=BENCH_DIR.parent).stdout.strip())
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
        control = build_cell(scenario)
        recorder = make_recorder(scenario, path)
        recorded = build_cell(scenario, recorder=recorder)
        t0 = time.perf_counter()
        attach_recorder(recorded, recorder)
        attach_s = time.perf_counter() - t0
        loop = {"plain": 0.0, "control": 0.0, "recorded": 0.0}
        cells = [("plain", plain), ("control", control), ("recorded", recorded)]
        chunk = 0
        while plain.plant.ledger.counts()["parts_completed"] < args.parts \
                and plain.sim.t < scenario.run.duration_s - 1e-9:
            until = plain.sim.t + CHUNK_S
            k = chunk % len(cells)
            for key, c in cells[k:] + cells[:k]:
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
    plain_s = 0.5 * (loop["plain"] + loop["control"])
    noise = abs(loop["control"] - loop["plain"]) / plain_s
    in_loop = loop["recorded"] - plain_s
    extra = import_s + attach_s + in_loop + finish_s
    ratio = (plain_s + extra) / plain_s
    # The same with the in-loop part timed directly (the loop's record timer around every frame)
    # instead of the difference of two totals, which carries the machine's load noise.
    direct = import_s + attach_s + recorded.sim.wall_record_s + finish_s
    ratio_direct = (plain_s + direct) / plain_s
    result = {
        "bench": "recording_cell", "scenario": scenario.name, "parts": args.parts,
        "parts_completed": report["parts_completed"], "sim_s": report["sim_time_s"],
        "frames": frames, "rate_hz": recorder.rate_hz, "chunks": chunk,
        "loop_plain_s": loop["plain"], "loop_control_s": loop["control"],
        "loop_recorded_s": loop["recorded"], "noise_floor": noise,
        "loop_ratio": loop["recorded"] / plain_s, "in_loop_extra_s": in_loop,
        "in_loop_per_frame_us": in_loop / frames * 1e6,
        "recorder_frames_s": recorded.sim.wall_record_s,
        "import_rerun_s": import_s, "attach_s": attach_s, "finish_s": finish_s,
        "extra_s": extra, "ratio": ratio, "extra_direct_s": direct, "ratio_direct": ratio_direct, "target_ratio": TARGET_RATIO, "rrd_bytes": rrd_bytes,
        "python": platform.python_version(), "mujoco": mujoco.__version__,
    }
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(result, indent=2) + "\n")
    print(f"{scenario.name}, {report['parts_completed']} parts, {report['sim_time_s']:.1f} s sim, "
          f"{frames} frames at {recorder.rate_hz:g} Hz, three copies interleaved in {chunk} chunks")
    print(f"loop: plain {loop['plain']:.2f} s and {loop['control']:.2f} s (noise floor "
          f"{noise * 100:.1f} %), recorded {loop['recorded']:.2f} s "
          f"(+{in_loop:.2f} s = {in_loop / frames * 1e6:.0f} us per frame; the loop's own "
          f"record timer {recorded.sim.wall_record_s:.2f} s)")
    print(f"once per run: import Rerun {import_s:.2f} s, attach (geometry) {attach_s:.2f} s, "
          f"finish (series + save) {finish_s:.2f} s")
    print(f"overhead ratio {ratio:.3f} from the loop difference, {ratio_direct:.3f} with the frames "
          f"timed directly (target <= {TARGET_RATIO:.2f}); .rrd {rrd_bytes / 1e6:.1f} MB; "
          f"wrote {args.json}")


if __name__ == "__main__":
    main()
