"""Work volume (work envelope) of a robot: the space its wrist end can reach, sampled from the
joint limits.

The notes define precision and reach "at the robot's wrist end with no hand attached", so the
envelope is that of the wrist centre p_W = o_3 + d_4 z_3 (where the spherical wrist's axes meet),
which only joints 1-3 move. Joints 1-3 are drawn uniformly within their limits (seeded), p_W is
computed for each draw in the robot's mounting frame (z up), and the points are binned into cubic
voxels of side h. The volume is
    V = h^3 (N_interior + N_surface / 2),
N_interior the occupied voxels whose six face neighbours are all occupied, N_surface the other
occupied ones: a voxel the envelope's surface cuts is on average half inside when the grid lies
at random against the surface, so counting it as half removes the first-order bias of a plain
voxel count (half a voxel layer over the surface, +8 to +20 % here). The grid is laid GRID_SHIFTS
times at seeded random offsets and V averaged (a face parallel to the grid, as a gantry's box,
would otherwise be off by up to half a layer). Measured against the exact volumes below (1e6
draws, 40 mm voxels): within 1 % for the three configurations.
Exact volumes where the configuration has one (for the same wrist-centre set):
    cartesian:   the box  dq1 dq2 dq3;
    cylindrical: (sweep / 2) (r_max^2 - r_min^2) stroke_z       = pi (r_max^2 - r_min^2) stroke_z
                                                                   * sweep / (2 pi);
    polar:       sweep (l_max^3 - l_min^3) / 3 (sin e_max - sin e_min)  (a spherical shell sector,
                 e the elevation of the arm, l the radial length).
The jointed arm (arm6) has no such formula; its volume is the sampled one only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from cell.kinematics.dh import DHRobot
from cell.kinematics.robot_kinds import NOTES_NAME, kind_spec

SAMPLES = 1_000_000   # joint draws (chosen: ~20 per 40 mm voxel in a 3 m^3 envelope; fewer leave holes)
VOXEL_M = 0.04        # voxel side h (chosen: 40 mm)
GRID_SHIFTS = 8       # random grid offsets averaged (chosen: spread of V about 1 % of V)
SEED = 1
ENVELOPE_GRID = 40   # points per side of each face of the joint box drawn as the envelope
_CHUNK = 100_000      # draws per vectorised FK call (memory: chunk x 3 x 16 doubles)
_TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class WorkVolume:
    """The sampled envelope of one robot kind, in its mounting frame (m)."""

    kind: str
    points: NDArray[np.float64]       # (m, 3) sampled wrist centres
    surface: NDArray[np.float64]      # (k, 3) centres of the surface voxels (the envelope drawn)
    voxel_m: float
    volume_m3: float                  # sampled (voxel estimate, see the module docstring)
    exact_m3: float | None            # closed form where the configuration has one
    reach_m: float                    # farthest wrist centre from the base's vertical axis
    inner_m: float                    # nearest wrist centre to that axis
    z_range_m: tuple[float, float]
    box_m: tuple[tuple[float, float], ...]   # (x, y, z) ranges

    def summary(self) -> str:
        """Two lines: the volume (sampled and exact) and the reach."""
        exact = f", exact {self.exact_m3:.4f} m^3" if self.exact_m3 is not None else ""
        (x0, x1), (y0, y1), (z0, z1) = self.box_m
        return (f"{self.kind} ({NOTES_NAME[self.kind]} configuration): work volume "
                f"{self.volume_m3:.4f} m^3 sampled ({len(self.points)} draws, {self.voxel_m * 1000:g} "
                f"mm voxels){exact}\n"
                f"  wrist centre reach {self.inner_m:.3f} .. {self.reach_m:.3f} m from the base "
                f"axis, z {z0:.3f} .. {z1:.3f} m; box x {x0:.3f} .. {x1:.3f}, y {y0:.3f} .. "
                f"{y1:.3f} m (mounting frame)")


def wrist_centres(kind: str, q123: NDArray[np.float64]) -> NDArray[np.float64]:
    """Wrist centres (m, mounting frame) for rows of joints 1-3, shape (m, 3)."""
    spec = kind_spec(kind)
    tool = np.eye(4)
    tool[2, 3] = spec.links[3].d
    arm = DHRobot(spec.links[:3], base=spec.mount_T_frame0, tool=tool, name=f"{kind} arm")
    out = np.empty((len(q123), 3))
    for start in range(0, len(q123), _CHUNK):
        out[start:start + _CHUNK] = arm.fk_many(q123[start:start + _CHUNK])[:, :3, 3]
    return out


def exact_volume_m3(kind: str) -> float | None:
    """The closed-form volume of the wrist-centre set (module docstring), None for arm6."""
    spec = kind_spec(kind)
    lim = np.asarray(spec.qlim)
    span = lim[:, 1] - lim[:, 0]
    if kind == "cartesian":
        return float(np.prod(span[:3]))
    sweep = min(float(span[0]), _TWO_PI)
    if kind == "cylindrical":
        r_min, r_max = _radial_range(kind)
        return 0.5 * sweep * (r_max**2 - r_min**2) * float(span[1])
    if kind == "polar":
        l_min, l_max = _radial_range(kind)
        e_lo, e_hi = -lim[1, 1], -lim[1, 0]        # elevation = -q2 (models/polar/dh.toml)
        return sweep * (l_max**3 - l_min**3) / 3.0 * (math.sin(e_hi) - math.sin(e_lo))
    return None


def _radial_range(kind: str) -> tuple[float, float]:
    """Radial extent of the wrist centre along the sliding arm at joint 3's limits (m)."""
    spec = kind_spec(kind)
    ends = [wrist_centres(kind, np.array([[0.0, 0.0, v]]))[0] for v in spec.qlim[2]]
    if kind == "cylindrical":
        return tuple(float(np.hypot(p[0], p[1])) for p in ends)   # type: ignore[return-value]
    pivot = np.array([0.0, 0.0, spec.links[0].d])
    return tuple(float(np.linalg.norm(p - pivot)) for p in ends)   # type: ignore[return-value]


