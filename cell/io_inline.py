"""Signals of the in-line cell's devices, declared once as data (cell.io_decl.SignalDecl).

The transfer (`tf1`): its drive commands, its limit switches, each nest's part-in-position
sensor (`<station>.part_in_position` at a station's nest, `<transfer>.nest<k>.part_in_position`
at the others), the loader and unloader. A station (`st1`): the process output the robot's
program switches on while the tcp is on the seam, and the seam gauge's findings. A station's
robot (`r1`): the job interface of controllers/robot.py without the job selection (one program).
"""

from __future__ import annotations

from cell.io_decl import SignalDecl


def nest_signal(transfer: str, k: int, station: str | None) -> str:
    """The part-in-position sensor of nest k: named by its station where there is one."""
    return f"{station}.part_in_position" if station else f"{transfer}.nest{k}.part_in_position"


def walking_beam_signals(name: str, nests: tuple[str, ...]) -> tuple[SignalDecl, ...]:
    """The walking beam's commands and sensors; `nests` the nest sensors' names in nest order."""
    p = name
    return (
        SignalDecl(f"{p}.lift", "DO", False, "raise the beam (parts off their rests)"),
        SignalDecl(f"{p}.advance", "DO", False, "beam forward by one pitch (off: back)"),
        SignalDecl(f"{p}.beam_up", "DI", False, "beam at its top (lift limit switch)"),
        SignalDecl(f"{p}.beam_down", "DI", True, "beam at its bottom, below the rests"),
        SignalDecl(f"{p}.beam_forward", "DI", False, "beam one pitch forward (limit switch)"),
        SignalDecl(f"{p}.beam_back", "DI", True, "beam back (limit switch)"),
        SignalDecl(f"{p}.lift_m", "AI", 0.0, "beam lift, m"),
        SignalDecl(f"{p}.advance_m", "AI", 0.0, "beam advance, m"),
        SignalDecl(f"{p}.load", "DO", False, "loader: put a part on the load nest"),
        SignalDecl(f"{p}.unload", "DO", False, "unloader: take the part off the unload nest"),
    ) + tuple(SignalDecl(s, "DI", False, f"part resting on nest {k} (proximity sensor)")
              for k, s in enumerate(nests))


def station_signals(station: str) -> tuple[SignalDecl, ...]:
    """A station's process output and its seam gauge's findings on the last part."""
    p = station
    return (
        SignalDecl(f"{p}.process_on", "DO", False, "process on (sealant flowing): tcp on the seam"),
        SignalDecl(f"{p}.part_rejected", "DI", False, "the part at the station is marked rejected"),
        SignalDecl(f"{p}.seam_rms_mm", "AI", 0.0, "last part's seam deviation, RMS, mm"),
        SignalDecl(f"{p}.seam_max_mm", "AI", 0.0, "last part's seam deviation, maximum, mm"),
    )


def seam_robot_signals(robot: str, zones: tuple[str, ...] = ()) -> tuple[SignalDecl, ...]:
    """A station robot's job interface (start, busy/done/fault, at home) and zone flags."""
    p = robot
    return (
        SignalDecl(f"{p}.start", "DO", False, "rising edge starts the station's program"),
        SignalDecl(f"{p}.busy", "DI", False, "the program is running"),
        SignalDecl(f"{p}.done", "DI", False, "the program finished (until the next start)"),
        SignalDecl(f"{p}.fault", "DI", False, "the robot stopped on a fault"),
        SignalDecl(f"{p}.fault_reason", "INT", "", "why the robot faulted"),
        SignalDecl(f"{p}.at_home", "DI", False, "measured joints at the home point"),
        SignalDecl(f"{p}.state", "INT", "home", "the program's move (home, to_approach, "
                   "approach, seam, depart, to_home, faulted)"),
    ) + tuple(SignalDecl(f"{p}.in_zone.{z}", "DI", False, f"robot inside zone {z}") for z in zones)
