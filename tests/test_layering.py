"""The layering of DESIGN.md, checked by parsing imports: logic never imports the plant.

`controllers/` imports neither `mujoco` nor the simulation modules of `cell/` (`cell.sim`,
`cell.layout`, `cell.recording`); `cell/kinematics` and `cell/trajectory` import no controllers.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FORBIDDEN_IN_CONTROLLERS = ("mujoco", "cell.sim", "cell.layout", "cell.recording")


def _imports(path: Path, package: str = "") -> set[str]:
    """Absolute names of every module (and imported member) of `path`; relative imports are
    resolved against `package` (the file's dotted package)."""
    tree = ast.parse(path.read_text(), filename=str(path))
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".") if package else []
                parts = parts[: len(parts) - (node.level - 1)] if node.level > 1 else parts
                base = ".".join([*parts, base] if base else parts)
            if base:
                names.add(base)
                names.update(f"{base}.{a.name}" for a in node.names)
    return names


def _package(path: Path) -> str:
    return ".".join(path.relative_to(ROOT).parent.parts)


def _hits(names: set[str], forbidden: tuple[str, ...]) -> list[str]:
    return sorted(n for n in names for f in forbidden if n == f or n.startswith(f + "."))


def _files(folder: str) -> list[Path]:
    return sorted((ROOT / folder).rglob("*.py"))


@pytest.mark.parametrize("path", _files("controllers"), ids=lambda p: p.name)
def test_controllers_do_not_import_the_plant(path: Path) -> None:
    assert _hits(_imports(path, _package(path)), FORBIDDEN_IN_CONTROLLERS) == []


@pytest.mark.parametrize("path", _files("cell/kinematics") + _files("cell/trajectory"),
                         ids=lambda p: f"{p.parent.name}/{p.name}")
def test_kinematics_and_trajectory_import_no_controllers(path: Path) -> None:
    assert _hits(_imports(path, _package(path)), ("controllers",)) == []


def test_the_check_sees_a_forbidden_import(tmp_path: Path) -> None:
    bad = tmp_path / "bad.py"
    bad.write_text("import mujoco as mj\nfrom cell.sim.plant import Plant\nfrom . import x\n"
                   "from ..recording import rec\n")
    assert _hits(_imports(bad, "cell.scenario"), FORBIDDEN_IN_CONTROLLERS) == [
        "cell.recording", "cell.recording.rec", "cell.sim.plant", "cell.sim.plant.Plant",
        "mujoco"]
