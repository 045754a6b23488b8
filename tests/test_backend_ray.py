"""Runs on Ray (cell.backend, `--backend ray`): a sweep and a comparison give, point by point,
the JSON of the local process pool apart from wall times; a journal resumes on Ray; a bad point
on Ray is the same one line; without Ray the flag says how to install it. One local Ray (two
CPUs) serves the module.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

from cell import backend, sweep
from cell.cli import main
from cell.compare import compare
from cli_helpers import one_line_error

PARTS = 1      # each run stops at its first finished part (it has a cycle time, from its release)
TIMING = ("wall_time_s", "realtime_factor", "timing_s")   # wall-clock figures only


def _strip(rows: list[dict]) -> list[dict]:
    return [{k: v for k, v in r.items() if k not in TIMING} for r in rows]


@pytest.fixture(scope="session")
def local_ray():
    """One local Ray for the session, started as cell.backend starts one."""
    ray = pytest.importorskip("ray")
    if not ray.is_initialized():
        ray.init(address="local", num_cpus=2, include_dashboard=False, log_to_driver=False,
                 configure_logging=False, object_store_memory=backend.RAY_OBJECT_STORE_BYTES)
    yield ray
    ray.shutdown()


def test_sweep_on_ray_is_the_local_sweep_point_by_point(local_ray, tmp_path: Path) -> None:
    sets, seeds = [("machine.machining_time_s", [4.0, 8.0])], [1, 2]
    on_ray, on_pool = tmp_path / "ray.json", tmp_path / "local.json"
    finished: list[tuple[int, int]] = []
    res = sweep.sweep("robot_centred", sets, seeds, parts=PARTS, workers=2, backend="ray",
                      on_point=lambda done, total: finished.append((done, total)))
    assert finished == [(1, 4), (2, 4), (3, 4), (4, 4)]   # progress as the points finish
    sweep.write_json(res, str(on_ray))
    assert main(["sweep", "--set", "machine.machining_time_s=4,8", "--seeds", "1,2",
                 "--parts", str(PARTS), "--workers", "2", "--json", str(on_pool),
                 "--quiet"]) == 0
    a, b = json.loads(on_ray.read_text()), json.loads(on_pool.read_text())
    assert {k: v for k, v in a.items() if k not in ("points", "wall_time_s")} == {
        k: v for k, v in b.items() if k not in ("points", "wall_time_s")}
    assert [(p["set"], p["seed"]) for p in a["points"]] == [
        ({"machine.machining_time_s": 4.0}, 1), ({"machine.machining_time_s": 4.0}, 2),
        ({"machine.machining_time_s": 8.0}, 1), ({"machine.machining_time_s": 8.0}, 2)]
    assert _strip(a["points"]) == _strip(b["points"])
    assert all(p["parts_completed"] == PARTS for p in a["points"])


def test_compare_on_ray_is_the_local_comparison(local_ray) -> None:
    names = ["robot_centred_vacuum", "robot_centred"]
    on_ray = compare(names, duration_s=2.0, workers=2, backend="ray")
    on_pool = compare(names, duration_s=2.0, workers=2)
    assert [e["scenario"] for e in on_ray] == names
    assert _strip(on_ray) == _strip(on_pool)


def test_a_journal_resumes_on_ray_as_locally(local_ray, tmp_path: Path) -> None:
    """A sweep's journal cut after two points (made on the local pool) resumes on Ray: only the
    two missing points run, and the rows are the local sweep's."""
    sets, seeds = [("machine.machining_time_s", [4.0, 8.0])], [1, 2]
    journal = tmp_path / "sweep.jsonl"
    whole = sweep.sweep("robot_centred", sets, seeds, parts=PARTS, workers=2, journal=journal)
    lines = journal.read_bytes().splitlines(keepends=True)
    journal.write_bytes(b"".join(lines[:3]))
    finished: list[tuple[int, int]] = []
    res = sweep.sweep("robot_centred", sets, seeds, parts=PARTS, workers=2, backend="ray",
                      journal=journal, on_point=lambda done, total: finished.append((done, total)))
    assert finished == [(2, 4), (3, 4), (4, 4)]
    assert len(journal.read_bytes().splitlines()) == 5
    assert _strip(res["points"]) == _strip(whole["points"])


def test_a_ray_worker_that_dies_is_one_line(local_ray) -> None:
    """A task whose worker process dies (after Ray's own retries) is WorkerLost, one line."""
    def dies_at_one(task: int) -> int:
        import os
        if task == 1:
            os._exit(1)
        return task

    with pytest.raises(backend.WorkerLost, match=r"^a Ray worker died \(WorkerCrashedError: "):
        list(backend.run_tasks(dies_at_one, [0, 1], 2, backend="ray"))


def test_cli_on_ray_and_a_bad_point_is_one_line(local_ray, capsys) -> None:
    """A point the robot cannot reach fails in its Ray task and the sweep goes on: the same one
    line as locally, exit 2."""
    rc = main(["sweep", "--set", "conveyor.pick_xyz=[0.62, 0, 0],[1.9, 0, 0]", "--duration",
               "0.5", "--backend", "ray", "--quiet"])
    line = one_line_error(capsys, rc)
    assert "sweep point 1 (conveyor.pick_xyz=[1.9, 0, 0], seed 1)" in line
    assert "out of reach" in line


@pytest.mark.parametrize("address, says", [
    ("127.0.0.1:1", "--address 127.0.0.1:1: cannot reach a Ray cluster there"),
    ("headnode", "--address headnode: expected HOST:PORT"),
])
def test_an_address_that_is_no_cluster_is_one_line(address: str, says: str, capsys) -> None:
    pytest.importorskip("ray")
    line = one_line_error(capsys, main(["compare", "robot_centred", "--duration", "1",
                                        "--backend", "ray", "--address", address, "--quiet"]))
    assert says in line


def test_without_ray_the_flag_says_how_to_install_it(monkeypatch, capsys) -> None:
    monkeypatch.setitem(sys.modules, "ray", None)   # `import ray` raises ImportError
    for command in (["sweep", "--set", "conveyor.speed_mps=0.2"], ["compare", "robot_centred"]):
        line = one_line_error(capsys, main([*command, "--duration", "1", "--backend", "ray",
                                            "--quiet"]))
        assert "--backend ray: Ray is not installed" in line and "pip install" in line
        assert "[ray]" in line
