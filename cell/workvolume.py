"""`workcell robot workvolume`: a robot configuration's work volume, printed and drawn.

Prints the sampled volume (and the exact one where the configuration has a formula) and the
reach of the wrist centre (cell.kinematics.work_volume); `--png` draws the envelope's side view
(its section through the base axis, x-z for the gantry) and top view (x-y) as the silhouettes of
the sampled wrist centres; `--rrd` writes a Rerun
recording with the envelope as a point cloud at `/world/work_volume/<kind>`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from cell.errors import RecordingError
from cell.kinematics.robot_kinds import KINDS, NOTES_NAME
from cell.kinematics.work_volume import WorkVolume, envelope_points, work_volume
from cell.recording.paths import work_volume_entity

ENVELOPE_RGBA = (60, 140, 230, 90)   # the envelope's colour in Rerun (chosen)
ENVELOPE_RADIUS_M = 0.006
PIXEL_M = 0.02                       # pixel of the drawn silhouettes (chosen)


def envelope_archetype(kind: str, world_T_mount: np.ndarray | None = None):
    """The envelope as a Rerun Points3D (world frame when world_T_mount is given)."""
    import rerun as rr
    return rr.Points3D(envelope_points(kind, world_T_mount), radii=ENVELOPE_RADIUS_M,
                       colors=[ENVELOPE_RGBA])


def _silhouette(ax, u: np.ndarray, v: np.ndarray, labels: tuple[str, str], title: str) -> None:
    bins = [max(2, int(np.ceil((w.max() - w.min()) / PIXEL_M))) for w in (u, v)]
    hist, ue, ve = np.histogram2d(u, v, bins=bins)
    ax.imshow((hist.T > 0).astype(float), origin="lower", cmap="Blues", vmin=0, vmax=1.4,
              extent=(ue[0], ue[-1], ve[0], ve[-1]), interpolation="nearest")
    ax.plot(0.0, 0.0, "k+", ms=12)
    ax.set_xlabel(labels[0])
    ax.set_ylabel(labels[1])
    ax.set_title(title)
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)


def draw_work_volume(wv: WorkVolume, path: Path) -> Path:
    """Side (x-z) and top (x-y) views of the sampled envelope to a PNG."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if not path.parent.is_dir():
        raise RecordingError(f"cannot write {path}: folder {path.parent} does not exist")
    p = wv.points
    fig, (side, top) = plt.subplots(1, 2, figsize=(11, 5))
    if wv.kind == "cartesian":
        _silhouette(side, p[:, 0], p[:, 2], ("x (m)", "z (m)"), "side view")
    else:   # a rotating base: the section through its axis, swept about it
        _silhouette(side, np.hypot(p[:, 0], p[:, 1]), p[:, 2],
                    ("distance from the base axis (m)", "z (m)"), "side view (section)")
    _silhouette(top, p[:, 0], p[:, 1], ("x (m)", "y (m)"), "top view")
    exact = f", exact {wv.exact_m3:.3f} m$^3$" if wv.exact_m3 is not None else ""
    fig.suptitle(f"{wv.kind}: {NOTES_NAME[wv.kind]} configuration, work volume of the wrist "
                 f"centre {wv.volume_m3:.3f} m$^3$ sampled{exact}")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def write_envelope_rrd(kind: str, path: Path) -> Path:
    """A Rerun recording holding the envelope alone (mounting frame = world)."""
    import rerun as rr
    if not path.parent.is_dir():
        raise RecordingError(f"cannot write {path}: folder {path.parent} does not exist")
    rec = rr.RecordingStream("workcell", recording_id=f"workcell work volume {kind}",
                             send_properties=False)
    rec.set_time("sim_time", duration=0.0)
    rec.log("/", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    rec.log(work_volume_entity(kind), envelope_archetype(kind), static=True)
    rec.save(str(path))
    return path


def robot_workvolume(kind: str | None, png: str | None = None, rrd: str | None = None) -> str:
    """The text `workcell robot workvolume` prints; one kind, or every kind when kind is None."""
    for target in (png, rrd):
        if target and not Path(target).parent.is_dir():
            raise RecordingError(f"cannot write {target}: folder {Path(target).parent} does not exist")
    lines = []
    for k in [kind] if kind else KINDS:
        wv = work_volume(k)
        lines.append(wv.summary())
        if png:
            target = Path(png) if kind else Path(png).with_name(f"{Path(png).stem}_{k}.png")
            lines.append(f"  drawn to {draw_work_volume(wv, target)}")
        if rrd:
            target = Path(rrd) if kind else Path(rrd).with_name(f"{Path(rrd).stem}_{k}.rrd")
            lines.append(f"  recorded to {write_envelope_rrd(k, target)}")
    return "\n".join(lines)
