"""The cell's fault-handling settings: wait timeouts by interlock and recovery delays.

`FaultConfig` is built from the scenario's `[faults]` table and `gripper.grasp_retries`
(cell/runner.py) and read by `controllers.cell_faults.FaultSupervisor`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from cell.errors import ScenarioError

# Wait timeouts by interlock, s: several times the longest normal wait of the robot-centred cell
# (robot jobs take 1-3 s, gripper and clamp under 0.5 s, a pallet swap 10 s). Machine waits are
# `machining_time_s + MACHINE_MARGIN_S`; None: no timeout (the condition alarms by itself).
WAIT_TIMEOUTS_S: dict[str, float | None] = {
    "robot_ready": 10.0, "robot_done": 20.0, "raw_part_present": 30.0, "pick_plausible": None,
    "cycle_acknowledged": 5.0, "fixture_empty": 15.0, "part_in_fixture": 5.0,
    "part_clamped": 5.0, "part_unclamped": 5.0, "robot_clear": 10.0, "pallet_present": 60.0,
    "slot_free": 60.0, "grasp_sensed": 5.0, "gripper_open": 5.0, "lost_gripper_open": 5.0,
}
MACHINE_WAITS: tuple[str, ...] = ("machine_ready", "cycle_complete")
# Door travel, spindle run-down and handshakes around the NC timer, s (measured ~4 s on mc1).
MACHINE_MARGIN_S = 30.0


@dataclass(frozen=True)
class FaultConfig:
    """Timeouts and recovery settings of the cell's fault handling."""

    grasp_retries: int = 2  # scenario gripper.grasp_retries
    grasp_timeout_s: float = 1.0  # closing to grasp sensed takes 0.16 s in the MuJoCo cell
    machining_time_s: float = 10.0
    auto_recover_s: float = 5.0  # used when the cell has no `safety.reset`
    debounce_s: float = 0.2  # plausibility checks: true this long before the alarm
    timeouts_s: dict[str, float | None] = field(default_factory=dict)  # overrides by interlock
    reset_signal: str = "safety.reset"
    safety_state_signal: str = "safety.state"

    def __post_init__(self) -> None:
        if not isinstance(self.grasp_retries, int) or self.grasp_retries < 0:
            raise ScenarioError(f"grasp_retries must be an int >= 0, got {self.grasp_retries!r}")
        for name in ("grasp_timeout_s", "machining_time_s", "auto_recover_s", "debounce_s"):
            if not getattr(self, name) >= 0.0:
                raise ScenarioError(f"fault config {name} must be >= 0, got {getattr(self, name)}")

    def timeout_s(self, interlock: str) -> float | None:
        """The wait timeout of `interlock` (s), None for none."""
        if interlock in self.timeouts_s:
            return self.timeouts_s[interlock]
        if interlock in MACHINE_WAITS:
            return self.machining_time_s + MACHINE_MARGIN_S
        return WAIT_TIMEOUTS_S.get(interlock.split(".", 1)[0])