def _voxel_grid(points: NDArray[np.float64], lo: NDArray[np.float64], h: float):
    """Occupied voxels (bool grid, one empty layer around) and which of them are interior."""
    idx = np.floor((points - lo) / h).astype(np.int64) + 1
    grid = np.zeros(idx.max(axis=0) + 2, dtype=bool)
    grid[idx[:, 0], idx[:, 1], idx[:, 2]] = True
    interior = grid.copy()
    for axis in range(3):
        for shift in (1, -1):
            interior &= np.roll(grid, shift, axis=axis)
    return grid, interior


def _voxel_volume(points: NDArray[np.float64], h: float,
                  rng: np.random.Generator) -> tuple[float, NDArray[np.float64]]:
    """Mean of h^3 (N_interior + N_surface / 2) over GRID_SHIFTS grid offsets, and the surface
    voxels' centres of the first grid."""
    volumes, centres = [], None
    for _ in range(GRID_SHIFTS):
        lo = points.min(axis=0) - h * rng.uniform(size=3)
        grid, interior = _voxel_grid(points, lo, h)
        surface = grid & ~interior
        volumes.append(h**3 * (int(interior.sum()) + 0.5 * int(surface.sum())))
        if centres is None:
            centres = (np.argwhere(surface) - 1 + 0.5) * h + lo
    return float(np.mean(volumes)), centres


def work_volume(kind: str, samples: int = SAMPLES, voxel_m: float = VOXEL_M,
                seed: int = SEED) -> WorkVolume:
    """Sample the work volume of a robot kind (see the module docstring)."""
    spec = kind_spec(kind)
    rng = np.random.default_rng(seed)
    lim = np.asarray(spec.qlim)[:3]
    q = rng.uniform(lim[:, 0], lim[:, 1], size=(samples, 3))
    pts = wrist_centres(kind, q)
    volume, surface = _voxel_volume(pts, voxel_m, rng)
    radial = np.hypot(pts[:, 0], pts[:, 1])
    box = tuple((float(pts[:, i].min()), float(pts[:, i].max())) for i in range(3))
    return WorkVolume(kind=kind, points=pts, surface=surface, voxel_m=voxel_m, volume_m3=volume,
                      exact_m3=exact_volume_m3(kind), reach_m=float(radial.max()),
                      inner_m=float(radial.min()), z_range_m=box[2], box_m=box)


def envelope_points(kind: str, world_T_mount: NDArray[np.float64] | None = None,
                    per_side: int = ENVELOPE_GRID) -> NDArray[np.float64]:
    """Points on the envelope: the wrist centres of a per_side x per_side grid on each of the six
    faces of the joint-limit box of joints 1-3 (the envelope is the image of those faces), in the
    world frame when world_T_mount is given, else in the mounting frame; shape (6 per_side^2, 3)."""
    lim = np.asarray(kind_spec(kind).qlim)[:3]
    u = np.linspace(0.0, 1.0, per_side)
    a, b = (g.ravel() for g in np.meshgrid(u, u))
    faces = []
    for fixed in range(3):
        free = [i for i in range(3) if i != fixed]
        for end in (0, 1):
            q = np.empty((len(a), 3))
            q[:, fixed] = lim[fixed, end]
            q[:, free[0]] = lim[free[0], 0] + a * (lim[free[0], 1] - lim[free[0], 0])
            q[:, free[1]] = lim[free[1], 0] + b * (lim[free[1], 1] - lim[free[1], 0])
            faces.append(q)
    pts = wrist_centres(kind, np.vstack(faces))
    if world_T_mount is None:
        return pts
    T = np.asarray(world_T_mount, dtype=float)
    return pts @ T[:3, :3].T + T[:3, 3]


@lru_cache(maxsize=8)
def reach_text(kind: str) -> str:
    """One phrase of the wrist centre's reach, for out-of-reach messages (100 000 draws)."""
    wv = work_volume(kind, samples=100_000)
    (x0, x1), (y0, y1), (z0, z1) = wv.box_m
    if kind == "cartesian":
        return (f"work volume x {x0:.2f} .. {x1:.2f}, y {y0:.2f} .. {y1:.2f}, z {z0:.2f} .. "
                f"{z1:.2f} m of its wrist centre about its mounting frame")
    return (f"work volume of its wrist centre {wv.inner_m:.2f} .. {wv.reach_m:.2f} m from its "
            f"base axis, z {z0:.2f} .. {z1:.2f} m above its base")
