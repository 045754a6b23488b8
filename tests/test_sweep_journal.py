"""`workcell sweep --journal` (cell.sweep_journal) and failed points: a sweep stopped after K
points resumes, runs only the missing ones and gives the JSON of an uninterrupted run; a journal
of another sweep or with a bad line is refused in one line; a point whose build fails is a row
with its error while the others run as single runs do, exit 2 after every output is written."""

from __future__ import annotations

import contextlib
import csv
import io
import json
import multiprocessing as mp
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import cell
from cell import backend, sweep
from cell.batch_console import Progress, terminate_as_interrupt
from cell.cli import main
from cell.errors import CellError
from cell.runner import run_scenario
from cell.scenario import SCENARIOS_DIR
from cli_helpers import one_line_error

DURATION_S = 2.0
SETS = [("conveyor.speed_mps", [0.2, 0.3])]
SEEDS = [1, 2]
ARGV = ["sweep", "--set", "conveyor.speed_mps=0.2,0.3", "--seeds", "1-2", "--duration",
        str(DURATION_S), "--workers", "1", "--quiet"]
TIMING = ("wall_time_s", "realtime_factor")   # wall-clock figures only
FAR = "conveyor.pick_xyz=[0.62, 0, 0],[1.9, 0, 0]"   # the second pick is out of the arm's reach


def _strip(result: dict) -> dict:
    """The sweep's JSON without its wall-clock figures."""
    out = {k: v for k, v in result.items() if k not in TIMING}
    out["points"] = [{k: v for k, v in p.items() if k not in TIMING} for p in result["points"]]
    return out


def _json_of(result: dict, path: Path) -> dict:
    sweep.write_json(result, str(path))
    return json.loads(path.read_text())


def _run(journal: Path, done: list | None = None) -> dict:
    return sweep.sweep("robot_centred", SETS, SEEDS, duration_s=DURATION_S, journal=journal,
                       on_point=None if done is None else lambda d, t: done.append((d, t)))


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> tuple[list[bytes], dict]:
    """An uninterrupted sweep with a journal: the journal's lines and the JSON (no wall times)."""
    d = tmp_path_factory.mktemp("reference")
    res = _run(d / "whole.jsonl")
    lines = (d / "whole.jsonl").read_bytes().splitlines(keepends=True)
    return lines, _strip(_json_of(res, d / "whole.json"))


def test_the_journal_is_a_header_and_the_json_rows(reference, tmp_path: Path) -> None:
    lines, whole = reference
    head = json.loads(lines[0])
    assert head["scenario"] == "robot_centred" and head["seeds"] == SEEDS
    assert head["grid"] == [["conveyor.speed_mps", [0.2, 0.3]]] and head["duration_s"] == 2.0
    rows = [json.loads(line) for line in lines[1:]]
    assert sorted(r["index"] for r in rows) == [0, 1, 2, 3]
    assert _strip({"points": sorted(rows, key=lambda r: r["index"])})["points"] == whole["points"]
    plain = sweep.sweep("robot_centred", SETS, SEEDS, duration_s=DURATION_S)   # no journal
    assert _strip(_json_of(plain, tmp_path / "plain.json")) == whole


@pytest.mark.parametrize("kept", [0, 1, 3, 4])
def test_a_sweep_cut_after_k_points_runs_only_the_rest(reference, kept: int,
                                                       tmp_path: Path) -> None:
    lines, whole = reference
    journal = tmp_path / "cut.jsonl"
    journal.write_bytes(b"".join(lines[:1 + kept]))
    done: list[tuple[int, int]] = []
    res = _run(journal, done)
    # the resumed points count as done at once, then one call per point run
    assert done == ([(kept, 4)] if kept else []) + [(n, 4) for n in range(kept + 1, 5)]
    after = journal.read_bytes().splitlines(keepends=True)
    assert after[:1 + kept] == lines[:1 + kept] and len(after) == 5   # appended, not rewritten
    assert _strip(_json_of(res, tmp_path / "resumed.json")) == whole


