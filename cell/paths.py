"""Where the cell's data lives: the device models (`models/`) and the ready scenarios (`scenarios/`).

In a source checkout, and in an editable install (`pip install -e .`), they are the top-level
folders beside the `cell` package. A wheel (`pip install .`) carries them as package data under
`cell/_data/` (setup.py maps the two folders there), found with `importlib.resources`.
Every module that reads a model or a scenario file asks this one; nothing counts parent folders.
"""

from __future__ import annotations

import importlib.resources
from pathlib import Path

import cell
from cell.errors import ModelError

PACKAGE_DATA = "_data"  # the folder inside the installed package that holds models/ and scenarios/
CHECKOUT_ROOT: Path = Path(cell.__file__).resolve().parent.parent


def _installed(folder: str) -> Path | None:
    """`folder` shipped inside the installed package, or None when the package has no data."""
    shipped = importlib.resources.files("cell") / PACKAGE_DATA / folder
    if isinstance(shipped, Path) and shipped.is_dir():
        return shipped
    return None


def data_dir(folder: str) -> Path:
    """The directory of `folder` ("models" or "scenarios"): the wheel's copy, else the checkout's."""
    installed = _installed(folder)
    if installed is not None:
        return installed
    checkout = CHECKOUT_ROOT / folder
    if checkout.is_dir():
        return checkout
    raise ModelError(f"{folder}/: not found in the installed package (cell/{PACKAGE_DATA}/{folder}) "
                     f"nor in a source checkout ({checkout}); reinstall workcell")


MODELS_DIR: Path = data_dir("models")
SCENARIOS_DIR: Path = data_dir("scenarios")


def model_path(device: str, file: str) -> Path:
    """The file `file` of the device model folder `models/<device>/` (e.g. "arm6", "scene.xml")."""
    return MODELS_DIR / device / file


def scenario_path(name: str) -> Path:
    """The ready scenario `scenarios/<name>` (a file name with its `.toml`)."""
    return SCENARIOS_DIR / name
