"""bench/run.py runs end to end on tiny slices and writes the JSON the README quotes (its keys are
what users script against). Nothing here looks at how fast anything was."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _bench():
    if str(ROOT / "bench") not in sys.path:   # run.py imports its neighbour layout_fit.py
        sys.path.insert(0, str(ROOT / "bench"))
    spec = importlib.util.spec_from_file_location("bench_run", ROOT / "bench" / "run.py")
    mod = importlib.util.module_from_spec(spec)
    assert spec.loader is not None
    sys.modules["bench_run"] = mod   # the sweep's workers unpickle its task function by name
    spec.loader.exec_module(mod)
    return mod


def test_bench_writes_every_figure(tmp_path: Path) -> None:
    out = tmp_path / "run.json"
    _bench().main(["--slice-s", "1.0", "--replay-s", "0.5", "--parts", "10", "--sweep-s", "0.5",
                   "--sweep-runs", "2", "--sweep-reps", "1", "--machines", "1", "2",
                   "--layout-s", "0.5", "--json", str(out)])
    res = json.loads(out.read_text())
    assert [r["scenario"] for r in res["runs"]] == ["robot_centred", "robot_centred_double",
                                                   "robot_centred_2mc", "mobile_rail",
                                                   "in_line_intermittent", "in_line_continuous",
                                                   "in_line_nonsync"]
    for r in res["runs"]:
        assert r["sim_s"] >= 1.0 - 1e-9 and r["steps"] > 0
        # Python per scan and physics per simulated second, from the split and the scan count.
        python_s = r["wall_s"] - r["split_s"]["physics"]
        assert r["python_us_per_scan"] == pytest.approx(python_s / r["scans"] * 1e6)
        assert r["physics_us_per_sim_s"] == pytest.approx(r["split_s"]["physics"] / r["sim_s"] * 1e6)
        assert r["python_share"] == pytest.approx(python_s / r["wall_s"])
        assert r["scans"] == round(r["sim_s"] / r["scan_s"])
        busy = min(1.0, r["cpu_s"] / r["wall_s"])   # the same split in CPU time
        assert r["python_us_per_scan_cpu"] == pytest.approx(r["python_us_per_scan"] * busy)
        assert r["physics_us_per_sim_s_cpu"] == pytest.approx(r["physics_us_per_sim_s"] * busy)
        assert set(r["split_s"]) == {"physics", "controllers", "signals", "recording", "loop"}
        assert r["replay"]["last_state_identical"] is True
        # The loop's time over the raw steps' (both wall times, so no bound on the value here:
        # on a loaded machine even the loop's own mj_step can time below the shadow's).
        rep = r["replay"]
        assert r["loop_over_raw"] == rep["loop_over_raw"] == rep["loop_s"] / rep["raw_mj_step_s"]
        assert rep["raw_mj_step_s"] > 0.0
        assert r["shift_wall_s"] > 0.0
        # The ceilings: the replay's simulated time over its raw steps' time, and over the
        # steps taken at the cheapest 5 % of a step's raw cost.
        assert rep["physics_ceiling_rtf"] == rep["sim_s"] / rep["raw_mj_step_s"]
        assert rep["physics_floor_ceiling_rtf"] == pytest.approx(
            rep["sim_s"] / (rep["stepped"] * rep["raw_us_per_step_p05"] * 1e-6))
        assert 0 < rep["stepped"] <= rep["steps"]
        assert r["largest_dt_s"] == pytest.approx(0.002) and r["dt_s"] == pytest.approx(0.002)
    assert res["parts_sweep"][0]["parts"] == 10
    sc = res["scaling"]
    assert len(sc["speedups"]) == 1 and sc["speedup"] == sc["speedups"][0] > 0.0
    assert [r["machines"] for r in res["machines_sweep"]] == [1, 2]
    assert res["machines_sweep"][1]["scenario"] == "robot_centred_2mc"
    assert "4 machines: not measured" in res["machines_note"]
    three, four = res["layouts"]
    assert (three["machines"], four["machines"]) == (3, 4)
    # the verdict on four is the loader's: every placement tried fails with an error naming a key
    assert not four["builds"] and four["rejected"]
    assert all(": pallet.xyz: " in r["error"] or ": machines[" in r["error"]
               for r in four["rejected"])
    assert four["rejected"][0]["error"] in res["machines_note"]
    assert out.with_suffix(".png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_largest_step_divides_scan_and_path_period() -> None:
    largest = _bench()._largest_dt_s
    assert largest(0.010, 0.004) == pytest.approx(0.002)    # 10 ms scan, 250 Hz path update
    assert largest(0.010, 0.005) == pytest.approx(0.005)    # 200 Hz
    assert largest(0.010, 0.010) == pytest.approx(0.010)
    assert largest(0.012, 0.008) == pytest.approx(0.004)
    assert largest(0.010, 1 / 300) == pytest.approx(1e-6)   # no common step but the microsecond


def test_runs_side_by_side_merge_into_one_table(tmp_path: Path) -> None:
    bench = _bench()
    files = []
    for name in ("robot_centred", "robot_centred_2mc"):
        out = tmp_path / f"shift_{name}.json"
        bench.main(["--slice-s", "1.0", "--replay-s", "0.5", "--scenarios", name, "--runs-only",
                    "--json", str(out)])
        files.append(out)
    merged = tmp_path / "run.json"
    bench.main(["--merge", *map(str, files), "--json", str(merged)])
    res = json.loads(merged.read_text())
    assert [r["scenario"] for r in res["runs"]] == ["robot_centred", "robot_centred_2mc"]
    assert {**res["runs"][1], "partial": None} == {**json.loads(files[1].read_text())["runs"][0],
                                                   "partial": None}
    assert not any(r["partial"] for r in res["runs"])
    assert res["targets"]["rtf_by_scenario"]["robot_centred"] == 100.0
    assert res["date"].endswith("UTC") and res["machine"]["cpus"] >= 1
    assert merged.with_suffix(".png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