def test_an_interrupted_sweep_keeps_its_finished_points(reference, tmp_path: Path,
                                                        monkeypatch, capsys) -> None:
    """Ctrl-C during the third point (one worker: the runs are in this process): the journal
    holds the two finished; the same sweep again runs the other two."""
    lines, whole = reference
    journal = tmp_path / "interrupted.jsonl"
    real = sweep.run_point
    calls: list[int] = []

    def stopped_at_third(*args):
        calls.append(1)
        if len(calls) == 3:
            raise KeyboardInterrupt
        return real(*args)

    monkeypatch.setattr(sweep, "run_point", stopped_at_third)
    assert main([*ARGV, "--journal", str(journal)]) == 130
    assert capsys.readouterr().err == (f"workcell: interrupted; the finished points are in "
                                       f"{journal}: run the same command again to resume\n")
    monkeypatch.setattr(sweep, "run_point", real)
    assert len(journal.read_bytes().splitlines()) == 1 + 2
    done: list[tuple[int, int]] = []
    res = _run(journal, done)
    assert done == [(2, 4), (3, 4), (4, 4)]
    assert _strip(_json_of(res, tmp_path / "resumed.json")) == whole


def test_a_worker_killed_mid_sweep_is_one_line_and_the_journal_resumes(
        reference, tmp_path: Path, monkeypatch, capsys) -> None:
    """The last point's worker is killed as the kernel's out-of-memory killer kills (SIGKILL):
    one line saying so and where the finished points are, not a pool waiting for ever; the
    same sweep again runs the points missing from the journal."""
    lines, whole = reference
    parent, real = os.getpid(), sweep.run_point

    def killed_at_last(scenario, point, *rest):
        if point.index == 3 and os.getpid() != parent:
            os.kill(os.getpid(), signal.SIGKILL)
        return real(scenario, point, *rest)

    monkeypatch.setattr(sweep, "run_point", killed_at_last)   # the forked workers inherit it
    journal = tmp_path / "killed.jsonl"
    argv = [*ARGV, "--journal", str(journal)]
    argv[argv.index("--workers") + 1] = "2"
    line = one_line_error(capsys, main(argv))
    assert line.startswith("workcell: a worker process died (killed by the system")
    assert line.endswith(f"the finished points are in {journal}: run the same command again "
                         "to resume")
    monkeypatch.setattr(sweep, "run_point", real)
    saved = len(journal.read_bytes().splitlines()) - 1
    assert saved < 4
    done: list[tuple[int, int]] = []
    res = _run(journal, done)
    assert [d for d, _ in done] == ([saved] if saved else []) + list(range(saved + 1, 5))
    assert _strip(_json_of(res, tmp_path / "resumed.json")) == whole


def test_a_sweep_stopped_by_sigterm_says_how_to_resume(tmp_path: Path) -> None:
    """`kill` (or a batch system's time limit) stops the sweep as Ctrl-C does: exit 130, one
    line naming the journal, which holds the finished points."""
    journal = tmp_path / "term.jsonl"
    argv = [*ARGV, "--journal", str(journal)]
    argv[argv.index("--duration") + 1] = "60"   # points long enough to stop one mid-run
    argv[argv.index("--workers") + 1] = "2"
    env = {**os.environ, "PYTHONPATH": str(Path(cell.__file__).resolve().parents[1])}
    proc = subprocess.Popen([sys.executable, "-m", "cell", *argv], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True, env=env)
    try:
        while proc.poll() is None and (not journal.exists()
                                       or len(journal.read_bytes().splitlines()) < 2):
            time.sleep(0.05)
        proc.send_signal(signal.SIGTERM)
        err = proc.communicate(timeout=300)[1]
    finally:
        proc.kill()
        proc.wait()
    assert proc.returncode == 130, err
    assert err == (f"workcell: interrupted; the finished points are in {journal}: run the same "
                   "command again to resume\n")
    rows = [json.loads(x) for x in journal.read_bytes().splitlines()[1:]]
    assert 1 <= len(rows) < 4 and all(r["error"] is None for r in rows)


