"""The in-line cell's transfer in the model, by `transfer.kind`: how it is added to the MjSpec
and where its ids are found after compiling.

`TRANSFER_MODELS` maps a kind to (add(spec, scenario), ids(model, scenario)); the in-line model
(cell.build.inline_model) calls both for the scenario's kind. The intermittent transfer is the
walking beam (cell.devices.walking_beam): added at `transfer.start_xy` turned `transfer.yaw_deg`
once the part is checked to fit it (a box resting on both rails, short enough for its locating
stops within a pitch), its ids in a `TransferMap`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from cell.build.cellmap import _id, _sensor_adr, _subtree
from cell.build.frames import yaw_quat
from cell.devices import attach_device
from cell.devices.walking_beam import (MIN_PART_WIDTH_M, STOP_GAP_M, STOP_HALF_THICK_M,
                                      build_walking_beam)
from cell.errors import ScenarioError
from cell.scenario import Scenario
from cell.scenario.inline_check import nest_count


@dataclass
class TransferMap:
    """Ids of the walking beam: its joints, servos, sensors and nests."""
    name: str
    lift_qpos: int
    advance_qpos: int
    lift_act: int
    advance_act: int
    lift_pos_adr: int
    advance_pos_adr: int
    nest_adr: tuple[int, ...]       # sensordata address of each nest's proximity sensor
    beam_body: int
    bodies: frozenset[int]


def check_beam_part(scenario: Scenario) -> None:
    """ScenarioError naming the key when the part does not fit the walking beam."""
    file = scenario.source or scenario.name
    part, tf = scenario.part, scenario.transfer
    if part.shape != "box":
        raise ScenarioError(f"{file}: part.shape: expected box (a part resting on the walking "
                            f"beam's rails), got '{part.shape}'")
    if part.size_m[1] < MIN_PART_WIDTH_M:
        raise ScenarioError(f"{file}: part.size_m: expected a part at least "
                            f"{MIN_PART_WIDTH_M * 1000:.0f} mm wide (its y edge) to rest on both "
                            f"rails of the walking beam, got {part.size_m[1] * 1000:.0f} mm")
    stops_m = part.size_m[0] + 4.0 * (STOP_GAP_M + 2.0 * STOP_HALF_THICK_M)
    if stops_m >= tf.pitch_m:
        raise ScenarioError(f"{file}: transfer.pitch_m: expected more than the part's length "
                            f"with its locating stops ({stops_m:.3f} m), got {tf.pitch_m:g}")


def add_walking_beam(spec: mujoco.MjSpec, scenario: Scenario) -> None:
    """The walking beam of the scenario's transfer, placed, as instance `<transfer>/`."""
    check_beam_part(scenario)
    tf = scenario.transfer
    n = nest_count(tf.length_m, tf.pitch_m)
    beam = build_walking_beam(n, tf.pitch_m, tf.height_m, scenario.part.size_m, tf.lift_m)
    attach_device(spec, beam, f"{tf.name}/", pos=(*tf.start_xy, 0.0),
                  quat=tuple(yaw_quat(np.radians(tf.yaw_deg))))


def walking_beam_map(model: mujoco.MjModel, scenario: Scenario) -> TransferMap:
    """The walking beam's ids in the compiled model."""
    J, B, A = mujoco.mjtObj.mjOBJ_JOINT, mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_ACTUATOR
    tf = scenario.transfer
    p = f"{tf.name}/"
    n = nest_count(tf.length_m, tf.pitch_m)
    return TransferMap(
        name=tf.name,
        lift_qpos=int(model.jnt_qposadr[_id(model, J, p + "lift")]),
        advance_qpos=int(model.jnt_qposadr[_id(model, J, p + "advance")]),
        lift_act=_id(model, A, p + "lift"), advance_act=_id(model, A, p + "advance"),
        lift_pos_adr=_sensor_adr(model, p + "lift_pos"),
        advance_pos_adr=_sensor_adr(model, p + "advance_pos"),
        nest_adr=tuple(_sensor_adr(model, f"{p}nest{k}") for k in range(n)),
        beam_body=_id(model, B, p + "beam"),
        bodies=_subtree(model, _id(model, B, p + "walking_beam")))


AddTransfer = Callable[[mujoco.MjSpec, Scenario], None]
TransferIds = Callable[[mujoco.MjModel, Scenario], Any]
# The transfer kinds' models, by `transfer.kind`.
TRANSFER_MODELS: dict[str, tuple[AddTransfer, TransferIds]] = {
    "intermittent": (add_walking_beam, walking_beam_map),
}


def transfer_model(scenario: Scenario) -> tuple[AddTransfer, TransferIds]:
    """The model functions of the scenario's transfer kind; ScenarioError for a kind without."""
    kind = scenario.transfer.kind
    if kind not in TRANSFER_MODELS:
        raise ScenarioError(f"{scenario.source or scenario.name}: transfer.kind: '{kind}' has no "
                            f"model in this version; expected one of {', '.join(TRANSFER_MODELS)}")
    return TRANSFER_MODELS[kind]
