"""`workcell robot calibrate`: identify arm6's DH errors from tracker measurements, AP before and after.

`calibration_report(seed, poses, noise_mm)` returns a JSON-ready dict (mm, deg as the keys say);
`format_calibration(report)` prints it.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from cell.errors import CellError
from cell.precision.calibration import calibrate
from cell.precision.identification import PARAMETERS, parameter_names
from cell.precision.iso9283 import CYCLES, POSE_NAMES
from cell.precision.precision_report import dh_error_json, format_dh_error, pose_json, setup_json
from cell.precision.setup import arm6_precision_setup

DEFAULT_POSES = 50        # measured configurations (the notes: l >> 4n / 3 for position rows)
DEFAULT_NOISE_MM = 0.02   # tracker noise per axis, mm (a laser tracker's class, chosen)
MAX_POSES = 5000          # keeps a run to seconds
MAX_NOISE_MM = 10.0
_MM = 1000.0
# Unit of each parameter kind in the report: m -> mm, rad -> deg.
_UNITS = {"d": ("mm", _MM), "a": ("mm", _MM), "alpha": ("deg", math.degrees(1.0)),
          "offset": ("deg", math.degrees(1.0))}


def _parameters(names: list[str], kinds: list[str], injected: np.ndarray, identified: np.ndarray,
                std: np.ndarray, kept: np.ndarray) -> list[dict[str, Any]]:
    rows = []
    for name, kind, inj, ide, sd, k in zip(names, kinds, injected, identified, std, kept):
        unit, f = _UNITS[kind]
        rows.append({"parameter": name, "unit": unit, "injected": inj * f,
                     "identified": ide * f if k else None, "std": sd * f if k else None,
                     "identifiable": bool(k)})
    return rows


def calibration_report(seed: int = 1, poses: int = DEFAULT_POSES, noise_mm: float = DEFAULT_NOISE_MM,
                       cycles: int = CYCLES, spec_path: Path | str | None = None) -> dict[str, Any]:
    """Calibrate the robot as built from `poses` tracker measurements (seed: configurations, noise)."""
    if seed < 0:
        raise CellError(f"robot calibrate: --seed: expected a whole number >= 0, got {seed}")
    if not math.isfinite(noise_mm) or not 0.0 <= noise_mm <= MAX_NOISE_MM:
        raise CellError(f"robot calibrate: --noise-mm: expected a standard deviation in "
                        f"[0, {MAX_NOISE_MM:g}] mm, got {noise_mm}")
    setup = arm6_precision_setup(spec_path)
    n = setup.nominal.n
    least = -(-4 * n // 3)   # 3 equations per position for 4 n parameters
    if not least <= poses <= MAX_POSES:
        raise CellError(f"robot calibrate: --poses: expected a number of measured configurations in "
                        f"[{least}, {MAX_POSES}] (3 equations each for {4 * n} DH parameters), got {poses}")
    cal = calibrate(setup.nominal, setup.real, setup.poses, setup.q_home, poses, noise_mm / _MM,
                    np.random.default_rng(seed), cycles)
    ident = cal.identification
    kept = ident.identifiable.ravel()
    return {**setup_json(setup), "seed": seed, "poses": poses, "noise_mm": noise_mm, "cycles": cycles,
            "iterations": ident.iterations,
            "residual_rms_mm": {"before": ident.residual_rms_before_m * _MM,
                                "after": ident.residual_rms_after_m * _MM},
            "unidentifiable": [p for p, k in zip(parameter_names(n), kept) if not k],
            "parameters": _parameters(parameter_names(n), list(PARAMETERS) * n, setup.dh_error.ravel(),
                                      ident.error.ravel(), ident.std_per_noise.ravel() * noise_mm / _MM,
                                      kept),
            "identified_error": dh_error_json(ident.error),
            "before": [pose_json(name, setup.poses[k, :3, 3], cal.before.poses[k])
                       for k, name in enumerate(POSE_NAMES)],
            "after": [pose_json(name, setup.poses[k, :3, 3], cal.after.poses[k])
                      for k, name in enumerate(POSE_NAMES)],
            "expected_ap_after_mm": (cal.expected_ap_after_m * _MM).tolist()}


def format_calibration(report: dict[str, Any]) -> str:
    """The report as text tables."""
    lines = [f"{report['robot']} calibration ({report['spec']}): {report['poses']} configurations "
             f"measured with a tracker noise of {report['noise_mm']:g} mm per axis, seed {report['seed']}; "
             f"Gauss-Newton in {report['iterations']} iterations",
             f"{'parameter':<11}{'unit':<6}{'injected':>10}{'identified':>12}{'std':>9}"]
    for p in report["parameters"]:
        if p["identifiable"]:
            lines.append(f"{p['parameter']:<11}{p['unit']:<6}{p['injected']:>10.4f}{p['identified']:>12.4f}"
                         f"{p['std']:>9.4f}")
        else:
            lines.append(f"{p['parameter']:<11}{p['unit']:<6}{p['injected']:>10.4f}{'not identifiable':>21}")
    lines.append(f"not identifiable from positions (left nominal, their errors absorbed by the others): "
                 f"{', '.join(report['unidentifiable']) or 'none'}")
    rms = report["residual_rms_mm"]
    lines.append(f"residual rms per coordinate: {rms['before']:.4f} mm with the nominal table, "
                 f"{rms['after']:.4f} mm with the identified one")
    lines.append(f"ISO 9283 pose test, {report['cycles']} cycles, before and after calibration")
    lines.append(f"{'pose':<5}{'AP before mm':>13}{'AP after mm':>13}{'expected mm':>13}"
                 f"{'RP before mm':>14}{'RP after mm':>13}{'APc before deg':>16}{'APc after deg':>15}")
    for b, a, e in zip(report["before"], report["after"], report["expected_ap_after_mm"]):
        lines.append(f"{b['pose']:<5}{b['ap_mm']:>13.4f}{a['ap_mm']:>13.4f}{e:>13.4f}{b['rp_mm']:>14.4f}"
                     f"{a['rp_mm']:>13.4f}{b['ap_abc_deg'][2]:>16.4f}{a['ap_abc_deg'][2]:>15.4f}")
    before = max(p["ap_mm"] for p in report["before"])
    after = max(p["ap_mm"] for p in report["after"])
    factor = f" (x{before / after:.1f})" if after > 0.0 else ""
    lines.append(f"largest AP: {before:.4f} mm before, {after:.4f} mm after{factor}")
    lines.append("identified DH errors")
    lines += format_dh_error(report["identified_error"])
    return "\n".join(lines)
