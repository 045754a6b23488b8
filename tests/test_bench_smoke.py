"""bench/run.py runs end to end on tiny slices and writes the JSON the README quotes (its keys are
what users script against). Nothing here looks at how fast anything was."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _bench():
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
                   "--json", str(out)])
    res = json.loads(out.read_text())
    assert [r["scenario"] for r in res["runs"]] == ["robot_centred", "robot_centred_double"]
    for r in res["runs"]:
        assert r["sim_s"] >= 1.0 - 1e-9 and r["steps"] > 0
        assert set(r["split_s"]) == {"physics", "controllers", "signals", "recording", "loop"}
        assert r["replay"]["last_state_identical"] is True
        assert r["loop_over_raw"] > 1.0   # the loop includes the raw steps
        assert r["shift_wall_s"] > 0.0
    assert res["parts_sweep"][0]["parts"] == 10
    sc = res["scaling"]
    assert len(sc["speedups"]) == 1 and sc["speedup"] == sc["speedups"][0] > 0.0
    assert [r["machines"] for r in res["machines_sweep"]] == [1, 2]
    assert res["machines_sweep"][1]["scenario"] == "robot_centred_2mc"
    assert "4 machines: not measured" in res["machines_note"]
    assert out.with_suffix(".png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
