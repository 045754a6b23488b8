"""`workcell robot precision` and `workcell robot calibrate` through cell.cli.main."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from cell.cli import main
from cell.precision.iso9283 import pose_accuracy_m
from cli_helpers import one_line_error


def test_precision_prints_resolution_and_every_pose(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["robot", "precision", "--cycles", "10"]) == 0
    out = capsys.readouterr().out
    assert "control resolution" in out and "spatial resolution mm" in out
    for name in ("J1", "J6", "P1", "P2", "P3", "P4", "P5"):
        assert f"\n{name} " in out, name


def test_precision_json(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "precision.json"
    assert main(["robot", "precision", "--seed", "4", "--cycles", "5", "--json", str(path)]) == 0
    report = json.loads(path.read_text())
    assert "P5" in capsys.readouterr().out   # the text as well as the file
    assert main(["robot", "precision", "--seed", "4", "--cycles", "5", "--json", "-"]) == 0
    assert json.loads(capsys.readouterr().out) == report
    assert (report["seed"], report["cycles"], len(report["poses"])) == (4, 5, 5)
    # 2^20 counts per revolution: 2 pi / 2^20 = 5.992 urad
    assert report["joints"][0]["control_resolution_urad"] == pytest.approx(5.992112, abs=1e-6)
    flange = report["spatial_resolution"]["flange"]
    assert flange["spatial_resolution_mm"] == pytest.approx(
        flange["control_part_mm"] + flange["mechanical_mm"])
    assert flange["control_part_mm"] == pytest.approx(sum(flange["tcp_increment_mm"]))
    for pose in report["poses"]:
        assert pose["ap_mm"] == pytest.approx(np.linalg.norm(pose["ap_xyz_mm"]))
        assert pose["rp_mm"] == pytest.approx(pose["l_mean_mm"] + 3 * pose["s_l_mm"])


def test_calibrate_prints_before_and_after(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["robot", "calibrate", "--poses", "30", "--json", "-"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["unidentifiable"] == ["d3", "offset6"]
    before = max(p["ap_mm"] for p in report["before"])
    after = max(p["ap_mm"] for p in report["after"])
    assert after < before / 5
    # the report's AP is ISO's formula on its own figures: barycentre offset of each pose
    for pose in report["after"]:
        assert pose["ap_mm"] == pytest.approx(pose_accuracy_m([0, 0, 0], [pose["ap_xyz_mm"]])[0])
    assert main(["robot", "calibrate", "--poses", "30", "--noise-mm", "0.05"]) == 0
    out = capsys.readouterr().out
    assert "not identifiable" in out and "largest AP" in out


@pytest.mark.parametrize(("argv", "words"), [
    (["robot", "calibrate", "--poses", "0"], "--poses"),
    (["robot", "calibrate", "--poses", "7"], "--poses"),
    (["robot", "calibrate", "--noise-mm", "-0.01"], "--noise-mm"),
    (["robot", "calibrate", "--seed", "-3"], "--seed"),
    (["robot", "precision", "--cycles", "1"], "--cycles"),
    (["robot", "precision", "--seed", "-1"], "--seed"),
])
def test_bad_flags_are_one_line_errors(argv: list[str], words: str,
                                       capsys: pytest.CaptureFixture[str]) -> None:
    line = one_line_error(capsys, main(argv))
    assert words in line


def test_unwritable_json_isone_line_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    rc = main(["robot", "precision", "--cycles", "2", "--json", str(tmp_path / "no" / "such.json")])
    assert "cannot write" in one_line_error(capsys, rc)
