"""The `workcell` command line (issues 2 and 3): commands, exit codes, one-line errors, outputs.

Most cases call `cell.cli.main([...])` in-process with capsys; the entry points (`python -m cell`
and the `workcell` console script) and one bad-input case run as subprocesses, as a user runs
them. Bad scenarios are written to tmp_path from the ready scenario with one key changed.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import matplotlib.image
import pytest
from report_contract import contract_problems, schema_problems

from cell.cli import EXIT_BAD_INPUT, main
from cell.report import report_schema
from cell.demo import PROGRAM, TCP_SPEED_MPS, run_demo
from cell.scenario.loader import SCENARIOS_DIR
from cli_helpers import one_line_error
from controllers.sequences import table_for

DEFAULT = SCENARIOS_DIR / "robot_centred.toml"
COMMANDS = ("run", "sweep", "compare", "check", "schema", "sequence", "replay", "robot")
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"   # PNG specification, 5.2 (file signature)
IN_POSITION_MM = 1.5   # 0.001 rad per joint (controllers/robot.py) is about 1 mm at the tool
SETTLE_S = 0.05        # servo lag kv/kp ~14 ms (models/arm6/README.md) plus settling into the band
PEAK_TOL = 0.05        # measured vs planned peak TCP speed, relative


def _variant(tmp_path: Path, old: str, new: str, name: str = "bad.toml") -> Path:
    text = DEFAULT.read_text()
    assert old in text, old
    path = tmp_path / name
    path.write_text(text.replace(old, new, 1))
    return path


def test_help_lists_every_command(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    for command in COMMANDS:
        assert re.search(rf"^\s+{command}\s", out, re.MULTILINE), command


@pytest.mark.parametrize("entry", [[sys.executable, "-m", "cell"],
                                   [str(Path(sys.executable).parent / "workcell")]],
                         ids=["python -m cell", "workcell"])
def test_entry_points_show_the_help(entry: list[str]) -> None:
    if not Path(entry[0]).exists():
        pytest.skip(f"{entry[0]} is not installed next to this interpreter")
    done = subprocess.run([*entry, "--help"], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert all(c in done.stdout for c in COMMANDS)


@pytest.mark.parametrize("scenario", ["robot_centred", "robot_centred_double"])
def test_check_accepts_the_ready_scenarios(scenario: str,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", scenario]) == 0
    out = capsys.readouterr().out
    assert out.splitlines()[0] == f"{SCENARIOS_DIR / scenario}.toml: ok"


# (case, how to make the file, words the one error line must contain)
BAD_SCENARIOS = [
    ("malformed TOML", ("[run]", "[run"), ("malformed TOML", "line")),
    ("unknown key", ("close_time_s = 0.12", "close_time_s = 0.12\nclose_speed = 3"),
     ("gripper.close_speed", "unknown key", "close_time_s")),
    ("wrong type", ("rows = 2", 'rows = "two"'), ("pallet.rows", "integer")),
    ("out of range", ("machining_time_s = 6.0", "machining_time_s = -3"),
     ("machine.machining_time_s", "[0.1, ", "-3")),
    ("unknown gripper", ('kind = "parallel"', 'kind = "suction"'),
     ("gripper.kind", "parallel", "vacuum", "double", "suction")),
    ("unknown robot kind", ('kind = "arm6"', 'kind = "arm7"'), ("robot.kind", "arm7")),
    ("robot model other than its kind", ('kind = "arm6"', 'kind = "arm6"\nmodel = "polar"'),
     ("robot.model", "polar")),
    ("station out of reach", ("xyz = [0.0, 0.62, 0.0]", "xyz = [0.0, 3.62, 0.0]"),
     ("pallet.xyz", "out of reach")),
    ("scan not a multiple of the timestep", ("scan_s = 0.010", "scan_s = 0.015"),
     ("run.scan_s", "whole multiple")),
]


@pytest.mark.parametrize("case,edit,words", BAD_SCENARIOS, ids=[c[0] for c in BAD_SCENARIOS])
@pytest.mark.parametrize("command", ["check", "run"])
def test_bad_scenario_is_one_line_and_exit_2(case: str, edit: tuple[str, str],
                                             words: tuple[str, ...], command: str, tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    path = _variant(tmp_path, *edit)
    line = one_line_error(capsys, main([command, str(path), "--quiet"] if command == "run"
                                        else [command, str(path)]))
    assert str(path) in line
    for word in words:
        assert word in line


BAD_CONTENT = [
    pytest.param(b"\xd0\xcf\x11\xe0 not text", ("not", "text"), id="binary file"),
    pytest.param(b"[part]\nsize_m = [0.05]\n", ("part.size_m",), id="part size of one value"),
]


@pytest.mark.parametrize("content,words", BAD_CONTENT)
def test_bad_file_content_is_one_line_and_exit_2(content: bytes, words: tuple[str, ...],
                                                 tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "bad.toml"
    path.write_bytes(content)
    line = one_line_error(capsys, main(["check", str(path)]))
    assert str(path) in line and all(w in line for w in words)


def test_missing_scenario_file_is_one_line_and_exit_2(tmp_path: Path,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    missing = tmp_path / "nope.toml"
    line = one_line_error(capsys, main(["check", str(missing)]))
    assert str(missing) in line and "no such scenario file" in line


@pytest.mark.parametrize("flag,value", [("--parts", "-1"), ("--seed", "-1"), ("--duration", "-5")])
def test_run_flags_out_of_range_are_one_line_and_exit_2(flag: str, value: str,
                                                        capsys: pytest.CaptureFixture[str]) -> None:
    line = one_line_error(capsys, main(["run", "--quiet", flag, value]))
    assert flag in line and value in line


def test_a_subprocess_sees_one_line_and_exit_2_for_bad_input(tmp_path: Path) -> None:
    path = _variant(tmp_path, "[run]", "[run")
    done = subprocess.run([sys.executable, "-m", "cell", "check", str(path)], capture_output=True,
                          text=True, timeout=60)
    assert done.returncode == EXIT_BAD_INPUT
    assert done.stdout == ""
    assert len(done.stderr.strip().splitlines()) == 1 and "Traceback" not in done.stderr


@pytest.mark.parametrize("scenario,variant", [("robot_centred", "single"),
                                              ("robot_centred_double", "double")])
def test_sequence_prints_the_state_tables_and_the_robot_jobs(
        scenario: str, variant: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["sequence", scenario]) == 0
    out = capsys.readouterr().out
    table = table_for(variant)
    for title in (f"{table.name}: initial state", "machine: initial state",
                  "conveyor: initial state", "pallet handling: initial state"):
        assert title in out
    rows = [line.split() for line in out.splitlines()]
    for tr in table.transitions:   # every transition row: its state first, its target last
        assert any(r and r[0] == tr.source and r[-1] == tr.target for r in rows), tr
    jobs = re.findall(r"^\s+job (\S+)\s+(\d+\.\d+)$", out, re.MULTILINE)
    expected = {"pick", "pick_retract", "load.mc1", "load_retract.mc1", "wait_machine.mc1", "unload.mc1",
                "unload_retract.mc1", "place.0", "place_retract.0"}
    assert {name for name, _ in jobs} == expected
    total = float(re.search(r"robot motion in one cycle: (\d+\.\d+) s", out).group(1))
    assert total == pytest.approx(sum(float(s) for _, s in jobs), abs=0.01)
    assert re.search(r"analytic \(element-time\) cycle estimate: \d+\.\d+ s", out)


def test_robot_demo_runs_and_prints_each_move(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["robot", "demo", "--motion", "linear"]) == 0
    out = capsys.readouterr().out
    number = r"\s+(\d+\.\d+)"
    moves = re.findall(rf"^linear (\S+){number * 5}$", out, re.MULTILINE)
    assert [m[0] for m in moves] == list(PROGRAM)
    for _, planned, simulated, _, peak, error_mm in moves:
        assert float(simulated) >= float(planned)
        assert float(peak) <= TCP_SPEED_MPS * (1.0 + PEAK_TOL)
        assert float(error_mm) < IN_POSITION_MM


@pytest.mark.parametrize("motion", ["slew", "joint", "linear"])
def test_robot_demo_moves_as_planned_in_mujoco(motion: str) -> None:
    """Per move: simulated time = planned time + servo lag and settling; the peak TCP speed
    measured at MuJoCo's tcp site matches the planned one (DH Jacobian); the move ends in
    position at the taught point."""
    results, t_end = run_demo(motion)
    assert [r.move for r in results] == [f"{motion} {p}" for p in PROGRAM]
    for r in results:
        assert r.planned_s <= r.simulated_s <= r.planned_s + SETTLE_S
        assert r.peak_tcp_mps == pytest.approx(r.planned_peak_tcp_mps, rel=PEAK_TOL)
        assert r.error_m * 1000 < IN_POSITION_MM
    if motion == "linear":
        assert max(r.peak_tcp_mps for r in results) <= TCP_SPEED_MPS * (1.0 + PEAK_TOL)
    assert t_end == pytest.approx(sum(r.simulated_s for r in results), abs=0.01)


def test_run_writes_the_json_report_to_stdout_and_the_timeline_png(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    png = tmp_path / "x.png"
    assert main(["run", "--parts", "2", "--json", "-", "--timeline", str(png), "--quiet"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert contract_problems(report) == []
    assert schema_problems(report) == []
    assert report["parts_completed"] == 2 and report["scenario"] == "robot_centred"
    assert png.read_bytes()[:8] == PNG_MAGIC
    height, width, _ = matplotlib.image.imread(png).shape
    assert width > 1000 and height > 400


def test_run_prints_the_text_report_and_writes_json_to_a_file(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "r.json"
    assert main(["run", "--duration", "3", "--json", str(path), "--quiet"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("workcell report: robot_centred")
    for heading in ("cycle time (s)", "utilization", "waits at interlocks", "real-time factor"):
        assert heading in out
    report = json.loads(path.read_text())
    assert report["sim_time_s"] == pytest.approx(3.0)
    assert report["cycle_time_s"]["mean"] is None   # no part finished yet: null figures validate
    assert schema_problems(report) == []


def test_schema_prints_the_report_schema_of_the_package(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["schema"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed == report_schema()
    assert printed["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    assert {"safety", "faults", "cycle_time_s", "events"} <= set(printed["required"])


@pytest.mark.parametrize("flag,name", [("--json", "r.json"), ("--timeline", "x.png")])
def test_unwritable_output_path_is_one_line_and_exit_2(flag: str, name: str, tmp_path: Path,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    target = tmp_path / "no" / "such" / "dir" / name
    line = one_line_error(capsys, main(["run", "--duration", "0.1", flag, str(target), "--quiet"]))
    assert str(target) in line


def test_replay_of_a_missing_recording_is_one_line_and_exit_2(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    line = one_line_error(capsys, main(["replay", str(tmp_path / "nope.rrd")]))
    assert "nope.rrd" in line
