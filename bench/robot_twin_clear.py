"""Whether a robot twin's geoms stay clear of the rest of the cell over a physics call (bench/robot_twin.py).

The candidates are the pairs MuJoCo's collision would test between a geom that moves with the
twin (robot links, tool, fingers, held parts) and a geom outside it: compatible contype /
conaffinity, different weld bodies, not parent and child (MuJoCo's parent filter), the body pair
not excluded. Over the call's k steps the twin, stepped ahead from the cell's state, puts each of
its geoms at k poses (those MuJoCo's collision sees at the k steps); every point of a geom is
then within its travel of where the cell's poses put it now, travel = max over the poses of
|centre displacement| + rbound * 2 sin(theta / 2) (theta the rotation angle; |R_s - R_0|_F / sqrt 2
is that chord). A pair is clear when the world-aligned boxes around the two geoms (MuJoCo's
geom_aabb in the world) are farther apart than both travels plus the pair's contact margin
(numpy, all pairs at once; a plane by the signed height of the box above it), else
when MuJoCo's `mj_geomDistance` finds the geoms that far apart; a pair that fails both is checked
at each of the k poses exactly (`mj_geomDistance` with the twin's geom put at that pose: MuJoCo
makes a contact only when the distance at a step's pose is under the margin). A moving door or
clamp (stepped by its own twin in cell.sim.twin) counts with its own travel and is never checked
pose by pose.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

CLEAR_EPS_M = 1e-9     # distances within this of the limit count as touching (rounding)
_PLANE = int(mujoco.mjtGeom.mjGEOM_PLANE)


def candidate_pairs(m: mujoco.MjModel, ours: np.ndarray, inside: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(our geom, other geom) pairs MuJoCo's collision would test; `inside` marks the twin's."""
    excluded = {int(x) for x in m.exclude_signature}
    filter_parent = not (m.opt.disableflags & int(mujoco.mjtDisableBit.mjDSBL_FILTERPARENT))
    weld = np.asarray(m.body_weldid)
    parent_weld = weld[np.asarray(m.body_parentid)[weld]]
    a, b = [], []
    for g in ours.tolist():
        bg = int(m.geom_bodyid[g])
        for o in range(m.ngeom):
            if inside[o]:
                continue
            if not (m.geom_contype[g] & m.geom_conaffinity[o] or m.geom_contype[o] & m.geom_conaffinity[g]):
                continue
            bo = int(m.geom_bodyid[o])
            wg, wo = int(weld[bg]), int(weld[bo])
            if wg == wo:
                continue
            if filter_parent and wg != 0 and wo != 0 and (wg == parent_weld[wo] or wo == parent_weld[wg]):
                continue
            lo, hi = sorted((bg, bo))
            if (lo << 16) + hi in excluded:
                continue
            a.append(g)
            b.append(o)
    return np.array(a, dtype=np.intp), np.array(b, dtype=np.intp)


