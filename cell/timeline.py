"""The cell's timeline: state intervals of each device from the signal log, and its Gantt chart.

`timeline_intervals(cell)` turns the change log of the signal image (`cell.image.changes`) into
a compact list of intervals, one per stretch of constant state of each controller's state signal
(`<cell>.state` for the robot's sequence, `mc1.state`, `cv1.state`, `<cell>.pallet_state`), not
one per scan. The robot's lane is split further at each change of the interlock the sequence
waits at (`<cell>.waiting_for`) where that wait changes the utilization category (e.g. waiting
at `machine_ready` is idle time in a busy state), and each interval carries the category the
state machine counts it under (the waiting condition's, else the state's), so each lane adds up
to the report's utilization. `draw_timeline(report, png)` draws the lanes and the part
completions with matplotlib (Agg backend): the whole run, and one steady cycle with state names.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from cell.errors import CellError
from controllers.cell_controller import CellController
from controllers.conveyor import ConveyorController
from controllers.machine import MachineController
from controllers.statemachine import StateMachine

# Times in the timeline are rounded to a microsecond (the events' rounding in cell.runner); the
# PLC scan is 1 ms or more, so no interval is lost.
TIME_DIGITS = 6
# Colours of the utilization categories (matplotlib named colours).
CATEGORY_COLOURS = {"busy": "tab:green", "idle": "lightgrey", "blocked": "tab:red",
                    "starved": "gold"}
LANE_ORDER = ("robot", "machine", "conveyor", "pallet", "station", "transfer", "line")


@dataclass(frozen=True)
class _Lane:
    """One row of the chart: a device, the state machine behind it, and its signals."""
    name: str
    role: str
    sm: StateMachine
    state_signal: str
    waiting_signal: str | None = None


def _lanes(cell: Any) -> list[_Lane]:
    lanes: list[_Lane] = []
    for item in cell.controllers.items:
        if isinstance(item, CellController):
            lanes.append(_Lane(item.config.robot, "robot", item.sm, item.state_signal,
                               item.waiting_signal))
            pal = item.pallet.sm
            if pal.state_signal is not None:
                lanes.append(_Lane(item.config.pallet, "pallet", pal, pal.state_signal))
        elif isinstance(item, (MachineController, ConveyorController)):
            role = "machine" if isinstance(item, MachineController) else "conveyor"
            if item.sm.state_signal is not None:
                lanes.append(_Lane(item.config.name, role, item.sm, item.sm.state_signal))
        elif getattr(item, "timeline_role", None) and item.sm.state_signal is not None:
            lanes.append(_Lane(item.config.name, item.timeline_role, item.sm,
                               item.sm.state_signal))   # an in-line cell's station, transfer, line
    return sorted(lanes, key=lambda lane: LANE_ORDER.index(lane.role))


def timeline_intervals(cell: Any) -> list[dict[str, Any]]:
    """State intervals of every lane: {lane, role, state, wait, category, t0, t1} (s)."""
    t_end = round(float(cell.sim.t), TIME_DIGITS)
    wanted: dict[str, list[tuple[float, str]]] = {}
    lanes = _lanes(cell)
    for lane in lanes:
        wanted[lane.state_signal] = []
        if lane.waiting_signal is not None:
            wanted[lane.waiting_signal] = []
    for t, name, value in cell.image.changes:
        log = wanted.get(name)
        if log is not None:
            log.append((round(float(t), TIME_DIGITS), str(value)))
    out: list[dict[str, Any]] = []
    for lane in lanes:
        out += _lane_intervals(lane, wanted[lane.state_signal],
                               wanted[lane.waiting_signal] if lane.waiting_signal else [], t_end)
    return out


def _lane_intervals(lane: _Lane, states: list[tuple[float, str]], waits: list[tuple[float, str]],
                    t_end: float) -> list[dict[str, Any]]:
    """Merge the state and waiting logs of one lane into intervals of constant (state, wait)."""
    sm = lane.sm
    marks = sorted([(t, 0, v) for t, v in states] + [(t, 1, v) for t, v in waits])
    state, wait, t0 = sm.table.initial, "", 0.0
    out: list[dict[str, Any]] = []

    def close(t1: float) -> None:
        if t1 <= t0:
            return
        cond = sm.conditions.get(wait) if wait else None
        own = sm.table.state(state).category
        category = (cond.category if cond is not None else None) or own
        shown = wait if category != own else ""   # a wait that changes nothing is not kept
        last = out[-1] if out else None
        if last is not None and last["state"] == state and last["wait"] == shown:
            last["t1"] = t1
            return
        out.append({"lane": lane.name, "role": lane.role, "state": state, "wait": shown,
                    "category": category, "t0": t0, "t1": t1})

    for t, kind, value in marks:
        close(t)
        t0 = max(t0, t)
        if kind == 0:
            state = value
        else:
            wait = value
    close(t_end)
    return out


# ---------------------------------------------------------------------------------- drawing
def draw_timeline(report: dict[str, Any], png_path: str | Path) -> Path:
    """Draw the report's timeline as a Gantt chart PNG; returns the path written."""
    intervals = report.get("timeline")
    if not intervals:
        raise CellError("the report has no 'timeline' to draw (run the cell first)")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    path = Path(png_path)
    lanes = list(dict.fromkeys(iv["lane"] for iv in intervals))
    done = sorted(e["t"] for e in report.get("events", []) if e["kind"] == "part_completed")
    window = _steady_window(done)
    rows = 2 if window is not None else 1
    fig, axes = plt.subplots(rows, 1, figsize=(14, 3.0 + 2.4 * rows), squeeze=False,
                             gridspec_kw={"hspace": 0.4})
    span = (0.0, float(report["sim_time_s"]))
    _draw_lanes(axes[0][0], intervals, lanes, report, span, labels=False)
    ct = report["cycle_time_s"]
    title = f"{report['scenario']}: {report['parts_completed']} parts in {span[1]:.0f} s"
    if ct.get("mean") is not None:
        title += (f", cycle {ct['mean']:.2f} s simulated, "
                  f"{report['analytic_cycle_time_s']:.2f} s analytic")
    axes[0][0].set_title(title, fontsize=10)
    if window is not None:
        _draw_lanes(axes[1][0], intervals, lanes, report, window, labels=True)
        axes[1][0].set_title(f"one steady cycle: {window[0]:.2f} s to {window[1]:.2f} s "
                             f"({window[1] - window[0]:.2f} s)", fontsize=10)
    handles = [Patch(color=c, label=k) for k, c in CATEGORY_COLOURS.items()]
    handles.append(plt.Line2D([], [], color="black", marker="v", linestyle="",
                              label="part completed"))
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=8, frameon=False)
    try:
        fig.savefig(path, dpi=110, bbox_inches="tight")
    except OSError as exc:
        raise CellError(f"{path}: cannot write the timeline: {exc.strerror}") from None
    finally:
        plt.close(fig)
    return path


