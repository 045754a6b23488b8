"""`workcell run --set KEY=VALUE`: a scenario key set for one run, as sweep and compare do (the
continuous line's belt speed `transfer.speed_mps` is the contract's example)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from cell.cli import main
from cli_helpers import one_line_error

LIMIT_MPS = 0.45 / 5.21   # st1's 0.45 m tracking window over its 5.21 s on a part (README)


def _run(tmp_path: Path, *args: str) -> dict:
    out = tmp_path / "report.json"
    assert main(["run", "in_line_continuous", *args, "--json", str(out), "--quiet"]) == 0
    return json.loads(out.read_text())


def test_the_belt_speed_set_past_the_window_misses_parts_and_below_it_none(tmp_path: Path,
                                                                           capsys) -> None:
    fast = _run(tmp_path, "--set", f"transfer.speed_mps={1.1 * LIMIT_MPS:.4f}",
                "--duration", "60")
    slow = _run(tmp_path, "--set", f"transfer.speed_mps={0.9 * LIMIT_MPS:.4f}",
                "--duration", "60")
    capsys.readouterr()
    assert fast["transfer"]["speed_mps"] == pytest.approx(1.1 * LIMIT_MPS, abs=1e-4)
    assert fast["parts_missed"] > 0 and fast["stations"]["st1"]["parts_missed"] > 0
    assert slow["parts_missed"] == 0 and slow["parts_completed"] > 0


@pytest.mark.parametrize("arg, says", [
    ("transfer.speed_mps=fast", "transfer.speed_mps"),
    ("transfer.no_such_key=1", "no_such_key"),
    ("transfer.speed_mps=0.05,0.06", "expected one value"),
])
def test_a_bad_set_is_one_line_exit_2(arg: str, says: str, capsys) -> None:
    rc = main(["run", "in_line_continuous", "--set", arg, "--duration", "1", "--quiet"])
    assert says in one_line_error(capsys, rc)
