"""Signals of the continuous transfer: the belt's encoder and sync sensor, and each tracking station.

Declared once, as data (like cell.io_decl): the plant block (cell.sim.blocks.tracking_belt) and the
station controllers (controllers.tracking_station) both take their declarations from here.
Counts are encoder increments (`encoder_resolution_m` each, counted along the belt's travel).
"""

from __future__ import annotations

from cell.io_decl import SignalDecl


def tracking_belt_signals(tf: str) -> tuple[SignalDecl, ...]:
    """A belt that never stops, its encoder and its sync sensor (a photo-eye across the belt)."""
    return (SignalDecl(f"{tf}.encoder", "AI", 0, "belt encoder, counts of encoder_resolution_m"),
            SignalDecl(f"{tf}.sync_eye", "DI", False, "sync sensor beam broken by a part"),
            SignalDecl(f"{tf}.sync_count", "AI", 0,
                       "encoder count latched when the sync sensor last tripped"),
            SignalDecl(f"{tf}.sync_latches", "AI", 0, "parts latched by the sync sensor so far"))


def tracking_station_signals(st: str) -> tuple[SignalDecl, ...]:
    """A tracking station: its state, the part it tracks, in sync, process on, window alarm."""
    return (SignalDecl(f"{st}.track_state", "INT", "waiting_part",
                       "tracking station state"),
            SignalDecl(f"{st}.track_part", "INT", -1, "latch index of the part tracked (-1: none)"),
            SignalDecl(f"{st}.in_sync", "DI", False, "robot moving with the part (work phase)"),
            SignalDecl(f"{st}.process_on", "DO", False, "process on (TCP on the seam)"),
            SignalDecl(f"{st}.window_alarm", "DI", False,
                       "a part crossed the end-of-work-area limit with the robot on it"))
