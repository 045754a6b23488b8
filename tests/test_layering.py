"""The layering of the design, checked by parsing imports: logic never imports the plant.

`controllers/` imports neither `mujoco` nor the plant's modules of `cell/` (`cell.sim`,
`cell.build`, `cell.recording`), directly or through anything it imports; `cell/sim` imports no
`controllers`, transitively too (composition is cell.compose's alone); `cell/kinematics` and
`cell/trajectory` import no controllers.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FORBIDDEN_IN_CONTROLLERS = ("mujoco", "cell.sim", "cell.build", "cell.recording")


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


def _module_file(name: str) -> Path | None:
    """The project file of dotted module `name` (a package's __init__.py), or None."""
    base = ROOT.joinpath(*name.split("."))
    for path in (base.with_suffix(".py"), base / "__init__.py"):
        if path.is_file():
            return path
    return None


def _module_name(path: Path) -> str:
    rel = path.relative_to(ROOT).with_suffix("")
    parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
    return ".".join(parts)


def _closure(start: Path) -> set[str]:
    """Every module `start` imports, transitively through the project's own modules (importing
    `a.b.c` runs `a` and `a.b` too), with external modules named as imported."""
    seen: set[str] = set()
    todo = [start]
    done: set[Path] = set()
    while todo:
        path = todo.pop()
        if path in done:
            continue
        done.add(path)
        pkg = _module_name(path) if path.name == "__init__.py" else _package(path)
        for name in _imports(path, pkg):
            parts = name.split(".")
            for k in range(1, len(parts) + 1):
                prefix = ".".join(parts[:k])
                f = _module_file(prefix)
                if f is not None:
                    seen.add(prefix)
                    todo.append(f)
                elif k == 1:
                    seen.add(name)
    return seen


@pytest.mark.parametrize("path", _files("controllers"), ids=lambda p: p.name)
def test_controllers_reach_no_plant_module_transitively(path: Path) -> None:
    assert _hits(_closure(path), FORBIDDEN_IN_CONTROLLERS) == []


@pytest.mark.parametrize("path", _files("cell/sim"), ids=lambda p: p.name)
def test_the_plant_reaches_no_controllers_transitively(path: Path) -> None:
    assert _hits(_closure(path), ("controllers",)) == []


def test_the_transitive_check_sees_an_import_two_steps_away() -> None:
    """cell.compose imports the controllers through cell.compose.cell: the closure finds them."""
    assert "controllers.robot" in _closure(ROOT / "cell" / "compose" / "__init__.py")
    assert "mujoco" in _closure(ROOT / "cell" / "compose" / "__init__.py")
