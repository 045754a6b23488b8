"""The Gymnasium examples run end to end on short episodes and write the figures they print."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _example(name: str):
    spec = importlib.util.spec_from_file_location(name, ROOT / "examples" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    assert spec.loader is not None
    spec.loader.exec_module(mod)
    return mod


def test_gym_policies_compares_the_sequencer_and_a_random_policy(tmp_path: Path) -> None:
    out = tmp_path / "rows.json"
    assert _example("gym_policies").main(["robot_centred_2mc", "--duration", "25",
                                          "--episodes", "1", "--json", str(out)]) == 0
    rows = {r["policy"]: r for r in json.loads(out.read_text())}
    assert set(rows) == {"sequencer", "random"}
    seq = rows["sequencer"]
    assert seq["parts_per_episode"] == 1.0                  # robot_centred_2mc: first part 24.07 s
    assert seq["throughput_per_hour"] == pytest.approx(1.0 / 25.0 * 3600.0)
    assert seq["return_per_episode"] == 1.0 and seq["decisions_per_episode"] > 5


def test_train_tabular_q_trains_and_evaluates(tmp_path: Path) -> None:
    out = tmp_path / "q.json"
    assert _example("train_tabular_q").main(
        ["robot_centred", "--episodes", "2", "--duration", "20", "--eval-episodes", "1",
         "--eval-duration", "20", "--json", str(out)]) == 0
    res = json.loads(out.read_text())
    assert res["training"]["episodes"] == 2 and len(res["training"]["parts_per_episode"]) == 2
    assert res["training"]["states"] > 2
    assert res["eval_throughput_per_hour"] == pytest.approx(
        res["eval_parts_per_episode"] / 20.0 * 3600.0)
