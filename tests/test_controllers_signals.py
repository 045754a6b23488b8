"""The signal image: declaration, typed values, the change log, errors naming close matches."""

from __future__ import annotations

import numpy as np
import pytest

from cell.errors import ScenarioError
from cell.signals import KINDS, RisingEdge, SignalImage


def _image() -> SignalImage:
    img = SignalImage()
    img.declare("cv1.part_present", "DI", False, "photo-eye")
    img.declare("cv1.run", "DO", False)
    img.declare("r1.speed_override", "AI", 1.0)
    img.declare("r1.job", "AO", "")
    img.declare("cell.picks", "INT", 0)
    return img


def test_writes_record_each_change_with_the_scan_time() -> None:
    img = _image()
    img.set_time(0.01)
    img["cv1.run"] = True
    img["cv1.run"] = True  # unchanged: not recorded
    img.set_time(0.02)
    img["cell.picks"] = 1
    img["r1.job"] = "pick"
    img["cv1.run"] = False
    assert img.changes == [(0.01, "cv1.run", True), (0.02, "cell.picks", 1),
                           (0.02, "r1.job", "pick"), (0.02, "cv1.run", False)]
    assert img.snapshot() == {"cv1.part_present": False, "cv1.run": False,
                              "r1.speed_override": 1.0, "r1.job": "pick", "cell.picks": 1}


@pytest.mark.parametrize("name,value", [
    ("cv1.run", 1), ("cv1.run", "yes"), ("cell.picks", True), ("cell.picks", 1.5),
    ("r1.speed_override", "fast"), ("r1.speed_override", False), ("r1.job", 3),
])
def test_declared_type_is_enforced(name: str, value: object) -> None:
    img = _image()
    with pytest.raises(ScenarioError, match=f"signal '{name}' is declared"):
        img[name] = value  # type: ignore[assignment]
    assert len(img.changes) == 0


@pytest.mark.parametrize("name,value,expected", [
    ("cv1.run", np.bool_(True), True), ("cell.picks", np.int64(4), 4),
    ("r1.speed_override", np.float32(0.25), 0.25), ("r1.speed_override", 0, 0.0),
])
def test_numpy_scalars_and_int_for_float_are_converted(name: str, value: object,
                                                       expected: object) -> None:
    img = _image()
    img[name] = value  # type: ignore[assignment]
    assert img[name] == expected and type(img[name]) is type(expected)


def test_unknown_name_names_the_close_matches() -> None:
    img = _image()
    with pytest.raises(ScenarioError, match="cv1.part_present"):
        img["cv1.part_presnt"]
    with pytest.raises(ScenarioError, match="cv1.run"):
        img["cv1.belt"] = True
    with pytest.raises(ScenarioError, match="no signal starts with 'mc9.'"):
        img["mc9.door_open"]


def test_declaration_rules() -> None:
    img = _image()
    img.declare("cv1.run", "DO", True)  # same kind and type: kept as it is
    assert img["cv1.run"] is False
    with pytest.raises(ScenarioError, match="already declared as DO bool"):
        img.declare("cv1.run", "DI", False)
    with pytest.raises(ScenarioError, match="kind 'XX'"):
        img.declare("x", "XX", False)
    with pytest.raises(ScenarioError, match="expected bool, int, float or str"):
        img.declare("y", "DI", [1])  # type: ignore[arg-type]
    assert img.kind("cv1.part_present") == "DI" and img.doc("cv1.part_present") == "photo-eye"
    assert img.type_of("cell.picks") is int
    assert img.names("cv1.") == ["cv1.part_present", "cv1.run"]
    assert set(KINDS) == {"DI", "DO", "AI", "AO", "INT"}
    with pytest.raises(ScenarioError, match="undeclared signals"):
        img.require(["cv1.run", "mc1.door_open"], "test")


def test_rising_edge() -> None:
    img = _image()
    edge = RisingEdge("cv1.part_present")
    seq = [False, True, True, False, True, False, False, True]
    seen = []
    for v in seq:
        img["cv1.part_present"] = v
        seen.append(edge(img))
    assert seen == [False, True, False, False, True, False, False, True]


@pytest.mark.parametrize("module", ["cell.signals", "controllers.table", "controllers.alarms"])
def test_docstring_examples_run(module: str) -> None:
    import doctest
    import importlib

    result = doctest.testmod(importlib.import_module(module))
    assert result.attempted > 0 and result.failed == 0
