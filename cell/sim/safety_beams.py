"""The light curtain's beams, cast once per scan: what its rangefinders measure, at scan rate.

MuJoCo evaluates every rangefinder sensor at every physics step; 51 beams cost about 180 us per
step in the cell (3.5 us a ray, measured), four times the rest of the physics. A curtain's output
is only read once per PLC scan, so the layout removes the rangefinder sensors and this caster
computes the same rays when the scan reads them: `mj_ray` from each beam site along its z axis,
all geom groups, static geoms included, the site's own body (the emitter) excluded, exactly the
rangefinder's ray (MuJoCo engine_sensor.c, mjSENS_RANGEFINDER). A conservative cull skips the rays
that no geom can reach: a beam is cast only if some geom's bounding sphere (MuJoCo's
`geom_rbound`, the test mj_ray itself starts with) and then its world box overlap the curtain's
field at the beam's height. Geoms welded to the world are tested once; the receiver post, which every beam reaches at
the clear distance, is left out of the cull.
"""

from __future__ import annotations

import mujoco
import numpy as np

# The field's half thickness across the beams for the cull, m: rays have no width, so a margin of
# round-off only.
FIELD_HALF_THICKNESS_M = 1e-4


class BeamCaster:
    """Readings of the curtain's beams (m; -1 = no return) by ray casting; see the docstring."""

    def __init__(self, m: mujoco.MjModel, d: mujoco.MjData, prefix: str, n_beams: int,
                 width_m: float) -> None:
        self.m, self.d = m, d
        self.sites = np.array([m.site(f"{prefix}beam{k}").id for k in range(n_beams)])
        self.root = int(m.site_bodyid[self.sites[0]])
        receiver = m.body(f"{prefix}receiver").id
        own = {self.root, receiver}
        geoms = np.array([g for g in range(m.ngeom) if int(m.geom_bodyid[g]) not in own
                          and m.geom_type[g] != mujoco.mjtGeom.mjGEOM_PLANE], dtype=int)
        static = m.body_weldid[m.geom_bodyid[geoms]] == 0   # welded to the world: never move
        self.width_m = width_m
        self._geomid = np.zeros(1, dtype=np.int32)
        mujoco.mj_kinematics(m, d)
        start = d.site_xpos[self.sites[0]].copy()
        end = start + d.site_xmat[self.sites[0]].reshape(3, 3)[:, 2] * width_m
        lo, hi = np.minimum(start, end), np.maximum(start, end)
        self.field_lo = lo[:2] - FIELD_HALF_THICKNESS_M
        self.field_hi = hi[:2] + FIELD_HALF_THICKNESS_M
        self.heights = d.site_xpos[self.sites][:, 2].copy()
        self.moving = geoms[~static]
        self._rbound = m.geom_rbound[self.moving][:, None]
        self._static_z = self._overlap_z(geoms[static], m.geom_rbound[geoms[static]][:, None])
        self.rays = 0   # rays cast so far (for the cost figures)

    def _overlap_z(self, geoms: np.ndarray, r: np.ndarray) -> np.ndarray:
        """(lo, hi) z ranges of those `geoms` (radii r) that reach the field in x and y.

        Bounding spheres first, then the world boxes of the few that pass (MuJoCo's `geom_aabb`
        turned by the geom's orientation), which are tighter for flat geoms such as the mat.
        """
        d = self.d
        p = d.geom_xpos[geoms]
        near = np.all((p[:, :2] - r <= self.field_hi) & (p[:, :2] + r >= self.field_lo), axis=1)
        g = geoms[near]
        if len(g) == 0:
            return np.zeros((0, 2))
        aabb = self.m.geom_aabb[g]
        R = d.geom_xmat[g].reshape(-1, 3, 3)
        centre = d.geom_xpos[g] + np.einsum("gij,gj->gi", R, aabb[:, :3])
        extent = np.einsum("gij,gj->gi", np.abs(R), aabb[:, 3:])
        lo, hi = centre - extent, centre + extent
        hit = np.all((lo[:, :2] <= self.field_hi) & (hi[:, :2] >= self.field_lo), axis=1)
        return np.column_stack([lo[hit, 2], hi[hit, 2]])

    def _candidates_z(self) -> np.ndarray:
        """(lo, hi) z ranges of every geom that may lie on a beam now."""
        moving = self._overlap_z(self.moving, self._rbound)
        return np.vstack([self._static_z, moving]) if len(self._static_z) else moving

    def readings(self) -> np.ndarray:
        """Distance along each beam to the first geom it hits, m; the clear distance is the width."""
        out = np.full(len(self.sites), self.width_m)
        z = self._candidates_z()
        if len(z) == 0:
            return out
        cast = np.any((self.heights[:, None] >= z[:, 0]) & (self.heights[:, None] <= z[:, 1]), axis=1)
        d, m = self.d, self.m
        for k in np.flatnonzero(cast):
            site = self.sites[k]
            out[k] = mujoco.mj_ray(m, d, d.site_xpos[site], d.site_xmat[site].reshape(3, 3)[:, 2],
                                   None, 1, self.root, self._geomid)
            self.rays += 1
        return out
