"""Layering of the motion code (DESIGN.md): cell/trajectory imports no controllers and no MuJoCo;
the robot job executor imports no MuJoCo and no simulation module of cell/."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
TRAJECTORY = sorted((ROOT / "cell" / "trajectory").glob("*.py"))
ROBOT_CONTROLLER = sorted((ROOT / "controllers").glob("robot*.py"))


def _imports(path: Path) -> set[str]:
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
    return names


@pytest.mark.parametrize("path", TRAJECTORY, ids=lambda p: p.name)
def test_trajectory_imports_no_controllers_or_mujoco(path: Path) -> None:
    bad = {m for m in _imports(path) if m.split(".")[0] in ("controllers", "mujoco")}
    assert not bad, f"{path.name} imports {sorted(bad)}"


@pytest.mark.parametrize("path", ROBOT_CONTROLLER, ids=lambda p: p.name)
def test_robot_controller_imports_no_mujoco_or_simulation(path: Path) -> None:
    bad = {m for m in _imports(path)
           if m.split(".")[0] == "mujoco" or m.startswith(("cell.sim", "cell.build", "cell.recording"))}
    assert not bad, f"{path.name} imports {sorted(bad)}"


def test_the_files_exist() -> None:
    assert len(TRAJECTORY) >= 10 and len(ROBOT_CONTROLLER) >= 4   # robot, jobs, planner, waits
