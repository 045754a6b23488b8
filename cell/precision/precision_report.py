"""`workcell robot precision`: control and spatial resolution of arm6, and its ISO 9283 AP and RP.

`precision_report(seed, cycles)` returns the figures as a JSON-ready dict (lengths in mm, angles
in deg or urad as the keys say); `format_precision(report)` prints them as tables.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from cell.errors import CellError
from cell.paths import MODELS_DIR
from cell.precision.iso9283 import CYCLES, POSE_NAMES, PoseCharacteristics
from cell.precision.pose_test import joint_commands, run_pose_test
from cell.precision.resolution import SpatialResolution, spatial_resolution
from cell.precision.setup import PrecisionSetup, arm6_precision_setup

MAX_CYCLES = 10000   # keeps a run to seconds
_MM = 1000.0


def _resolution(sr: SpatialResolution) -> dict[str, Any]:
    return {"q_extended_deg": (np.degrees(sr.q_extended).round(3) + 0.0).tolist(),
            "lever_m": sr.lever_m.round(6).tolist(),
            "tcp_increment_mm": (sr.control_increment_m * _MM).tolist(),
            "control_part_mm": sr.control_part_m * _MM,
            "mechanical_mm": float(np.sum(sr.mechanical_m)) * _MM,
            "spatial_resolution_mm": sr.spatial_resolution_m * _MM,
            "accuracy_mm": sr.accuracy_m * _MM,
            "repeatability_mm": sr.repeatability_m * _MM}


def pose_json(name: str, commanded_m: np.ndarray, p: PoseCharacteristics) -> dict[str, Any]:
    """One pose's ISO 9283 figures as JSON (mm, deg)."""
    return {"pose": name, "commanded_m": commanded_m.round(6).tolist(),
            "ap_mm": p.ap_m * _MM, "ap_xyz_mm": (p.ap_xyz_m * _MM).tolist(),
            "rp_mm": p.rp_m * _MM, "l_mean_mm": p.l_mean_m * _MM, "s_l_mm": p.s_l_m * _MM,
            "ap_abc_deg": np.degrees(p.ap_abc_rad).tolist(),
            "rp_abc_deg": np.degrees(p.rp_abc_rad).tolist()}


def dh_error_json(error: np.ndarray) -> list[dict[str, Any]]:
    """The DH error vector per link (mm, deg)."""
    return [{"link": i + 1, "d_mm": row[0] * _MM, "a_mm": row[1] * _MM,
             "alpha_deg": math.degrees(row[2]), "offset_deg": math.degrees(row[3])}
            for i, row in enumerate(error)]


def setup_json(setup: PrecisionSetup) -> dict[str, Any]:
    """The stated inputs: spec file, measuring point, test cube, the robot's DH error."""
    spec = setup.spec
    root = MODELS_DIR.parent
    source = spec.source.resolve()
    shown = source.relative_to(root) if source.is_relative_to(root) else source
    return {"robot": setup.nominal.name, "spec": str(shown),
            "measuring_point_mm": (spec.flange_p_point_m * _MM).tolist(),
            "test_cube": {"centre_m": spec.cube_centre_m.tolist(), "side_m": spec.cube_side_m},
            "dh_error_seed": spec.dh_error_seed, "dh_error": dh_error_json(setup.dh_error)}


def precision_report(seed: int = 1, cycles: int = CYCLES,
                     spec_path: Path | str | None = None) -> dict[str, Any]:
    """Resolution, and the ISO 9283 pose test of the robot as built (seed: the servo's noise)."""
    if not 2 <= cycles <= MAX_CYCLES:
        raise CellError(f"robot precision: --cycles: expected a whole number in [2, {MAX_CYCLES}], "
                        f"got {cycles}")
    if seed < 0:
        raise CellError(f"robot precision: --seed: expected a whole number >= 0, got {seed}")
    setup = arm6_precision_setup(spec_path)
    spec = setup.spec
    at_flange = spatial_resolution(setup.flange_robot, spec.encoder_counts, spec.servo_error_counts)
    at_point = spatial_resolution(setup.nominal, spec.encoder_counts, spec.servo_error_counts)
    q_cmd = joint_commands(setup.nominal, setup.poses, setup.q_home)
    test = run_pose_test(setup.real, q_cmd, setup.poses, np.random.default_rng(seed), cycles)
    joints = [{"joint": i + 1, "encoder_counts": int(spec.encoder_counts[i]),
               "control_resolution_urad": float(setup.control_resolution[i] * 1e6),
               "servo_error_counts": float(spec.servo_error_counts[i])} for i in range(setup.nominal.n)]
    return {**setup_json(setup), "seed": seed, "cycles": cycles, "joints": joints,
            "spatial_resolution": {"flange": _resolution(at_flange),
                                   "measuring_point": _resolution(at_point)},
            "poses": [pose_json(name, setup.poses[k, :3, 3], test.poses[k])
                      for k, name in enumerate(POSE_NAMES)]}


