"""Part presence on the pallet slots: one upward light beam per slot, cast by MuJoCo's `mj_ray`.

A touch sensor cannot see a part that rests there: MuJoCo puts a resting part to sleep and a
sleeping body has no contacts. A beam from just below the slot's surface up through it is broken
by a part standing on the slot, asleep or not, and not by a gripper passing above (a part
shorter than the gap would be; parts are at least a few centimetres tall). One ray per slot per
PLC scan costs about 1.5 us each, far less than a rangefinder sensor evaluated at every physics
step. Nearly all of that is the Python call (MuJoCo's loop over the geoms is cheap), but
`mujoco.mj_multiRay` casts a fan of rays from one point, not parallel beams from six; and a numpy
pre-test of which geoms come near the beams costs as many calls as it saves (the speed specification).
"""

from __future__ import annotations

import mujoco
import numpy as np

BEAM_START_BELOW_M = 0.005     # the emitter sits 5 mm under the slot surface, in the board
                               # (deeper than a resting part ever sinks into it)
BLOCKED_WITHIN_M = 0.010       # a part standing on the slot breaks the beam within 10 mm


class SlotEyes:
    """Presence of a part on each pallet slot, from a ray up through the slot site."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, slot_sites: np.ndarray) -> None:
        self.m, self.d = model, data
        self.sites = [int(s) for s in slot_sites]
        self._board = [int(model.site_bodyid[s]) for s in self.sites]
        self._up = np.array([0.0, 0.0, 1.0])
        self._starts: list[np.ndarray] = []

    def read(self) -> list[bool]:
        """One presence value per slot, in slot order."""
        if not self._starts:   # pallet boards are fixed in the world: read each start once
            self._starts = [np.array(self.d.site_xpos[site] - BEAM_START_BELOW_M * self._up)
                            for site in self.sites]
        m, d, up, ray = self.m, self.d, self._up, mujoco.mj_ray
        reach = BLOCKED_WITHIN_M + BEAM_START_BELOW_M
        # geomid=None: the id of the geom hit is an output only, not needed (~0.1 us a ray).
        return [0.0 <= ray(m, d, start, up, None, 0, board, None) <= reach
                for start, board in zip(self._starts, self._board)]
