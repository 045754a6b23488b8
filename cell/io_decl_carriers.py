"""Signals of the power-and-free carrier loop (non-synchronous transfer), declared once as data.

Beside `cell.io_decl` (the other device types): the loop `tf` has a stop gate with an arrival
sensor at every stop (`load`, each station, `end`, `return`), a lift-and-locate unit, a tag
reader and a buffer-full sensor at every station, a tag writer at the load station, two transfer
elevators (`unit_end` down, `unit_start` up) and two presence beams (`entry`, `landing`).
"""

from __future__ import annotations

from cell.io_decl import SignalDecl

UNITS: tuple[str, ...] = ("end", "start")


def stop_signals(tf: str, stop: str) -> tuple[SignalDecl, ...]:
    """One stop gate with its arrival sensor (the carrier's stop lug over the gate)."""
    p = f"{tf}.{stop}"
    return (SignalDecl(f"{p}.arrival", "DI", False, "arrival sensor: a carrier's lug at the gate"),
            SignalDecl(f"{p}.gate_closed", "DI", True, "stop gate blade up (limit switch)"),
            SignalDecl(f"{p}.gate_lowered", "DI", False, "stop gate blade down (limit switch)"),
            SignalDecl(f"{p}.gate_open", "DO", False, "lower the stop gate (let the carrier go)"))


def station_signals(tf: str, st: str) -> tuple[SignalDecl, ...]:
    """A station's lift-and-locate unit, tag reader and buffer-full sensor (upstream)."""
    p = f"{tf}.{st}"
    return (SignalDecl(f"{p}.lift", "DO", False, "raise the lift-and-locate unit"),
            SignalDecl(f"{p}.lift_up", "DI", False, "lift up: carrier located on its pin"),
            SignalDecl(f"{p}.lift_down", "DI", True, "lift down (limit switch)"),
            SignalDecl(f"{p}.buffer_full", "DI", False,
                       "buffer-full sensor: a carrier's lug at the buffer's last place"),
            SignalDecl(f"{p}.tag", "INT", "", "part type read from the carrier's tag ('' none)"),
            SignalDecl(f"{p}.carrier", "INT", -1, "carrier number read from the tag (-1 none)"),
            SignalDecl(f"{p}.buffer_count", "INT", 0,
                       "carriers in the buffer before the station (measured on the plant)"),
            SignalDecl(f"{st}.part_in_position", "DI", False,
                       "carrier located at the station: lift up, a tag in the reader's range"))


def load_signals(tf: str) -> tuple[SignalDecl, ...]:
    """The load / unload station's tag writer and reader."""
    p = f"{tf}.load"
    return (SignalDecl(f"{p}.tag_value", "INT", "", "part type to write into the tag"),
            SignalDecl(f"{p}.tag_write", "DO", False, "rising edge: write tag_value into the tag"),
            SignalDecl(f"{p}.tag", "INT", "", "part type read from the carrier's tag ('' none)"),
            SignalDecl(f"{p}.carrier", "INT", -1, "carrier number read from the tag (-1 none)"))


def unit_signals(tf: str, unit: str) -> tuple[SignalDecl, ...]:
    """A transfer elevator between the forward and the return lane."""
    p = f"{tf}.unit_{unit}"
    return (SignalDecl(f"{p}.lower", "DO", False, "move the elevator to the return lane (else up)"),
            SignalDecl(f"{p}.belt", "INT", 0, "elevator strands: +1 along +x, -1 along -x, 0 off"),
            SignalDecl(f"{p}.at_top", "DI", True, "elevator at the forward lane's level"),
            SignalDecl(f"{p}.at_bottom", "DI", False, "elevator at the return lane's level"),
            SignalDecl(f"{p}.home", "DI", False, "a carrier against the elevator's end wall"),
            SignalDecl(f"{p}.edge", "DI", False, "a carrier over the elevator's hand-over edge"))


def carrier_loop_signals(tf: str, stations: tuple[str, ...]) -> tuple[SignalDecl, ...]:
    """Every signal of the loop `tf` with `stations` in line order."""
    out: list[SignalDecl] = []
    for stop in ("load", *stations, "end", "return"):
        out += stop_signals(tf, stop)
    for st in stations:
        out += station_signals(tf, st)
    out += load_signals(tf)
    for u in UNITS:
        out += unit_signals(tf, u)
    out += [SignalDecl(f"{tf}.entry_occupied", "DI", False,
                       "a carrier on the forward lane just after the up elevator"),
            SignalDecl(f"{tf}.landing_occupied", "DI", False,
                       "a carrier on the return lane just after the down elevator")]
    return tuple(out)