def format_dh_error(rows: list[dict[str, Any]]) -> list[str]:
    """Lines of the DH error table."""
    lines = [f"{'link':<6}{'d mm':>9}{'a mm':>9}{'alpha deg':>11}{'offset deg':>12}"]
    lines += [f"{r['link']:<6}{r['d_mm']:>9.4f}{r['a_mm']:>9.4f}{r['alpha_deg']:>11.4f}"
              f"{r['offset_deg']:>12.4f}" for r in rows]
    return lines


def format_precision(report: dict[str, Any]) -> str:
    """The report as text tables."""
    flange, point = report["spatial_resolution"]["flange"], report["spatial_resolution"]["measuring_point"]
    lines = [f"{report['robot']} precision ({report['spec']}), seed {report['seed']}, "
             f"{report['cycles']} cycles",
             f"{'joint':<7}{'encoder counts/rev':>19}{'control resolution urad':>25}"
             f"{'servo error counts':>20}{'lever m':>9}{'tcp increment um':>18}"]
    for j, lever, inc in zip(report["joints"], flange["lever_m"], flange["tcp_increment_mm"]):
        lines.append(f"J{j['joint']:<6}{j['encoder_counts']:>19}{j['control_resolution_urad']:>25.3f}"
                     f"{j['servo_error_counts']:>20.2f}{lever:>9.3f}{inc * 1000:>18.3f}")
    lines.append(f"worst case, arm fully extended (flange at q = {flange['q_extended_deg']} deg); "
                 "levers and increments at the flange")
    lines.append(f"{'':<36}{'flange':>10}{'measuring point':>17}")
    for key, label in (("control_part_mm", "control resolution part mm"),
                       ("mechanical_mm", "mechanical inaccuracies (6 s) mm"),
                       ("spatial_resolution_mm", "spatial resolution mm"),
                       ("accuracy_mm", "accuracy (spatial res. / 2) mm"),
                       ("repeatability_mm", "repeatability (+-3 s) mm")):
        lines.append(f"{label:<36}{flange[key]:>10.4f}{point[key]:>17.4f}")
    lines.append(f"robot as built: DH errors (dh_error.seed = {report['dh_error_seed']})")
    lines += format_dh_error(report["dh_error"])
    cube = report["test_cube"]
    lines.append(f"ISO 9283 pose test: cube centre {cube['centre_m']} m, side {cube['side_m']} m, tool "
                 f"down, measuring point {report['measuring_point_mm']} mm in the flange frame")
    lines.append(f"{'pose':<5}{'x m':>8}{'y m':>8}{'z m':>8}{'AP mm':>9}{'APx':>9}{'APy':>9}{'APz':>9}"
                 f"{'RP mm':>9}{'APa deg':>10}{'APb':>9}{'APc':>9}{'RPa deg':>10}{'RPb':>9}{'RPc':>9}")
    for p in report["poses"]:
        x, y, z = p["commanded_m"]
        ax, ay, az = p["ap_xyz_mm"]
        a, b, c = p["ap_abc_deg"]
        ra, rb, rc = p["rp_abc_deg"]
        lines.append(f"{p['pose']:<5}{x:>8.3f}{y:>8.3f}{z:>8.3f}{p['ap_mm']:>9.4f}{ax:>9.4f}{ay:>9.4f}"
                     f"{az:>9.4f}{p['rp_mm']:>9.4f}{a:>10.4f}{b:>9.4f}{c:>9.4f}"
                     f"{ra:>10.4f}{rb:>9.4f}{rc:>9.4f}")
    return "\n".join(lines)