class Clearance:
    """The clearance test for one twin variant (module docstring). The pairs are held as a
    dense (our geom x other geom) mask, so each call is a few whole-array numpy operations."""

    def __init__(self, m: mujoco.MjModel, moving: np.ndarray, inside: np.ndarray) -> None:
        self.m = m
        collides = (np.asarray(m.geom_contype) | np.asarray(m.geom_conaffinity)) != 0
        self.moving = moving[collides[moving]]       # the twin's geoms that can touch anything
        ours, others = candidate_pairs(m, self.moving, inside)
        self.other_geoms = np.unique(others)
        row = {int(g): i for i, g in enumerate(self.moving)}
        col = {int(g): j for j, g in enumerate(self.other_geoms)}
        self.pairs = np.zeros((self.moving.size, self.other_geoms.size), dtype=bool)
        self.pairs[[row[int(g)] for g in ours], [col[int(o)] for o in others]] = True
        self.n_pairs = int(ours.size)
        self.margin = np.maximum(m.geom_margin[self.moving][:, None],
                                 m.geom_margin[self.other_geoms][None, :])
        self.rb_ours = m.geom_rbound[self.moving]
        self.plane = np.asarray(m.geom_type)[self.other_geoms] == _PLANE
        aabb = np.asarray(m.geom_aabb)
        self._box_ours, self._box_others = aabb[self.moving], aabb[self.other_geoms]
        self.chk = mujoco.MjData(m)
        self.near_pairs = 0     # pairs that needed mj_geomDistance, summed over calls
        self.pose_checks = 0    # pairs checked pose by pose

    def travel(self, d: mujoco.MjData, xpos: np.ndarray, xmat: np.ndarray) -> np.ndarray:
        """Per geom of `moving`, the bound on any point's distance from where `d` puts it, over
        the poses xpos (k, n, 3) and xmat (k, n, 9) of those geoms."""
        c0, r0 = d.geom_xpos[self.moving], d.geom_xmat[self.moving]
        dc = np.sqrt(((xpos - c0[None]) ** 2).sum(axis=2))
        chord = np.sqrt(((xmat - r0[None]) ** 2).sum(axis=2)) / math.sqrt(2.0)
        return (dc + self.rb_ours[None] * chord).max(axis=0)

    def clear(self, d: mujoco.MjData, travel: np.ndarray, xpos: np.ndarray, xmat: np.ndarray,
              other_travel: np.ndarray) -> bool:
        """Whether no candidate pair can come within its margin over the call (module docstring).
        `other_travel` is per cell geom (a moving door's or clamp's travel, else 0)."""
        if not self.n_pairs:
            return True
        m = self.m
        reach = travel[:, None] + other_travel[self.other_geoms][None, :] + self.margin + CLEAR_EPS_M
        # World-aligned boxes around every geom (MuJoCo's local geom_aabb turned into the
        # world), coordinates first: the squared distance between each of ours and each other.
        wc_o, wh_o = _world_boxes(d, self.moving, self._box_ours)
        wc_x, wh_x = _world_boxes(d, self.other_geoms, self._box_others)
        sep = np.abs(wc_o.T[:, :, None] - wc_x.T[:, None, :])
        sep -= wh_o.T[:, :, None]
        sep -= wh_x.T[:, None, :]
        np.maximum(sep, 0.0, out=sep)
        sep *= sep
        gap2 = sep[0] + sep[1] + sep[2]
        near = gap2 <= reach * reach
        if self.plane.any():   # a plane by the signed height of our box above it
            normal = d.geom_xmat[self.other_geoms[self.plane]][:, 6:9]   # the plane's z axis
            origin = d.geom_xpos[self.other_geoms[self.plane]]
            height = wc_o @ normal.T - (origin * normal).sum(axis=1)[None, :] - wh_o @ np.abs(normal).T
            near[:, self.plane] = height <= reach[:, self.plane]
        near_i, near_j = np.nonzero(self.pairs & near)
        self.near_pairs += near_i.size
        for i, j in zip(near_i.tolist(), near_j.tolist()):
            g, o = int(self.moving[i]), int(self.other_geoms[j])
            r = float(reach[i, j])
            if mujoco.mj_geomDistance(m, d, g, o, r + 1e-3, None) > r:
                continue
            if other_travel[o] > 0.0:
                return False
            self.pose_checks += 1
            if not self._clear_at_poses(d, g, o, i, float(self.margin[i, j]), xpos, xmat):
                return False
        return True

    def _clear_at_poses(self, d: mujoco.MjData, g: int, o: int, slot: int, margin: float,
                        xpos: np.ndarray, xmat: np.ndarray) -> bool:
        chk = self.chk
        chk.geom_xpos[o], chk.geom_xmat[o] = d.geom_xpos[o], d.geom_xmat[o]
        limit = margin + CLEAR_EPS_M
        for s in range(xpos.shape[0]):
            chk.geom_xpos[g], chk.geom_xmat[g] = xpos[s, slot], xmat[s, slot]
            if mujoco.mj_geomDistance(self.m, chk, g, o, limit + 1e-3, None) <= limit:
                return False
        return True


def _world_boxes(d: mujoco.MjData, geoms: np.ndarray, aabb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Centres and half sizes of world-aligned boxes around `geoms` (local boxes `aabb`)."""
    R = d.geom_xmat[geoms].reshape(-1, 3, 3)
    centre = d.geom_xpos[geoms] + np.einsum("nij,nj->ni", R, aabb[:, :3])
    half = np.einsum("nij,nj->ni", np.abs(R), aabb[:, 3:])
    return centre, half
