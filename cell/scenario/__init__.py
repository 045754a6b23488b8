"""Scenarios: TOML files validated into frozen dataclasses."""

from cell.scenario.loader import DEFAULT_SCENARIO, SCENARIOS_DIR, from_dict, load, resolve_path
from cell.scenario.schema import (ArrivalSpec, ConveyorSpec, GripperSpec, MachineSpec, PalletSpec,
                                  PartSpec, RailSpec, RobotSpec, RunSpec, Scenario)

__all__ = ["ArrivalSpec", "ConveyorSpec", "DEFAULT_SCENARIO", "GripperSpec", "MachineSpec",
           "PalletSpec", "PartSpec", "RailSpec", "RobotSpec", "RunSpec", "SCENARIOS_DIR", "Scenario",
           "from_dict", "load", "resolve_path"]
