"""The comparison's picture (`workcell compare --png`): throughput and utilization bars of every
layout on top, then each layout's steady-cycle Gantt chart (cell.timeline), one under another.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from cell.errors import CellError
from cell.timeline import CATEGORY_COLOURS, draw_steady_cycle

# Heights of the figure's rows, inches: the bars, and each Gantt chart per lane it has.
BARS_IN = 3.4
GANTT_BASE_IN = 0.9
GANTT_LANE_IN = 0.42
BAR_WIDTH = 0.8   # the share of a scenario's slot its utilization bars take together


def draw_comparison(entries: list[dict[str, Any]], png_path: str | Path) -> Path:
    """Draw the comparison of `entries` (cell.compare) to a PNG; returns the path written.
    The Gantt charts are coloured by utilization category, as the utilization bars' legend."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(png_path)
    lanes = [len({iv["lane"] for iv in e["timeline"]}) for e in entries]
    heights = [BARS_IN] + [GANTT_BASE_IN + GANTT_LANE_IN * n for n in lanes]
    fig = plt.figure(figsize=(13, sum(heights) + 0.6))
    grid = fig.add_gridspec(len(heights), 2, height_ratios=heights, hspace=0.8, wspace=0.18)
    names = [e["scenario"] for e in entries]
    _throughput(fig.add_subplot(grid[0, 0]), entries, names)
    _utilization(fig.add_subplot(grid[0, 1]), entries, names)
    for k, e in enumerate(entries):
        ax = fig.add_subplot(grid[k + 1, :])
        t0, t1 = draw_steady_cycle(ax, e)
        c = e["compare"]
        ax.set_title(f"{e['scenario']}: one steady cycle, {t0:.2f} s to {t1:.2f} s "
                     f"({t1 - t0:.2f} s); mean cycle {_s(c['cycle_time_s'])}", fontsize=9)
    try:
        fig.savefig(path, dpi=100, bbox_inches="tight")
    except OSError as exc:
        raise CellError(f"{path}: cannot write the comparison picture: {exc.strerror}") from None
    finally:
        plt.close(fig)
    return path


def _s(x: float | None) -> str:
    return "-" if x is None else f"{x:.2f} s"


def _throughput(ax: Any, entries: list[dict[str, Any]], names: list[str]) -> None:
    xs = range(len(entries))
    ys = [e["compare"]["throughput_per_hour"] for e in entries]
    bars = ax.bar(xs, ys, color="tab:blue")
    for b, e in zip(bars, entries):
        per_m2 = e["compare"]["parts_per_m2_hour"]
        ax.annotate(f"{b.get_height():.0f}\n{per_m2:.0f}/m2" if per_m2 is not None else
                    f"{b.get_height():.0f}", (b.get_x() + b.get_width() / 2, b.get_height()),
                    ha="center", va="bottom", fontsize=7)
    ax.set_xticks(list(xs), names, rotation=25, ha="right", fontsize=8)
    ax.set_ylabel("parts per hour (steady)", fontsize=8)
    ax.set_ylim(0, 1.25 * max(ys + [1.0]))
    ax.set_title("throughput (and per m2 of floor)", fontsize=9)
    ax.tick_params(axis="y", labelsize=8)


def _utilization(ax: Any, entries: list[dict[str, Any]], names: list[str]) -> None:
    """A bar per robot and machine of each scenario: its busy share, stacked on blocked,
    starved and idle in the timeline's colours."""
    for k, e in enumerate(entries):
        c = e["compare"]
        devs = c["robots"] + c["machines"]
        w = BAR_WIDTH / max(len(devs), 1)
        for j, name in enumerate(devs):
            x = k - BAR_WIDTH / 2 + (j + 0.5) * w
            bottom = 0.0
            for cat in ("busy", "blocked", "starved", "idle"):
                share = 100 * e["utilization"][c["utilization_lane"][name]][cat]
                ax.bar(x, share, w * 0.9, bottom=bottom, color=CATEGORY_COLOURS[cat],
                       edgecolor="black", linewidth=0.3)
                bottom += share
            ax.text(x, 101, name, ha="center", va="bottom", fontsize=6, rotation=90)
    ax.set_xticks(range(len(entries)), names, rotation=25, ha="right", fontsize=8)
    from matplotlib.patches import Patch
    ax.legend(handles=[Patch(color=col, label=k) for k, col in CATEGORY_COLOURS.items()],
              loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=7, frameon=False)
    ax.set_ylim(0, 118)
    ax.set_ylabel("share of the run, %", fontsize=8)
    ax.set_title("utilization of robots and machines", fontsize=9)
    ax.tick_params(axis="y", labelsize=8)
