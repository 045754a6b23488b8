"""Finding models/ and scenarios/: in the checkout, and in a built wheel run from another folder.

The wheel is built by pip as a user's `pip install .` builds it (a copy of the source tree in
tmp_path, so the checkout gets no build/ or egg-info), then unpacked and run from a folder that
is not the checkout: `workcell run` must find the default scenario and every device model there.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

import cell
from cell import paths
from cell.scenario import DEFAULT_SCENARIO, resolve_path

SOURCE_ITEMS = ("cell", "controllers", "models", "scenarios", "pyproject.toml", "README.md")
BUILD_TIMEOUT_S = 300
RUN_TIMEOUT_S = 300


def _checkout_files(folder: str) -> set[str]:
    root = paths.CHECKOUT_ROOT / folder
    return {p.relative_to(paths.CHECKOUT_ROOT).as_posix() for p in root.rglob("*")
            if p.is_file() and "__pycache__" not in p.parts}


def test_the_checkout_is_found_beside_the_package() -> None:
    root = Path(cell.__file__).resolve().parent.parent
    assert paths.MODELS_DIR == root / "models" and paths.SCENARIOS_DIR == root / "scenarios"
    assert paths.model_path("arm6", "arm6.xml").is_file()
    assert DEFAULT_SCENARIO == paths.scenario_path("robot_centred.toml")
    assert resolve_path("robot_centred_vacuum") == paths.SCENARIOS_DIR / "robot_centred_vacuum.toml"


def test_no_module_counts_parent_folders() -> None:
    offenders = [str(p.relative_to(paths.CHECKOUT_ROOT))
                 for folder in ("cell", "controllers", "bench")
                 for p in (paths.CHECKOUT_ROOT / folder).rglob("*.py")
                 if "parents[" in p.read_text()]
    assert not offenders


def test_pyproject_lists_every_package_of_the_source_tree() -> None:
    """The explicit package list of pyproject.toml (it maps models/ and scenarios/ into the
    wheel) names every folder of Python modules under cell/ and controllers/, and no other."""
    import tomllib
    listed = tomllib.loads((paths.CHECKOUT_ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"]
    found = {p.parent.relative_to(paths.CHECKOUT_ROOT).as_posix().replace("/", ".")
             for folder in ("cell", "controllers") for p in (paths.CHECKOUT_ROOT / folder).rglob("*.py")
             if "__pycache__" not in p.parts}
    data = {f"cell.{paths.PACKAGE_DATA}.models", f"cell.{paths.PACKAGE_DATA}.scenarios"}
    assert set(listed) == found | data


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    src = tmp_path_factory.mktemp("src")
    for item in SOURCE_ITEMS:
        origin = paths.CHECKOUT_ROOT / item
        if origin.is_dir():
            shutil.copytree(origin, src / item, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy2(origin, src / item)
    out = tmp_path_factory.mktemp("wheel")
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--quiet", "-w", str(out),
                    str(src)], check=True, capture_output=True, timeout=BUILD_TIMEOUT_S)
    (built,) = out.glob("workcell-*.whl")
    return built


@pytest.mark.install
def test_the_wheel_carries_every_model_scenario_and_module(wheel: Path) -> None:
    names = set(zipfile.ZipFile(wheel).namelist())
    shipped = {n.removeprefix(f"cell/{paths.PACKAGE_DATA}/") for n in names
               if n.startswith(f"cell/{paths.PACKAGE_DATA}/")}
    assert {"models/arm6/arm6.xml", "scenarios/robot_centred.toml"} <= shipped
    assert shipped == _checkout_files("models") | _checkout_files("scenarios")
    code = {n for n in names if n.endswith(".py")}
    assert code == {f for folder in ("cell", "controllers") for f in _checkout_files(folder)
                    if f.endswith(".py")}


@pytest.mark.install
def test_the_unpacked_wheel_runs_from_another_folder(wheel: Path, tmp_path: Path) -> None:
    site = tmp_path / "site"
    zipfile.ZipFile(wheel).extractall(site)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    env = {**os.environ, "PYTHONPATH": str(site)}
    probe = ("import json, cell, cell.paths as p; print(json.dumps([cell.__file__, "
             "str(p.MODELS_DIR), str(p.SCENARIOS_DIR)]))")
    where = json.loads(subprocess.run([sys.executable, "-c", probe], cwd=elsewhere, env=env,
                                      check=True, capture_output=True, text=True).stdout)
    data = site / "cell" / paths.PACKAGE_DATA
    assert where == [str(site / "cell" / "__init__.py"), str(data / "models"),
                     str(data / "scenarios")]
    run = subprocess.run([sys.executable, "-m", "cell", "run", "--duration", "2", "--quiet",
                          "--json", "-"], cwd=elsewhere, env=env, capture_output=True, text=True,
                         timeout=RUN_TIMEOUT_S)
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout)
    assert report["scenario"] == "robot_centred" and report["parts_released"] >= 1
