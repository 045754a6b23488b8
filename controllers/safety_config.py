"""Configuration and signal list of the safety controller (controllers/safety.py).

Defaults follow the standards the controller implements:
- ISO 10218-1:2011 5.6: reduced speed, TCP at most 250 mm/s.
- IEC 60204-1:2016 9.2.2: stop category 0 (immediate removal of power), 1 (controlled stop, then
  power removed), 2 (controlled stop, power kept). Protective stops are category 2 here; the
  emergency stop is category 0 or 1 (IEC 60204-1 and ISO 13850 allow no category 2 for it).
- IEC 60204-1 / ISO 13850: resetting an emergency stop is a manual act; automatic reset
  after a delay is offered for protective stops only, and only where the scenario enables it.
- ISO/TS 15066:2016 5.5.4: speed and separation monitoring (cell/safety_distance.py).
"""

from __future__ import annotations

from dataclasses import dataclass

from cell.errors import ScenarioError
from cell.safety_distance import SeparationParameters
from cell.signals import Value

# ISO 10218-1 5.6: reduced speed limit of the TCP, m/s.
REDUCED_SPEED_MPS = 0.25
# SS1-t (IEC 61800-5-2 safe stop 1, time controlled): power is removed this long after a
# category 1 stop begins; at least the robot's measured stopping time (cell/safety_stopping.py), s.
STOP1_DELAY_S = 0.6
# Value of `safety.stop_category` while no stop is commanded.
NO_STOP = -1


@dataclass(frozen=True)
class SsmConfig:
    """Speed and separation monitoring (ISO/TS 15066) from a sensed operator distance."""

    separation: SeparationParameters
    nominal_tcp_speed_mps: float = 1.0  # the TCP speed an override of 1.0 stands for
    warning_distance_m: float = 2.5  # closer than this: warning zone (reduced speed)
    min_speed_mps: float = 0.05  # allowed speed below this: protective stop
    distance_input: str = "safety.operator_distance_m"

    def __post_init__(self) -> None:
        if self.nominal_tcp_speed_mps <= 0.0 or self.warning_distance_m <= 0.0:
            raise ScenarioError(
                f"ssm nominal_tcp_speed_mps = {self.nominal_tcp_speed_mps}, warning_distance_m = "
                f"{self.warning_distance_m}: expected both > 0"
            )
        if self.min_speed_mps < 0.0:
            raise ScenarioError(f"ssm min_speed_mps = {self.min_speed_mps}: expected >= 0")


@dataclass(frozen=True)
class SafetyConfig:
    """What the safety controller watches and how it stops the robots."""

    robots: tuple[str, ...] = ("r1",)
    # Danger zone inputs, True = clear (gate switch closed, light curtain clear).
    danger_clear_inputs: tuple[str, ...] = ("safety.gate_closed", "safety.curtain_clear")
    # Warning zone inputs, True = a person is there (floor mat pressed).
    warning_inputs: tuple[str, ...] = ("safety.mat_pressed",)
    estop_input: str = "safety.estop_ok"
    reset_input: str = "safety.reset"
    estop_category: int = 1
    stop1_delay_s: float = STOP1_DELAY_S
    auto_reset_delay_s: float | None = None
    ssm: SsmConfig | None = None

    def __post_init__(self) -> None:
        if self.estop_category not in (0, 1):
            raise ScenarioError(
                f"safety estop_category = {self.estop_category}: expected 0 or 1 (IEC 60204-1 "
                "and ISO 13850: an emergency stop is stop category 0 or 1)"
            )
        if self.stop1_delay_s < 0.0:
            raise ScenarioError(f"safety stop1_delay_s = {self.stop1_delay_s}: expected >= 0 s")
        if self.auto_reset_delay_s is not None and self.auto_reset_delay_s < 0.0:
            raise ScenarioError(
                f"safety auto_reset_delay_s = {self.auto_reset_delay_s}: expected >= 0 s or none"
            )
        if not self.robots:
            raise ScenarioError("safety robots: expected at least one robot name")


def signal_declarations(config: SafetyConfig) -> list[tuple[str, str, Value, str]]:
    """(name, kind, initial, doc) of every signal the safety controller reads or writes."""
    rows: list[tuple[str, str, Value, str]] = []
    for name in config.danger_clear_inputs:
        rows.append((name, "DI", True, "danger zone clear (True = no intrusion)"))
    for name in config.warning_inputs:
        rows.append((name, "DI", False, "person in the warning zone"))
    rows.append((config.estop_input, "DI", True, "emergency stop not pressed"))
    rows.append((config.reset_input, "DI", False, "safety reset (rising edge)"))
    if config.ssm is not None:
        rows.append((config.ssm.distance_input, "AI", 1.0e9, "sensed operator distance, m"))
    for r in config.robots:
        # kinds as controllers/robot.py declares them (the robot's job interface)
        rows.append((f"{r}.speed_override", "AO", 1.0, "path speed fraction 0..1 (SSM)"))
        rows.append((f"{r}.reduced_speed", "DO", False, "limit the TCP speed to 0.25 m/s"))
        rows.append((f"{r}.stop", "DO", False, "controlled stop, category 2: decelerate, hold"))
    rows.append(("safety.state", "INT", "normal", "safety controller state"))
    rows.append(("safety.stop_category", "INT", NO_STOP, "IEC 60204-1 stop category, -1 none"))
    rows.append(("safety.power_on", "DO", True, "drive power (False: the plant cuts it)"))
    rows.append(("safety.cause", "INT", "", "active causes, comma separated"))
    return rows