def _steady_window(done: list[float]) -> tuple[float, float] | None:
    """The interval between two completions in the middle of the run (None if fewer than 3)."""
    if len(done) < 3:
        return None
    k = len(done) // 2
    return done[k - 1], done[k]


def _draw_lanes(ax: Any, intervals: list[dict[str, Any]], lanes: list[str], report: dict[str, Any],
                span: tuple[float, float], labels: bool) -> None:
    n = len(lanes)
    width = span[1] - span[0]
    for iv in intervals:
        if iv["t1"] <= span[0] or iv["t0"] >= span[1]:
            continue
        y = n - 1 - lanes.index(iv["lane"])
        t0, t1 = max(iv["t0"], span[0]), min(iv["t1"], span[1])
        ax.broken_barh([(t0, t1 - t0)], (y - 0.38, 0.76),
                       facecolors=CATEGORY_COLOURS.get(iv["category"], "white"),
                       edgecolors="black" if labels else "none", linewidth=0.3)
        if labels and (t1 - t0) > 0.035 * width:
            text = iv["state"] + (f"\n[{iv['wait']}]" if iv["wait"] else "")
            ax.text((t0 + t1) / 2, y, text, ha="center", va="center", fontsize=5.5,
                    rotation=90 if (t1 - t0) < 0.08 * width else 0, clip_on=True)
    for e in report.get("events", []):
        if span[0] <= e["t"] <= span[1]:
            if e["kind"] == "part_completed":
                ax.plot([e["t"]], [n - 0.35], marker="v", color="black", markersize=5)
            elif e["kind"] in ("part_scrapped", "collision"):
                ax.plot([e["t"]], [n - 0.35], marker="x", color="tab:red", markersize=6)
    roles = {iv["lane"]: iv["role"] for iv in intervals}
    ax.set_yticks(range(n))
    ax.set_yticklabels([f"{name} ({roles[name]})" for name in reversed(lanes)], fontsize=8)
    ax.set_ylim(-0.6, n - 0.1)
    ax.set_xlim(*span)
    ax.set_xlabel("simulation time (s)", fontsize=8)
    ax.tick_params(axis="x", labelsize=8)
    ax.grid(axis="x", linewidth=0.3, alpha=0.5)


def draw_steady_cycle(ax: Any, report: dict[str, Any]) -> tuple[float, float]:
    """Draw the lanes of one steady cycle of the report's timeline on `ax` (the middle interval
    between two finished parts; the whole run when fewer than three finished), with state
    names; returns the window drawn (s)."""
    intervals = report.get("timeline")
    if not intervals:
        raise CellError(f"the report of {report.get('scenario')} has no 'timeline' to draw")
    lanes = list(dict.fromkeys(iv["lane"] for iv in intervals))
    done = sorted(e["t"] for e in report.get("events", []) if e["kind"] == "part_completed")
    window = _steady_window(done) or (0.0, float(report["sim_time_s"]))
    _draw_lanes(ax, intervals, lanes, report, window, labels=True)
    return window
