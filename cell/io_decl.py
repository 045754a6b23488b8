"""Signals of every device type, declared once as data.

A device type's signals are a function of its instance name (and of its size where it has one:
pallet slots, grippers); the plant's I/O blocks and the controllers' test fake are both built
from these functions, so the two cannot drift apart. Kinds are IEC 61131-3 style (cell.signals).
"""

from __future__ import annotations

from typing import NamedTuple

from cell.signals import Value


class SignalDecl(NamedTuple):
    """One signal: full name (`mc1.door_open`), kind (DI/DO/AI/AO/INT), initial value, what it is."""

    name: str
    kind: str
    initial: Value
    doc: str


def conveyor_signals(cv: str) -> tuple[SignalDecl, ...]:
    """An infeed conveyor with a photo-eye at its pick position."""
    return (SignalDecl(f"{cv}.part_present", "DI", False, "photo-eye at the pick position"),
            SignalDecl(f"{cv}.run", "DO", False, "conveyor run"))


# A machining centre's inputs, then its outputs.
MACHINE_INPUTS: tuple[tuple[str, str], ...] = (
    ("door_open", "door open limit switch"),
    ("door_closed", "door closed limit switch"),
    ("clamp_closed", "fixture clamp closed switch"),
    ("clamp_open", "fixture clamp open switch"),
    ("part_present", "part-present switch in the fixture"),
    ("spindle_running", "spindle speed switch"),
    ("fault", "machine fault input (NC alarm contact)"),
)
MACHINE_OUTPUTS: tuple[tuple[str, Value, str], ...] = (
    ("door_cmd", True, "door open (1) / close (0)"),
    ("clamp_cmd", False, "clamp (1) / unclamp (0)"),
    ("spindle_cmd", False, "spindle run"),
    ("lamp", 0, "status lamp: 0 off, 1 green, 2 amber, 3 red"),
)


def machine_signals(mc: str) -> tuple[SignalDecl, ...]:
    """A machining centre: door, fixture clamp, part-present switch, spindle, NC alarm, lamp."""
    return (tuple(SignalDecl(f"{mc}.{key}", "DI", False, doc) for key, doc in MACHINE_INPUTS)
            + tuple(SignalDecl(f"{mc}.{key}", "DO", initial, doc)
                    for key, initial, doc in MACHINE_OUTPUTS))


def pallet_signals(pal: str, n_slots: int) -> tuple[SignalDecl, ...]:
    """An output pallet with a presence switch, a part-present eye per slot and a swap request."""
    return ((SignalDecl(f"{pal}.present", "DI", False, "a pallet is in place"),)
            + tuple(SignalDecl(f"{pal}.slot{k}", "DI", False, f"part present in pallet slot {k}")
                    for k in range(n_slots))
            + (SignalDecl(f"{pal}.swap", "DO", False, "swap the full pallet"),))


def gripper_signals(robot: str, tool: str) -> tuple[SignalDecl, ...]:
    """One gripper (or one side of a double gripper) on `robot`: grasp sensed, open, close."""
    return (SignalDecl(f"{robot}.{tool}.grasp_ok", "DI", False, "grasp sensed"),
            SignalDecl(f"{robot}.{tool}.open", "DI", False, "gripper open"),
            SignalDecl(f"{robot}.{tool}.close", "DO", False, "gripper close / vacuum on"))


def robot_signals(robot: str, zones: tuple[str, ...] = ()) -> tuple[SignalDecl, ...]:
    """A robot's job interface (select, start, busy/done/fault, at home), speed limits, zones."""
    p = robot
    return (
        SignalDecl(f"{p}.job", "DO", "", "robot job selected by the cell controller"),
        SignalDecl(f"{p}.start", "DO", False, "rising edge starts the selected job"),
        SignalDecl(f"{p}.speed_override", "AO", 1.0, "path speed fraction 0..1 (safety controller)"),
        SignalDecl(f"{p}.reduced_speed", "DO", False, "limit the TCP speed to 0.25 m/s (ISO 10218-1)"),
        SignalDecl(f"{p}.stop", "DO", False, "controlled stop, category 2: decelerate and hold"),
        SignalDecl(f"{p}.busy", "DI", False, "a job is running"),
        SignalDecl(f"{p}.done", "DI", False, "the last job finished (until the next start)"),
        SignalDecl(f"{p}.fault", "DI", False, "the robot stopped on a fault"),
        SignalDecl(f"{p}.fault_reason", "INT", "", "why the robot faulted"),
        SignalDecl(f"{p}.at_home", "DI", False, "measured joints at the home point"),
    ) + tuple(SignalDecl(f"{p}.in_zone.{z}", "DI", False, f"robot inside zone {z}") for z in zones)


# The safety devices of a cell (one set of each: a light curtain and a gated fence at the access
# side, a floor mat in front of it, an e-stop and a reset button, a scanner for speed and
# separation monitoring) wire their inputs under `safety.`, to the safety controller
# (controllers/safety.py), which also declares what it watches; the image checks the two agree.
def light_curtain_signals() -> tuple[SignalDecl, ...]:
    """A type 4 light curtain across the access opening: its OSSD output, True = every beam clear."""
    return (SignalDecl("safety.curtain_clear", "DI", True, "light curtain clear (no beam broken)"),)


def floor_mat_signals() -> tuple[SignalDecl, ...]:
    """A pressure-sensitive floor mat in the warning zone: True = someone stands on it."""
    return (SignalDecl("safety.mat_pressed", "DI", False, "person on the floor mat"),)


def gate_signals() -> tuple[SignalDecl, ...]:
    """The fence's gate with its interlock switch: True = the gate is closed."""
    return (SignalDecl("safety.gate_closed", "DI", True, "fence gate closed (interlock switch)"),)


def estop_signals() -> tuple[SignalDecl, ...]:
    """An emergency stop button (NC contacts): True = not pressed."""
    return (SignalDecl("safety.estop_ok", "DI", True, "emergency stop not pressed"),)


def reset_button_signals() -> tuple[SignalDecl, ...]:
    """The safety reset push button: True while it is held."""
    return (SignalDecl("safety.reset", "DI", False, "safety reset button held"),)


def safety_scanner_signals() -> tuple[SignalDecl, ...]:
    """A safety laser scanner measuring the operator's distance to the robot, m (1e9: nobody)."""
    return (SignalDecl("safety.operator_distance_m", "AI", 1.0e9,
                       "sensed distance from the operator to the robot, m"),)


def drive_power_signals() -> tuple[SignalDecl, ...]:
    """The robot drives' safe torque off input, from the safety controller: True = powered."""
    return (SignalDecl("safety.power_on", "DO", True, "drive power (False: safe torque off)"),)


def rail_signals(rail: str, stations: tuple[str, ...] = ()) -> tuple[SignalDecl, ...]:
    """A floor track: carriage moving, in position at its setpoint, one zone per station."""
    return ((SignalDecl(f"{rail}.moving", "DI", False, "carriage moving (speed above 1 mm/s)"),
             SignalDecl(f"{rail}.in_position", "DI", False,
                        "carriage still within 1 mm of its servo setpoint"))
            + tuple(SignalDecl(f"{rail}.zone.{st}", "DI", False,
                               f"carriage in the track segment of station {st}")
                    for st in stations))