@pytest.mark.parametrize("sweep_handler", [False, True])
def test_a_batch_stopped_early_stops_its_workers(sweep_handler: bool) -> None:
    """The local pool's generator closed after the first result (as Ctrl-C or SIGTERM in the
    sweep closes it): the workers busy with the other tasks are stopped by SIGTERM, not left
    running, also when they were forked under the sweep's SIGTERM handler (which raises
    KeyboardInterrupt, and a worker's task loop would catch that and go on)."""
    with terminate_as_interrupt() if sweep_handler else contextlib.nullcontext():
        assert (signal.getsignal(signal.SIGTERM) != signal.SIG_DFL) == sweep_handler
        before = set(mp.active_children())
        runs = backend.run_tasks(time.sleep, [0.0, 60.0, 60.0], 2)
        assert next(runs) is None
        workers = set(mp.active_children()) - before
        assert len(workers) == 2
        runs.close()
    # Stopped means not running by the kernel's account: gone, or a zombie awaiting its reaping.
    # (multiprocessing's own account cannot tell a worker reaped by someone else in the process,
    # which the whole suite's run has shown once, from one still running.)
    assert [w.pid for w in workers if _running(w.pid)] == []
    # Died of SIGTERM, where multiprocessing reaped it (else it is gone from the process table).
    assert all(w.exitcode == -signal.SIGTERM for w in workers if w.exitcode is not None)
    assert all(w.exitcode is not None or not Path(f"/proc/{w.pid}").exists() for w in workers)


