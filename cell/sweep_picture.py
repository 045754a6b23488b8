"""The picture of a sweep (`workcell sweep --png`): cycle time and throughput against the first
key set, a line per value of the second, the spread over the seeds as error bars; a bar per
point where the points set different keys, per seed where they set none. A failed point (no
figures) leaves a gap in its line.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from cell.sweep import _figure, _key, _text, summary_rows


def draw_sweep(result: dict[str, Any], path: Path) -> None:
    """Cycle time and throughput against the first key (one line per value of the second key;
    the spread over the seeds as error bars), or per seed when nothing was set."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4))
    keys = result["keys"]
    rows = summary_rows(result)
    if not keys:
        pts = result["points"]
        xs = [str(r["seed"]) for r in pts]
        ax.bar(xs, [_figure(r, "cycle_time_s") or 0.0 for r in pts])
        bx.bar(xs, [_figure(r, "throughput_per_hour") or 0.0 for r in pts])
        for a in (ax, bx):
            a.set_xlabel("seed")
    elif any(k not in r["set"] for r in rows for k in keys):
        _point_bars(ax, bx, rows)   # points that set different keys: one bar each
    else:
        first = keys[0]
        lines: dict[str, tuple[list, list[dict[str, Any]]]] = {}
        for r in rows:
            rest = [(k, v) for k, v in r["set"].items() if k != first]
            lines.setdefault(_key(rest), (rest, []))[1].append(r)
        numeric = all(isinstance(r["set"][first], (int, float))
                      and not isinstance(r["set"][first], bool) for r in rows)
        for rest, rs in lines.values():
            label = ", ".join(f"{k}={_text(v)}" for k, v in rest) or None
            xs = [r["set"][first] if numeric else _text(r["set"][first]) for r in rs]
            for a, key in ((ax, "cycle_time_s"), (bx, "throughput_per_hour")):
                ys = [r[key] if r[key] is not None else math.nan for r in rs]
                err = [[y - (r[f"{key}_range"] or (y, y))[0] for y, r in zip(ys, rs)],
                       [(r[f"{key}_range"] or (y, y))[1] - y for y, r in zip(ys, rs)]]
                a.errorbar(xs, ys, yerr=err, marker="o", capsize=3, label=label)
        for a in (ax, bx):
            a.set_xlabel(first)
            if len(lines) > 1:
                a.legend(fontsize=8)
    ax.set_ylabel("cycle time, s")
    bx.set_ylabel("parts per hour")
    ax.set_title(f"{result['scenario']}: cycle time")
    bx.set_title("throughput")
    n_seeds = len(result["seeds"])
    spread = "; bars: range over the seeds" if n_seeds > 1 else ""
    fig.suptitle(f"sweep of {len(result['points'])} runs ({n_seeds} seed{'s' * (n_seeds > 1)} "
                 f"per point{spread})", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _point_bars(ax: Any, bx: Any, rows: list[dict[str, Any]]) -> None:
    """A bar per point (its mean over the seeds, the range as error bars), labelled by its set."""
    labels = ["\n".join(f"{k}={_text(v)}" for k, v in r["set"].items()) or "as in the file"
              for r in rows]
    for a, key in ((ax, "cycle_time_s"), (bx, "throughput_per_hour")):
        ys = [r[key] if r[key] is not None else 0.0 for r in rows]
        err = [[y - (r[f"{key}_range"] or (y, y))[0] for y, r in zip(ys, rows)],
               [(r[f"{key}_range"] or (y, y))[1] - y for y, r in zip(ys, rows)]]
        a.bar(range(len(rows)), ys, yerr=err, capsize=3)
        a.set_xticks(range(len(rows)), labels, fontsize=6)
        a.set_xlabel("point")
