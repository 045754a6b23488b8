"""Work volume of the configurations: sampled from the joint limits, against the closed forms.

Outside references: the textbook volumes of the wrist-centre sets (cartesian: the box;
cylindrical: pi (r_max^2 - r_min^2) stroke_z sweep / (2 pi); polar: a spherical shell sector),
computed here from dh.toml read with tomllib, not from the code's own formulas.
"""

from __future__ import annotations

import math
import tomllib

import numpy as np
import pytest

from cell.cli import main
from cell.paths import MODELS_DIR
from cell.kinematics.work_volume import envelope_points, exact_volume_m3, work_volume

SAMPLED_TOL = 0.02    # sampled volume within 2 % of the exact one (measured: 0.3-0.9 %)


def _links(kind: str) -> list[dict]:
    return tomllib.loads((MODELS_DIR / kind / "dh.toml").read_text())["link"]


def _textbook_m3(kind: str) -> float:
    L = _links(kind)
    if kind == "cartesian":
        return float(np.prod([lk["qlim_m"][1] - lk["qlim_m"][0] for lk in L[:3]]))
    sweep = math.radians(L[0]["qlim_deg"][1] - L[0]["qlim_deg"][0])
    r_min, r_max = L[2]["qlim_m"]            # wrist centre at q3 from the axis / the pivot
    if kind == "cylindrical":
        return math.pi * (r_max**2 - r_min**2) * (L[1]["qlim_m"][1] - L[1]["qlim_m"][0]) \
            * sweep / (2 * math.pi)
    e_lo, e_hi = (-math.radians(v) for v in reversed(L[1]["qlim_deg"]))   # elevation = -q2
    return sweep * (r_max**3 - r_min**3) / 3 * (math.sin(e_hi) - math.sin(e_lo))


@pytest.mark.parametrize("kind", ["cartesian", "cylindrical", "polar"])
def test_exact_volume_is_the_textbook_formula(kind: str) -> None:
    assert exact_volume_m3(kind) == pytest.approx(_textbook_m3(kind), rel=1e-12)


@pytest.mark.parametrize("kind", ["cartesian", "cylindrical", "polar"])
def test_sampled_volume_matches_the_closed_form(kind: str) -> None:
    wv = work_volume(kind)
    assert wv.volume_m3 == pytest.approx(_textbook_m3(kind), rel=SAMPLED_TOL)


def test_cylindrical_reach_is_the_radial_stroke() -> None:
    wv = work_volume("cylindrical", samples=200_000)
    L = _links("cylindrical")
    assert wv.reach_m == pytest.approx(L[2]["qlim_m"][1], abs=2e-3)
    assert wv.inner_m == pytest.approx(L[2]["qlim_m"][0], abs=2e-3)
    assert wv.z_range_m == pytest.approx((L[0]["d"] + L[1]["qlim_m"][0],
                                          L[0]["d"] + L[1]["qlim_m"][1]), abs=2e-3)


def test_arm6_has_no_formula_but_a_volume() -> None:
    wv = work_volume("arm6", samples=200_000)
    assert wv.exact_m3 is None and wv.volume_m3 > 0.0
    # Reach from the J1 axis: a1 + a2 + |(a3, d4)| (the wrist centre fully stretched).
    assert wv.reach_m <= 0.05 + 0.45 + math.hypot(0.04, 0.42) + 1e-9


def test_sampling_is_seeded() -> None:
    a, b = work_volume("polar", samples=50_000), work_volume("polar", samples=50_000)
    assert a.volume_m3 == b.volume_m3 and np.array_equal(a.points, b.points)


def test_cylindrical_envelope_points_lie_on_its_faces() -> None:
    """Every drawn point is at r_min or r_max, at the bottom or top of the stroke, or at a
    column limit (the faces of the cylinder sector)."""
    L = _links("cylindrical")
    pts = envelope_points("cylindrical", per_side=12)
    r, z, phi = np.hypot(pts[:, 0], pts[:, 1]), pts[:, 2], np.arctan2(pts[:, 1], pts[:, 0])
    on_r = np.isclose(r, L[2]["qlim_m"][0]) | np.isclose(r, L[2]["qlim_m"][1])
    on_z = np.isclose(z, L[0]["d"] + L[1]["qlim_m"][0]) | np.isclose(z, L[0]["d"] + L[1]["qlim_m"][1])
    on_phi = np.isclose(np.abs(phi), math.radians(L[0]["qlim_deg"][1]))
    assert pts.shape == (6 * 144, 3)
    assert np.all(on_r | on_z | on_phi)


def test_cli_prints_volume_and_draws(tmp_path, capsys) -> None:
    png, rrd = tmp_path / "wv.png", tmp_path / "wv.rrd"
    assert main(["robot", "workvolume", "--kind", "cylindrical", "--png", str(png),
                 "--rrd", str(rrd)]) == 0
    out = capsys.readouterr().out
    assert "work volume" in out and "m^3" in out and "exact" in out
    assert png.stat().st_size > 10_000 and rrd.stat().st_size > 1_000


def test_cli_bad_folder_is_one_line(tmp_path, capsys) -> None:
    assert main(["robot", "workvolume", "--kind", "polar", "--png",
                 str(tmp_path / "missing" / "wv.png")]) == 2
    assert "does not exist" in capsys.readouterr().err