def _running(pid: int) -> bool:
    """Whether process `pid` exists and is not a zombie (Linux's /proc/PID/stat state)."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except FileNotFoundError:
        return False
    return stat[stat.rindex(")") + 2] not in "ZX"


@pytest.mark.parametrize("tail, run_again", [
    ("half", 1),         # killed while writing the last line: that point runs again
    ("zeros", 1),        # a power cut left zeros where the last line was
    ("no_newline", 0),   # whole but for its newline: kept
])
def test_a_last_line_cut_mid_write_is_run_again(reference, tail: str, run_again: int,
                                               tmp_path: Path) -> None:
    lines, whole = reference
    last = lines[-1]
    cut = {"half": last[:len(last) // 2], "zeros": b"\0" * 64, "no_newline": last[:-1]}[tail]
    journal = tmp_path / "torn.jsonl"
    journal.write_bytes(b"".join(lines[:-1]) + cut)
    done: list[tuple[int, int]] = []
    res = _run(journal, done)
    assert len(done) - 1 == run_again   # the first call: the resumed points
    after = journal.read_bytes()
    assert after.endswith(b"\n") and all(json.loads(x) for x in after.splitlines())
    assert len(after.splitlines()) == 5
    assert _strip(_json_of(res, tmp_path / "resumed.json")) == whole


def test_a_header_cut_mid_write_starts_the_journal_again(reference, tmp_path: Path) -> None:
    lines, whole = reference
    journal = tmp_path / "torn_header.jsonl"
    journal.write_bytes(lines[0][:40])
    done: list[tuple[int, int]] = []
    res = _run(journal, done)
    assert done == [(1, 4), (2, 4), (3, 4), (4, 4)]   # nothing resumed
    assert journal.read_bytes().splitlines(keepends=True)[0] == lines[0]
    assert _strip(_json_of(res, tmp_path / "r.json")) == whole


def test_cli_resume_says_how_many_and_writes_the_whole_json(reference, tmp_path: Path,
                                                            capsys) -> None:
    lines, whole = reference
    journal, out = tmp_path / "sweep.jsonl", tmp_path / "sweep.json"
    journal.write_bytes(b"".join(lines[:2]))
    assert main([*ARGV, "--journal", str(journal), "--json", str(out)]) == 0
    assert capsys.readouterr().err == f"resumed 1 of 4 points from {journal}\n"
    assert _strip(json.loads(out.read_text())) == whole


def _edited_scenario(tmp_path: Path) -> str:
    path = tmp_path / "robot_centred.toml"
    path.write_text((SCENARIOS_DIR / "robot_centred.toml").read_text() + "# edited\n")
    return str(path)


@pytest.mark.parametrize("change, says", [
    (["--seeds", "1-3"], "(seeds 1-2, this sweep 1-3)"),
    (["--duration", "3"], "(duration 2 s, this sweep 3 s)"),
    (["--set", "conveyor.speed_mps=0.2,0.4"],
     "(grid conveyor.speed_mps=0.2,0.3, this sweep conveyor.speed_mps=0.2,0.4)"),
    (["--parts", "2"], "(parts as in the scenario, this sweep 2)"),
    ("edited", "(scenario file sha256 "),
])
def test_a_journal_of_another_sweep_is_refused(reference, change, says: str, tmp_path: Path,
                                               capsys) -> None:
    lines, _ = reference
    journal, out = tmp_path / "sweep.jsonl", tmp_path / "sweep.json"
    journal.write_bytes(b"".join(lines[:3]))
    argv = list(ARGV)
    if change == "edited":
        argv.insert(1, _edited_scenario(tmp_path))
    elif change[0] in argv:
        argv[argv.index(change[0]) + 1] = change[1]
    else:
        argv += change
    line = one_line_error(capsys, main([*argv, "--journal", str(journal), "--json", str(out)]))
    assert line.startswith(f"workcell: {journal}: journal of a different sweep {says}")
    assert line.endswith("; use a new --journal path")
    assert journal.read_bytes() == b"".join(lines[:3]) and not out.exists()   # nothing run


@pytest.mark.parametrize("bad, says", [
    (b"{not json\n", "line 3: not a JSON object"),
    (b'{"index": 9}\n', "line 3: no set in it"),
    ("other_point", "line 3: point 1 has other values or another seed"),
    ("twice", "line 3: point 0 a second time (first on line 2)"),
])
def test_a_bad_line_is_one_line_naming_file_and_line(reference, bad, says: str,
                                                     tmp_path: Path, capsys) -> None:
    lines, _ = reference
    row = json.loads(lines[1])
    if bad == "other_point":
        bad = (json.dumps({**row, "index": 1 if row["index"] != 1 else 2}) + "\n").encode()
    elif bad == "twice":
        bad = lines[1]
        says = f"line 3: point {row['index']} a second time (first on line 2)"
    journal = tmp_path / "sweep.jsonl"
    text = lines[0] + lines[1] + bad + lines[2]
    journal.write_bytes(text)
    line = one_line_error(capsys, main([*ARGV, "--journal", str(journal)]))
    assert line.startswith(f"workcell: {journal}: {says}")
    assert journal.read_bytes() == text


def test_a_file_that_is_no_journal_is_left_alone(tmp_path: Path, capsys) -> None:
    """E.g. the --json output named as the journal by mistake: refused, not cut or appended to."""
    other = tmp_path / "sweep.json"
    other.write_text('{\n  "scenario": "robot_centred"\n}\n')
    line = one_line_error(capsys, main([*ARGV, "--journal", str(other)]))
    assert line == (f"workcell: {other}: line 1: not a workcell sweep journal (expected its "
                    "header line); use a new --journal path")
    assert other.read_text() == '{\n  "scenario": "robot_centred"\n}\n'


@pytest.mark.parametrize("flag", ["--json", "--csv", "--png"])
def test_a_journal_that_is_an_output_file_is_refused(flag: str, tmp_path: Path, capsys) -> None:
    same = tmp_path / "sweep.out"
    line = one_line_error(capsys, main([*ARGV, "--journal", str(same), flag, str(same)]))
    assert line == (f"workcell: --journal {same}: the same file as {flag}; expected a file of "
                    "its own (e.g. sweep.jsonl)")
    assert not same.exists()


def test_a_journal_in_use_by_another_sweep_is_refused(reference, tmp_path: Path) -> None:
    """Another process holds the journal's lock (as a sweep running with it does)."""
    lines, _ = reference
    journal = tmp_path / "busy.jsonl"
    journal.write_bytes(b"".join(lines[:2]))
    holder = subprocess.Popen(
        [sys.executable, "-c", "import fcntl, sys, time; f = open(sys.argv[1], 'r+b'); "
         "fcntl.lockf(f, fcntl.LOCK_EX); print('locked', flush=True); time.sleep(60)",
         str(journal)], stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline() == "locked\n"
        with pytest.raises(CellError, match=r"busy.jsonl: journal in use by another sweep"):
            _run(journal)
    finally:
        holder.kill()
        holder.wait()
    assert journal.read_bytes() == b"".join(lines[:2])


def test_a_failing_point_is_a_row_and_the_others_run(tmp_path: Path, capsys) -> None:
    """The far pick fails at its build (out of reach) as a single run does; the near one's
    figures are those of its single runs; two lines, exit 2, every output written; a resume
    does not run the failed points again."""
    out, csv_path, png, journal = (tmp_path / n for n in ("s.json", "s.csv", "s.png", "s.jsonl"))
    argv = ["sweep", "--set", FAR, "--seeds", "1-2", "--duration", str(DURATION_S), "--workers",
            "2", "--json", str(out), "--csv", str(csv_path), "--png", str(png), "--journal",
            str(journal), "--quiet"]
    assert main(argv) == 2
    captured = capsys.readouterr()
    with pytest.raises(CellError) as single:
        run_scenario("robot_centred", duration_s=DURATION_S, overrides={
            "conveyor.pick_xyz": [1.9, 0, 0]})
    assert "out of reach" in str(single.value)
    assert captured.err.splitlines() == [
        f"workcell: sweep point {i} (conveyor.pick_xyz=[1.9, 0, 0], seed {s}): {single.value}"
        for i, s in ((2, 1), (3, 2))]
    assert "failed" in captured.out and "out of reach" in captured.out   # the table says why
    points = json.loads(out.read_text())["points"]
    for p in points[2:]:
        assert p["error"] == str(single.value)
        assert all(p[k] is None for k in sweep.FIGURES) and p["utilization"] is None
    for p in points[:2]:
        assert p["error"] is None
        report = run_scenario("robot_centred", duration_s=DURATION_S, seed=p["seed"],
                              overrides={"conveyor.pick_xyz": [0.62, 0, 0]})
        for key in sweep.FIGURES:
            if key not in TIMING:
                assert p[key] == report[key], key
        assert p["utilization"] == report["utilization"]
    with open(csv_path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [r["error"] for r in rows] == ["", "", str(single.value), str(single.value)]
    assert rows[2]["cycle_time_s.mean"] == "" and rows[0]["analytic_cycle_time_s"] != ""
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert len(journal.read_bytes().splitlines()) == 1 + 4   # the failed points too
    again = tmp_path / "again.json"
    assert main([*argv[:argv.index("--json") + 1], str(again), "--journal", str(journal),
                 "--quiet"]) == 2
    err = capsys.readouterr().err.splitlines()
    assert err[0] == f"resumed 4 of 4 points from {journal}"
    assert err[1:] == captured.err.splitlines()
    assert _strip(json.loads(again.read_text())) == _strip(json.loads(out.read_text()))


def test_a_bug_in_a_point_still_propagates(tmp_path: Path, monkeypatch) -> None:
    def broken(*args):
        raise ZeroDivisionError("a bug, not bad input")
    monkeypatch.setattr(sweep, "run_point", broken)
    with pytest.raises(ZeroDivisionError):
        _run(tmp_path / "bug.jsonl")


def test_the_progress_bar_shows_done_total_elapsed_and_remaining() -> None:
    from rich.console import Console
    console = Console(file=io.StringIO(), force_terminal=True, width=120)
    with Progress("sweep", False, console) as bar:
        bar.resume(1, 4)
        bar.done(2, 4)
        task = bar.bar.tasks[0]
        assert (task.completed, task.total) == (2, 4)
        text = "".join(str(col.render(task)) for col in bar.bar.columns
                       if not isinstance(col, str))
    assert "2/4" in text and "0:00:0" in text and "eta" in text

