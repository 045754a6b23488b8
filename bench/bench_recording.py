"""Recording overhead: the arm6 scene under random servo motion, with and without a Recorder.

60 s of simulated time at the model's 2 ms step, frames at 30 Hz (issue 5 defaults). The recorded
loop does what the simulation loop does: `due`, `frame`, `robot` (joints, TCP, speed) every
frame, a signal change every second, and `save` at the end (included in its wall time). Runs
alternate baseline / recorded and the medians are compared, so both see the same machine load.

    /tmp/venv/bin/python bench/bench_recording.py [--sim-s 60] [--repeats 3] [--json PATH]

Prints the ratio recorded / baseline, split into the once-per-run part (static geometry and
`save`) and the per-frame part, and writes the figures as JSON. Not a test: nothing here
asserts on wall time.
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
import numpy as np

from cell.paths import MODELS_DIR, model_path
from cell.recording import Recorder

SCENE = model_path("arm6", "scene.xml")
DEFAULT_JSON = Path(__file__).resolve().parent / "results" / "bench_recording.json"
SIM_S = 60.0            # issue 5 bench: 60 s of simulated time
RATE_HZ = 30.0          # issue 5: default frame rate
TARGET_PERIOD_S = 0.5   # a new random servo target twice a second
MOTION_FRACTION = 0.5   # targets drawn within this fraction of each joint's control range
SEED = 1


def loop(model: mujoco.MjModel, sim_s: float, rec: Recorder | None,
         out: Path | None) -> tuple[float, float, float]:
    """Run the random-motion loop: (wall s, of which geometry + save s, of which calls s).

    The calls figure is the time measured inside the loop's recorder calls (due, frame, robot,
    signals): a direct measure of the per-frame cost, not the small difference of two totals.
    """
    data = mujoco.MjData(model)
    rng = np.random.default_rng(SEED)
    lo = MOTION_FRACTION * model.actuator_ctrlrange[:, 0]
    hi = MOTION_FRACTION * model.actuator_ctrlrange[:, 1]
    tcp = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, "tcp")
    start, goal = np.zeros(model.nu), rng.uniform(lo, hi)
    steps_per_target = round(TARGET_PERIOD_S / model.opt.timestep)
    n_steps = round(sim_s / model.opt.timestep)
    qpos, qvel, force, site_xpos = data.qpos, data.qvel, data.actuator_force, data.site_xpos
    last_tcp, last_t = np.array(site_xpos[tcp]), 0.0
    t0 = time.perf_counter()
    if rec is not None:
        rec.log_static_geometry()
    fixed = time.perf_counter() - t0
    calls = 0.0
    clock = time.perf_counter
    for k in range(n_steps):
        phase = k % steps_per_target
        if phase == 0:
            start, goal = goal, rng.uniform(lo, hi)
        data.ctrl[:] = start + (goal - start) * (phase / steps_per_target)
        mujoco.mj_step(model, data)
        t = data.time              # both loops read the clock: a simulation loop always does
        if rec is not None:
            c0 = clock()
            if rec.due(t):
                p = site_xpos[tcp]
                speed = float(np.linalg.norm(p - last_tcp) / (t - last_t)) if t > last_t else 0.0
                last_tcp[:], last_t = p, t
                rec.frame(t, data)
                rec.robot(t, qpos, qvel, force, p, speed, 0.25 if (t % 10.0) < 5.0 else np.inf)
            if phase == 0 and k % (2 * steps_per_target) == 0:
                rec.signals([(t, "cv1.run", bool(k % (4 * steps_per_target)))])
            calls += clock() - c0
    if rec is not None and out is not None:
        t_save = time.perf_counter()
        rec.save(out)
        fixed += time.perf_counter() - t_save
    return time.perf_counter() - t0, fixed, calls


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sim-s", type=float, default=SIM_S)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", type=Path, default=DEFAULT_JSON)
    args = parser.parse_args()
    model = mujoco.MjModel.from_xml_path(str(SCENE))
    base, recorded, fixed, inloop, sizes, frames = [], [], [], [], [], 0
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.repeats):
            base.append(loop(model, args.sim_s, None, None)[0])
            path = Path(tmp) / f"run{i}.rrd"
            rec = Recorder(model, recording_id_seed="bench", rate_hz=RATE_HZ)
            wall, once, calls = loop(model, args.sim_s, rec, path)
            recorded.append(wall)
            fixed.append(once)
            inloop.append(calls)
            sizes.append(path.stat().st_size)
            frames = rec.frame_count
    b, r, f = statistics.median(base), statistics.median(recorded), statistics.median(fixed)
    c = statistics.median(inloop)
    per_frame_us = c / frames * 1e6
    direct = (b + f + c) / b
    result = {
        "bench": "recording", "scene": str(SCENE.relative_to(MODELS_DIR.parent)), "sim_s": args.sim_s,
        "timestep_s": model.opt.timestep, "rate_hz": RATE_HZ, "frames": frames,
        "moving_bodies": int(np.count_nonzero(model.body_weldid)),
        "repeats": args.repeats, "baseline_wall_s": base, "recorded_wall_s": recorded,
        "baseline_median_s": b, "recorded_median_s": r, "ratio": r / b,
        "geometry_and_save_median_s": f, "recorder_calls_median_s": c,
        "recorder_calls_per_frame_us": per_frame_us,
        "ratio_measured_inside": direct, "ratio_per_frame_part_only": (b + c) / b,
        "rrd_bytes": sizes[-1],
        "python": platform.python_version(), "mujoco": mujoco.__version__,
    }
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(result, indent=2) + "\n")
    print(f"arm6, {args.sim_s:.0f} s sim at {model.opt.timestep * 1e3:.0f} ms, {frames} frames "
          f"at {RATE_HZ:.0f} Hz: baseline {b:.3f} s, recorded {r:.3f} s (save included)")
    print(f"ratio recorded/baseline = {r / b:.3f} (totals); measured inside: {direct:.3f} = "
          f"once per run {f * 1e3:.0f} ms (geometry + save) + recorder calls "
          f"{per_frame_us:.1f} us per frame (ratio {(b + c) / b:.3f} for that part alone)")
    print(f".rrd {sizes[-1] / 1e6:.2f} MB")
    print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
